// The inline SVG line plots of the HTML report (io/svg_plot.hpp): round ticks that cover the
// data, the data mapped into the frame, a break at non-finite points, escaped text, nothing
// that refers outside the element.

#include "io/svg_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

namespace coldgas {
namespace svg_plot_test {

std::size_t Count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + part.size())) ++n;
  return n;
}

TEST(NiceTicks, RoundStepsCoveringTheRange) {
  // 0.3 to 158.9 bar in about 6 ticks: a step of 25 or 50 (1, 2, 2.5, 5 times a power of ten).
  const std::vector<double> ticks = NiceTicks(0.3, 158.9, 6);
  ASSERT_GE(ticks.size(), 4u);
  EXPECT_LE(ticks.front(), 0.3);
  EXPECT_GE(ticks.back(), 158.9);
  const double step = ticks[1] - ticks[0];
  EXPECT_TRUE(step == 25.0 || step == 50.0) << step;
  for (std::size_t i = 1; i < ticks.size(); ++i) EXPECT_NEAR(ticks[i] - ticks[i - 1], step, 1e-12 * step);
  // A small range: steps of a power of ten below one.
  const std::vector<double> small = NiceTicks(0.0012, 0.0049, 5);
  EXPECT_NEAR(small[1] - small[0], 0.001, 1e-15);
}

TEST(EscapeXml, EveryMarkupCharacter) {
  EXPECT_EQ(EscapeXml("<a href=\"x\">R&D's</a>"), "&lt;a href=&quot;x&quot;&gt;R&amp;D&#39;s&lt;/a&gt;");
}

TEST(SvgLinePlot, PointsInsideTheFrameAndABreakAtNaN) {
  LinePlot plot;
  plot.title = "p <bar> & T";
  plot.x_label = "x";
  plot.y_label = "y";
  PlotSeries s;
  s.label = "replay";
  s.x = {0, 1, 2, 3, 4};
  s.y = {10, 20, std::nan(""), 40, 50};
  plot.series.push_back(s);
  const std::string svg = SvgLinePlot(plot);
  // Two polylines: the NaN breaks the curve into [0, 1] and [3, 4].
  EXPECT_EQ(Count(svg, "<polyline"), 2u);
  EXPECT_NE(svg.find("p &lt;bar&gt; &amp; T"), std::string::npos);
  EXPECT_EQ(svg.find("<bar>"), std::string::npos);
  // Every polyline point lies in the frame: x in [72, 560 - 18], y in [top, 340 - 46].
  int points = 0;
  for (std::size_t at = svg.find("points=\""); at != std::string::npos; at = svg.find("points=\"", at + 1)) {
    std::istringstream list(svg.substr(at + 8, svg.find('"', at + 8) - at - 8));
    for (std::string pair; list >> pair;) {
      const std::size_t comma = pair.find(',');
      ASSERT_NE(comma, std::string::npos) << pair;
      const double x = std::stod(pair.substr(0, comma)), y = std::stod(pair.substr(comma + 1));
      EXPECT_GE(x, 72.0 - 1e-9);
      EXPECT_LE(x, 560.0 - 18.0 + 1e-9);
      EXPECT_LE(y, 340.0 - 46.0 + 1e-9);
      EXPECT_GE(y, 0.0);
      ++points;
    }
  }
  EXPECT_EQ(points, 4);
  // Nothing outside the element: no namespace URL, no link, no url() reference.
  EXPECT_EQ(svg.find("http"), std::string::npos);
  EXPECT_EQ(svg.find("href"), std::string::npos);
  EXPECT_EQ(svg.find("url("), std::string::npos);
}

TEST(SvgLinePlot, TickLabelsShowTheStepExactly) {
  // 0 to 1 in steps of 0.25 (of 5 to 8 ticks, the one that ends at the data): 0.25 and 0.75
  // need two decimals, not one ("0.2", "0.8" would label the wrong values).
  LinePlot plot;
  PlotSeries s;
  s.x = {0.0, 1.0};
  s.y = {0.0, 1.0};
  plot.series.push_back(s);
  const std::string svg = SvgLinePlot(plot);
  for (const char* label : {">0.00<", ">0.25<", ">0.50<", ">0.75<", ">1.00<"}) {
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  }
  EXPECT_EQ(svg.find(">0.2<"), std::string::npos);
}

TEST(SvgLinePlot, NoDataSaysSo) {
  LinePlot plot;
  plot.title = "empty";
  EXPECT_NE(SvgLinePlot(plot).find("no data"), std::string::npos);
}

}  // namespace
}  // namespace coldgas
