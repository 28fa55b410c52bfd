#include "tools/scene/scene_builder.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <utility>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "components/controller/needle_guide_model.h"
#include "components/controller/obstacle_geometry.h"
#include "tools/mesh/mesh_report.h"
#include "tools/mesh/surface_file.h"
#include "tools/mesh/surface_mesh.h"
#include "tools/mesh/surface_repair.h"
#include "tools/mesh/surface_volume_mesher.h"
#include "tools/mesh/tet_mesh.h"
#include "tools/mesh/wall_shell.h"
#include "tools/scene/insertion_scene.h"

namespace haystack::tools::scene {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json jpoint(const Vec3& p) { return json::array({p[0], p[1], p[2]}); }
std::string millimetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f mm", metres * 1e3);
  return text;
}

/// One input surface after reading and repair.
struct Input {
  std::string file;
  std::string role;  // "skin", "liver", "vessel", "bone", "organ", "tumour"
  mesh::SurfaceMesh surface;
  std::vector<std::string> repairs;
  std::size_t triangles_read = 0;
};

Input readInput(const std::string& file, const std::string& role, double metres_per_unit,
                std::ostream& log) {
  Input in{file, role, {}, {}, 0};
  mesh::SurfaceMesh raw;
  try {
    raw = mesh::readSurfaceFile(file, metres_per_unit);
  } catch (const mesh::SurfaceFileError& e) {
    throw SceneBuildError(e.what());
  }
  in.triangles_read = raw.triangles.size();
  // The skin may be open at the CT's cut planes; the liver and the tumour are meshed or tested
  // for inside, so closed; vessels, bones and organs are used as they are.
  const auto kind = role == "skin"                        ? mesh::SurfaceKind::kOpenSkin
                    : role == "liver" || role == "tumour" ? mesh::SurfaceKind::kClosed
                                                          : mesh::SurfaceKind::kGeometryOnly;
  try {
    mesh::RepairedSurface repaired = mesh::repairSurface(raw, kind);
    in.surface = std::move(repaired.surface);
    in.repairs = std::move(repaired.repairs);
  } catch (const mesh::SurfaceDefect& e) {
    throw SceneBuildError(file + " (" + role + "): " + e.what());
  }
  log << "  " << role << " " << file << ": " << in.triangles_read << " triangles";
  if (in.repairs.empty()) log << ", nothing to repair";
  for (const std::string& r : in.repairs) log << "; " << r;
  log << "\n";
  return in;
}

/// The surface's bounding-box diagonal, m.
double extent(const mesh::SurfaceMesh& s) {
  Eigen::AlignedBox3d box;
  for (const Vec3& p : s.points) box.extend(p);
  return box.diagonal().norm();
}

/// The centroid of the volume a closed surface encloses, m.
Vec3 volumeCentroid(const mesh::SurfaceMesh& s) {
  Vec3 sum = Vec3::Zero();
  double volume = 0;
  for (const mesh::Tri& t : s.triangles) {
    const Vec3 a = s.points[t[0]], b = s.points[t[1]], c = s.points[t[2]];
    const double v = a.dot(b.cross(c)) / 6;  // the tetrahedron (origin, a, b, c)
    sum += v * (a + b + c) / 4;
    volume += v;
  }
  return sum / volume;
}

/// The point of `s` nearest to x.
Vec3 nearestOn(const mesh::SurfaceMesh& s, const Vec3& x) {
  Vec3 best = s.points.at(0);
  double best_distance = (best - x).norm();
  for (const mesh::Tri& t : s.triangles) {
    const Vec3 q =
        components::closestPointOnTriangle(x, s.points[t[0]], s.points[t[1]], s.points[t[2]]);
    if ((q - x).norm() < best_distance) best = q, best_distance = (q - x).norm();
  }
  return best;
}

