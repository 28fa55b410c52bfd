#include "tools/render/surface_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "framework/error.h"
#include "tools/render/bitmap_font.h"

namespace haystack::tools::render {

namespace {

constexpr double kAmbient = 0.35;  // of the surface colour, lit or not
constexpr double kDiffuse = 0.65;  // of the surface colour, times cos(angle to the light)
constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Colours while rendering, 0..255 per channel, unclamped.
using Colour = Eigen::Vector3d;

Colour toColour(Rgb c) { return {double(c.r), double(c.g), double(c.b)}; }

Rgb toRgb(const Colour& c) {
  auto channel = [](double v) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
  };
  return {channel(c.x()), channel(c.y()), channel(c.z())};
}

/// A rectangle of pixels [x0, x1) x [y0, y1).
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

/// The pixels of `clip` that [x_min, x_max] x [y_min, y_max] (pixel units) touches; empty when a
/// bound is not a number. Clamped before the conversion to int, which far points would overflow.
PixelRect pixelsOver(double x_min, double x_max, double y_min, double y_max,
                     const PixelRect& clip) {
  if (!(x_min <= x_max && y_min <= y_max)) return {};
  auto bound = [](double v, int lo, int hi) {
    return static_cast<int>(std::clamp(v, double(lo), double(hi)));
  };
  return {bound(std::floor(x_min), clip.x0, clip.x1), bound(std::floor(y_min), clip.y0, clip.y1),
          bound(std::ceil(x_max) + 1, clip.x0, clip.x1),
          bound(std::ceil(y_max) + 1, clip.y0, clip.y1)};
}

/// Where each part of the image goes.
struct Layout {
  int top = 0;     // height of the title strip, pixels
  int bottom = 0;  // height of the legend strip, pixels
  std::vector<PixelRect> panels;
};

using LegendEntry = LegendItem;

std::vector<LegendEntry> legendEntries(const RenderScene& scene) {
  std::vector<LegendEntry> entries;
  auto add = [&](const std::string& label, Rgb colour) {
    if (label.empty()) return;
    for (const auto& e : entries)
      if (e.label == label) return;
    entries.push_back({label, colour});
  };
  for (const auto& m : scene.meshes) add(m.label, m.colour);
  for (const auto& p : scene.polylines) add(p.label, p.colour);
  for (const auto& item : scene.legend_items) add(item.label, item.colour);
  return entries;
}

/// Text metrics at the options' scale.
struct TextBox {
  int scale, line, pad;
  explicit TextBox(int s) : scale(s), line(kGlyphHeight * s), pad(4 * s) {}
  int swatch() const { return line; }
  int entryWidth(const std::string& label) const {
    return swatch() + scale * 3 + textWidth(label, scale) + pad * 3;
  }
};

/// Legend entries as rows that fit the image's width.
std::vector<std::vector<LegendEntry>> legendRows(const std::vector<LegendEntry>& entries,
                                                 const TextBox& box, int width) {
  std::vector<std::vector<LegendEntry>> rows;
  int used = 0;
  for (const auto& e : entries) {
    const int w = box.entryWidth(e.label);
    if (rows.empty() || (used + w > width - 2 * box.pad && !rows.back().empty())) {
      rows.emplace_back();
      used = 0;
    }
    rows.back().push_back(e);
    used += w;
  }
  return rows;
}

Layout layoutOf(const RenderScene& scene, const RenderOptions& options) {
  Layout layout;
  if (options.text_scale > 0) {
    const TextBox box(options.text_scale);
    bool titles = !scene.title.empty();
    for (const auto& v : options.views) titles |= !v.title.empty();
    if (titles) layout.top = box.line + 2 * box.pad;
    if (options.legend) {
      const auto rows = legendRows(legendEntries(scene), box, options.width);
      if (!rows.empty())
        layout.bottom = static_cast<int>(rows.size()) * (box.line + box.pad) + box.pad;
    }
  }
  const int n = static_cast<int>(options.views.size());
  for (int i = 0; i < n; ++i)
    layout.panels.push_back({options.width * i / n, layout.top, options.width * (i + 1) / n,
                             std::max(layout.top + 1, options.height - layout.bottom)});
  return layout;
}

/// The buffers of one render: the nearest opaque surface and, per translucent mesh, its
/// nearest surface in front of the opaque one.
struct Frame {
  int width, height;
  std::vector<double> depth;  // (height x width), m, +inf where nothing opaque
  std::vector<Colour> colour;
  struct Layer {
    std::vector<double> depth;
    std::vector<Colour> colour;
    std::vector<double> alpha;
  };
  std::vector<Layer> layers;  // one per translucent mesh, in scene order

