#pragma once
// The comparison as pictures: one SVG per period (lissajous_<T>s.svg), a panel per
// controller with the flown path (first seed; every run for the policies) over the
// reference in black, seen from above like the paper's tracking figure.
#include <string>

#include "core/cli/track_comparison.hpp"

namespace rotorlab::cli {

// Writes the files into `directory` (created if missing) and returns their paths.
std::vector<std::string> write_comparison_plots(const Comparison& comparison, const std::string& directory);

}  // namespace rotorlab::cli
