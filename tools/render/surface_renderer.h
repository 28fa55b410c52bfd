#pragma once

// A deterministic software rasteriser for pictures of scenes: orthographic panels side by side,
// a z-buffer, Lambert + ambient shading with a fixed light, opaque meshes first and translucent
// ones blended over them, thick polylines (optionally drawn over everything, for annotations),
// per-vertex colours, a legend. No GUI, no OpenGL: the same input gives the same bytes.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "framework/types.h"
#include "tools/render/png_image.h"

namespace haystack::tools::render {

/// A triangle surface to draw.
struct SurfaceMesh {
  std::string label;                // legend text; "" keeps it out of the legend
  std::vector<Vec3> positions;      // (n x 3), metres, world frame
  std::vector<Triangle> triangles;  // (m x 3), indices into positions, any orientation
  Rgb colour;
  /// 1: opaque; in (0, 1): translucent, blended over what lies behind (more opaque where the
  /// surface is seen edge-on, so its outline shows).
  double opacity = 1.0;
  /// Empty: `colour` everywhere. Else one colour per position, interpolated linearly over each
  /// triangle (in sRGB values) and shaded like `colour` would be (a cost map).
  std::vector<Rgb> vertex_colours = {};
};

/// A line through points, drawn as segments of constant width in pixels (a needle, a path).
struct Polyline {
  std::string label;
  std::vector<Vec3> points;  // (n x 3), metres, world frame
  Rgb colour;
  double width = 3.0;  // pixels, > 0
  double dash = 0.0;   // pixels of each dash and of each gap; 0: a solid line
  /// Drawn after every surface, over them whatever their depth (an outline, an annotation),
  /// in scene order among such lines.
  bool on_top = false;
};

/// A legend entry: a colour swatch and its text.
struct LegendItem {
  std::string label;
  Rgb colour;
};

/// What to draw.
struct RenderScene {
  std::string title;  // drawn at the image's top left ("" for none)
  std::vector<SurfaceMesh> meshes;
  std::vector<Polyline> polylines;
  /// Legend entries after those of the meshes and polylines (a colour nothing in the scene has
  /// alone: an infeasible region, a marker).
  std::vector<LegendItem> legend_items = {};
};

/// One panel's camera direction.
struct View {
  Vec3 direction = -Vec3::UnitZ();  // the direction the camera looks along, world frame
  Vec3 up = Vec3::UnitY();          // the image's up, world frame; not parallel to direction
  std::string title;                // drawn at the panel's top ("" for none)
  /// The box this panel fits (metres, world frame); empty: RenderOptions::fit_box (a zoom next to
  /// an overview).
  Eigen::AlignedBox3d fit_box = Eigen::AlignedBox3d();
};

/// An orthographic camera mapping the world to the pixels of one panel: x to the right, y
/// down, pixel (i, j) covering [i, i + 1) x [j, j + 1); depth grows away from the camera.
class OrthographicCamera {
 public:
  /// Fits `box` (metres, world frame) into the rectangle of pixels [x0, x0 + width) x
  /// [y0, y0 + height), centred, leaving `margin` (a fraction in [0, 0.5)) of each side free.
  OrthographicCamera(const View& view, const Eigen::AlignedBox3d& box, double x0, double y0,
                     double width, double height, double margin);
  /// (pixel x, pixel y, depth in m) of a world point.
  Vec3 project(const Vec3& p) const;
  /// Pixels per metre.
  double scale() const { return scale_; }
  /// Unit vectors of the image's right and up and the view direction, world frame.
  const Vec3& right() const { return right_; }
  const Vec3& up() const { return up_; }
  const Vec3& direction() const { return direction_; }

 private:
  Vec3 right_, up_, direction_;
  Vec3 centre_;             // world point at the rectangle's centre
  double cx_ = 0, cy_ = 0;  // the rectangle's centre, pixels
  double scale_ = 1;
};

struct RenderOptions {
  int width = 960, height = 480;   // the whole image, pixels
  std::vector<View> views = {{}};  // one panel per view, side by side, equal widths
  double margin = 0.04;            // of each panel's drawing area, in [0, 0.5)
  /// The box each panel fits unless its view has its own; empty (the default): the box of
  /// everything drawn.
  Eigen::AlignedBox3d fit_box;
  Rgb background{255, 255, 255};
  Rgb text_colour{20, 20, 20};
  int text_scale = 2;  // font pixels per glyph pixel; 0: no text (titles and legend)
  bool legend = true;  // a row of colour swatches with the labels under the panels
  /// A bar of a round length (1, 2 or 5 times a power of ten metres, at most a quarter of the
  /// panel's width) with its length written, at each panel's bottom right.
  bool scale_bar = false;
};

/// Renders `scene` into an RGB image of options.width x options.height pixels.
Image renderImage(const RenderScene& scene, const RenderOptions& options);

/// The panel rectangles' cameras renderImage() uses for `scene` and `options`, one per view.
std::vector<OrthographicCamera> panelCameras(const RenderScene& scene,
                                             const RenderOptions& options);

/// The box of every mesh point and polyline point of `scene`.
Eigen::AlignedBox3d boundingBox(const RenderScene& scene);

}  // namespace haystack::tools::render
