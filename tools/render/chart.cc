#include "tools/render/chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "tools/render/bitmap_font.h"

namespace haystack::tools::render {

namespace {

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kText{20, 20, 20};
constexpr Rgb kGrid{225, 225, 225};
constexpr Rgb kLink{150, 150, 150};

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", v);
  return text;
}

/// A legend entry: a bar swatch (plain or hatched) or a point marker.
struct Key {
  std::string name;
  Rgb colour;
  bool reference = false;
  bool point = false;
  Marker marker = Marker::kCircle;
};

/// What the bar and the point chart share: the axis, the layout, the legend.
struct Spec {
  std::string what;  // "bar chart 'title'", for messages
  std::string title, y_label;
  std::vector<std::string> categories;
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;
  std::vector<Key> keys;
  bool log_scale = false;
};

[[noreturn]] void fail(const Spec& spec, const std::string& message) {
  throw std::invalid_argument(spec.what + ": " + message);
}

void validate(const Spec& spec, int width, int height) {
  if (spec.categories.empty()) fail(spec, "no categories");
  if (spec.values.empty()) fail(spec, "no series");
  for (std::size_t s = 0; s < spec.values.size(); ++s) {
    const std::string series = "series '" + spec.names[s] + "'";
    if (spec.values[s].size() != spec.categories.size())
      fail(spec, series + " has " + std::to_string(spec.values[s].size()) + " values for " +
                     std::to_string(spec.categories.size()) + " categories");
    for (std::size_t c = 0; c < spec.categories.size(); ++c) {
      const double v = spec.values[s][c];
      const std::string where = series + ", " + spec.categories[c];
      if (std::isnan(v)) fail(spec, where + ": the value is not a number (NaN)");
      if (!std::isfinite(v)) fail(spec, where + ": the value " + number(v) + " is not finite");
      if (spec.log_scale && !(v > 0))
        fail(spec, where + ": the value " + number(v) + " cannot be drawn on a log scale (> 0)");
    }
  }
  if (width < 120 || height < 80)
    fail(spec, "the image (" + std::to_string(width) + " x " + std::to_string(height) +
                   " pixels) is too small (at least 120 x 80)");
}

/// The largest of 1, 2, 5 times a power of ten that is at least `v` (> 0).
double niceStep(double v) {
  const double power = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * power >= v * (1 - 1e-12)) return m * power;
  return 10 * power;
}

struct Axis {
  double low = 0, high = 1;
  std::vector<double> ticks;
};

Axis axisOf(const Spec& spec) {
  double lo = spec.values[0][0], hi = lo;
  for (const auto& series : spec.values)
    for (double v : series) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  Axis axis;
  if (spec.log_scale) {
    const double e0 = std::floor(std::log10(lo));
    double e1 = std::ceil(std::log10(hi));
    if (e1 <= e0) e1 = e0 + 1;
    axis.low = std::pow(10.0, e0);
    axis.high = std::pow(10.0, e1);
    for (double e = e0; e <= e1; ++e) axis.ticks.push_back(std::pow(10.0, e));
    return axis;
  }
  lo = std::min(lo, 0.0);
  hi = std::max(hi, 0.0);
  if (hi == lo) hi = lo + 1;
  const double step = niceStep((hi - lo) / 5);
  const double k0 = std::floor(lo / step + 1e-9), k1 = std::ceil(hi / step - 1e-9);
  axis.low = k0 * step;
  axis.high = k1 * step;
  for (double k = k0; k <= k1; ++k) axis.ticks.push_back(k * step);
  return axis;
}

struct Layout {
  int scale = 2, line = 14, pad = 8;
  int category_scale = 2;
  int title_y = 0, legend_y = 0, label_y = 0;
  std::vector<std::vector<std::size_t>> legend_rows;
  ChartFrame frame;
};

int keyWidth(const Key& key, int scale) {
  return kGlyphHeight * scale + 3 * scale + textWidth(key.name, scale) + 12 * scale;
}

