#pragma once

// Pictures of scenes: the geometry of every object of a scene graph, coloured by its role
// (skin, liver, tumour, vessel, bone, needle), drawn with the SurfaceRenderer.

#include <functional>
#include <string>
#include <string_view>

#include "framework/diagnostics.h"
#include "framework/factory.h"
#include "framework/node.h"
#include "tools/render/surface_renderer.h"

namespace haystack::tools::render {

/// The default size of a scene picture, pixels: two panels of 480 x 480 (the datasets' pictures).
inline constexpr int kPictureWidth = 960;
inline constexpr int kPictureHeight = 480;

/// What an object of a scene is, for its colour.
enum class Role { kSkin, kLiver, kTumour, kVessel, kBone, kNeedle, kOther };

/// How an object of a role is drawn.
struct RoleStyle {
  Role role = Role::kOther;
  Rgb colour{150, 150, 150};
  double opacity = 1.0;  // in (0, 1]; < 1: translucent (see SurfaceMesh::opacity)
};

/// The style of an object from the name of its node, by the role table of scene_picture.cc: the
/// first role one of whose keywords the name contains, ignoring case (needle; tumour, tumor,
/// lesion; portal (violet); vein, vena, cava, vessel, artery, aorta (blue); rib, bone, spine,
/// vertebra, sternum; wall, skin, abdomen, body (translucent); liver (translucent)), else
/// kOther in a neutral grey.
RoleStyle roleStyle(std::string_view node_name);

/// The geometry of every object under `root` that has some, in scene order, each labelled with
/// its node's name in words ("PortalVein": "Portal vein") and styled by roleStyle():
/// - a topology with tetrahedra: its boundary triangles;
/// - a topology with triangles (or quads, split in two): those;
/// - a topology with edges only (a needle: Rigid3d frames with lines): a polyline through the
///   points, 3 px wide; with a NeedleInsertionController in the node, also its path, dashed:
///   the tip moved maxDepth along the controller's direction (without one, along the needle's
///   last segment, as the controller pushes).
/// Points are those of the node's mechanical state (current positions), else the topology's.
/// A skin surface (triangles, skin role) is left out when a skin-role volume (an abdominal wall)
/// is there: it is that wall's outer face.
RenderScene sceneGeometry(Node& root);

/// The two panels of a picture of `geometry`, of width x height pixels: the front (looking into
/// the body along -z, +y up) and the side (looking along -x, +z up), fitted to the meshes (a
/// needle's shaft beyond them is cut), with a legend and a scale bar.
RenderOptions scenePictureOptions(const RenderScene& geometry, int width, int height);

/// Loads `scene_file` with `factory` (initialised, not stepped), draws it with
/// scenePictureOptions() titled with the file's stem, and writes the PNG `png_file`. Diagnostics of
/// the load are passed to `on_diagnostic` when given. Throws InputError when the scene cannot be
/// loaded (the message names its file and lines) and PngError when the picture cannot be written.
void writeScenePicture(const std::string& scene_file, const std::string& png_file, int width,
                       int height, const Factory& factory,
                       const std::function<void(const Diagnostic&)>& on_diagnostic = {});

}  // namespace haystack::tools::render
