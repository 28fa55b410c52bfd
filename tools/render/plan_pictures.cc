#include "tools/render/plan_pictures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "tools/render/bitmap_font.h"
#include "tools/render/scene_picture.h"

namespace haystack::tools::render {

namespace {

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kText{20, 20, 20};
constexpr Rgb kBestPlan{15, 15, 15};
constexpr Rgb kNoComponent{90, 90, 90};
constexpr Rgb kStaticGrey{140, 140, 140};
constexpr double kZoneLift = 0.0002;  // m, towards the first panel's camera
constexpr int kZoneCuts = 4;          // each zone triangle cut in kZoneCuts² for its colours
constexpr double kZoomPath = 0.06;    // m of each path's end in the trajectory zoom
constexpr double kZoomPad = 0.005;    // m around the trajectory zoom's box

[[noreturn]] void fail(const std::string& what, const std::string& message) {
  throw std::invalid_argument(what + ": " + message);
}

bool finite(const Vec3& p) { return p.allFinite(); }

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g", v);
  return text;
}

void checkSurface(const std::string& what, const NamedSurface& s) {
  for (const auto& p : s.points)
    if (!finite(p)) fail(what, "the surface '" + s.name + "' has a point that is not finite");
  for (const auto& t : s.triangles)
    for (Index i : t)
      if (i >= s.points.size())
        fail(what, "a triangle of the surface '" + s.name + "' has point " + std::to_string(i) +
                       " of " + std::to_string(s.points.size()));
}

Eigen::AlignedBox3d boxOf(const std::vector<Vec3>& points) {
  Eigen::AlignedBox3d box;
  for (const auto& p : points) box.extend(p);
  return box;
}

/// A unit vector perpendicular to `d` (unit) for the image's up: +y, or +z when d is near y.
Vec3 upAcross(const Vec3& d) {
  const Vec3 axis = std::abs(d.y()) < 0.9 ? Vec3(Vec3::UnitY()) : Vec3(Vec3::UnitZ());
  return (axis - axis.dot(d) * d).normalized();
}

/// "along -x" for a direction near a world axis, else `otherwise`.
std::string alongText(const Vec3& d, const std::string& otherwise) {
  for (int a = 0; a < 3; ++a)
    if (std::abs(d[a]) > 0.95)
      return std::string("along ") + (d[a] > 0 ? "+" : "-") + char('x' + a);
  return otherwise;
}

SurfaceMesh meshOf(const NamedSurface& s, const std::string& label, Rgb colour, double opacity) {
  return {label, s.points, s.triangles, colour, opacity};
}

Rgb vesselColour(const std::string& name) {
  const RoleStyle style = roleStyle(name);
  return style.role == Role::kVessel ? style.colour : roleStyle("vessel").colour;
}

std::string nameOr(const std::string& name, const std::string& fallback) {
  return name.empty() ? fallback : name;
}

/// A ring of outer radius `radius` and `thickness` pixels centred at (cx, cy).
void drawRing(Image& image, double cx, double cy, double radius, double thickness, Rgb colour) {
  for (int y = int(std::floor(cy - radius)); y <= int(std::ceil(cy + radius)); ++y)
    for (int x = int(std::floor(cx - radius)); x <= int(std::ceil(cx + radius)); ++x) {
      const double r = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      if (r <= radius && r >= radius - thickness) image.setPixel(x, y, colour);
    }
}

// ---- cost map ----

void checkCostMap(const CostMapPicture& p) {
  const std::string what = "cost map picture";
  const std::size_t n = p.zone_points.size();
  for (const auto& q : p.zone_points)
    if (!finite(q)) fail(what, "a zone point is not finite");
  for (const auto& t : p.zone_triangles)
    for (Index i : t)
      if (i >= n)
        fail(what, "a zone triangle has point " + std::to_string(i) + " of " + std::to_string(n));
  if (p.f.size() != n)
    fail(what,
         std::to_string(p.f.size()) + " values of f for " + std::to_string(n) + " zone points");
  for (double v : p.f)
    if (!std::isnan(v) && !(v >= 0 && v <= 1))
      fail(what, "f = " + number(v) + " is outside [0, 1] (NaN marks an infeasible point)");
  if (!p.component.empty() && p.component.size() != n)
    fail(what, std::to_string(p.component.size()) + " component indices for " + std::to_string(n) +
                   " zone points");
  for (int c : p.component)
    if (c < -1) fail(what, "component index " + std::to_string(c) + " (-1 is none)");
  if (!(p.zone_opacity > 0 && p.zone_opacity <= 1))
    fail(what, "the zone's opacity " + number(p.zone_opacity) + " is not in (0, 1]");
  checkSurface(what, p.skin);
  checkSurface(what, p.target);
  for (const auto& s : p.bones) checkSurface(what, s);
  for (const auto& s : p.vessels) checkSurface(what, s);
  int best = 0;
  for (const auto& o : p.optima) {
    if (!finite(o.entry) || !finite(o.tip)) fail(what, "an optimum's entry or tip is not finite");
    if (!(o.f >= 0 && o.f <= 1))
      fail(what, "an optimum's f = " + number(o.f) + " is not in [0, 1]");
    if (o.component < -1)
      fail(what, "an optimum's component index " + std::to_string(o.component) + " (-1 is none)");
    best += o.best;
  }
  if (best > 1) fail(what, std::to_string(best) + " optima are marked best");
}

/// The optimum the first panel looks along: the best, else the first; nullptr when none.
const CostMapOptimum* leadingOptimum(const CostMapPicture& p) {
  for (const auto& o : p.optima)
    if (o.best) return &o;
  return p.optima.empty() ? nullptr : &p.optima.front();
}

/// The direction of the first panel, into the body.
Vec3 costMapDirection(const CostMapPicture& p) {
  if (const auto* o = leadingOptimum(p); o && (o->tip - o->entry).norm() > 0)
    return (o->tip - o->entry).normalized();
  if (!p.zone_points.empty() && !p.target.points.empty()) {
    const Vec3 d = boxOf(p.target.points).center() - boxOf(p.zone_points).center();
    if (d.norm() > 0) return d.normalized();
  }
  return -Vec3::UnitZ();
}

/// The zone with each triangle cut in kZoneCuts², points shared along common edges, f
/// interpolated from the feasible corners (infeasible where the infeasible corners weigh at
/// least half).
struct FineZone {
  std::vector<Vec3> points;
  std::vector<double> f;
  std::vector<Triangle> triangles;
};

FineZone refineZone(const CostMapPicture& p) {
  FineZone zone;
  // A point of the refined zone by its corners and their weights (in kZoneCuts-ths), sorted by
  // corner, so that neighbouring triangles share it.
  using Key = std::array<std::pair<Index, int>, 3>;
  std::map<Key, Index> index;
  auto pointOf = [&](const Triangle& t, std::array<int, 3> w) {
    Key key;
    for (int k = 0; k < 3; ++k) key[k] = w[k] > 0 ? std::pair(t[k], w[k]) : std::pair(Index(0), 0);
    std::sort(key.begin(), key.end());
    const auto [it, added] = index.emplace(key, Index(zone.points.size()));
    if (!added) return it->second;
    Vec3 q = Vec3::Zero();
    double f = 0, feasible = 0;
    for (int k = 0; k < 3; ++k) {
      const double l = double(w[k]) / kZoneCuts;
      q += l * p.zone_points[t[k]];
      if (l > 0 && !std::isnan(p.f[t[k]])) {
        f += l * p.f[t[k]];
        feasible += l;
      }
    }
    zone.points.push_back(q);
    zone.f.push_back(feasible > 0.5 ? f / feasible : std::nan(""));
    return it->second;
  };
  for (const auto& t : p.zone_triangles) {
    // Grid points (i, j): weight i on corner 1, j on corner 2, the rest on corner 0.
    auto at = [&](int i, int j) { return pointOf(t, {kZoneCuts - i - j, i, j}); };
    for (int i = 0; i < kZoneCuts; ++i)
      for (int j = 0; i + j < kZoneCuts; ++j) {
        zone.triangles.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
        if (i + j + 2 <= kZoneCuts)
          zone.triangles.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      }
  }
  return zone;
}

/// The outline of component k: segments between the midpoints of the zone's edges from its points
/// to the others, and the zone's border edges between two of its points.
std::vector<std::array<Vec3, 2>> componentOutline(const CostMapPicture& p, int k) {
  std::vector<std::array<Vec3, 2>> segments;
  auto in = [&](Index i) { return p.component[i] == k; };
  auto mid = [&](Index a, Index b) { return Vec3(0.5 * (p.zone_points[a] + p.zone_points[b])); };
  std::map<std::pair<Index, Index>, int> uses;
  for (const auto& t : p.zone_triangles) {
    for (int e = 0; e < 3; ++e) ++uses[std::minmax(t[e], t[(e + 1) % 3])];
    const int count = in(t[0]) + in(t[1]) + in(t[2]);
    if (count == 0 || count == 3) continue;
    // The corner alone on its side of the outline, and the two others.
    for (int c = 0; c < 3; ++c) {
      const Index a = t[c], b = t[(c + 1) % 3], d = t[(c + 2) % 3];
      if (in(a) != in(b) && in(a) != in(d)) segments.push_back({mid(a, b), mid(a, d)});
    }
  }
  for (const auto& [edge, n] : uses)
    if (n == 1 && in(edge.first) && in(edge.second))
      segments.push_back({p.zone_points[edge.first], p.zone_points[edge.second]});
  return segments;
}

int componentCount(const CostMapPicture& p) {
  int n = 0;
  for (int c : p.component) n = std::max(n, c + 1);
  for (const auto& o : p.optima) n = std::max(n, o.component + 1);
  return n;
}

int costTextScale(int width) { return width >= 640 ? 2 : 1; }

/// The colour bar's strip at the image's right, pixels.
int colourBarStrip(int scale) { return (4 + 6 + 4 + textWidth("0.0000", 1) + 6) * scale; }

void drawColourBar(Image& image, const CostMapPicture& p, int x0, int scale) {
  const int pad = 4 * scale, line = kGlyphHeight * scale;
  const int top = line + 2 * pad + line + pad;  // under the title strip and the bar's own title
  const int bottom = std::max(top + 10, int(image.height() * 0.7));
  const int bar_x = x0 + pad, bar_w = 6 * scale;
  drawText(image, bar_x, top - line - pad, "f", kText, scale);
  const auto [low, high] = costRange(p);
  for (int y = top; y < bottom; ++y) {
    const double t = 1 - (y - top + 0.5) / (bottom - top);  // the worst at the top
    image.fillRect(bar_x, y, bar_w, 1, std::isnan(low) ? kInfeasible : costColour(t));
  }
  const int text_x = bar_x + bar_w + pad;
  if (std::isnan(low)) {
    drawText(image, text_x, top, "none", kText, scale);
    return;
  }
  drawText(image, text_x, top, number(high), kText, scale);
  drawText(image, text_x, bottom - line, number(low), kText, scale);
  if (bottom - top > 4 * line)
    drawText(image, text_x, (top + bottom - line) / 2, number(0.5 * (low + high)), kText, scale);
}

// ---- trajectory ----

void checkTrajectory(const TrajectoryPicture& p) {
  const std::string what = "trajectory picture";
  for (const auto& s : p.surfaces) {
    checkSurface(what, s.static_surface);
    checkSurface(what, s.deformed_surface);
  }
  for (const auto& l : p.lines) {
    if (l.points.empty()) fail(what, "the line '" + l.name + "' has no point");
    for (const auto& q : l.points)
      if (!finite(q)) fail(what, "the line '" + l.name + "' has a point that is not finite");
    if (!(l.width > 0)) fail(what, "the line '" + l.name + "' needs a width > 0");
  }
  if (!finite(p.direction)) fail(what, "the direction is not finite");
}

Vec3 trajectoryDirection(const TrajectoryPicture& p) {
  if (p.direction.norm() > 0) return p.direction.normalized();
  if (!p.lines.empty()) {
    const Vec3 d = p.lines.front().points.back() - p.lines.front().points.front();
    if (d.norm() > 0) return d.normalized();
  }
  return -Vec3::UnitZ();
}

/// The deformed surface when it has points, else the static one.
const NamedSurface& latest(const AnatomySurface& s) {
  return s.deformed_surface.points.empty() ? s.static_surface : s.deformed_surface;
}

/// The box of the target (both versions) and of the last kZoomPath of each line, kZoomPad more
/// on each side.
Eigen::AlignedBox3d zoomBox(const TrajectoryPicture& p) {
  Eigen::AlignedBox3d box;
  for (const auto& s : p.surfaces)
    if (s.kind == AnatomyKind::kTarget) {
      box.extend(boxOf(s.static_surface.points));
      box.extend(boxOf(s.deformed_surface.points));
    }
  for (const auto& l : p.lines) {
    if (l.points.empty()) continue;
    box.extend(l.points.back());
    double left = kZoomPath;
    for (std::size_t i = l.points.size() - 1; i > 0 && left > 0; --i) {
      const Vec3 step = l.points[i - 1] - l.points[i];
      const double length = step.norm();
      box.extend(length <= left ? l.points[i - 1] : Vec3(l.points[i] + (left / length) * step));
      left -= length;
    }
  }
  if (box.isEmpty()) return box;
  return Eigen::AlignedBox3d(box.min() - Vec3::Constant(kZoomPad),
                             box.max() + Vec3::Constant(kZoomPad));
}

}  // namespace

