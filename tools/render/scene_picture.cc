#include "tools/render/scene_picture.h"

#include <array>
#include <cctype>
#include <filesystem>

#include "components/topology/topology_container.h"
#include "framework/base_mechanical_state.h"
#include "framework/base_topology.h"
#include "framework/data.h"
#include "framework/scene_loader.h"

namespace haystack::tools::render {

namespace {

struct RoleEntry {
  RoleStyle style;
  std::array<std::string_view, 6> keywords;  // lower case; "" ends the list
};

// The role table, in the order names are tried: a tumour in a liver named "LiverTumour" is a
// tumour, "LiverVessels" vessels. The skin is translucent so that what it covers shows, the liver
// too so that its vessels and the tumour inside show.
constexpr std::array<RoleEntry, 7> kRoles = {{
    {{Role::kNeedle, {25, 25, 25}, 1.0}, {"needle"}},
    {{Role::kTumour, {40, 230, 40}, 1.0}, {"tumour", "tumor", "lesion"}},
    // The portal system in violet, the hepatic veins and the vena cava in blue.
    {{Role::kVessel, {175, 60, 215}, 1.0}, {"portal"}},
    {{Role::kVessel, {40, 90, 235}, 1.0}, {"vein", "vena", "cava", "vessel", "artery", "aorta"}},
    {{Role::kBone, {235, 225, 190}, 1.0}, {"rib", "bone", "spine", "vertebra", "sternum"}},
    {{Role::kSkin, {240, 180, 150}, 0.25}, {"wall", "skin", "abdomen", "body"}},
    {{Role::kLiver, {170, 75, 60}, 0.35}, {"liver"}},
}};

std::string lowerCase(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower;
}

/// "PortalVein" -> "Portal vein": a node name as legend text.
std::string labelOf(const std::string& name) {
  std::string label;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const bool upper = std::isupper(static_cast<unsigned char>(name[i]));
    if (upper && i > 0 && std::islower(static_cast<unsigned char>(name[i - 1]))) {
      label += ' ';
      label += static_cast<char>(std::tolower(static_cast<unsigned char>(name[i])));
    } else {
      label += name[i] == '_' ? ' ' : name[i];
    }
  }
  return label;
}

/// Chains edges (a, b), (b, c), ... into polylines.
std::vector<std::vector<Vec3>> chains(const std::vector<Edge>& edges,
                                      const std::vector<Vec3>& points) {
  std::vector<std::vector<Vec3>> lines;
  Index last = 0;
  for (const Edge& e : edges) {
    if (lines.empty() || e[0] != last) lines.push_back({points[e[0]]});
    lines.back().push_back(points[e[1]]);
    last = e[1];
  }
  return lines;
}

/// The dashed path of a needle (`shaft`, base to tip) driven by a NeedleInsertionController, or
/// nothing. Without a direction written, the controller pushes along the shaft's last segment.
std::optional<Polyline> insertionPath(const Node& node, const std::vector<Vec3>& shaft,
                                      const RoleStyle& style) {
  for (const auto& c : node.components()) {
    if (c->className() != "NeedleInsertionController") continue;
    const auto* direction = dynamic_cast<const Data<Vec3>*>(c->findField("direction"));
    const auto* depth = dynamic_cast<const Data<double>*>(c->findField("maxDepth"));
    if (!direction || !depth) return std::nullopt;
    const Vec3& tip = shaft.back();
    const Vec3 axis = direction->value().norm() > 0 || shaft.size() < 2
                          ? direction->value()
                          : Vec3(tip - shaft[shaft.size() - 2]);
    if (axis.norm() == 0) return std::nullopt;
    Polyline path{labelOf(node.name()) + " path",
                  {tip, tip + depth->value() * axis.normalized()},
                  style.colour,
                  2.0,
                  5.0};
    return path;
  }
  return std::nullopt;
}

void addNode(Node& node, RenderScene& scene) {
  const auto* topology = node.get<BaseTopology>();
  if (!topology) return;
  const auto* state = node.get<BaseMechanicalState>();
  std::vector<Vec3> points;
  if (state && state->size() >= topology->numPoints())
    points = state->points();
  else if (topology->positions().size() >= topology->numPoints())
    points = topology->positions();
  else
    return;  // nothing says where the points are
  const RoleStyle style = roleStyle(node.name());
  std::vector<Triangle> triangles;
  const auto* container = dynamic_cast<const components::TopologyContainer*>(topology);
  if (!topology->tetrahedra().empty() && container)
    triangles = container->boundaryTriangles();
  else {
    triangles = topology->triangles();
    for (const Quad& q : topology->quads()) {
      triangles.push_back({q[0], q[1], q[2]});
      triangles.push_back({q[0], q[2], q[3]});
    }
  }
  if (!triangles.empty()) {
    scene.meshes.push_back({labelOf(node.name()), std::move(points), std::move(triangles),
                            style.colour, style.opacity});
    return;
  }
  if (topology->edges().empty()) return;
  for (auto& line : chains(topology->edges(), points))
    scene.polylines.push_back({labelOf(node.name()), std::move(line), style.colour, 3.0, 0.0});
  if (auto path = insertionPath(node, scene.polylines.back().points, style))
    scene.polylines.push_back(std::move(*path));
}

}  // namespace

