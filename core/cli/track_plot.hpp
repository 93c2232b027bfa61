#pragma once
// The comparison as pictures: one SVG per period (lissajous_<T>s.svg), a panel per
// controller with the flown path (first seed; every run for the policies) over the
// reference in black, seen from above like the paper's tracking figure.
#include <string>
#include <vector>

#include "core/cli/track_comparison.hpp"

namespace rotorlab::cli {

// The file of each period in `directory`; refuses (CommandError, check_replaceable's rule)
// a name that holds anything but an earlier SVG figure, so a user's file is never replaced.
std::vector<std::string> comparison_plot_files(const std::vector<double>& periods, const std::string& directory);

// Writes the files into `directory` (created if missing) and returns their paths.
std::vector<std::string> write_comparison_plots(const Comparison& comparison, const std::string& directory);

}  // namespace rotorlab::cli