Rgb costColour(double t) {
  if (std::isnan(t)) return kInfeasible;
  constexpr std::array<Rgb, 4> stops = {kCostBest, kCostGood, kCostPoor, kCostWorst};
  const double s = std::clamp(t, 0.0, 1.0) * 3;
  const int i = std::min(2, int(s));
  const double u = s - i;
  auto mix = [u](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(a + u * (double(b) - a)));
  };
  const Rgb a = stops[i], b = stops[i + 1];
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

Rgb componentColour(int k) {
  constexpr std::array<Rgb, 6> palette = {{{235, 40, 235},
                                           {0, 215, 230},
                                           {250, 250, 250},
                                           {255, 150, 200},
                                           {125, 40, 165},
                                           {250, 230, 0}}};
  return palette[std::size_t(std::max(0, k)) % palette.size()];
}

std::pair<double, double> costRange(const CostMapPicture& picture) {
  double low = std::nan(""), high = std::nan("");
  for (double v : picture.f)
    if (!std::isnan(v)) {
      low = std::isnan(low) ? v : std::min(low, v);
      high = std::isnan(high) ? v : std::max(high, v);
    }
  return {low, high};
}

RenderScene costMapScene(const CostMapPicture& picture) {
  checkCostMap(picture);
  RenderScene scene;
  scene.title = picture.title;
  const RoleStyle skin = roleStyle("skin");
  scene.meshes.push_back(
      meshOf(picture.skin, nameOr(picture.skin.name, "skin"), skin.colour, skin.opacity));
  scene.meshes.push_back(meshOf(picture.target, nameOr(picture.target.name, "target"),
                                roleStyle("tumour").colour, 1.0));
  for (const auto& b : picture.bones)
    scene.meshes.push_back(meshOf(b, nameOr(b.name, "bone"), roleStyle("bone").colour, 1.0));
  for (const auto& v : picture.vessels)
    scene.meshes.push_back(meshOf(v, nameOr(v.name, "vessel"), vesselColour(v.name), 1.0));

  // The zone after the skin: at equal depths its translucent layer is blended over the skin's.
  const Vec3 lift = -kZoneLift * costMapDirection(picture);
  FineZone fine = refineZone(picture);
  const auto [low, high] = costRange(picture);
  SurfaceMesh zone{"", {}, std::move(fine.triangles), kInfeasible, picture.zone_opacity};
  bool infeasible = false;
  for (std::size_t i = 0; i < fine.points.size(); ++i) {
    zone.positions.push_back(fine.points[i] + lift);
    const double t = high > low ? (fine.f[i] - low) / (high - low) : 0.0;
    zone.vertex_colours.push_back(costColour(std::isnan(fine.f[i]) ? fine.f[i] : t));
    infeasible |= std::isnan(fine.f[i]);
  }
  scene.meshes.push_back(std::move(zone));
  for (double v : picture.f) infeasible |= std::isnan(v);
  if (infeasible) scene.legend_items.push_back({"infeasible", kInfeasible});

  const int components = componentCount(picture);
  for (int k = 0; k < components; ++k) {
    std::string label = "CC" + std::to_string(k + 1);
    for (const auto& o : picture.optima)
      if (o.component == k) label += " f=" + number(o.f);
    scene.legend_items.push_back({label, componentColour(k)});
    if (picture.component.empty()) continue;
    for (const auto& s : componentOutline(picture, k))
      scene.polylines.push_back(
          {"", {s[0] + lift, s[1] + lift}, componentColour(k), 3.0, 0.0, true});
  }
  for (const auto& o : picture.optima)
    if (!o.best)
      scene.polylines.push_back({"",
                                 {o.entry, o.tip},
                                 o.component >= 0 ? componentColour(o.component) : kNoComponent,
                                 5.0,
                                 0.0,
                                 true});
  for (const auto& o : picture.optima)
    if (o.best) {
      scene.polylines.push_back({"", {o.entry, o.tip}, kBestPlan, 7.0, 0.0, true});
      scene.legend_items.push_back({"best plan f=" + number(o.f), kBestPlan});
    }
  return scene;
}

