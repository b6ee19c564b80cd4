// A small line-plot writer: inline SVG for the HTML design report (svg_plot.hpp).
#include "io/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace coldgas {

namespace {

constexpr double kCharWidthPx = 6.6;  // a 12 px sans-serif character, roughly: for the legend's layout
constexpr double kLeftPx = 72.0, kRightPx = 18.0, kBottomPx = 46.0, kTitlePx = 24.0, kLegendRowPx = 17.0;

struct Range {
  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    low = std::min(low, v);
    high = std::max(high, v);
  }
  bool empty() const { return !(low <= high); }
};

/// A tick's text: as many decimals as the step needs, exponent form for very large or small values.
std::string TickText(double value, double step) {
  if (std::abs(value) < step * 1e-9) value = 0.0;
  const double magnitude = std::max(std::abs(value), step);
  if (magnitude >= 1e6 || step < 1e-4) return fmt::format("{:.3g}", value);
  // The fewest decimals that show the step exactly (0.25: two, 0.5: one, 50: none).
  int decimals = 0;
  while (decimals < 6) {
    const double scaled = step * std::pow(10.0, decimals);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * scaled) break;
    ++decimals;
  }
  return fmt::format("{:.{}f}", value, decimals);
}

/// The axis over [low, high]: round ticks, the axis from the first to the last.
std::vector<double> AxisTicks(Range r, bool from_zero) {
  if (r.empty()) r = {0.0, 1.0};
  if (from_zero && r.low > 0.0) r.low = 0.0;
  if (r.high - r.low <= 1e-12 * std::max(std::abs(r.high), 1e-300)) {
    const double pad = r.high != 0.0 ? 0.05 * std::abs(r.high) : 1.0;
    r.low -= pad;
    r.high += pad;
  }
  // Of 5 to 8 ticks, those that waste the least of the axis beyond the data (then the fewest).
  std::vector<double> best;
  for (int target = 5; target <= 8; ++target) {
    std::vector<double> ticks = NiceTicks(r.low, r.high, target);
    if (best.empty() || ticks.back() - ticks.front() < (best.back() - best.front()) * (1.0 - 1e-9)) best = std::move(ticks);
  }
  return best;
}

struct LegendEntry {
  const PlotSeries* series;
  double x_px, y_px;
};

}  // namespace

std::string EscapeXml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::vector<double> NiceTicks(double low, double high, int target) {
  if (!(high > low) || !std::isfinite(low) || !std::isfinite(high)) return {low};
  const double raw = (high - low) / std::max(target - 1, 1);
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * power;
  for (const double factor : {1.0, 2.0, 2.5, 5.0}) {
    if (factor * power >= raw * 0.999) {
      step = factor * power;
      break;
    }
  }
  const double first = std::floor(low / step + 1e-9) * step;
  const double last = std::ceil(high / step - 1e-9) * step;
  std::vector<double> ticks;
  const int count = static_cast<int>(std::lround((last - first) / step));
  for (int i = 0; i <= count; ++i) ticks.push_back(first + i * step);
  return ticks;
}