  Frame(int w, int h, Rgb background)
      : width(w),
        height(h),
        depth(std::size_t(w) * h, kInfinity),
        colour(std::size_t(w) * h, toColour(background)) {}
  std::size_t index(int x, int y) const { return std::size_t(y) * width + x; }
};

/// Shading of one mesh in one panel: Lambert + ambient, two-sided.
struct Shader {
  Vec3 to_light;   // unit, world frame
  Vec3 to_camera;  // unit, world frame
  Colour shade(const Colour& base, Vec3 normal) const {
    if (normal.dot(to_camera) < 0) normal = -normal;
    const double lambert = std::max(0.0, normal.dot(to_light));
    return base * (kAmbient + kDiffuse * lambert);
  }
};

/// Area-weighted vertex normals (unit; zero at points no triangle uses).
std::vector<Vec3> vertexNormals(const SurfaceMesh& mesh) {
  std::vector<Vec3> normals(mesh.positions.size(), Vec3::Zero());
  for (const auto& t : mesh.triangles) {
    const Vec3 n = (mesh.positions[t[1]] - mesh.positions[t[0]])
                       .cross(mesh.positions[t[2]] - mesh.positions[t[0]]);
    for (Index i : t) normals[i] += n;
  }
  for (auto& n : normals)
    if (n.norm() > 0) n.normalize();
  return normals;
}

/// Calls fragment(x, y, depth, l0, l1, l2) for every pixel of `rect` whose centre is inside the
/// projected triangle (a, b, c) = (pixel x, pixel y, depth), with its barycentric coordinates.
/// A pixel centre on an edge shared by two triangles goes to exactly one of them.
template <class Fragment>
void rasterise(Vec3 a, Vec3 b, Vec3 c, const PixelRect& rect, Fragment&& fragment) {
  auto edge = [](const Vec3& p, const Vec3& q, double x, double y) {
    return (q.x() - p.x()) * (y - p.y()) - (q.y() - p.y()) * (x - p.x());
  };
  double area = edge(a, b, c.x(), c.y());
  bool swapped = false;
  if (area < 0) {
    std::swap(b, c);
    area = -area;
    swapped = true;
  }
  if (!(area > 0)) return;
  // Ties on an edge p -> q go to the triangle that has the edge pointing down (or left).
  auto owns = [](const Vec3& p, const Vec3& q) {
    const double dx = q.x() - p.x(), dy = q.y() - p.y();
    return dy > 0 || (dy == 0 && dx < 0);
  };
  const bool own_a = owns(b, c), own_b = owns(c, a), own_c = owns(a, b);
  const PixelRect box =
      pixelsOver(std::min({a.x(), b.x(), c.x()}), std::max({a.x(), b.x(), c.x()}),
                 std::min({a.y(), b.y(), c.y()}), std::max({a.y(), b.y(), c.y()}), rect);
  for (int y = box.y0; y < box.y1; ++y)
    for (int x = box.x0; x < box.x1; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      const double wa = edge(b, c, px, py), wb = edge(c, a, px, py), wc = edge(a, b, px, py);
      if (wa < 0 || wb < 0 || wc < 0) continue;
      if ((wa == 0 && !own_a) || (wb == 0 && !own_b) || (wc == 0 && !own_c)) continue;
      const double la = wa / area, lb = wb / area, lc = wc / area;
      const double depth = la * a.z() + lb * b.z() + lc * c.z();
      if (swapped)
        fragment(x, y, depth, la, lc, lb);
      else
        fragment(x, y, depth, la, lb, lc);
    }
}

/// Draws a mesh: into the opaque buffers (layer == nullptr) or into its translucent layer.
void drawMesh(const SurfaceMesh& mesh, const OrthographicCamera& camera, const PixelRect& rect,
              const Shader& shader, Frame& frame, Frame::Layer* layer) {
  std::vector<Vec3> screen;
  screen.reserve(mesh.positions.size());
  for (const auto& p : mesh.positions) screen.push_back(camera.project(p));
  const std::vector<Vec3> normals = vertexNormals(mesh);
  const Colour base = toColour(mesh.colour);
  for (const auto& t : mesh.triangles) {
    const Vec3 face = (mesh.positions[t[1]] - mesh.positions[t[0]])
                          .cross(mesh.positions[t[2]] - mesh.positions[t[0]])
                          .normalized();
    rasterise(screen[t[0]], screen[t[1]], screen[t[2]], rect,
              [&](int x, int y, double depth, double l0, double l1, double l2) {
                const std::size_t i = frame.index(x, y);
                if (!(depth < frame.depth[i])) return;
                if (layer && !(depth < layer->depth[i])) return;
                Vec3 n = l0 * normals[t[0]] + l1 * normals[t[1]] + l2 * normals[t[2]];
                // A vertex normal averaged to nothing (a folded or inconsistent surface).
                n = n.norm() > 1e-6 ? Vec3(n.normalized()) : face;
                const Colour c = shader.shade(
                    mesh.vertex_colours.empty() ? base
                                                : Colour(l0 * toColour(mesh.vertex_colours[t[0]]) +
                                                         l1 * toColour(mesh.vertex_colours[t[1]]) +
                                                         l2 * toColour(mesh.vertex_colours[t[2]])),
                    n);
                if (!layer) {
                  frame.depth[i] = depth;
                  frame.colour[i] = c;
                  return;
                }
                // Seen edge-on, a translucent sheet is thicker along the ray: more opaque.
                const double facing = std::abs(n.dot(shader.to_camera));
                layer->depth[i] = depth;
                layer->colour[i] = c;
                layer->alpha[i] =
                    mesh.opacity + (1 - mesh.opacity) * 0.6 * (1 - facing) * (1 - facing);
              });
  }
}

/// Draws a polyline as round-capped segments into the opaque buffers (or, for lines on top, into
/// the composited colours with a depth buffer of their own).
void drawPolyline(const Polyline& line, const OrthographicCamera& camera, const PixelRect& rect,
                  std::vector<double>& depth_buffer, std::vector<Colour>& colour_buffer,
                  int frame_width) {
  const double radius = line.width / 2;
  const Colour base = toColour(line.colour);
  double travelled = 0;  // pixels along the line, for the dashes
  for (std::size_t s = 0; s + 1 < line.points.size() || (s == 0 && line.points.size() == 1); ++s) {
    const Vec3 a = camera.project(line.points[s]);
    const Vec3 b = line.points.size() > 1 ? camera.project(line.points[s + 1]) : a;
    const Eigen::Vector2d ab(b.x() - a.x(), b.y() - a.y());
    const double length2 = ab.squaredNorm();
    const PixelRect box =
        pixelsOver(std::min(a.x(), b.x()) - radius, std::max(a.x(), b.x()) + radius,
                   std::min(a.y(), b.y()) - radius, std::max(a.y(), b.y()) + radius, rect);
    for (int y = box.y0; y < box.y1; ++y)
      for (int x = box.x0; x < box.x1; ++x) {
        const Eigen::Vector2d ap(x + 0.5 - a.x(), y + 0.5 - a.y());
        const double t = length2 > 0 ? std::clamp(ap.dot(ab) / length2, 0.0, 1.0) : 0.0;
        const double distance = (ap - t * ab).norm();
        if (distance > radius) continue;
        if (line.dash > 0 &&
            std::fmod(travelled + t * std::sqrt(length2), 2 * line.dash) >= line.dash)
          continue;
        const double depth = a.z() + t * (b.z() - a.z());
        const std::size_t i = std::size_t(y) * frame_width + x;
        if (!(depth < depth_buffer[i])) continue;
        depth_buffer[i] = depth;
        // Darker towards the sides, so the line reads as a round rod.
        const double r = distance / radius;
        colour_buffer[i] = base * (1.0 - 0.35 * r * r);
      }
    travelled += std::sqrt(length2);
  }
}

/// Blends each pixel's translucent layers over its opaque colour, farthest first.
void composite(Frame& frame) {
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t i = 0; i < frame.colour.size(); ++i) {
    order.clear();
    for (std::size_t k = 0; k < frame.layers.size(); ++k)
      if (frame.layers[k].depth[i] < kInfinity) order.emplace_back(frame.layers[k].depth[i], k);
    std::sort(order.begin(), order.end(), [](const auto& p, const auto& q) {
      return p.first != q.first ? p.first > q.first : p.second < q.second;
    });
    for (const auto& [depth, k] : order) {
      const double a = frame.layers[k].alpha[i];
      frame.colour[i] = a * frame.layers[k].colour[i] + (1 - a) * frame.colour[i];
    }
  }
}