RenderOptions costMapOptions(const CostMapPicture& picture, int width, int height) {
  const int scale = costTextScale(width);
  if (width < 3 * colourBarStrip(scale) || height < 100)
    fail("cost map picture", "the image (" + std::to_string(width) + " x " +
                                 std::to_string(height) + " pixels) is too small");
  RenderOptions options;
  options.width = width - colourBarStrip(scale);
  options.height = height;
  options.text_scale = scale;
  options.scale_bar = true;
  const Vec3 d = costMapDirection(picture);
  const Vec3 up = upAcross(d);
  options.views = {{d, up, "along the plan"}, {up.cross(d), -d, "side"}};
  options.fit_box = boxOf(picture.zone_points);
  options.fit_box.extend(boxOf(picture.target.points));
  for (const auto& o : picture.optima) options.fit_box.extend(o.entry).extend(o.tip);
  return options;
}

Image renderCostMap(const CostMapPicture& picture, int width, int height) {
  const RenderScene scene = costMapScene(picture);
  const RenderOptions options = costMapOptions(picture, width, height);
  const Image panels = renderImage(scene, options);
  Image image(width, height, 3, kWhite);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < panels.width(); ++x) image.setPixel(x, y, panels.pixel(x, y));
  const int scale = options.text_scale;
  const auto cameras = panelCameras(scene, options);
  const int n = static_cast<int>(cameras.size());
  for (int panel = 0; panel < n; ++panel) {
    const auto& camera = cameras[panel];
    const int x_lo = options.width * panel / n, x_hi = options.width * (panel + 1) / n;
    // Each component's number at the top right of its points.
    for (int k = 0; k < componentCount(picture); ++k) {
      Eigen::AlignedBox2d drawn;
      for (std::size_t i = 0; i < picture.component.size(); ++i)
        if (picture.component[i] == k)
          drawn.extend(camera.project(picture.zone_points[i]).head<2>());
      if (drawn.isEmpty()) continue;
      const std::string text = std::to_string(k + 1);
      const int w = textWidth(text, scale) + 2 * scale, h = (kGlyphHeight + 2) * scale;
      const int x = std::clamp(int(drawn.max().x()) + 3 * scale, x_lo, x_hi - w);
      const int y = std::clamp(int(drawn.min().y()) - h - scale, 0, height - h);
      image.fillRect(x, y, w, h, Rgb{40, 40, 40});
      drawText(image, x + scale, y + scale, text, componentColour(k), scale);
    }
    for (const auto& o : picture.optima)
      if (o.best) {
        const Vec3 q = camera.project(o.entry);
        drawRing(image, q.x(), q.y(), 7.0 * scale, 1.5 * scale, kBestPlan);
      }
  }
  drawColourBar(image, picture, options.width, scale);
  return image;
}

