#include "core/cli/number_options.hpp"

#include <charconv>
#include <cmath>
#include <limits>

namespace rotorlab::cli {
namespace {

std::string plain(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

}  // namespace

CLI::Validator whole_number(int64_t lo, int64_t hi) {
  const std::string limits = "a whole number from " + std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, limits](std::string& text) -> std::string {
        int64_t x = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), x);
        if (text.empty() || error != std::errc() || end != text.data() + text.size() || x < lo || x > hi)
          return "must be " + limits + ", got " + text;
        return {};
      },
      limits);
}

CLI::Validator seed_number() {
  const std::string limits = "a whole number from 0 to " + std::to_string(std::numeric_limits<uint64_t>::max());
  return CLI::Validator(
      [limits](std::string& text) -> std::string {
        uint64_t x = 0;
        // from_chars for unsigned types rejects a sign, unlike strtoull.
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), x);
        if (text.empty() || error != std::errc() || end != text.data() + text.size())
          return "must be " + limits + ", got " + text;
        return {};
      },
      limits);
}

CLI::Validator number_in(double lo, double hi) {
  const std::string limits = "a number from " + plain(lo) + " to " + plain(hi);
  return CLI::Validator(
      [lo, hi, limits](std::string& text) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(x) || x < lo || x > hi)
          return "must be " + limits + ", got " + text;
        return {};
      },
      limits);
}

}  // namespace rotorlab::cli