/// Distance queries to a closed surface within a cut-off, through a grid of its triangles.
class NearSurface {
 public:
  explicit NearSurface(const mesh::SurfaceMesh& s) : surface_(s) {
    for (const Vec3& p : s.points) points_.push_back(p);
    for (const mesh::Tri& t : s.triangles)
      triangles_.push_back({Index(t[0]), Index(t[1]), Index(t[2])});
    grid_.build(points_, triangles_);
  }
  /// Whether x lies within `d` (m) of the surface.
  bool within(const Vec3& x, double d) {
    grid_.candidates(x - Vec3::Constant(d), x + Vec3::Constant(d), found_);
    for (Index i : found_) {
      const auto& t = triangles_[i];
      const Vec3 q =
          components::closestPointOnTriangle(x, points_[t[0]], points_[t[1]], points_[t[2]]);
      if ((q - x).norm() <= d) return true;
    }
    return false;
  }
  bool inside(const Vec3& x) const { return mesh::windingNumber(surface_, x) > 0.5; }

 private:
  const mesh::SurfaceMesh& surface_;
  std::vector<Vec3> points_;
  std::vector<Triangle> triangles_;
  components::TriangleGrid grid_;
  std::vector<Index> found_;
};

/// A scene node name from a file's stem: "portal_vein.stl" → "PortalVein".
std::string nodeName(const std::string& file, const std::string& fallback,
                     std::set<std::string>& taken) {
  std::string name;
  bool upper = true;
  for (char c : fs::path(file).stem().string()) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      name += upper ? char(std::toupper(static_cast<unsigned char>(c))) : c;
      upper = false;
    } else {
      upper = true;
    }
  }
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name[0]))) name = fallback + name;
  std::string unique = name;
  for (int k = 2; taken.count(unique); ++k) unique = name + std::to_string(k);
  taken.insert(unique);
  return unique;
}

/// A file name from a node name: "PortalVein" → "portal_vein".
std::string fileStem(const std::string& node) {
  std::string out;
  for (char c : node) {
    if (std::isupper(static_cast<unsigned char>(c)) && !out.empty()) out += '_';
    out += char(std::tolower(static_cast<unsigned char>(c)));
  }
  return out;
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw SceneBuildError("cannot write \"" + path.string() + "\"");
}

void writeSurface(const fs::path& path, const mesh::SurfaceMesh& s) {
  std::string error;
  if (!mesh::writeSurfaceMsh(path.string(), mesh::TetMesh{s.points, {}}, s.triangles, error))
    throw SceneBuildError(error);
}

mesh::TetMesh meshVolume(const std::string& name, const mesh::SurfaceMesh& surface,
                         std::size_t target, std::ostream& log, json& figures) {
  mesh::GeneratedMesh generated;
  try {
    generated = mesh::meshEnclosedVolume(surface, target);
  } catch (const mesh::MeshGenerationError& e) {
    throw SceneBuildError(name + ": the mesher failed: " + e.what());
  }
  std::string problem;
  figures = mesh::describeVolumeMesh(name, generated.mesh, target, log, problem);
  if (!problem.empty()) throw SceneBuildError(problem);
  return std::move(generated.mesh);
}

/// Throws when the guide's joints cannot put the needle on `entry` along `direction` (a value
/// outside a joint's <limit>): the guide assumes the scene's z out of the skin and the entry
/// point near the origin, which a user's frame may not be.
void checkGuideReach(const fs::path& urdf, const Vec3& entry, const Vec3& direction) {
  components::NeedleGuideModel model;
  std::string problem;
  if (components::readNeedleGuideModel(urdf.string(), "needle", model, problem) !=
      components::GuideReadStatus::kOk)
    throw SceneBuildError(problem);
  for (const GuideSetting& g : guideSettings(entry, direction)) {
    const components::GuideJoint* j = model.joint(g.joint);
    if (!j) throw SceneBuildError(urdf.string() + ": no joint '" + g.joint + "'");
    if (j->lower <= g.value && g.value <= j->upper) continue;
    throw SceneBuildError(
        "the needle guide cannot reach the default approach (entry " + millimetres(entry[0]) +
        ", " + millimetres(entry[1]) + ", " + millimetres(entry[2]) + "; direction " +
        components::guideNumberText(direction[0]) + ", " +
        components::guideNumberText(direction[1]) + ", " +
        components::guideNumberText(direction[2]) + "): joint '" + g.joint +
        "' = " + components::guideNumberText(g.value) + " " + j->unit() +
        " is outside its limits [" + components::guideNumberText(j->lower) + ", " +
        components::guideNumberText(j->upper) + "] " + j->unit() + " (" + model.where(j->line) +
        "). The guide takes the scene's z out of the skin (the needle along -z at zero tilt) "
        "and the entry point within its entry_x, entry_y and entry_z limits: give the surfaces "
        "in such a frame");
  }
}

