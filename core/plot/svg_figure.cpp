#include "core/plot/svg_figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

namespace rotorlab::plot {
namespace {

// The "tab10" palette: distinct, and readable for the common colour deficiencies.
const char* const kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

// Layout, in px.
constexpr double kLeft = 72, kRight = 24, kLegendRow = 18, kPanelTitle = 26, kBelowAxes = 44;

std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", v);
  return buffer;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  void add(const std::vector<double>& values) {
    for (const double v : values) add(v);
  }
  bool empty() const { return !(lo <= hi); }
};

// Maps data to pixels inside one panel's plot area.
struct Axes {
  double x0, x1, y0, y1;           // plot area in px (y0 top)
  std::vector<double> xt, yt;      // ticks, whose ends are the data range shown
  double px(double x) const { return x0 + (x - xt.front()) / (xt.back() - xt.front()) * (x1 - x0); }
  double py(double y) const { return y1 - (y - yt.front()) / (yt.back() - yt.front()) * (y1 - y0); }
};

// "M x y L x y ..." through the finite points; a gap starts a new piece.
std::string polyline(const Axes& a, const std::vector<double>& x, const std::vector<double>& y) {
  std::string d;
  bool pen_down = false;
  for (size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      pen_down = false;
      continue;
    }
    d += (pen_down ? " L" : " M") + num(a.px(x[i])) + " " + num(a.py(y[i]));
    pen_down = true;
  }
  return d;
}

// The band as one closed shape: along the upper edge, back along the lower one.
std::string band(const Axes& a, const Series& s) {
  std::string d;
  std::vector<size_t> kept;
  for (size_t i = 0; i < s.x.size(); ++i)
    if (std::isfinite(s.x[i]) && std::isfinite(s.lower[i]) && std::isfinite(s.upper[i])) kept.push_back(i);
  if (kept.size() < 2) return d;
  for (size_t k = 0; k < kept.size(); ++k) d += (k ? " L" : "M") + num(a.px(s.x[kept[k]])) + " " + num(a.py(s.upper[kept[k]]));
  for (size_t k = kept.size(); k-- > 0;) d += " L" + num(a.px(s.x[kept[k]])) + " " + num(a.py(s.lower[kept[k]]));
  return d + " Z";
}

