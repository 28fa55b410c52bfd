// Charts: bars as tall as their values on the axis (linear and log), reference series hatched,
// the legend drawn, points where their values are, the same bytes twice, and bad charts
// rejected with the problem named.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "tests/test_support.h"
#include "tools/render/chart.h"
#include "tools/render/png_image.h"

namespace haystack::tools::render {
namespace {

const Rgb kOrange{240, 140, 20};
const Rgb kBlue{40, 90, 220};
const Rgb kGreen{40, 170, 60};

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

/// Pixels of exactly `colour` in column x between rows y0 and y1.
int columnCount(const Image& image, int x, int y0, int y1, Rgb colour) {
  int n = 0;
  for (int y = y0; y < y1; ++y) n += image.pixel(x, y) == colour;
  return n;
}

/// Pixels of exactly `colour` outside the plot area.
int outsidePlot(const Image& image, const ChartFrame& f, Rgb colour) {
  int n = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x)
      if ((y < f.y0 || y > f.y1 || x < f.x0 || x >= f.x1) && image.pixel(x, y) == colour) ++n;
  return n;
}

BarChart methods(bool log_scale) {
  BarChart chart;
  chart.title = "simulations";
  chart.y_label = "count";
  chart.categories = {"DS1", "DS2", "DS3", "DS4"};
  chart.series = {{"EX", {1000, 1000, 1000, 1000}, kOrange, false},
                  {"DH", {52, 66, 77, 470}, kBlue, false},
                  {"HST", {21, 13, 25, 210}, kGreen, false},
                  {"HST paper", {21, 13, 25, 21}, kGreen, true}};
  chart.log_scale = log_scale;
  return chart;
}

/// The height in pixels of the bar of (c, s): its solid column's pixels of its colour, or for a
/// reference bar its outline's left column.
int barHeight(const Image& image, const BarChart& chart, const ChartFrame& f, int c, int s) {
  const auto [x0, x1] = barColumns(chart, f, c, s);
  const bool reference = chart.series[std::size_t(s)].reference;
  return columnCount(image, reference ? x0 : (x0 + x1) / 2, f.y0 - 2, f.y1,
                     chart.series[std::size_t(s)].colour);
}

TEST(ChartTest, BarsAreAsTallAsTheirValues) {
  const BarChart chart = methods(false);
  const int width = 800, height = 400;
  const Image image = renderBarChart(chart, width, height);
  ASSERT_EQ(image.width(), width);
  ASSERT_EQ(image.height(), height);
  const ChartFrame f = barChartFrame(chart, width, height);
  EXPECT_EQ(f.low, 0);
  EXPECT_GE(f.high, 1000);
  EXPECT_LT(f.high, 1500);  // a round top near the largest value
  for (int c = 0; c < 4; ++c)
    for (int s = 0; s < 4; ++s) {
      const double value = chart.series[std::size_t(s)].values[std::size_t(c)];
      const double expected = f.valueY(0) - f.valueY(value);
      EXPECT_NEAR(barHeight(image, chart, f, c, s), expected, 1.0) << c << " " << s;
      // Proportional to the value: 1000 is as tall as 1000 / value bars of this one.
      EXPECT_NEAR(barHeight(image, chart, f, c, s) * 1000.0 / value,
                  barHeight(image, chart, f, 0, 0), 1.5 * 1000.0 / value)
          << c << " " << s;
    }
  // The bars of a group side by side, in series order, not overlapping.
  for (int s = 1; s < 4; ++s)
    EXPECT_LE(barColumns(chart, f, 1, s - 1).second, barColumns(chart, f, 1, s).first);
  // A reference bar is hatched: its colour and a paler one inside.
  const auto [x0, x1] = barColumns(chart, f, 3, 3);
  int pale = 0, full = 0;
  for (int y = int(f.valueY(21)) + 2; y < f.y1 - 1; ++y)
    for (int x = x0 + 1; x < x1 - 1; ++x) {
      const Rgb p = image.pixel(x, y);
      full += p == kGreen;
      pale += p.g > kGreen.g && p.r > kGreen.r && p.b > kGreen.b;
    }
  EXPECT_GT(full, 0);
  EXPECT_GT(pale, full);
}

TEST(ChartTest, LogScaleSpacesDecadesEvenly) {
  const BarChart chart = methods(true);
  const Image image = renderBarChart(chart, 800, 400);
  const ChartFrame f = barChartFrame(chart, 800, 400);
  // Decades from 10 (at or below 13) to 1000: the EX bars reach the top.
  EXPECT_EQ(f.low, 10);
  EXPECT_EQ(f.high, 1000);
  EXPECT_TRUE(f.log_scale);
  const int top = f.y1 - f.y0;
  EXPECT_NEAR(barHeight(image, chart, f, 0, 0), top, 1.0);
  for (int c = 0; c < 4; ++c)
    for (int s = 1; s < 3; ++s) {
      const double value = chart.series[std::size_t(s)].values[std::size_t(c)];
      EXPECT_NEAR(barHeight(image, chart, f, c, s), top * (std::log10(value) - 1) / 2, 1.0)
          << c << " " << s;
    }
  // Equal ratios, equal steps: 21 -> 210 (DS4's HST) is a decade, as 47 -> 470 would be.
  const int h21 = barHeight(image, chart, f, 0, 2), h210 = barHeight(image, chart, f, 3, 2);
  EXPECT_NEAR(h210 - h21, top / 2.0, 2.0);
}

TEST(ChartTest, LegendShowsEverySeriesAndChartsAreTheSameBytes) {
  const BarChart chart = methods(true);
  const Image image = renderBarChart(chart, 800, 400);
  const ChartFrame f = barChartFrame(chart, 800, 400);
  // Swatches outside the plot: the solid ones whole, the hatched one outlined.
  const int swatch = 7 * 2;  // the text's line at scale 2
  EXPECT_GE(outsidePlot(image, f, kOrange), swatch * swatch);
  EXPECT_GE(outsidePlot(image, f, kBlue), swatch * swatch);
  EXPECT_GE(outsidePlot(image, f, kGreen), swatch * swatch + 4 * (swatch - 1));
  // Text in the legend's row: dark pixels right of each swatch.
  int text = 0;
  for (int y = 0; y < f.y0; ++y)
    for (int x = f.x0; x < image.width(); ++x) text += image.pixel(x, y) == (Rgb{20, 20, 20});
  EXPECT_GT(text, 200);

  const std::string dir = haystack::testing::scratchDir("charts");
  writeBarChart(chart, dir + "/a.png", 800, 400);
  writeBarChart(chart, dir + "/b.png", 800, 400);
  EXPECT_TRUE(haystack::testing::readFile(dir + "/a.png") ==
              haystack::testing::readFile(dir + "/b.png"));
  EXPECT_TRUE(readPng(dir + "/a.png") == image);
}

TEST(ChartTest, PointsSitAtTheirValues) {
  // Fig. 7: per dataset, the target's centre displacement and the needle tip's, mm.
  PointChart chart;
  chart.title = "displacements";
  chart.y_label = "mm";
  chart.categories = {"DS1", "DS2", "DS3", "DS4", "DS5"};
  chart.series = {{"target centre", {4.2, 7.5, 2.0, 9.1, 5.5}, kOrange, Marker::kCircle},
                  {"needle tip", {6.0, 3.1, 2.2, 16.0, 8.8}, kBlue, Marker::kSquare}};
  const Image image = renderPointChart(chart, 640, 360);
  ASSERT_EQ(image.width(), 640);
  ASSERT_EQ(image.height(), 360);
  const ChartFrame f = pointChartFrame(chart, 640, 360);
  EXPECT_EQ(f.low, 0);
  EXPECT_GE(f.high, 16);
  for (int c = 0; c < 5; ++c)
    for (int s = 0; s < 2; ++s) {
      const double value = chart.series[std::size_t(s)].values[std::size_t(c)];
      const double x = pointX(chart, f, c, s), y = f.valueY(value);
      EXPECT_EQ(image.pixel(int(x), int(y)), chart.series[std::size_t(s)].colour) << c << s;
      // The marker's centre: its colour spans about as far up as down (within a pixel).
      int up = 0, down = 0;
      while (image.pixel(int(x), int(y) - up - 1) == chart.series[std::size_t(s)].colour) ++up;
      while (image.pixel(int(x), int(y) + down + 1) == chart.series[std::size_t(s)].colour) ++down;
      EXPECT_LE(std::abs(up - down), 1) << c << s;
    }
  // The pair of DS4 (9.1 and 16 mm) joined by a grey line half-way.
  const double mx = 0.5 * (pointX(chart, f, 3, 0) + pointX(chart, f, 3, 1));
  const double my = 0.5 * (f.valueY(9.1) + f.valueY(16.0));
  int grey = 0;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx)
      grey += image.pixel(int(mx) + dx, int(my) + dy) == (Rgb{150, 150, 150});
  EXPECT_GT(grey, 0);
  EXPECT_TRUE(renderPointChart(chart, 640, 360) == image);
}

