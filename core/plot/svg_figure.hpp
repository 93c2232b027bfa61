#pragma once
// Line charts with shaded bands (mean and standard deviation, or any interval) as SVG,
// written directly: no plotting dependency. A figure is a stack of panels sharing one
// legend; a series keeps its colour in every panel (matched by label).
#include <string>
#include <vector>

namespace rotorlab::plot {

struct Series {
  std::string label;
  std::vector<double> x, y;
  std::vector<double> lower, upper;  // the band, same length as x; empty for none
};

struct Panel {
  std::string title, x_label, y_label;
  std::vector<Series> series;
};

struct Figure {
  std::string title;
  std::vector<Panel> panels;
  double width = 760;         // px
  double panel_height = 300;  // px, plot area and axes of one panel
};

// A complete SVG document. Points with a non-finite coordinate are left out.
std::string render_svg(const Figure& figure);

// Round tick positions (1, 2 or 5 times a power of ten apart) covering [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target_count = 6);

// 300000 -> "300k", 3000000 -> "3M", 2500 -> "2.5k", -171 -> "-171", 0.25 -> "0.25".
std::string compact_number(double value);

}  // namespace rotorlab::plot