Layout layoutOf(const Spec& spec, const Axis& axis, int width, int height) {
  Layout l;
  l.scale = width >= 480 && height >= 300 ? 2 : 1;
  l.line = kGlyphHeight * l.scale;
  l.pad = 4 * l.scale;
  int y = l.pad;
  if (!spec.title.empty()) {
    l.title_y = y;
    y += l.line + 2 * l.pad;
  }
  int used = 0;
  for (std::size_t k = 0; k < spec.keys.size(); ++k) {
    const int w = keyWidth(spec.keys[k], l.scale);
    if (l.legend_rows.empty() || used + w > width - 2 * l.pad) {
      l.legend_rows.emplace_back();
      used = 0;
    }
    l.legend_rows.back().push_back(k);
    used += w;
  }
  l.legend_y = y;
  y += static_cast<int>(l.legend_rows.size()) * (l.line + l.pad) + l.pad;
  if (!spec.y_label.empty()) {
    l.label_y = y;
    y += l.line + l.pad;
  }
  int tick_text = 0;
  for (double t : axis.ticks) tick_text = std::max(tick_text, textWidth(number(t), l.scale));
  ChartFrame& f = l.frame;
  f.low = axis.low;
  f.high = axis.high;
  f.log_scale = spec.log_scale;
  f.categories = static_cast<int>(spec.categories.size());
  f.x0 = l.pad + tick_text + l.pad + 3 * l.scale;
  f.x1 = width - 2 * l.pad;
  f.y0 = y + l.line / 2;  // room for the top tick's label
  f.y1 = height - (3 * l.scale + l.pad + l.line + l.pad);
  if (f.x1 - f.x0 < 2 * f.categories || f.y1 - f.y0 < 20)
    fail(spec, "the image (" + std::to_string(width) + " x " + std::to_string(height) +
                   " pixels) leaves no room for the plot");
  int widest = 0;
  for (const auto& c : spec.categories) widest = std::max(widest, textWidth(c, l.scale));
  l.category_scale = widest <= f.groupWidth() - 2 ? l.scale : 1;
  return l;
}

void drawHatched(Image& image, int x0, int y0, int x1, int y1, Rgb colour, int scale) {
  auto light = [](std::uint8_t c) {
    return static_cast<std::uint8_t>(std::lround(0.45 * c + 0.55 * 255));
  };
  const Rgb pale{light(colour.r), light(colour.g), light(colour.b)};
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const bool edge = x == x0 || x == x1 - 1 || y == y0 || y == y1 - 1;
      const bool hatch = (x + y) % (4 * scale) < scale;
      image.setPixel(x, y, edge || hatch ? colour : pale);
    }
}

void drawMarker(Image& image, double cx, double cy, double r, Marker marker, Rgb colour) {
  for (int y = int(std::floor(cy - r)); y <= int(std::ceil(cy + r)); ++y)
    for (int x = int(std::floor(cx - r)); x <= int(std::ceil(cx + r)); ++x) {
      const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
      bool inside = false;
      switch (marker) {
        case Marker::kCircle:
          inside = dx * dx + dy * dy <= r * r;
          break;
        case Marker::kSquare:
          inside = std::abs(dx) <= 0.85 * r && std::abs(dy) <= 0.85 * r;
          break;
        case Marker::kDiamond:
          inside = std::abs(dx) + std::abs(dy) <= 1.2 * r;
          break;
      }
      if (inside) image.setPixel(x, y, colour);
    }
}

/// A line of `width` pixels from (ax, ay) to (bx, by).
void drawSegment(Image& image, double ax, double ay, double bx, double by, int width, Rgb colour) {
  const double length = std::hypot(bx - ax, by - ay);
  const int steps = std::max(1, int(std::ceil(length * 4)));
  for (int i = 0; i <= steps; ++i) {
    const double t = double(i) / steps;
    const int x = int(std::floor(ax + t * (bx - ax) - 0.5 * (width - 1)));
    const int y = int(std::floor(ay + t * (by - ay) - 0.5 * (width - 1)));
    image.fillRect(x, y, width, width, colour);
  }
}