/// "5 cm", "2 mm", "1.5 m".
std::string lengthText(double metres) {
  char text[32];
  if (metres >= 1)
    std::snprintf(text, sizeof(text), "%g m", metres);
  else if (metres >= 0.01)
    std::snprintf(text, sizeof(text), "%g cm", metres * 100);
  else
    std::snprintf(text, sizeof(text), "%g mm", metres * 1000);
  return text;
}

/// The largest of 1, 2, 5 times a power of ten that is at most `metres` (> 0).
double roundLength(double metres) {
  const double power = std::pow(10.0, std::floor(std::log10(metres)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * power <= metres) return m * power;
  return power;
}

/// A bar of a round length with its length written above it, at the panel's bottom right.
void drawScaleBar(Image& image, const OrthographicCamera& camera, const PixelRect& rect,
                  const TextBox& box, Rgb colour) {
  const double metres = roundLength(0.25 * (rect.x1 - rect.x0) / camera.scale());
  const int length = static_cast<int>(std::lround(metres * camera.scale()));
  if (length < 2) return;
  const int x1 = rect.x1 - box.pad, x0 = x1 - length;
  const int y = rect.y1 - box.pad - box.scale;
  image.fillRect(x0, y, length, box.scale, colour);
  image.fillRect(x0, y - 2 * box.scale, box.scale, 3 * box.scale, colour);
  image.fillRect(x1 - box.scale, y - 2 * box.scale, box.scale, 3 * box.scale, colour);
  const std::string text = lengthText(metres);
  drawText(image, x1 - textWidth(text, box.scale), y - 3 * box.scale - box.line, text, colour,
           box.scale);
}

void drawLabels(Image& image, const RenderScene& scene, const RenderOptions& options,
                const Layout& layout, const std::vector<OrthographicCamera>& cameras) {
  const TextBox box(options.text_scale);
  if (options.scale_bar)
    for (std::size_t p = 0; p < cameras.size(); ++p)
      drawScaleBar(image, cameras[p], layout.panels[p], box, options.text_colour);
  if (layout.top > 0) {
    drawText(image, box.pad, box.pad, scene.title, options.text_colour, box.scale);
    // A long title pushes the first panel's to its right, and a pushed panel title the next.
    int free_from =
        scene.title.empty() ? 0 : box.pad + textWidth(scene.title, box.scale) + 3 * box.pad;
    for (std::size_t p = 0; p < options.views.size(); ++p) {
      const auto& rect = layout.panels[p];
      const std::string& title = options.views[p].title;
      const int x = std::max(free_from, (rect.x0 + rect.x1 - textWidth(title, box.scale)) / 2);
      drawText(image, x, box.pad, title, options.text_colour, box.scale);
      if (!title.empty()) free_from = x + textWidth(title, box.scale) + 3 * box.pad;
    }
  }
  if (layout.bottom == 0) return;
  int y = options.height - layout.bottom + box.pad;
  for (const auto& row : legendRows(legendEntries(scene), box, options.width)) {
    int x = box.pad;
    for (const auto& e : row) {
      image.fillRect(x, y, box.swatch(), box.swatch(), Rgb{90, 90, 90});
      image.fillRect(x + box.scale, y + box.scale, box.swatch() - 2 * box.scale,
                     box.swatch() - 2 * box.scale, e.colour);
      drawText(image, x + box.swatch() + box.scale * 3, y, e.label, options.text_colour, box.scale);
      x += box.entryWidth(e.label);
    }
    y += box.line + box.pad;
  }
}

}  // namespace

