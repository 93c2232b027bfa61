// The SVG line-and-band charts: tick choice, number labels, and that the document has
// a line per series, a band where asked, and no points that are not finite.
#include <gtest/gtest.h>

#include <cmath>

#include "core/plot/svg_figure.hpp"

using namespace rotorlab::plot;

namespace {

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST(SvgFigure, TicksAreRoundAndCoverTheRange) {
  EXPECT_EQ(nice_ticks(0, 300000), (std::vector<double>{0, 50000, 100000, 150000, 200000, 250000, 300000}));
  EXPECT_EQ(nice_ticks(10000, 295000), (std::vector<double>{0, 50000, 100000, 150000, 200000, 250000, 300000}));
  EXPECT_EQ(nice_ticks(-880, -160, 5), (std::vector<double>{-1000, -800, -600, -400, -200, 0}));
  const auto flat = nice_ticks(5, 5);  // a constant series still gets an axis
  EXPECT_LT(flat.front(), 5);
  EXPECT_GT(flat.back(), 5);
}

TEST(SvgFigure, CompactNumbers) {
  EXPECT_EQ(compact_number(300000), "300k");
  EXPECT_EQ(compact_number(3000000), "3M");
  EXPECT_EQ(compact_number(2500), "2.5k");
  EXPECT_EQ(compact_number(-171), "-171");
  EXPECT_EQ(compact_number(0.25), "0.25");
  EXPECT_EQ(compact_number(0), "0");
}

TEST(SvgFigure, DrawsALinePerSeriesAndTheBandsAsked) {
  Figure f;
  f.title = "A & B";
  Series a{"a <1>", {0, 1, 2}, {1, 2, 3}, {0, 1, 2}, {2, 3, 4}};
  Series b{"b", {0, 1, 2}, {3, NAN, 1}, {}, {}};
  f.panels = {Panel{"first", "x", "y", {a, b}}, Panel{"second", "x", "y", {b}}};
  const std::string svg = render_svg(f);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(count(svg, "stroke-width=\"1.8\""), 3u);  // lines: a, b, b
  EXPECT_EQ(count(svg, "fill-opacity=\"0.18\""), 1u);  // a's band
  EXPECT_NE(svg.find("A &amp; B"), std::string::npos);
  EXPECT_NE(svg.find("a &lt;1&gt;"), std::string::npos);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  // b keeps its colour in both panels; the NaN point breaks its line into two pieces.
  const size_t first_b = svg.find("<title>b</title>"), second_b = svg.find("<title>b</title>", first_b + 1);
  ASSERT_NE(second_b, std::string::npos);
  const auto colour_before = [&](size_t at) { return svg.substr(svg.rfind("stroke=\"#", at) + 8, 7); };
  EXPECT_EQ(colour_before(first_b), colour_before(second_b));
  EXPECT_EQ(count(svg.substr(svg.rfind("<path", first_b), first_b - svg.rfind("<path", first_b)), " M"), 2u);
}