/// The title, the legend, the grid, the axes with their ticks and labels; the data is drawn
/// between drawBackground() and drawAxes() so that the axes stay on top.
void drawBackground(Image& image, const Spec& spec, const Axis& axis, const Layout& l) {
  const ChartFrame& f = l.frame;
  for (double t : axis.ticks) {
    const int y = int(std::lround(f.valueY(t)));
    if (y < f.y1) image.fillRect(f.x0, y, f.x1 - f.x0, 1, kGrid);
  }
  if (!spec.title.empty()) drawText(image, l.pad, l.title_y, spec.title, kText, l.scale);
  int y = l.legend_y;
  for (const auto& row : l.legend_rows) {
    int x = f.x0;
    for (std::size_t k : row) {
      const Key& key = spec.keys[k];
      const int s = l.line;
      if (key.point)
        drawMarker(image, x + s / 2.0, y + s / 2.0, s / 2.0, key.marker, key.colour);
      else if (key.reference)
        drawHatched(image, x, y, x + s, y + s, key.colour, l.scale);
      else
        image.fillRect(x, y, s, s, key.colour);
      drawText(image, x + s + 3 * l.scale, y, key.name, kText, l.scale);
      x += keyWidth(key, l.scale);
    }
    y += l.line + l.pad;
  }
  if (!spec.y_label.empty()) drawText(image, l.pad, l.label_y, spec.y_label, kText, l.scale);
}

void drawAxes(Image& image, const Spec& spec, const Axis& axis, const Layout& l) {
  const ChartFrame& f = l.frame;
  const int s = l.scale;
  image.fillRect(f.x0 - s, f.y0, s, f.y1 - f.y0 + s, kText);
  image.fillRect(f.x0 - s, f.y1, f.x1 - f.x0 + s, s, kText);
  for (double t : axis.ticks) {
    const int y = int(std::lround(f.valueY(t)));
    image.fillRect(f.x0 - 4 * s, y, 3 * s, s, kText);
    const std::string text = number(t);
    drawText(image, f.x0 - 5 * s - textWidth(text, s), y - l.line / 2, text, kText, s);
  }
  if (spec.log_scale)  // minor ticks at 2..9 times each decade
    for (std::size_t i = 0; i + 1 < axis.ticks.size(); ++i)
      for (int m = 2; m <= 9; ++m) {
        const int y = int(std::lround(f.valueY(m * axis.ticks[i])));
        image.fillRect(f.x0 - 3 * s, y, 2 * s, s, kText);
      }
  const int cs = l.category_scale;
  for (int c = 0; c < f.categories; ++c) {
    const int x = int(std::lround(f.categoryX(c)));
    image.fillRect(x, f.y1 + s, s, 2 * s, kText);
    const std::string& text = spec.categories[std::size_t(c)];
    drawText(image, x - textWidth(text, cs) / 2, f.y1 + 3 * s + l.pad, text, kText, cs);
  }
}

Spec barSpec(const BarChart& chart) {
  Spec spec;
  spec.what = chart.title.empty() ? "bar chart" : "bar chart '" + chart.title + "'";
  spec.title = chart.title;
  spec.y_label = chart.y_label;
  spec.categories = chart.categories;
  spec.log_scale = chart.log_scale;
  for (const auto& s : chart.series) {
    spec.names.push_back(s.name);
    spec.values.push_back(s.values);
    spec.keys.push_back({s.name, s.colour, s.reference, false, Marker::kCircle});
  }
  return spec;
}

Spec pointSpec(const PointChart& chart) {
  Spec spec;
  spec.what = chart.title.empty() ? "point chart" : "point chart '" + chart.title + "'";
  spec.title = chart.title;
  spec.y_label = chart.y_label;
  spec.categories = chart.categories;
  spec.log_scale = chart.log_scale;
  for (const auto& s : chart.series) {
    spec.names.push_back(s.name);
    spec.values.push_back(s.values);
    spec.keys.push_back({s.name, s.colour, false, true, s.marker});
  }
  return spec;
}

}  // namespace

double ChartFrame::valueY(double value) const {
  const double u =
      log_scale ? (std::log10(value) - std::log10(low)) / (std::log10(high) - std::log10(low))
                : (value - low) / (high - low);
  return y1 - u * (y1 - y0);
}

double ChartFrame::categoryX(int c) const { return x0 + (c + 0.5) * groupWidth(); }

