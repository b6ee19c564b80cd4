#pragma once
/// A small line-plot writer: one plot as an inline SVG element (axes, ticks, labels, polylines,
/// a legend), for the HTML design report (io/html_report.hpp), so that the report needs no
/// Python or any other program at run time. Nothing fancy: linear axes, solid or dashed lines,
/// optional point markers, text notes at data coordinates. The element carries no xmlns (HTML
/// puts an inline <svg> in the SVG namespace itself) and references nothing outside itself.

#include <string>
#include <string_view>
#include <vector>

namespace coldgas {

/// One curve. Non-finite points break the line (nothing is drawn through them).
struct PlotSeries {
  std::string label;            // the legend's entry; "" for none
  std::vector<double> x;
  std::vector<double> y;        // as many as x
  std::string color = "#1f4e8c";
  bool dashed = false;
  double width_px = 1.6;
  bool markers = false;         // a dot at every point
  bool line = true;             // false: the dots alone
};

/// A text at a data point (a numbered state, "FAILED").
struct PlotNote {
  double x = 0.0;
  double y = 0.0;
  std::string text;
  std::string color = "#222222";
};

struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<PlotSeries> series;
  std::vector<PlotNote> notes;
  int width_px = 560;
  int height_px = 340;
  bool y_from_zero = false;     // the y axis starts at 0 (when the data are positive)
};

/// The plot as one <svg> element. Axes span the finite data (with a margin, rounded to ticks);
/// a plot without finite data draws its frame and says "no data".
std::string SvgLinePlot(const LinePlot& plot);

/// About `target` round tick values (1, 2, 2.5 or 5 times a power of ten) covering [low, high].
std::vector<double> NiceTicks(double low, double high, int target = 6);

/// `text` with & < > " ' escaped, for XML and HTML text and attribute values.
std::string EscapeXml(std::string_view text);

}  // namespace coldgas
