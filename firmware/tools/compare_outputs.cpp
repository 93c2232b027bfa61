// Compares the scenario program's output on the host with its output under QEMU (see
// firmware/qemu/scenario.c for the line format):
//   compare_outputs HOST.txt TARGET.txt [TOLERANCE]
// M lines must be identical, A lines (float bit patterns) equal to TOLERANCE (default 1e-5),
// U lines (motor commands) to 1 count, T lines (target only) are reported, not compared.
// Exit status 0 when everything matches and both runs finished with "done 1".
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Line {
  std::string kind, label, text;
  std::vector<std::string> values;
};

std::vector<Line> read_lines(const std::string& path, std::vector<Line>& timing) {
  std::ifstream file(path);
  if (!file) {
    std::cerr << "cannot read " << path << "\n";
    std::exit(2);
  }
  std::vector<Line> lines;
  std::string text;
  while (std::getline(file, text)) {
    std::istringstream tokens(text);
    Line line;
    std::string index;
    if (!(tokens >> line.kind >> line.label >> index)) continue;  // QEMU noise, empty lines
    if (line.kind.size() != 1 || std::strchr("MAUT", line.kind[0]) == nullptr) continue;
    line.label += " " + index;
    line.text = text;
    std::string value;
    while (tokens >> value) line.values.push_back(value);
    (line.kind == "T" ? timing : lines).push_back(line);
  }
  return lines;
}

float from_bits(const std::string& hex) {
  const std::uint32_t bits = static_cast<std::uint32_t>(std::stoul(hex, nullptr, 16));
  float value;
  std::memcpy(&value, &bits, sizeof(value));
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: " << argv[0] << " HOST.txt TARGET.txt [TOLERANCE]\n";
    return 2;
  }
  const double tolerance = argc > 3 ? std::atof(argv[3]) : 1e-5;
  std::vector<Line> host_timing, target_timing;
  const std::vector<Line> host = read_lines(argv[1], host_timing);
  const std::vector<Line> target = read_lines(argv[2], target_timing);

  int mismatches = 0;
  double worst = 0.0;
  std::size_t actions = 0;
  auto report = [&](const Line& a, const Line& b, const std::string& why) {
    if (++mismatches <= 20) std::cerr << "mismatch (" << why << "):\n  host:   " << a.text << "\n  target: " << b.text << "\n";
  };
  if (host.size() != target.size()) {
    std::cerr << "host printed " << host.size() << " lines, target " << target.size() << "\n";
    ++mismatches;
  }
  const std::size_t n = std::min(host.size(), target.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Line& a = host[i];
    const Line& b = target[i];
    if (a.kind != b.kind || a.label != b.label || a.values.size() != b.values.size()) {
      report(a, b, "structure");
      continue;
    }
    for (std::size_t v = 0; v < a.values.size(); ++v) {
      if (a.kind == "M" && a.values[v] != b.values[v]) {
        report(a, b, "exact value");
        break;
      }
      if (a.kind == "U" && std::llabs(std::atoll(a.values[v].c_str()) - std::atoll(b.values[v].c_str())) > 1) {
        report(a, b, "motor command beyond 1 count");
        break;
      }
      if (a.kind == "A") {
        const float x = from_bits(a.values[v]);
        const float y = from_bits(b.values[v]);
        const double difference = std::fabs(static_cast<double>(x) - static_cast<double>(y));
        ++actions;
        if (!(difference <= tolerance)) {
          report(a, b, "action beyond tolerance");
          break;
        }
        worst = std::max(worst, difference);
      }
    }
  }
  bool finished = false;
  for (const std::vector<Line>* lines : {&host, &target}) {
    bool done = false;
    for (const Line& line : *lines) done = done || (line.label == "done 0" && line.values.size() == 1 && line.values[0] == "1");
    if (!done) std::cerr << (lines == &host ? "host" : "target") << " run did not finish with done 1\n";
    finished = finished || done;
    if (!done) ++mismatches;
  }
  std::cout << "compared " << n << " lines, " << actions << " action values, worst difference " << worst
            << " (tolerance " << tolerance << ")\n";
  for (const Line& line : target_timing) std::cout << "target timing: " << line.text << "\n";
  if (mismatches > 0) {
    std::cerr << mismatches << " mismatches\n";
    return 1;
  }
  std::cout << "host and target agree\n";
  return finished ? 0 : 1;
}