/// Where the vessels reach the liver's capsule (enter the liver, or run along it as the vena cava
/// does): their points within `entry_distance` of its surface, inside or outside, gathered into
/// balls of `fixed_radius`. Points deep inside (the branches within the organ) do not hold it.
std::vector<FixedBall> vesselEntries(const mesh::SurfaceMesh& liver,
                                     const std::vector<Input>& vessels,
                                     const SceneBuildOptions& o) {
  NearSurface near(liver);
  std::vector<FixedBall> balls;
  for (const Input& v : vessels)
    for (const Vec3& p : v.surface.points) {
      const Vec3 x = p;
      bool covered = false;
      for (const FixedBall& b : balls) covered |= (b.centre - x).norm() < o.fixed_radius;
      if (covered || !near.within(x, o.entry_distance)) continue;
      balls.push_back({p, o.fixed_radius});
    }
  return balls;
}

}  // namespace

void buildScene(const SceneBuildOptions& o, std::ostream& log) {
  const double unit = o.metres_per_unit;
  log << "reading and checking the surfaces (" << unit << " m per unit):\n";
  const Input skin = readInput(o.skin, "skin", unit, log);
  const Input liver = readInput(o.liver, "liver", unit, log);
  const double liver_extent = extent(liver.surface);
  if (liver_extent < 0.05 || liver_extent > 0.6)
    throw SceneBuildError(o.liver + ": the liver is " + millimetres(liver_extent) +
                          " across with --units giving " + std::to_string(unit) +
                          " m per unit; a liver is 10 to 30 cm: are the files in another unit?");
  std::vector<Input> vessels, bones, organs;
  for (const std::string& f : o.vessels) vessels.push_back(readInput(f, "vessel", unit, log));
  for (const std::string& f : o.bones) bones.push_back(readInput(f, "bone", unit, log));
  for (const std::string& f : o.organs) organs.push_back(readInput(f, "organ", unit, log));

  Input tumour;
  if (!o.tumour.empty()) {
    tumour = readInput(o.tumour, "tumour", unit, log);
  } else {
    if (!o.tumour_centre) throw SceneBuildError("give --tumor FILE or --tumor-center and radii");
    tumour.role = "tumour";
    tumour.surface = mesh::icosphere(3);
    for (Vec3& p : tumour.surface.points)
      for (int k = 0; k < 3; ++k) p[k] = ((*o.tumour_centre)[k] + o.tumour_radii[k] * p[k]) * unit;
    log << "  tumour: an ellipsoid of radii " << millimetres(o.tumour_radii[0] * unit) << ", "
        << millimetres(o.tumour_radii[1] * unit) << ", " << millimetres(o.tumour_radii[2] * unit)
        << "\n";
  }
  const Vec3 centre = volumeCentroid(tumour.surface);
  std::size_t outside = 0;
  for (const Vec3& p : tumour.surface.points)
    outside += mesh::windingNumber(liver.surface, p) < 0.5;
  if (outside > 0)
    throw SceneBuildError(
        (o.tumour.empty() ? std::string("--tumor-center/--tumor-radii") : o.tumour) +
        ": the tumour is not inside the liver (" + std::to_string(outside) + " of its " +
        std::to_string(tumour.surface.points.size()) + " surface points are outside)");
  double tumour_radius = 0;
  for (const Vec3& p : tumour.surface.points)
    tumour_radius = std::max(tumour_radius, (p - centre).norm());

  // The default straight approach: from the skin point nearest the tumour's centre.
  const Vec3 entry = nearestOn(skin.surface, centre);
  const double depth = (centre - entry).norm();
  if (!(depth > 0)) throw SceneBuildError(o.skin + ": the tumour's centre lies on the skin");
  const Vec3 direction = (centre - entry) / depth;

  fs::path out(o.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw SceneBuildError("--out: cannot create \"" + o.out + "\": " + ec.message());
  // The needle guide, next to the scene (which must not depend on the repository), read back to
  // check that it reaches the default approach before anything is meshed.
  writeText(out / kNeedleGuideFile, std::string(needleGuideUrdf()));
  checkGuideReach(out / kNeedleGuideFile, entry, direction);

  log << "meshing:\n";
  json meshes;
  mesh::SurfaceMesh patch, shell;
  mesh::WallShellReport thinned;
  try {
    patch = mesh::skinPatch(skin.surface, entry, o.wall_radius);
    shell = mesh::wallShell(patch, o.wall_thickness, centre, &thinned);
  } catch (const std::exception& e) {
    throw SceneBuildError(o.skin + ": the abdominal wall: " + e.what());
  }
  if (thinned.thinned_vertices > 0) {
    char at[96];
    std::snprintf(at, sizeof at, "(%.1f, %.1f, %.1f) mm", thinned.thinnest_at[0] * 1e3,
                  thinned.thinnest_at[1] * 1e3, thinned.thinnest_at[2] * 1e3);
    log << "  the wall thins under " << thinned.thinned_vertices << " skin vertices, to "
        << millimetres(thinned.min_thickness) << " at " << at
        << ", where the skin curves more tightly than its " << millimetres(o.wall_thickness)
        << "\n";
  }
  const mesh::TetMesh wall =
      meshVolume("abdominal wall", shell, o.wall_elements, log, meshes["abdominal_wall"]);
  mesh::TetMesh liver_mesh =
      meshVolume("liver", liver.surface, o.liver_elements, log, meshes["liver"]);

  // The liver's fixed nodes.
  const std::vector<FixedBall> balls = vesselEntries(liver.surface, vessels, o);
  if (balls.empty())
    throw SceneBuildError(
        "no vessel reaches the liver's surface (no vessel point within " +
        millimetres(o.entry_distance) +
        " of it): give --vessels with the portal vein or the vena cava, which hold the liver in "
        "place");
  std::size_t fixed_nodes = 0;
  json fixed = json::array();
  for (const Vec3& p : liver_mesh.points) {
    bool in = false;
    for (const FixedBall& b : balls) in |= (p - b.centre).norm() <= b.radius;
    fixed_nodes += in;
  }
  for (const FixedBall& b : balls)
    fixed.push_back({{"centre", jpoint(b.centre)}, {"radius", b.radius}});
  if (fixed_nodes < 3)
    throw SceneBuildError("the vessels' entries into the liver hold " +
                          std::to_string(fixed_nodes) +
                          " of its nodes: too few to hold it (raise --fixed-radius)");
  meshes["liver"]["fixed_nodes"] = fixed_nodes;
  log << "  liver fixed where the vessels reach its surface: " << balls.size() << " balls of "
      << millimetres(o.fixed_radius) << ", " << fixed_nodes << " of " << liver_mesh.points.size()
      << " nodes\n";

  // Warnings: what the user may want to change, reported, nothing changed.
  std::vector<std::string> warnings;
  std::size_t liver_in_wall = 0;
  NearSurface near_wall(shell);  // a point inside the layer is within its thickness of a face
  for (const Vec3& p : liver_mesh.points)
    liver_in_wall += near_wall.within(p, o.wall_thickness) && near_wall.inside(p);
  if (liver_in_wall > 0)
    warnings.push_back(std::to_string(liver_in_wall) +
                       " liver nodes lie inside the abdominal wall's layer (a thinner "
                       "--wall-thickness keeps them apart)");
  if (double(fixed_nodes) > 0.3 * double(liver_mesh.points.size()))
    warnings.push_back(
        "more than 30% of the liver's nodes are fixed (a smaller --fixed-radius "
        "frees them)");
  const double needle_reach = 0.16;  // m: the needle's 17 cm less the 5 mm it starts outside
  if (depth + tumour_radius > needle_reach)
    warnings.push_back("the tumour's far side is " + millimetres(depth + tumour_radius) +
                       " from the skin, beyond the needle's " + millimetres(needle_reach));
  for (const std::string& w : warnings) log << "warning: " << w << "\n";

  // Files.
  std::string error;
  if (!mesh::writeVolumeMsh((out / "abdominal_wall.msh").string(), wall, error) ||
      !mesh::writeVolumeMsh((out / "liver.msh").string(), liver_mesh, error) ||
      !mesh::writeSurfaceMsh((out / "liver_surface.msh").string(), liver_mesh,
                             mesh::boundaryTriangles(liver_mesh), error))
    throw SceneBuildError(error);
  writeSurface(out / "skin.msh", patch);
  writeSurface(out / "tumour.msh", tumour.surface);

  InsertionScene s;
  s.wall_mesh = "abdominal_wall.msh";
  s.liver_mesh = "liver.msh";
  s.tumour_mesh = "tumour.msh";
  s.skin_mesh = "skin.msh";
  s.guide_file = kNeedleGuideFile;
  s.fixed_balls = balls;
  s.fixed_comment = "where the vessels reach the liver's surface (enter it or run along it)";
  std::set<std::string> taken = {"AbdominalWall", "Liver", "Tumour", "Skin", "Needle"};
  json inputs = json::array();
  auto record = [&](const Input& in, const std::string& written) {
    inputs.push_back({{"file", in.file},
                      {"role", in.role},
                      {"triangles_read", in.triangles_read},
                      {"triangles", in.surface.triangles.size()},
                      {"repairs", in.repairs},
                      {"written", written}});
  };
  record(skin, "skin.msh");
  record(liver, "liver_surface.msh (remeshed)");
  for (const Input& v : vessels) {
    const std::string name = nodeName(v.file, "Vessel", taken);
    const std::string file = "vessel_" + fileStem(name) + ".msh";
    writeSurface(out / file, v.surface);
    s.mapped.push_back({name, file});
    record(v, file);
  }
  for (const auto& [list, inputs_of_kind] :
       {std::pair{&s.bones, &bones}, std::pair{&s.organs, &organs}})
    for (const Input& b : *inputs_of_kind) {
      const std::string name = nodeName(b.file, b.role == "bone" ? "Bone" : "Organ", taken);
      const std::string file = b.role + "_" + fileStem(name) + ".msh";
      writeSurface(out / file, b.surface);
      list->push_back({name, file});
      record(b, file);
    }
  if (!o.tumour.empty()) record(tumour, "tumour.msh");
  s.entry = entry;
  s.direction = direction;
  s.max_depth = std::min(needle_reach, depth + tumour_radius + 0.02);
  s.comment =
      "Built by haystack scene build from a user's surfaces (build.json lists them, with the "
      "repairs made and the meshes' figures). The scene of scenes/insertion/needle_wall_liver.scn "
      "on this anatomy: the needle enters the skin at the point nearest the tumour's centre (a "
      "default straight approach, for the planner to improve); the abdominal wall is a layer " +
      millimetres(o.wall_thickness) + " thick under the skin within " + millimetres(o.wall_radius) +
      " of the entry, fixed farther than 10 cm from it; the liver is fixed where the vessels reach "
      "its surface; the tumour and the vessels follow the liver; bones and other organs are "
      "obstacles. The needle is placed by the URDF guide " +
      std::string(kNeedleGuideFile) +
      " (a copy of scenes/needle/needle_guide.urdf); the PlanningProblem at the end says what "
      "the planner needs.";
  writeText(out / "scene.scn", insertionSceneXml(s));

  const json report = {{"units", {{"metres_per_unit", unit}, {"written", "m"}}},
                       {"inputs", inputs},
                       {"wall",
                        {{"thickness", o.wall_thickness},
                         {"radius", o.wall_radius},
                         {"thinned_vertices", thinned.thinned_vertices},
                         {"min_thickness", thinned.min_thickness}}},
                       {"meshes", meshes},
                       {"fixed_regions", fixed},
                       {"tumour",
                        {{"centre", jpoint(centre)},
                         {"volume", mesh::enclosedVolume(tumour.surface)},
                         {"radius", tumour_radius}}},
                       {"needle",
                        {{"entry", jpoint(s.entry)},
                         {"direction", jpoint(s.direction)},
                         {"depth_to_centre", depth},
                         {"max_depth", s.max_depth}}},
                       {"warnings", warnings}};
  writeText(out / "build.json", report.dump(2) + "\n");
  log << "wrote " << (out / "scene.scn").string() << " (tumour " << millimetres(depth)
      << " from the entry)\n";
}

}  // namespace haystack::tools::scene