OrthographicCamera::OrthographicCamera(const View& view, const Eigen::AlignedBox3d& box, double x0,
                                       double y0, double width, double height, double margin) {
  HAYSTACK_ASSERT(view.direction.norm() > 0, "a view needs a direction");
  HAYSTACK_ASSERT(view.direction.cross(view.up).norm() > 1e-9 * view.up.norm(),
                  "a view's up must not be parallel to its direction");
  HAYSTACK_ASSERT(margin >= 0 && margin < 0.5, "the margin is a fraction in [0, 0.5)");
  direction_ = view.direction.normalized();
  right_ = direction_.cross(view.up).normalized();
  up_ = right_.cross(direction_);
  centre_ = box.isEmpty() ? Vec3(Vec3::Zero()) : Vec3(box.center());
  cx_ = x0 + width / 2;
  cy_ = y0 + height / 2;
  double extent_right = 0, extent_up = 0;
  if (!box.isEmpty())
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 d = box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)) - centre_;
      extent_right = std::max(extent_right, 2 * std::abs(d.dot(right_)));
      extent_up = std::max(extent_up, 2 * std::abs(d.dot(up_)));
    }
  const double free = 1 - 2 * margin;
  const double sx = extent_right > 0 ? width * free / extent_right : kInfinity;
  const double sy = extent_up > 0 ? height * free / extent_up : kInfinity;
  scale_ = std::min(sx, sy);
  if (!(scale_ < kInfinity)) scale_ = 1;
}

