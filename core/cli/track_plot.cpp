#include "core/cli/track_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/cli/output_file.hpp"
#include "core/util/atomic_file.hpp"

namespace rotorlab::cli {
namespace {

constexpr double kPanelWidth = 360, kPanelHeight = 260, kMargin = 24, kTitle = 34;
constexpr double kXRange = 1.45, kYRange = 0.95;  // m either side of the centre: the figure plus room
const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf"};

struct Panel {
  double left, top;
  double x(double metres) const { return left + kMargin + (metres + kXRange) / (2 * kXRange) * (kPanelWidth - 2 * kMargin); }
  double y(double metres) const {
    return top + kTitle + (kYRange - metres) / (2 * kYRange) * (kPanelHeight - kTitle - kMargin);
  }
};

// A polyline through every second sample of the trajectory time range (settling left out).
void path(std::ostringstream& out, const Panel& p, const TrackingResult& r, bool reference, const char* style) {
  out << "<polyline fill=\"none\" " << style << " points=\"";
  for (size_t i = 0; i < r.samples.size(); i += 2) {
    const TrackingSample& s = r.samples[i];
    if (s.time_s <= 0) continue;
    const Eigen::Vector3f& v = reference ? s.reference : s.position;
    const double px = std::clamp(double(v.x()), -kXRange, kXRange), py = std::clamp(double(v.y()), -kYRange, kYRange);
    char b[48];
    std::snprintf(b, sizeof b, "%.1f,%.1f ", p.x(px), p.y(py));
    out << b;
  }
  out << "\"/>\n";
}

std::string format(const char* f, double a, double b = 0) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, f, a, b);
  return buffer;
}

}  // namespace

std::vector<std::string> comparison_plot_files(const std::vector<double>& periods, const std::string& directory) {
  std::vector<std::string> files;
  for (double period : periods) {
    files.push_back((std::filesystem::path(directory) / format("lissajous_%gs.svg", period)).string());
    check_replaceable(files.back(), "--plot", "SVG figure", kSvgStart);
  }
  return files;
}

std::vector<std::string> write_comparison_plots(const Comparison& c, const std::string& directory) {
  const std::vector<std::string> files = comparison_plot_files(c.periods, directory);
  std::filesystem::create_directories(directory);
  // One panel per classical controller, one for all policies together.
  std::vector<std::vector<size_t>> panels;
  std::vector<size_t> policies;
  for (size_t i = 0; i < c.pilots.size(); ++i) {
    if (c.pilots[i].actor)
      policies.push_back(i);
    else
      panels.push_back({i});
  }
  if (!policies.empty()) panels.push_back(policies);
  for (size_t k = 0; k < c.periods.size(); ++k) {
    std::ostringstream out;
    const double width = kPanelWidth * static_cast<double>(panels.size());
    out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << kPanelHeight
        << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    for (size_t j = 0; j < panels.size(); ++j) {
      const Panel p{kPanelWidth * static_cast<double>(j), 0};
      const Pilot& first = c.pilots[panels[j].front()];
      const bool policy = first.actor != nullptr;
      std::string title = policy ? "policy (" + std::to_string(panels[j].size()) + " runs)" : first.name;
      title += format(", T = %g s", c.periods[k]);
      out << "<rect x=\"" << p.left + kMargin << "\" y=\"" << kTitle << "\" width=\"" << kPanelWidth - 2 * kMargin
          << "\" height=\"" << kPanelHeight - kTitle - kMargin << "\" fill=\"none\" stroke=\"#ccc\"/>\n";
      out << "<text x=\"" << p.left + kMargin << "\" y=\"14\">" << title << "</text>\n";
      path(out, p, c.results[panels[j].front()][k].flights.front(), true, "stroke=\"black\" stroke-width=\"1.5\"");
      std::string errors;
      for (size_t n = 0; n < panels[j].size(); ++n) {
        const FlightSummary& f = c.results[panels[j][n]][k];
        const TrackingResult& r = f.flights.front();
        const std::string style = std::string("stroke=\"") + kColours[policy ? n % 8 : j % 8] +
                                  "\" stroke-width=\"1\" stroke-opacity=\"0.8\"";
        path(out, p, r, false, style.c_str());
        if (r.crashed && !r.samples.empty()) {
          const Eigen::Vector3f& e = r.samples.back().position;
          out << "<text x=\"" << p.x(std::clamp(double(e.x()), -kXRange, kXRange)) - 4 << "\" y=\""
              << p.y(std::clamp(double(e.y()), -kYRange, kYRange)) + 4 << "\" fill=\"red\">x</text>\n";
        }
        if (n < 3) errors += f.crashes ? " crashed" : format(" %.3f m", f.rmse_m);
      }
      if (panels[j].size() > 3) errors += " ...";
      out << "<text x=\"" << p.left + kMargin << "\" y=\"28\" fill=\"#555\">RMSE" << errors << "</text>\n";
    }
    out << "</svg>\n";
    write_file_atomically(files[k], out.str());
  }
  return files;
}

}  // namespace rotorlab::cli
