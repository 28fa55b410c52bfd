// The planner's pictures: per-vertex colours in the rasteriser (interpolated, and the dataset
// pictures unchanged), the cost gradient, the cost map of a synthetic zone whose f is a ramp
// along x (blue at the left, red at the right, grey where infeasible, the components outlined
// where they are, the best entry ringed), the trajectory picture's lines where they project, and
// that each picture is the same bytes twice.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

#include "tests/test_support.h"
#include "tools/render/plan_pictures.h"
#include "tools/render/png_image.h"
#include "tools/render/scene_picture.h"
#include "tools/render/surface_renderer.h"

namespace haystack::tools::render {
namespace {

const Rgb kWhite{255, 255, 255};

/// A closed box of 8 points and 12 triangles (outward).
NamedSurface box(const std::string& name, const Vec3& centre, const Vec3& half) {
  NamedSurface s{name, {}, {}};
  for (int i = 0; i < 8; ++i)
    s.points.push_back(centre + Vec3((i & 1 ? 1 : -1) * half.x(), (i & 2 ? 1 : -1) * half.y(),
                                     (i & 4 ? 1 : -1) * half.z()));
  s.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return s;
}

/// A flat grid of (n + 1)² points over [x0, x0 + size] x [y0, y0 + size] at height z.
NamedSurface grid(double x0, double y0, double size, double z, int n) {
  NamedSurface s{"skin", {}, {}};
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) s.points.push_back(Vec3(x0 + size * i / n, y0 + size * j / n, z));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Index a = Index(j * (n + 1) + i), b = a + 1, c = a + Index(n + 1), d = c + 1;
      s.triangles.push_back({a, b, d});
      s.triangles.push_back({a, d, c});
    }
  return s;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

/// The pixel under a projected point.
Rgb pixelAt(const Image& image, const Vec3& projected) {
  return image.pixel(int(std::floor(projected.x())), int(std::floor(projected.y())));
}

TEST(PlanPicturesTest, CostGradientRunsFromBlueToRed) {
  EXPECT_EQ(costColour(0), kCostBest);
  EXPECT_EQ(costColour(1.0 / 3), kCostGood);
  EXPECT_EQ(costColour(2.0 / 3), kCostPoor);
  EXPECT_EQ(costColour(1), kCostWorst);
  EXPECT_EQ(costColour(-0.5), kCostBest);
  EXPECT_EQ(costColour(7), kCostWorst);
  EXPECT_EQ(costColour(std::nan("")), kInfeasible);
  // Half-way: half-way between green and orange.
  const Rgb mid = costColour(0.5);
  EXPECT_NEAR(mid.r, 0.5 * (kCostGood.r + kCostPoor.r), 0.5);
  EXPECT_NEAR(mid.g, 0.5 * (kCostGood.g + kCostPoor.g), 0.5);
  EXPECT_NEAR(mid.b, 0.5 * (kCostGood.b + kCostPoor.b), 0.5);
  // The ends are blue and red, the hue turning from blue (240 degrees) through green and orange
  // to red (0) on the way.
  EXPECT_GT(kCostBest.b, kCostBest.r + 150);
  EXPECT_GT(kCostWorst.r, kCostWorst.b + 150);
  auto hue = [](Rgb c) {
    const double r = c.r, g = c.g, b = c.b;
    return std::fmod(std::atan2(std::sqrt(3.0) * (g - b), 2 * r - g - b) * 180 / M_PI + 360, 360);
  };
  EXPECT_NEAR(hue(costColour(0)), 230, 15);
  for (int i = 1; i <= 100; ++i)
    EXPECT_LE(hue(costColour(i / 100.0)), hue(costColour((i - 1) / 100.0)) + 0.5) << i;
  EXPECT_LT(hue(costColour(1)), 5);
  // Components stand out from every colour of the gradient.
  for (int k = 0; k < 6; ++k)
    for (int i = 0; i <= 100; ++i) {
      const Rgb c = componentColour(k), g = costColour(i / 100.0);
      EXPECT_GT(std::abs(c.r - g.r) + std::abs(c.g - g.g) + std::abs(c.b - g.b), 100)
          << k << " " << i;
    }
  EXPECT_EQ(componentColour(6), componentColour(0));
}

TEST(PlanPicturesTest, VertexColoursAreInterpolatedAndShaded) {
  // A triangle facing the camera, red, green and blue at its corners, on a 200 px unit square.
  RenderOptions options;
  options.width = options.height = 200;
  options.margin = 0;
  options.text_scale = 0;
  options.fit_box = Eigen::AlignedBox3d(Vec3::Zero(), Vec3::Ones());
  const std::vector<Vec3> corners = {Vec3(0.1, 0.1, 0.5), Vec3(0.9, 0.2, 0.5),
                                     Vec3(0.3, 0.95, 0.5)};
  const std::vector<Rgb> colours = {{250, 0, 0}, {0, 250, 0}, {0, 0, 250}};
  RenderScene coloured, white;
  coloured.meshes.push_back({"t", corners, {Triangle{0, 1, 2}}, kWhite, 1.0, colours});
  white.meshes.push_back({"t", corners, {Triangle{0, 1, 2}}, kWhite, 1.0});
  const Image image = renderImage(coloured, options);
  const Image shade = renderImage(white, options);
  const auto camera = panelCameras(coloured, options).front();
  std::vector<Vec3> screen;
  for (const auto& c : corners) screen.push_back(camera.project(c));
  auto edge = [](const Vec3& p, const Vec3& q, double x, double y) {
    return (q.x() - p.x()) * (y - p.y()) - (q.y() - p.y()) * (x - p.x());
  };
  const double area = edge(screen[0], screen[1], screen[2].x(), screen[2].y());
  int checked = 0;
  for (const Vec3& weights :
       std::vector<Vec3>{Vec3(1.0 / 3, 1.0 / 3, 1.0 / 3), Vec3(0.8, 0.1, 0.1), Vec3(0.1, 0.8, 0.1),
                         Vec3(0.1, 0.1, 0.8), Vec3(0.45, 0.45, 0.1)}) {
    const Vec3 world = weights[0] * corners[0] + weights[1] * corners[1] + weights[2] * corners[2];
    const Vec3 p = camera.project(world);
    const int x = int(std::floor(p.x())), y = int(std::floor(p.y()));
    // The pixel centre's own barycentric coordinates.
    const double l0 = edge(screen[1], screen[2], x + 0.5, y + 0.5) / area;
    const double l1 = edge(screen[2], screen[0], x + 0.5, y + 0.5) / area;
    const double l2 = 1 - l0 - l1;
    const double factor = shade.pixel(x, y).r / 255.0;  // the Lambert + ambient shading
    EXPECT_GT(factor, 0.5);
    const Rgb got = image.pixel(x, y);
    EXPECT_NEAR(got.r, factor * l0 * 250, 1.5) << x << "," << y;
    EXPECT_NEAR(got.g, factor * l1 * 250, 1.5) << x << "," << y;
    EXPECT_NEAR(got.b, factor * l2 * 250, 1.5) << x << "," << y;
    ++checked;
  }
  EXPECT_EQ(checked, 5);
}

class DatasetPictureTest : public haystack::testing::DiagnosticsTest {};

TEST_F(DatasetPictureTest, Ds1PictureIsTheShippedBytes) {
  // The shipped dataset pictures come from this renderer: extending it must not change them
  // (if a change to the pictures is meant, regenerate them with `haystack phantom` or
  // `haystack picture`).
  const std::string ds1 = std::string(HAYSTACK_SCENES_DIR) + "/datasets/DS1/DS1";
  const std::string png = haystack::testing::scratchDir("dataset_picture") + "/DS1.png";
  writeScenePicture(ds1 + ".scn", png, kPictureWidth, kPictureHeight,
                    haystack::testing::testFactory());
  EXPECT_TRUE(haystack::testing::readFile(png) == haystack::testing::readFile(ds1 + ".png"));
}

/// A 10 cm square zone of 21 x 21 points on the plane z = 0 inside a 20 cm skin, f = x / 10 cm
/// (0 at the left, 1 at the right), infeasible where x and y are both above 7 cm; component 1
/// (index 0) the points within 1.2 cm of (2, 5) cm, component 2 within 1 cm of (6, 2) cm; the
/// target 5 cm under (3, 5) cm; the best optimum straight down to it, the other one oblique.
CostMapPicture rampZone() {
  CostMapPicture p;
  p.title = "ramp";
  const NamedSurface zone = grid(0, 0, 0.1, 0, 20);
  p.zone_points = zone.points;
  p.zone_triangles = zone.triangles;
  for (const auto& q : p.zone_points) {
    p.f.push_back(q.x() > 0.07 + 1e-9 && q.y() > 0.07 + 1e-9 ? std::nan("") : q.x() / 0.1);
    const bool first = (q - Vec3(0.02, 0.05, 0)).norm() < 0.012;
    const bool second = (q - Vec3(0.06, 0.02, 0)).norm() < 0.010;
    p.component.push_back(first ? 0 : second ? 1 : -1);
  }
  p.skin = grid(-0.05, -0.05, 0.2, 0, 8);
  p.target = box("tumour", Vec3(0.03, 0.05, -0.05), Vec3(0.006, 0.006, 0.005));
  p.bones = {box("rib", Vec3(0.05, 0.09, -0.02), Vec3(0.05, 0.004, 0.004))};
  p.vessels = {box("portal vein", Vec3(0.07, 0.05, -0.07), Vec3(0.004, 0.04, 0.004))};
  p.optima = {{Vec3(0.03, 0.05, 0), Vec3(0.03, 0.05, -0.045), 0.2, true, 0},
              {Vec3(0.06, 0.02, 0), Vec3(0.03, 0.05, -0.045), 0.6, false, 1}};
  return p;
}

bool magentaish(Rgb p) { return p.r > 150 && p.b > 150 && p.g < 100; }
bool cyanish(Rgb p) { return p.g > 150 && p.b > 150 && p.r < 100; }

TEST(PlanPicturesTest, CostMapShowsTheRampTheInfeasiblePointsAndTheComponents) {
  const CostMapPicture picture = rampZone();
  const int width = 600, height = 320;
  const std::string dir = haystack::testing::scratchDir("cost_map");
  writeCostMapPicture(picture, dir + "/a.png", width, height);
  writeCostMapPicture(picture, dir + "/b.png", width, height);
  EXPECT_TRUE(haystack::testing::readFile(dir + "/a.png") ==
              haystack::testing::readFile(dir + "/b.png"));
  const Image image = readPng(dir + "/a.png");
  ASSERT_EQ(image.width(), width);
  ASSERT_EQ(image.height(), height);

  const RenderScene scene = costMapScene(picture);
  const RenderOptions options = costMapOptions(picture, width, height);
  EXPECT_LT(options.width, width);  // the colour bar's strip
  const auto cameras = panelCameras(scene, options);
  ASSERT_EQ(cameras.size(), 2u);
  const auto& front = cameras[0];
  // The first panel looks along the best plan: straight down, x to the right.
  EXPECT_TRUE(front.direction().isApprox(-Vec3::UnitZ()));
  EXPECT_GT(front.right().x(), 0.99);

  // Left (f about 0.05): blue; right (0.95): red; middle (0.5): between green and orange.
  for (double y : {0.01, 0.03, 0.09}) {
    const Rgb left = pixelAt(image, front.project(Vec3(0.005, y, 0)));
    EXPECT_GT(left.b, left.r + 80) << y;
    EXPECT_GT(left.b, left.g + 40) << y;
  }
  for (double y : {0.01, 0.04}) {
    const Rgb right = pixelAt(image, front.project(Vec3(0.095, y, 0)));
    EXPECT_GT(right.r, right.g + 80) << y;
    EXPECT_GT(right.r, right.b + 80) << y;
  }
  const Rgb middle = pixelAt(image, front.project(Vec3(0.05, 0.085, 0)));
  EXPECT_GT(middle.g, middle.b + 40);
  EXPECT_GT(middle.r, middle.b + 40);
  // Infeasible: grey.
  const Rgb grey = pixelAt(image, front.project(Vec3(0.09, 0.09, 0)));
  EXPECT_LT(std::max({grey.r, grey.g, grey.b}) - std::min({grey.r, grey.g, grey.b}), 12);
  EXPECT_GT(grey.r, 100);
  EXPECT_LT(grey.r, 200);

  // Component 1's outline, magenta, about 1.2 cm from its centre (its points' border and the
  // next points' are 5 mm apart); component 2's, cyan, about 1 cm from its own.
  const double mm = front.scale() / 1000;  // pixels per mm
  for (int k = 0; k < 2; ++k) {
    const Vec3 centre = front.project(k == 0 ? Vec3(0.02, 0.05, 0) : Vec3(0.06, 0.02, 0));
    const double radius = k == 0 ? 12 : 10;  // mm
    EXPECT_EQ(componentColour(k), (k == 0 ? Rgb{235, 40, 235} : Rgb{0, 215, 230}));
    // Component 2's optimum starts at its centre, in its colour: left out.
    const Vec3 a = front.project(picture.optima[1].entry), b = front.project(picture.optima[1].tip);
    const Eigen::Vector2d ab = (b - a).head<2>();
    int near = 0, far = 0;
    for (int y = int(centre.y() - 25 * mm); y < int(centre.y() + 25 * mm); ++y)
      for (int x = int(centre.x() - 25 * mm); x < int(centre.x() + 25 * mm); ++x) {
        if (!image.contains(x, y)) continue;
        const Rgb p = image.pixel(x, y);
        if (!(k == 0 ? magentaish(p) : cyanish(p))) continue;
        const Eigen::Vector2d ap(x + 0.5 - a.x(), y + 0.5 - a.y());
        const double t = std::clamp(ap.dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        if (k == 1 && (ap - t * ab).norm() < 5) continue;
        const double r = std::hypot(x + 0.5 - centre.x(), y + 0.5 - centre.y()) / mm;
        (std::abs(r - radius) < 5 + 2 / mm ? near : far) += 1;
      }
    EXPECT_GT(near, 2 * M_PI * radius * mm) << "component " << k;  // a perimeter's worth
    EXPECT_LT(far, near / 4) << "component " << k;
    std::cout << "component " << k + 1 << ": " << near << " outline pixels near its radius, " << far
              << " elsewhere (its number, its optimum)\n";
  }
  // The best entry ringed in black, 5.5 to 7 px out (the text's scale is 1 at this width), its
  // needle a black dot in the middle (seen along itself), the map between them.
  const Vec3 best = front.project(picture.optima[0].entry);
  int ring = 0, ring_dark = 0, gap = 0, gap_dark = 0;
  for (int y = int(best.y()) - 10; y <= int(best.y()) + 10; ++y)
    for (int x = int(best.x()) - 10; x <= int(best.x()) + 10; ++x) {
      const double r = std::hypot(x + 0.5 - best.x(), y + 0.5 - best.y());
      const Rgb p = image.pixel(x, y);
      const bool dark = p.r < 60 && p.g < 60 && p.b < 60;
      if (r > 5.6 && r < 6.9) {
        ++ring;
        ring_dark += dark;
      } else if (r > 4 && r < 5.2) {
        ++gap;
        gap_dark += dark;
      }
    }
  EXPECT_GT(ring_dark, 0.95 * ring);
  EXPECT_LT(gap_dark, 0.2 * gap);
  EXPECT_TRUE(pixelAt(image, best) == (Rgb{15, 15, 15}) || pixelAt(image, best).r < 30);

  // The oblique optimum runs under the (opaque) zone, drawn over it in component 2's colour.
  const Vec3 under = front.project(0.5 * (picture.optima[1].entry + picture.optima[1].tip));
  EXPECT_TRUE(cyanish(pixelAt(image, under)));
  // The side panel: the oblique optimum (component 2's colour) drawn over everything half-way.
  const auto& side = cameras[1];
  EXPECT_NEAR(side.direction().dot(front.direction()), 0, 1e-12);
  const Vec3 half = side.project(0.5 * (picture.optima[1].entry + picture.optima[1].tip));
  EXPECT_TRUE(cyanish(pixelAt(image, half)))
      << int(pixelAt(image, half).r) << " " << int(pixelAt(image, half).g) << " "
      << int(pixelAt(image, half).b);

  // The colour bar: red at its top, blue at its bottom, in the strip at the right.
  int red_row = -1, blue_row = -1;
  for (int y = 0; y < height; ++y)
    for (int x = options.width; x < width; ++x) {
      const Rgb p = image.pixel(x, y);
      if (p.r > p.g + 150 && red_row < 0) red_row = y;
      if (p.b > p.r + 150) blue_row = y;
    }
  EXPECT_GE(red_row, 0);
  EXPECT_GT(blue_row, red_row + height / 4);
  EXPECT_EQ(costRange(picture), std::make_pair(0.0, 1.0));
}

TEST(PlanPicturesTest, CostMapRejectsBadInput) {
  auto error = [](const std::function<void(CostMapPicture&)>& spoil) {
    CostMapPicture p = rampZone();
    spoil(p);
    return errorOf([&] { renderCostMap(p, 600, 320); });
  };
  EXPECT_NE(error([](auto& p) { p.f.pop_back(); }).find("440 values of f for 441 zone points"),
            std::string::npos);
  EXPECT_NE(error([](auto& p) { p.f[3] = 1.5; }).find("f = 1.5 is outside [0, 1]"),
            std::string::npos);
  EXPECT_NE(
      error([](auto& p) { p.zone_triangles[0][1] = 999; }).find("zone triangle has point 999"),
      std::string::npos);
  EXPECT_NE(error([](auto& p) { p.optima[1].best = true; }).find("2 optima are marked best"),
            std::string::npos);
  EXPECT_NE(error([](auto& p) { p.component.resize(3); }).find("3 component indices"),
            std::string::npos);
  EXPECT_NE(error([](auto& p) { p.target.triangles[0][0] = 8; }).find("surface 'tumour'"),
            std::string::npos);
  EXPECT_NE(errorOf([] { renderCostMap(rampZone(), 100, 50); }).find("too small"),
            std::string::npos);
  EXPECT_EQ(error([](auto&) {}), "(no error)");
}

/// x (m) of the planned path `depth` (m) under the skin: from -1 cm at the skin to 4 mm at the
/// moved target's centre, 8.2 cm deep.
double plannedX(double depth) {
  const double s = depth / 0.082;
  return -0.01 + 0.014 * s * s;
}

/// A target that moved 4 mm along +x and 2 mm down under the planned insertion, a vessel beside
/// it, the skin at z = 0; the static plan straight down at x = 0, the planned path curving to the
/// moved target, and the static plan's own simulated path, dashed, bending to +x (it misses).
TrajectoryPicture movedTarget() {
  TrajectoryPicture p;
  p.title = "moved target";
  p.surfaces.push_back({AnatomyKind::kSkin, grid(-0.06, -0.06, 0.12, 0, 4), {}});
  p.surfaces.push_back({AnatomyKind::kTarget,
                        box("tumour", Vec3(0, 0, -0.08), Vec3(0.005, 0.005, 0.005)),
                        box("tumour", Vec3(0.004, 0, -0.082), Vec3(0.005, 0.005, 0.005))});
  p.surfaces.push_back({AnatomyKind::kVessel,
                        box("hepatic veins", Vec3(-0.02, 0, -0.09), Vec3(0.003, 0.03, 0.003)),
                        box("hepatic veins", Vec3(-0.018, 0, -0.091), Vec3(0.003, 0.03, 0.003))});
  p.surfaces.push_back(
      {AnatomyKind::kBone, box("ribs", Vec3(0, 0.04, -0.02), Vec3(0.05, 0.004, 0.004)), {}});
  TrajectoryLine planned{"planned", "reached target", {}, Rgb{20, 20, 20}, 3, false};
  for (int i = 0; i <= 20; ++i)
    planned.points.push_back(Vec3(plannedX(0.082 * i / 20), 0, -0.082 * i / 20));
  p.lines.push_back(planned);
  p.lines.push_back(
      {"static plan", "", {Vec3(0, 0, 0), Vec3(0, 0, -0.08)}, Rgb{230, 30, 30}, 3, false});
  p.lines.push_back({"static plan simulated",
                     "missed target",
                     {Vec3(0, 0, 0), Vec3(0.004, 0, -0.04), Vec3(0.012, 0, -0.078)},
                     Rgb{250, 150, 0},
                     2,
                     true});
  p.direction = -Vec3::UnitZ();
  return p;
}

TEST(PlanPicturesTest, TrajectoryLinesAppearWhereTheyProject) {
  const TrajectoryPicture picture = movedTarget();
  const int width = 900, height = 360;
  const std::string dir = haystack::testing::scratchDir("trajectory");
  writeTrajectoryPicture(picture, dir + "/a.png", width, height);
  writeTrajectoryPicture(picture, dir + "/b.png", width, height);
  EXPECT_TRUE(haystack::testing::readFile(dir + "/a.png") ==
              haystack::testing::readFile(dir + "/b.png"));
  const Image image = readPng(dir + "/a.png");
  ASSERT_EQ(image.width(), width);
  ASSERT_EQ(image.height(), height);

  const RenderScene scene = trajectoryScene(picture);
  const RenderOptions options = trajectoryOptions(picture, width, height);
  const auto cameras = panelCameras(scene, options);
  ASSERT_EQ(cameras.size(), 3u);
  // The legend gives each line's outcome.
  ASSERT_EQ(scene.polylines.size(), 3u);
  EXPECT_EQ(scene.polylines[0].label, "planned: reached target");
  EXPECT_EQ(scene.polylines[1].label, "static plan");
  EXPECT_GT(scene.polylines[2].dash, 0);
  // The zooms fit the target and the paths' last 6 cm, not the entries; the overview all.
  const auto& zoom = options.views[0].fit_box;
  EXPECT_TRUE(zoom.contains(Vec3(0.009, 0.005, -0.087)));  // the moved target's corner
  EXPECT_TRUE(zoom.contains(Vec3(0, 0, -0.021)));          // 6 cm up the static plan
  EXPECT_FALSE(zoom.contains(Vec3(0, 0, -0.01)));
  EXPECT_TRUE(options.fit_box.contains(Vec3(-0.01, 0, 0)));
  EXPECT_GT(cameras[0].scale(), cameras[2].scale());
  // The zooms look across the insertion from two sides: along -x (the paths, in the x-z plane,
  // one behind the other) and along -y (x across the image).
  EXPECT_TRUE(cameras[0].direction().isApprox(-Vec3::UnitX()));
  EXPECT_TRUE(cameras[1].direction().isApprox(-Vec3::UnitY()));

  // At 3.5 cm and 6 cm deep, each solid line's colour where it projects in the second zoom: the
  // planned one black, the static one red, apart by at least 6 px.
  {
    const auto& camera = cameras[1];
    for (double depth : {0.035, 0.06}) {
      const Vec3 planned = camera.project(Vec3(plannedX(depth), 0, -depth));
      const Vec3 straight = camera.project(Vec3(0, 0, -depth));
      EXPECT_GE(std::abs(planned.x() - straight.x()), 6) << depth;
      const Rgb a = pixelAt(image, planned), b = pixelAt(image, straight);
      EXPECT_LT(std::max({a.r, a.g, a.b}), 60) << depth;
      EXPECT_GT(b.r, 180) << depth;
      EXPECT_LT(b.g, 60) << depth;
      EXPECT_LT(b.b, 60) << depth;
    }
  }
  // The rib in front of the paths 2 cm deep (seen along -y) does not hide them.
  const auto& along_y = cameras[1];
  const Rgb rib = pixelAt(image, along_y.project(Vec3(0.02, 0.04, -0.02)));
  EXPECT_TRUE(rib.r > 150 && rib.g > 140 && rib.b > 100) << int(rib.r) << " " << int(rib.g);
  const Rgb over = pixelAt(image, along_y.project(Vec3(0, 0, -0.02)));
  EXPECT_TRUE(over.r > 180 && over.g < 60 && over.b < 60) << int(over.r) << " " << int(over.g);
  // Looking along -x (the first zoom, the overview), the paths lie one behind the other: the
  // nearer ones (larger x: the static plan, or its simulated path, red or orange) hide the
  // planned one (black) behind them.
  for (int panel : {0, 2}) {
    const Rgb p = pixelAt(image, cameras[std::size_t(panel)].project(Vec3(0, 0, -0.035)));
    EXPECT_GT(p.r, 180) << panel;
    EXPECT_LT(p.b, 60) << panel;
  }
}

TEST(PlanPicturesTest, TrajectoryRejectsBadInput) {
  TrajectoryPicture p = movedTarget();
  p.lines[0].points.clear();
  EXPECT_NE(errorOf([&] { renderTrajectory(p, 900, 360); }).find("the line 'planned' has no point"),
            std::string::npos);
  p = movedTarget();
  p.lines[1].points[1].z() = std::nan("");
  EXPECT_NE(errorOf([&] { renderTrajectory(p, 900, 360); }).find("'static plan' has a point"),
            std::string::npos);
  p = movedTarget();
  p.surfaces[1].deformed_surface.triangles[2][2] = 40;
  EXPECT_NE(errorOf([&] { renderTrajectory(p, 900, 360); }).find("point 40 of 8"),
            std::string::npos);
}

}  // namespace
}  // namespace haystack::tools::render