Vec3 OrthographicCamera::project(const Vec3& p) const {
  const Vec3 d = p - centre_;
  return {cx_ + scale_ * d.dot(right_), cy_ - scale_ * d.dot(up_), d.dot(direction_)};
}

Eigen::AlignedBox3d boundingBox(const RenderScene& scene) {
  Eigen::AlignedBox3d box;
  for (const auto& m : scene.meshes)
    for (const auto& t : m.triangles)
      for (Index i : t) box.extend(m.positions[i]);
  for (const auto& l : scene.polylines)
    for (const auto& p : l.points) box.extend(p);
  return box;
}

std::vector<OrthographicCamera> panelCameras(const RenderScene& scene,
                                             const RenderOptions& options) {
  const Layout layout = layoutOf(scene, options);
  const Eigen::AlignedBox3d box = options.fit_box.isEmpty() ? boundingBox(scene) : options.fit_box;
  std::vector<OrthographicCamera> cameras;
  for (std::size_t p = 0; p < options.views.size(); ++p) {
    const auto& r = layout.panels[p];
    const auto& view = options.views[p];
    cameras.emplace_back(view, view.fit_box.isEmpty() ? box : view.fit_box, r.x0, r.y0, r.x1 - r.x0,
                         r.y1 - r.y0, options.margin);
  }
  return cameras;
}

Image renderImage(const RenderScene& scene, const RenderOptions& options) {
  HAYSTACK_ASSERT(options.width > 0 && options.height > 0, "an image needs a positive size");
  HAYSTACK_ASSERT(!options.views.empty(), "a picture needs at least one view");
  for (const auto& m : scene.meshes) {
    HAYSTACK_ASSERT(m.opacity > 0 && m.opacity <= 1, "a mesh's opacity is in (0, 1]");
    HAYSTACK_ASSERT(m.vertex_colours.empty() || m.vertex_colours.size() == m.positions.size(),
                    "'" + m.label + "' needs one vertex colour per point");
    for (const auto& t : m.triangles)
      for (Index i : t)
        HAYSTACK_ASSERT(i < m.positions.size(), "a triangle of '" + m.label + "' has no point");
  }
  const Layout layout = layoutOf(scene, options);
  const auto cameras = panelCameras(scene, options);
  Frame frame(options.width, options.height, options.background);
  for (const auto& m : scene.meshes)
    if (m.opacity < 1)
      frame.layers.push_back({std::vector<double>(frame.depth.size(), kInfinity),
                              std::vector<Colour>(frame.depth.size()),
                              std::vector<double>(frame.depth.size())});
  for (std::size_t p = 0; p < cameras.size(); ++p) {
    const auto& camera = cameras[p];
    const PixelRect& rect = layout.panels[p];
    const Shader shader{
        (-camera.direction() + 0.6 * camera.up() - 0.4 * camera.right()).normalized(),
        -camera.direction()};
    for (const auto& m : scene.meshes)
      if (m.opacity == 1) drawMesh(m, camera, rect, shader, frame, nullptr);
    for (const auto& l : scene.polylines)
      if (!l.on_top) drawPolyline(l, camera, rect, frame.depth, frame.colour, frame.width);
    std::size_t k = 0;
    for (const auto& m : scene.meshes)
      if (m.opacity < 1) drawMesh(m, camera, rect, shader, frame, &frame.layers[k++]);
  }
  composite(frame);
  bool on_top = false;
  for (const auto& l : scene.polylines) on_top |= l.on_top;
  if (on_top) {
    std::vector<double> depth(frame.depth.size(), kInfinity);
    for (std::size_t p = 0; p < cameras.size(); ++p)
      for (const auto& l : scene.polylines)
        if (l.on_top)
          drawPolyline(l, cameras[p], layout.panels[p], depth, frame.colour, frame.width);
  }

  Image image(options.width, options.height, 3, options.background);
  for (int y = 0; y < options.height; ++y)
    for (int x = 0; x < options.width; ++x)
      image.setPixel(x, y, toRgb(frame.colour[frame.index(x, y)]));
  // A thin line between panels.
  for (std::size_t p = 1; p < layout.panels.size(); ++p)
    image.fillRect(layout.panels[p].x0, layout.panels[p].y0, 1,
                   layout.panels[p].y1 - layout.panels[p].y0, Rgb{200, 200, 200});
  if (options.text_scale > 0) drawLabels(image, scene, options, layout, cameras);
  return image;
}

}  // namespace haystack::tools::render