RoleStyle roleStyle(std::string_view node_name) {
  const std::string name = lowerCase(node_name);
  for (const auto& entry : kRoles)
    for (std::string_view keyword : entry.keywords)
      if (!keyword.empty() && name.find(keyword) != std::string::npos) return entry.style;
  return {};
}

RenderScene sceneGeometry(Node& root) {
  // A skin surface beside a skin-role volume (the insertion scenes' Skin and AbdominalWall) is
  // the wall's outer face: drawn again, its translucent layer would dim what is under it.
  bool skin_volume = false;
  root.forEachNode([&](Node& node) {
    const auto* topology = node.get<BaseTopology>();
    skin_volume |=
        topology && !topology->tetrahedra().empty() && roleStyle(node.name()).role == Role::kSkin;
  });
  RenderScene scene;
  root.forEachNode([&](Node& node) {
    const auto* topology = node.get<BaseTopology>();
    if (skin_volume && topology && topology->tetrahedra().empty() &&
        !topology->triangles().empty() && roleStyle(node.name()).role == Role::kSkin)
      return;
    addNode(node, scene);
  });
  return scene;
}

RenderOptions scenePictureOptions(const RenderScene& geometry, int width, int height) {
  RenderOptions options;
  // The anatomy fills the panels; a needle's shaft outside it is cut at the panel's edge.
  for (const auto& m : geometry.meshes)
    for (const auto& t : m.triangles)
      for (Index i : t) options.fit_box.extend(m.positions[i]);
  options.scale_bar = true;
  options.width = width;
  options.height = height;
  options.views = {{-Vec3::UnitZ(), Vec3::UnitY(), "front"},
                   {-Vec3::UnitX(), Vec3::UnitZ(), "side"}};
  return options;
}

void writeScenePicture(const std::string& scene_file, const std::string& png_file, int width,
                       int height, const Factory& factory,
                       const std::function<void(const Diagnostic&)>& on_diagnostic) {
  const SceneDescription description = parseSceneFile(scene_file);
  SceneOptions load;
  load.init = false;
  auto scene = instantiateScene(description, factory, load);
  if (on_diagnostic) {
    for (const auto& d : scene->diagnostics().messages()) on_diagnostic(d);
    scene->diagnostics().setEcho(on_diagnostic);
  }
  scene->init();
  RenderScene geometry = sceneGeometry(scene->root());
  geometry.title = std::filesystem::path(scene_file).stem().string();
  writePng(renderImage(geometry, scenePictureOptions(geometry, width, height)), png_file);
}

}  // namespace haystack::tools::render