void writeCostMapPicture(const CostMapPicture& picture, const std::string& png, int width,
                         int height) {
  writePng(renderCostMap(picture, width, height), png);
}

RenderScene trajectoryScene(const TrajectoryPicture& picture) {
  checkTrajectory(picture);
  RenderScene scene;
  scene.title = picture.title;
  // Translucent layers blend in scene order at equal depths: the faint ones first.
  for (const auto& s : picture.surfaces)
    if (s.kind == AnatomyKind::kSkin) {
      const RoleStyle skin = roleStyle("skin");
      scene.meshes.push_back(meshOf(latest(s), nameOr(latest(s).name, "skin"), skin.colour, 0.15));
    }
  for (const auto& s : picture.surfaces)
    if (s.kind == AnatomyKind::kOrgan)
      scene.meshes.push_back(meshOf(latest(s), nameOr(latest(s).name, "organ"),
                                    roleStyle(latest(s).name).colour, 0.2));
  for (const auto& s : picture.surfaces)
    if (s.kind == AnatomyKind::kBone)
      scene.meshes.push_back(
          meshOf(latest(s), nameOr(latest(s).name, "bone"), roleStyle("bone").colour, 1.0));
  for (const auto& s : picture.surfaces) {
    if (s.kind != AnatomyKind::kTarget && s.kind != AnatomyKind::kVessel) continue;
    const bool target = s.kind == AnatomyKind::kTarget;
    const std::string name = nameOr(latest(s).name, target ? "target" : "vessel");
    const Rgb colour = target ? roleStyle("tumour").colour : vesselColour(name);
    if (!s.deformed_surface.points.empty())
      scene.meshes.push_back(meshOf(s.static_surface, "static anatomy", kStaticGrey, 0.35));
    scene.meshes.push_back(meshOf(latest(s), name, colour, target ? 0.6 : 1.0));
  }
  for (const auto& l : picture.lines)
    scene.polylines.push_back({l.outcome.empty() ? l.name : l.name + ": " + l.outcome, l.points,
                               l.colour, l.width, l.dashed ? 10.0 : 0.0, true});
  return scene;
}