std::string SvgLinePlot(const LinePlot& plot) {
  const double width = plot.width_px, height = plot.height_px;
  // The legend: entries in rows under the title, wrapped at the plot's width.
  std::vector<LegendEntry> legend;
  double legend_x = kLeftPx, rows = 0;
  for (const PlotSeries& s : plot.series) {
    if (s.label.empty()) continue;
    const double entry_px = 34.0 + kCharWidthPx * static_cast<double>(s.label.size()) + 14.0;
    if (rows == 0 || legend_x + entry_px > width - kRightPx) {
      rows += 1;
      legend_x = kLeftPx;
    }
    legend.push_back({&s, legend_x, kTitlePx + rows * kLegendRowPx - 4.0});
    legend_x += entry_px;
  }
  const double top = kTitlePx + rows * kLegendRowPx + 8.0;
  const double left = kLeftPx, right = width - kRightPx, bottom = height - kBottomPx;

  Range xr, yr;
  for (const PlotSeries& s : plot.series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        xr.Add(s.x[i]);
        yr.Add(s.y[i]);
      }
    }
  }
  const bool no_data = xr.empty();
  const std::vector<double> x_ticks = AxisTicks(xr, false), y_ticks = AxisTicks(yr, plot.y_from_zero);
  const double x0 = x_ticks.front(), x1 = x_ticks.back(), y0 = y_ticks.front(), y1 = y_ticks.back();
  const auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * (right - left); };
  const auto py = [&](double y) { return bottom - (y - y0) / (y1 - y0) * (bottom - top); };

  std::string svg = fmt::format(
      "<svg class=\"plot\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" role=\"img\" "
      "aria-label=\"{2}\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"12\">\n",
      plot.width_px, plot.height_px, EscapeXml(plot.title));
  svg += fmt::format("<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"#ffffff\"/>\n", width, height);
  svg += fmt::format("<text x=\"{:.1f}\" y=\"16\" font-size=\"13\" font-weight=\"bold\">{}</text>\n", left,
                     EscapeXml(plot.title));
  // Grid and ticks.
  const double x_step = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : 1.0;
  const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : 1.0;
  for (const double t : x_ticks) {
    svg += fmt::format(
        "<line x1=\"{0:.2f}\" y1=\"{1:.2f}\" x2=\"{0:.2f}\" y2=\"{2:.2f}\" stroke=\"#e3e3e3\"/>"
        "<line x1=\"{0:.2f}\" y1=\"{2:.2f}\" x2=\"{0:.2f}\" y2=\"{3:.2f}\" stroke=\"#333333\"/>"
        "<text x=\"{0:.2f}\" y=\"{4:.2f}\" text-anchor=\"middle\">{5}</text>\n",
        px(t), top, bottom, bottom + 5.0, bottom + 18.0, EscapeXml(TickText(t, x_step)));
  }
  for (const double t : y_ticks) {
    svg += fmt::format(
        "<line x1=\"{1:.2f}\" y1=\"{0:.2f}\" x2=\"{2:.2f}\" y2=\"{0:.2f}\" stroke=\"#e3e3e3\"/>"
        "<line x1=\"{3:.2f}\" y1=\"{0:.2f}\" x2=\"{1:.2f}\" y2=\"{0:.2f}\" stroke=\"#333333\"/>"
        "<text x=\"{4:.2f}\" y=\"{5:.2f}\" text-anchor=\"end\">{6}</text>\n",
        py(t), left, right, left - 5.0, left - 8.0, py(t) + 4.0, EscapeXml(TickText(t, y_step)));
  }
  svg += fmt::format("<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" fill=\"none\" "
                     "stroke=\"#333333\"/>\n",
                     left, top, right - left, bottom - top);
  svg += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"middle\">{}</text>\n", (left + right) / 2.0,
                     height - 8.0, EscapeXml(plot.x_label));
  svg += fmt::format("<text x=\"14\" y=\"{0:.2f}\" text-anchor=\"middle\" transform=\"rotate(-90 14 {0:.2f})\">{1}</text>\n",
                     (top + bottom) / 2.0, EscapeXml(plot.y_label));
  if (no_data) {
    svg += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"middle\" fill=\"#888888\">no data</text>\n",
                       (left + right) / 2.0, (top + bottom) / 2.0);
  }
  // The curves: one polyline per run of finite points.
  for (const PlotSeries& s : plot.series) {
    const std::string dash = s.dashed ? " stroke-dasharray=\"6 4\"" : "";
    std::string points;
    const auto flush = [&]() {
      if (s.line && !points.empty()) {
        svg += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"{:.2f}\" stroke-linejoin=\"round\"{} "
                           "points=\"{}\"/>\n",
                           EscapeXml(s.color), s.width_px, dash, points);
      }
      points.clear();
    };
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        flush();
        continue;
      }
      points += fmt::format("{}{:.2f},{:.2f}", points.empty() ? "" : " ", px(s.x[i]), py(s.y[i]));
      if (s.markers) {
        svg += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"2.6\" fill=\"{}\"/>\n", px(s.x[i]), py(s.y[i]),
                           EscapeXml(s.color));
      }
    }
    flush();
  }
  for (const PlotNote& note : plot.notes) {
    if (!std::isfinite(note.x) || !std::isfinite(note.y)) continue;
    svg += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" fill=\"{}\" font-weight=\"bold\">{}</text>\n", px(note.x) + 4.0,
                       py(note.y) - 4.0, EscapeXml(note.color), EscapeXml(note.text));
  }
  for (const LegendEntry& e : legend) {
    const PlotSeries& s = *e.series;
    if (s.line) {
      svg += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"{}\" "
                         "stroke-width=\"{:.2f}\"{}/>",
                         e.x_px, e.y_px - 4.0, e.x_px + 28.0, e.y_px - 4.0, EscapeXml(s.color), s.width_px,
                         s.dashed ? " stroke-dasharray=\"6 4\"" : "");
    }
    if (s.markers) {
      svg += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"2.6\" fill=\"{}\"/>", e.x_px + 14.0, e.y_px - 4.0,
                         EscapeXml(s.color));
    }
    svg += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\">{}</text>\n", e.x_px + 34.0, e.y_px, EscapeXml(s.label));
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace coldgas