void draw_panel(std::string& svg, const Panel& p, double top, double width, double height,
                const std::map<std::string, const char*>& colour, int index) {
  Range xr, yr;
  for (const auto& s : p.series) {
    xr.add(s.x);
    yr.add(s.y);
    yr.add(s.lower);
    yr.add(s.upper);
  }
  if (xr.empty()) xr = {0, 1};
  if (yr.empty()) yr = {0, 1};
  Axes a{kLeft, width - kRight, top + kPanelTitle, top + height - kBelowAxes, nice_ticks(xr.lo, xr.hi),
         nice_ticks(yr.lo, yr.hi, 5)};
  const std::string clip = "plot" + std::to_string(index);
  svg += "<clipPath id=\"" + clip + "\"><rect x=\"" + num(a.x0) + "\" y=\"" + num(a.y0) + "\" width=\"" +
         num(a.x1 - a.x0) + "\" height=\"" + num(a.y1 - a.y0) + "\"/></clipPath>\n";
  svg += "<text x=\"" + num(a.x0) + "\" y=\"" + num(top + 16) + "\" font-weight=\"bold\">" + escape(p.title) + "</text>\n";
  for (const double t : a.xt) {
    svg += "<line x1=\"" + num(a.px(t)) + "\" y1=\"" + num(a.y0) + "\" x2=\"" + num(a.px(t)) + "\" y2=\"" + num(a.y1) +
           "\" stroke=\"#e6e6e6\"/>\n";
    svg += "<text x=\"" + num(a.px(t)) + "\" y=\"" + num(a.y1 + 16) + "\" text-anchor=\"middle\">" + compact_number(t) +
           "</text>\n";
  }
  for (const double t : a.yt) {
    svg += "<line x1=\"" + num(a.x0) + "\" y1=\"" + num(a.py(t)) + "\" x2=\"" + num(a.x1) + "\" y2=\"" + num(a.py(t)) +
           "\" stroke=\"#e6e6e6\"/>\n";
    svg += "<text x=\"" + num(a.x0 - 6) + "\" y=\"" + num(a.py(t) + 4) + "\" text-anchor=\"end\">" + compact_number(t) +
           "</text>\n";
  }
  svg += "<text x=\"" + num((a.x0 + a.x1) / 2) + "\" y=\"" + num(a.y1 + 36) + "\" text-anchor=\"middle\">" +
         escape(p.x_label) + "</text>\n";
  svg += "<text transform=\"translate(" + num(18) + " " + num((a.y0 + a.y1) / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">" + escape(p.y_label) + "</text>\n";
  svg += "<g clip-path=\"url(#" + clip + ")\">\n";
  for (const auto& s : p.series)
    if (!s.lower.empty() && s.lower.size() == s.x.size() && s.upper.size() == s.x.size())
      svg += "<path d=\"" + band(a, s) + "\" fill=\"" + colour.at(s.label) + "\" fill-opacity=\"0.18\" stroke=\"none\"/>\n";
  for (const auto& s : p.series)
    svg += "<path d=\"" + polyline(a, s.x, s.y) + "\" fill=\"none\" stroke=\"" + colour.at(s.label) +
           "\" stroke-width=\"1.8\"><title>" + escape(s.label) + "</title></path>\n";
  svg += "</g>\n<rect x=\"" + num(a.x0) + "\" y=\"" + num(a.y0) + "\" width=\"" + num(a.x1 - a.x0) + "\" height=\"" +
         num(a.y1 - a.y0) + "\" fill=\"none\" stroke=\"#444\"/>\n";
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target_count) {
  if (!(hi > lo)) {
    const double pad = lo == 0 ? 1 : std::abs(lo) * 0.1;
    lo -= pad;
    hi += pad;
  }
  const double raw = (hi - lo) / std::max(target_count, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double n = raw / magnitude;
  // Round to 1, 2, 5 or 10 at the geometric midpoints between them.
  const double step = (n < std::sqrt(2.0) ? 1 : n < std::sqrt(10.0) ? 2 : n < std::sqrt(50.0) ? 5 : 10) * magnitude;
  const long first = static_cast<long>(std::floor(lo / step + 1e-9)), last = static_cast<long>(std::ceil(hi / step - 1e-9));
  std::vector<double> ticks;
  for (long i = first; i <= last; ++i) ticks.push_back(i == 0 ? 0.0 : i * step);
  if (ticks.size() < 2) ticks.push_back(ticks.back() + step);
  return ticks;
}

std::string compact_number(double v) {
  char buffer[32];
  const double a = std::abs(v);
  if (a >= 1e6) std::snprintf(buffer, sizeof buffer, "%.3gM", v / 1e6);
  else if (a >= 1e3) std::snprintf(buffer, sizeof buffer, "%.3gk", v / 1e3);
  else std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

std::string render_svg(const Figure& f) {
  // One colour per label, in order of first appearance.
  std::map<std::string, const char*> colour;
  std::vector<std::string> labels;
  for (const auto& p : f.panels)
    for (const auto& s : p.series)
      if (!colour.count(s.label)) {
        colour[s.label] = kColours[labels.size() % (sizeof kColours / sizeof *kColours)];
        labels.push_back(s.label);
      }
  // The legend flows left to right and wraps; text width estimated at 7 px a character.
  std::string legend;
  double x = kLeft, y = f.title.empty() ? 18 : 46;
  for (const auto& label : labels) {
    const double item = 28 + 7.0 * static_cast<double>(label.size()) + 16;
    if (x + item > f.width - kRight && x > kLeft) x = kLeft, y += kLegendRow;
    legend += "<line x1=\"" + num(x) + "\" y1=\"" + num(y - 4) + "\" x2=\"" + num(x + 22) + "\" y2=\"" + num(y - 4) +
              "\" stroke=\"" + colour[label] + "\" stroke-width=\"6\" stroke-opacity=\"0.5\"/>\n";
    legend += "<text x=\"" + num(x + 28) + "\" y=\"" + num(y) + "\">" + escape(label) + "</text>\n";
    x += item;
  }
  const double panels_top = y + 12;
  const double height = panels_top + f.panel_height * static_cast<double>(f.panels.size()) + 8;
  std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
                    num(f.width) + "\" height=\"" + num(height) + "\" viewBox=\"0 0 " + num(f.width) + " " + num(height) +
                    "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"12\">\n<rect width=\"100%\" "
                    "height=\"100%\" fill=\"white\"/>\n";
  if (!f.title.empty())
    svg += "<text x=\"" + num(f.width / 2) + "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\">" +
           escape(f.title) + "</text>\n";
  svg += legend;
  for (size_t i = 0; i < f.panels.size(); ++i)
    draw_panel(svg, f.panels[i], panels_top + f.panel_height * static_cast<double>(i), f.width, f.panel_height, colour,
               static_cast<int>(i));
  return svg + "</svg>\n";
}

}  // namespace rotorlab::plot