ChartFrame barChartFrame(const BarChart& chart, int width, int height) {
  const Spec spec = barSpec(chart);
  validate(spec, width, height);
  return layoutOf(spec, axisOf(spec), width, height).frame;
}

std::pair<int, int> barColumns(const BarChart& chart, const ChartFrame& frame, int c, int s) {
  const int n = static_cast<int>(chart.series.size());
  const int bar = std::max(1, int(std::floor(0.8 * frame.groupWidth() / n)));
  const int gap = bar >= 6 ? 1 : 0;
  const int first = int(std::lround(frame.categoryX(c) - 0.5 * n * bar)) + s * bar;
  return {first, first + bar - gap};
}

Image renderBarChart(const BarChart& chart, int width, int height) {
  const Spec spec = barSpec(chart);
  validate(spec, width, height);
  const Axis axis = axisOf(spec);
  const Layout l = layoutOf(spec, axis, width, height);
  const ChartFrame& f = l.frame;
  Image image(width, height, 3, kWhite);
  drawBackground(image, spec, axis, l);
  // Bars rise from 0 (linear) or from the axis' bottom (log).
  const double base = chart.log_scale ? f.low : std::clamp(0.0, f.low, f.high);
  const int base_y = int(std::lround(f.valueY(base)));
  for (int c = 0; c < f.categories; ++c)
    for (std::size_t s = 0; s < chart.series.size(); ++s) {
      const BarSeries& series = chart.series[s];
      const auto [x0, x1] = barColumns(chart, f, c, int(s));
      const int y = int(std::lround(f.valueY(series.values[std::size_t(c)])));
      const int top = std::min(y, base_y), bottom = std::max(y, base_y);
      if (bottom == top) continue;
      if (series.reference)
        drawHatched(image, x0, top, x1, bottom, series.colour, l.scale);
      else
        image.fillRect(x0, top, x1 - x0, bottom - top, series.colour);
    }
  drawAxes(image, spec, axis, l);
  return image;
}

void writeBarChart(const BarChart& chart, const std::string& png, int width, int height) {
  writePng(renderBarChart(chart, width, height), png);
}

ChartFrame pointChartFrame(const PointChart& chart, int width, int height) {
  const Spec spec = pointSpec(chart);
  validate(spec, width, height);
  return layoutOf(spec, axisOf(spec), width, height).frame;
}

double pointX(const PointChart& chart, const ChartFrame& frame, int c, int s) {
  const double n = static_cast<double>(chart.series.size());
  const double spacing = std::min(0.6 * frame.groupWidth() / n, 12.0);
  return frame.categoryX(c) + (s - 0.5 * (n - 1)) * spacing;
}

Image renderPointChart(const PointChart& chart, int width, int height) {
  const Spec spec = pointSpec(chart);
  validate(spec, width, height);
  const Axis axis = axisOf(spec);
  const Layout l = layoutOf(spec, axis, width, height);
  const ChartFrame& f = l.frame;
  Image image(width, height, 3, kWhite);
  drawBackground(image, spec, axis, l);
  const std::size_t n = chart.series.size();
  if (chart.link_pairs)
    for (int c = 0; c < f.categories; ++c)
      for (std::size_t s = 0; s + 1 < n; ++s)
        drawSegment(image, pointX(chart, f, c, int(s)),
                    f.valueY(chart.series[s].values[std::size_t(c)]),
                    pointX(chart, f, c, int(s + 1)),
                    f.valueY(chart.series[s + 1].values[std::size_t(c)]), l.scale, kLink);
  const double radius = 3.0 * l.scale + 1;
  for (int c = 0; c < f.categories; ++c)
    for (std::size_t s = 0; s < n; ++s)
      drawMarker(image, pointX(chart, f, c, int(s)),
                 f.valueY(chart.series[s].values[std::size_t(c)]), radius, chart.series[s].marker,
                 chart.series[s].colour);
  drawAxes(image, spec, axis, l);
  return image;
}

void writePointChart(const PointChart& chart, const std::string& png, int width, int height) {
  writePng(renderPointChart(chart, width, height), png);
}

}  // namespace haystack::tools::render