RenderOptions trajectoryOptions(const TrajectoryPicture& picture, int width, int height) {
  if (width < 150 || height < 100)
    fail("trajectory picture", "the image (" + std::to_string(width) + " x " +
                                   std::to_string(height) + " pixels) is too small");
  RenderOptions options;
  options.width = width;
  options.height = height;
  options.text_scale = width >= 900 ? 2 : 1;
  options.scale_bar = true;
  const Vec3 d = trajectoryDirection(picture);
  const Vec3 up = upAcross(d);
  const Vec3 side = up.cross(d);
  const Eigen::AlignedBox3d zoom = picture.zoom_box.isEmpty() ? zoomBox(picture) : picture.zoom_box;
  options.views = {{side, -d, "zoom, " + alongText(side, "side 1"), zoom},
                   {-up, -d, "zoom, " + alongText(-up, "side 2"), zoom},
                   {side, -d, "overview", Eigen::AlignedBox3d()}};
  for (const auto& s : picture.surfaces)
    if (s.kind != AnatomyKind::kSkin) {
      options.fit_box.extend(boxOf(s.static_surface.points));
      options.fit_box.extend(boxOf(s.deformed_surface.points));
    }
  for (const auto& l : picture.lines) options.fit_box.extend(boxOf(l.points));
  return options;
}

Image renderTrajectory(const TrajectoryPicture& picture, int width, int height) {
  // The scene first: it checks the picture (lines with points, finite, triangles in range) that
  // the options' zoom box then reads.
  const RenderScene scene = trajectoryScene(picture);
  return renderImage(scene, trajectoryOptions(picture, width, height));
}

void writeTrajectoryPicture(const TrajectoryPicture& picture, const std::string& png, int width,
                            int height) {
  writePng(renderTrajectory(picture, width, height), png);
}

}  // namespace haystack::tools::render
