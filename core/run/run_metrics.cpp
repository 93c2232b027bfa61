#include "core/run/run_metrics.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace rotorlab {

namespace fs = std::filesystem;

const char* const kMetricsHeader =
    "step,wall_seconds,eval_length_mean,eval_length_std,eval_return_mean,eval_return_std,"
    "weight_position,weight_orientation,weight_linear_velocity,weight_angular_velocity,weight_action,"
    "check_length_mean,check_hover_survival,check_hover_xy_m,flies\n";

MetricsWriter::MetricsWriter(const fs::path& path) : path_(path), out_(path, std::ios::app) {
  if (!out_) throw std::runtime_error("cannot open " + path.string() + " to append to it");
}

void MetricsWriter::append(int64_t step, double wall_seconds, const EvaluationResult& e, const RewardWeights& w,
                           const std::optional<FlightCheckResult>& check) {
  // The check's cells: empty when none ran; without hover numbers when its episodes
  // already missed the bar (the hover test was not flown); with the hover screen's when
  // the screen stopped it ("screened out": its 32 flights, no episodes flown).
  char cells[128] = ",,,-";
  if (check && check->hover.episodes > 0)
    std::snprintf(cells, sizeof cells, "%.2f,%.4f,%.4f,%s", check->episodes.length_mean, check->hover.survival,
                  check->hover.position_error_xy_m, check->flies ? "yes" : "no");
  else if (check && check->episodes.episodes > 0)
    std::snprintf(cells, sizeof cells, "%.2f,,,no", check->episodes.length_mean);
  else if (check)
    std::snprintf(cells, sizeof cells, ",%.4f,%.4f,screened out", check->screen.survival,
                  check->screen.position_error_xy_m);
  char row[640];
  std::snprintf(row, sizeof row, "%lld,%.3f,%.2f,%.2f,%.3f,%.3f,%g,%g,%g,%g,%g,%s\n", static_cast<long long>(step),
                wall_seconds, e.length_mean, e.length_std, e.return_mean, e.return_std, w.position, w.orientation,
                w.linear_velocity, w.angular_velocity, w.action, cells);
  out_ << row << std::flush;
  if (!out_) throw std::runtime_error("cannot write " + path_.string() + " (disk full?)");
}

void MetricsWriter::sync() {
  const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  if (fd >= 0) ::close(fd);
  if (!synced) throw std::runtime_error("cannot put " + path_.string() + " on disk");
}

std::vector<MetricsRow> read_metrics(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error("cannot read " + path.string());
  std::vector<std::string> lines;
  for (size_t at = 0; at < text.size();) {
    const size_t end = text.find('\n', at);
    if (end == std::string::npos) break;  // cut short by a crash
    lines.push_back(text.substr(at, end - at));
    at = end + 1;
  }
  if (lines.empty()) return {};
  std::vector<std::string> header;
  std::istringstream names(lines[0]);
  for (std::string name; std::getline(names, name, ',');) header.push_back(name);
  const auto column = [&](const char* name) {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    throw std::runtime_error(path.string() + " has no column " + name);
  };
  const size_t step = column("step"), length_mean = column("eval_length_mean"), length_std = column("eval_length_std"),
               return_mean = column("eval_return_mean"), return_std = column("eval_return_std");
  const size_t wall = column("wall_seconds");
  std::vector<MetricsRow> rows;
  for (size_t l = 1; l < lines.size(); ++l) {
    const std::string where = path.string() + " line " + std::to_string(l + 1);
    std::vector<std::string> cells;
    std::istringstream row(lines[l]);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (!lines[l].empty() && lines[l].back() == ',') cells.emplace_back();
    if (cells.size() != header.size())
      throw std::runtime_error(where + " has " + std::to_string(cells.size()) + " cells, the header " +
                               std::to_string(header.size()));
    const auto number = [&](size_t c) {
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      if (cells[c].empty() || *end != '\0' || !std::isfinite(v))
        throw std::runtime_error(where + ": " + header[c] + " \"" + cells[c] + "\" is not a finite number");
      return v;
    };
    const auto not_negative = [&](size_t c) {
      const double v = number(c);
      if (v < 0) throw std::runtime_error(where + ": " + header[c] + " " + cells[c] + " is negative, which no run writes");
      return v;
    };
    MetricsRow r;
    r.step = static_cast<int64_t>(not_negative(step));
    if (!rows.empty() && r.step <= rows.back().step)
      throw std::runtime_error(where + ": step " + cells[step] + " does not follow step " +
                               std::to_string(rows.back().step) + " (rows are one per evaluation, in order)");
    r.wall_seconds = not_negative(wall);
    r.length_mean = not_negative(length_mean);
    r.length_std = not_negative(length_std);
    r.return_mean = number(return_mean);
    r.return_std = not_negative(return_std);
    rows.push_back(r);
  }
  return rows;
}

int64_t last_metrics_step(const fs::path& path) {
  std::ifstream in(path, std::ios::ate);
  if (!in) return 0;
  const std::streamoff size = in.tellg();
  const std::streamoff start = std::max<std::streamoff>(0, size - 512);
  in.seekg(start);
  std::string tail(static_cast<size_t>(size - start), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  // The last complete line (rows end with '\n'); a header has no leading digit.
  const size_t end = tail.find_last_of('\n');
  if (end == std::string::npos || end == 0) return 0;
  const size_t begin = tail.find_last_of('\n', end - 1);
  const size_t first = begin == std::string::npos ? 0 : begin + 1;
  const std::string row = tail.substr(first, end - first);
  return !row.empty() && std::isdigit(static_cast<unsigned char>(row[0])) ? std::strtoll(row.c_str(), nullptr, 10) : 0;
}

double truncate_metrics(const fs::path& path, uint64_t bytes) {
  std::error_code error;
  fs::resize_file(path, bytes, error);
  if (error) throw std::runtime_error("cannot cut " + path.string() + " back to the checkpoint's rows: " + error.message());
  // The wall clock of the last row: the text after the last row's first comma.
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t end = text.empty() ? std::string::npos : text.find_last_of('\n', text.size() - 2);
  if (end == std::string::npos) return 0;  // the header alone
  const std::string row = text.substr(end + 1);
  const size_t comma = row.find(',');
  return comma == std::string::npos ? 0 : std::strtod(row.c_str() + comma + 1, nullptr);
}

}  // namespace rotorlab
