// The software rasteriser: a triangle covers its area in pixels, the z-buffer keeps the nearer
// surface, translucent surfaces show what is behind them, lines have their width, and two
// renders are the same bytes.

#include <gtest/gtest.h>

#include <cmath>

#include "tests/test_support.h"
#include "tools/render/bitmap_font.h"
#include "tools/render/surface_renderer.h"

namespace haystack::tools::render {
namespace {

const Rgb kWhite{255, 255, 255};

/// One front view of the unit cube on a size x size image, no margin and no text: 1 m is
/// `size` pixels, world (x, y) = (0, 1) at the top-left corner.
RenderOptions unitCube(int size) {
  RenderOptions options;
  options.width = options.height = size;
  options.margin = 0;
  options.text_scale = 0;
  options.fit_box = Eigen::AlignedBox3d(Vec3::Zero(), Vec3::Ones());
  return options;
}

SurfaceMesh triangle(Vec3 a, Vec3 b, Vec3 c, Rgb colour, double opacity = 1) {
  return {"t", {a, b, c}, {Triangle{0, 1, 2}}, colour, opacity};
}

int countNot(const Image& image, Rgb background) {
  int n = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) n += image.pixel(x, y) != background;
  return n;
}

TEST(SurfaceRendererTest, CameraFitsTheBoxWithItsMargin) {
  const Eigen::AlignedBox3d box(Vec3(-1, 0, 2), Vec3(3, 1, 4));  // 4 m x 1 m seen from the front
  const OrthographicCamera camera({}, box, 100, 0, 200, 100, 0.1);
  EXPECT_DOUBLE_EQ(camera.scale(), 200 * 0.8 / 4);
  const Vec3 low = camera.project(Vec3(-1, 0, 4));
  EXPECT_NEAR(low.x(), 100 + 20, 1e-9);       // the box's left side after the margin
  EXPECT_NEAR(low.y(), 50 + 0.5 * 40, 1e-9);  // world y down the image
  // Looking along -z, a point farther along -z is deeper.
  EXPECT_GT(camera.project(Vec3(0, 0, 2)).z(), camera.project(Vec3(0, 0, 4)).z());
  // The side view: looking along -x with +z up, +y is to the right.
  const OrthographicCamera side({-Vec3::UnitX(), Vec3::UnitZ(), ""}, box, 0, 0, 100, 100, 0);
  EXPECT_GT(side.project(Vec3(0, 1, 3)).x(), side.project(Vec3(0, 0, 3)).x());
  EXPECT_LT(side.project(Vec3(0, 0, 4)).y(), side.project(Vec3(0, 0, 3)).y());
}

TEST(SurfaceRendererTest, TriangleCoversItsAreaInPixels) {
  const int size = 200;
  RenderScene scene;
  const Vec3 a(0.1, 0.1, 0.5), b(0.83, 0.27, 0.5), c(0.34, 0.91, 0.5);
  scene.meshes.push_back(triangle(a, b, c, Rgb{200, 30, 30}));
  const Image image = renderImage(scene, unitCube(size));
  const double area_pixels = 0.5 * (b - a).cross(c - a).norm() * size * size;
  EXPECT_NEAR(countNot(image, kWhite), area_pixels, 0.02 * area_pixels);

  // A square made of two triangles on pixel boundaries: its shared diagonal counted once.
  RenderScene square;
  square.meshes.push_back(
      triangle(Vec3(0.1, 0.1, 0), Vec3(0.6, 0.1, 0), Vec3(0.6, 0.6, 0), Rgb{10, 10, 200}));
  square.meshes.push_back(
      triangle(Vec3(0.1, 0.1, 0), Vec3(0.6, 0.6, 0), Vec3(0.1, 0.6, 0), Rgb{10, 200, 10}));
  const Image s = renderImage(square, unitCube(size));
  EXPECT_EQ(countNot(s, kWhite), 100 * 100);
}

TEST(SurfaceRendererTest, DepthBufferKeepsTheNearerTriangle) {
  // Red at z = 0.7 (nearer the camera looking along -z) over blue at z = 0.2, both orders.
  const SurfaceMesh red =
      triangle(Vec3(0.1, 0.1, 0.7), Vec3(0.9, 0.1, 0.7), Vec3(0.5, 0.9, 0.7), Rgb{220, 0, 0});
  const SurfaceMesh blue =
      triangle(Vec3(0.1, 0.8, 0.2), Vec3(0.5, 0.0, 0.2), Vec3(0.9, 0.8, 0.2), Rgb{0, 0, 220});
  for (bool red_first : {true, false}) {
    RenderScene scene;
    scene.meshes = red_first ? std::vector{red, blue} : std::vector{blue, red};
    const Image image = renderImage(scene, unitCube(100));
    const Rgb middle = image.pixel(50, 50);  // inside both
    EXPECT_GT(middle.r, 100) << red_first;
    EXPECT_EQ(middle.b, 0) << red_first;
    const Rgb blue_only = image.pixel(14, 21);  // world (0.145, 0.785): blue's, not red's
    EXPECT_GT(blue_only.b, 100) << red_first;
    EXPECT_EQ(blue_only.r, 0) << red_first;
  }
}

TEST(SurfaceRendererTest, TranslucentSurfaceShowsWhatIsBehindIt) {
  RenderScene scene;
  scene.meshes.push_back(
      triangle(Vec3(0, 0, 0.2), Vec3(1, 0, 0.2), Vec3(0.5, 1, 0.2), Rgb{0, 0, 220}));
  // A translucent red sheet in front of the blue triangle, another behind it.
  scene.meshes.push_back(
      triangle(Vec3(0, 0, 0.8), Vec3(1, 0, 0.8), Vec3(0, 1, 0.8), Rgb{220, 0, 0}, 0.4));
  scene.meshes.push_back(
      triangle(Vec3(-1, -1, 0.1), Vec3(3, -1, 0.1), Vec3(-1, 3, 0.1), Rgb{0, 220, 0}, 0.4));
  const Image image = renderImage(scene, unitCube(100));
  const Rgb front = image.pixel(40, 60);  // world (0.4, 0.4): inside blue, the red sheet in front
  EXPECT_GT(front.r, 30);
  EXPECT_GT(front.b, 30);
  EXPECT_EQ(front.g, 0);                       // the green sheet is behind the opaque blue triangle
  const Rgb green_only = image.pixel(90, 10);  // world (0.9, 0.9): only the green sheet
  EXPECT_NEAR(green_only.r, 0.6 * 255, 2);     // over the white background
  EXPECT_GT(green_only.g, green_only.r + 50);
}

TEST(SurfaceRendererTest, PolylineHasItsWidth) {
  RenderScene scene;
  scene.polylines.push_back(
      {"line", {Vec3(0.2, 0.5, 0.5), Vec3(0.5, 0.5, 0.5), Vec3(0.8, 0.5, 0.5)}, Rgb{0, 0, 0}, 6});
  const Image image = renderImage(scene, unitCube(200));
  // 120 px long, 6 px wide, with round caps of radius 3 px.
  const double expected = 120 * 6 + M_PI * 9;
  EXPECT_NEAR(countNot(image, kWhite), expected, 0.05 * expected);
  // Dashed: about half of it.
  scene.polylines[0].dash = 10;
  const Image dashed = renderImage(scene, unitCube(200));
  EXPECT_NEAR(countNot(dashed, kWhite), 0.5 * 120 * 6, 0.1 * 120 * 6);
}

TEST(SurfaceRendererTest, RendersAreTheSameBytes) {
  RenderScene scene;
  scene.title = "twice";
  // A translucent tetrahedron around an opaque one and a line through both.
  const std::vector<Triangle> faces = {{1, 2, 3}, {0, 3, 2}, {1, 3, 0}, {0, 2, 1}};
  scene.meshes.push_back(
      {"inner",
       {Vec3(0.4, 0.4, 0.4), Vec3(0.6, 0.4, 0.4), Vec3(0.4, 0.6, 0.4), Vec3(0.45, 0.45, 0.6)},
       faces,
       Rgb{30, 200, 30}});
  scene.meshes.push_back(
      {"outer",
       {Vec3(0.1, 0.1, 0.1), Vec3(0.9, 0.1, 0.1), Vec3(0.1, 0.9, 0.1), Vec3(0.3, 0.3, 0.9)},
       faces,
       Rgb{240, 180, 150},
       0.3});
  scene.polylines.push_back({"needle", {Vec3(0, 0, 1), Vec3(0.5, 0.5, 0.3)}, Rgb{20, 20, 20}});
  RenderOptions options;
  options.width = 320;
  options.height = 160;
  options.views = {{-Vec3::UnitZ(), Vec3::UnitY(), "front"},
                   {Vec3(-1, -1, -1), Vec3::UnitZ(), "oblique"}};
  const Image first = renderImage(scene, options);
  const Image second = renderImage(scene, options);
  EXPECT_TRUE(first == second);
  const std::string dir = haystack::testing::scratchDir("render_twice");
  writePng(first, dir + "/a.png");
  writePng(second, dir + "/b.png");
  EXPECT_EQ(haystack::testing::readFile(dir + "/a.png"),
            haystack::testing::readFile(dir + "/b.png"));
  // Something of each mesh is drawn: the inner one's green through the outer one.
  int green = 0;
  for (int y = 0; y < first.height(); ++y)
    for (int x = 0; x < first.width(); ++x) {
      const Rgb p = first.pixel(x, y);
      green += p.g > p.r + 30 && p.g > p.b + 30;
    }
  EXPECT_GT(green, 100);
}

TEST(SurfaceRendererTest, TextIsDrawnInGlyphs) {
  Image image(40, 10, 3, kWhite);
  drawText(image, 1, 1, "L1", Rgb{0, 0, 0}, 1);
  EXPECT_EQ(textWidth("L1", 1), 2 * kGlyphAdvance - 1);
  // 'L': the left column and the bottom row, 11 pixels; '1': 10 pixels.
  EXPECT_EQ(countNot(image, kWhite), 11 + 10);
  EXPECT_EQ(image.pixel(1, 7), (Rgb{0, 0, 0}));  // the corner of the L
  EXPECT_EQ(image.pixel(2, 1), kWhite);
  // An apostrophe has its own glyph (3 pixels at the top), not the '?' of unknown characters.
  Image quote(10, 10, 3, kWhite);
  drawText(quote, 1, 1, "'", Rgb{0, 0, 0}, 1);
  EXPECT_EQ(countNot(quote, kWhite), 3);
  EXPECT_EQ(quote.pixel(3, 1), (Rgb{0, 0, 0}));
}

}  // namespace
}  // namespace haystack::tools::render