TEST(ChartTest, BadChartsAreRejectedWithTheProblemNamed) {
  auto barError = [](const std::function<void(BarChart&)>& spoil) {
    BarChart chart = methods(true);
    spoil(chart);
    return errorOf([&] { renderBarChart(chart, 800, 400); });
  };
  EXPECT_NE(barError([](auto& c) { c.categories.clear(); }).find("'simulations': no categories"),
            std::string::npos);
  EXPECT_NE(barError([](auto& c) { c.series.clear(); }).find("no series"), std::string::npos);
  const std::string negative = barError([](auto& c) { c.series[1].values[1] = -3; });
  EXPECT_NE(negative.find("series 'DH', DS2"), std::string::npos) << negative;
  EXPECT_NE(negative.find("-3 cannot be drawn on a log scale"), std::string::npos) << negative;
  EXPECT_NE(barError([](auto& c) { c.series[0].values[2] = 0; }).find("log scale"),
            std::string::npos);
  EXPECT_NE(barError([](auto& c) {
              c.series[2].values[3] = std::nan("");
            }).find("series 'HST', DS4: the value is not a number"),
            std::string::npos);
  EXPECT_NE(barError([](auto& c) { c.series[2].values[0] = INFINITY; }).find("not finite"),
            std::string::npos);
  EXPECT_NE(barError([](auto& c) {
              c.series[3].values.pop_back();
            }).find("series 'HST paper' has 3 values for 4 categories"),
            std::string::npos);
  EXPECT_NE(errorOf([] { renderBarChart(methods(false), 60, 40); }).find("too small"),
            std::string::npos);
  // Negative values are fine on a linear scale: the axis goes below 0.
  BarChart below = methods(false);
  below.series[1].values[1] = -300;
  EXPECT_EQ(errorOf([&] { renderBarChart(below, 800, 400); }), "(no error)");
  EXPECT_LE(barChartFrame(below, 800, 400).low, -300);

  PointChart points;
  points.categories = {"DS1"};
  points.series = {{"tip", {std::nan("")}, kBlue, Marker::kDiamond}};
  EXPECT_NE(errorOf([&] {
              renderPointChart(points, 640, 360);
            }).find("point chart: series 'tip', DS1: the value is not a number"),
            std::string::npos);
}

}  // namespace
}  // namespace haystack::tools::render
