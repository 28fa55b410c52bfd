#pragma once

// Charts of the benchmark as PNG pictures (the paper's Table 2 as bars per dataset and method,
// its Fig. 7 as paired points): a grouped bar chart and a point chart on one y axis, linear or
// logarithmic, with ticks, a legend and a title, drawn with the bitmap font. Deterministic: the
// same chart gives the same bytes. Bad input throws std::invalid_argument naming the problem.

#include <string>
#include <utility>
#include <vector>

#include "tools/render/png_image.h"

namespace haystack::tools::render {

/// One series of a bar chart (a method): one value per category.
struct BarSeries {
  std::string name;            // legend text
  std::vector<double> values;  // one per category, finite; > 0 on a log scale
  Rgb colour;
  /// A reference (the paper's values): drawn lighter and hatched, outlined in `colour`.
  bool reference = false;
};

/// Bars grouped by category (x), one per series in each group.
struct BarChart {
  std::string title;
  std::string y_label;                  // written above the y axis, e.g. "simulations"
  std::vector<std::string> categories;  // e.g. DS1 .. DS12
  std::vector<BarSeries> series;
  /// A logarithmic y axis (simulation counts from 13 to 1000): decades from the power of ten at
  /// or below the smallest value to the one at or above the largest; bars rise from its bottom.
  bool log_scale = false;
};

enum class Marker { kCircle, kSquare, kDiamond };

/// One series of a point chart: one value per category.
struct PointSeries {
  std::string name;
  std::vector<double> values;  // one per category, finite; > 0 on a log scale
  Rgb colour;
  Marker marker = Marker::kCircle;
};

/// Points per category, the points of a category side by side (the paper's Fig. 7: the target's
/// centre displacement and the tip's, mm, per dataset).
struct PointChart {
  std::string title;
  std::string y_label;
  std::vector<std::string> categories;
  std::vector<PointSeries> series;
  bool log_scale = false;
  bool link_pairs = true;  // a thin grey line joins the points of each category
};

/// Where a chart's plot lies and how values map to pixels (the picture's own geometry, for tests
/// and for annotations).
struct ChartFrame {
  int x0 = 0, y0 = 0, x1 = 0,
      y1 = 0;                // the plot area, pixels [x0, x1) x [y0, y1); the x axis at y1
  double low = 0, high = 1;  // the y axis' range, the chart's units
  bool log_scale = false;
  int categories = 1;
  /// The pixel row (continuous, growing downwards) of a value: y1 at `low`, y0 at `high`.
  double valueY(double value) const;
  /// The horizontal centre of category c's group, pixels.
  double categoryX(int c) const;
  /// The width of one category's group, pixels.
  double groupWidth() const { return double(x1 - x0) / categories; }
};

/// The frame of a bar chart of width x height pixels (validates the chart).
ChartFrame barChartFrame(const BarChart& chart, int width, int height);
/// The columns [first, last) of the bar of series s in category c.
std::pair<int, int> barColumns(const BarChart& chart, const ChartFrame& frame, int c, int s);
Image renderBarChart(const BarChart& chart, int width, int height);
/// Writes renderBarChart() as a PNG (PngError when it cannot be written).
void writeBarChart(const BarChart& chart, const std::string& png, int width, int height);

/// The frame of a point chart of width x height pixels (validates the chart).
ChartFrame pointChartFrame(const PointChart& chart, int width, int height);
/// The horizontal centre of the point of series s in category c, pixels.
double pointX(const PointChart& chart, const ChartFrame& frame, int c, int s);
Image renderPointChart(const PointChart& chart, int width, int height);
void writePointChart(const PointChart& chart, const std::string& png, int width, int height);

}  // namespace haystack::tools::render
