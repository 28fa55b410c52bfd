#include "tools/phantom/phantom_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/mesh/mesh_generator.h"
#include "tools/mesh/mesh_report.h"
#include "tools/mesh/tet_mesh.h"
#include "tools/scene/insertion_scene.h"

namespace haystack::tools::phantom {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string format(const char* pattern, double v) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, v);
  return text;
}
json jpoint(const Vec3& p) { return json::array({p[0], p[1], p[2]}); }

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw PhantomError("cannot write \"" + path.string() + "\"");
}

void writeSurface(const fs::path& path, const mesh::SurfaceMesh& s) {
  std::string error;
  if (mesh::openEdgeCount(s.triangles) != 0)
    throw PhantomError(path.string() + ": the surface is not closed");
  if (!mesh::writeSurfaceMsh(path.string(), mesh::TetMesh{s.points, {}}, s.triangles, error))
    throw PhantomError(error);
}

/// Meshes one volume, checks it, prints its statistics and returns them as JSON.
json meshVolume(const std::string& name, const mesh::MeshRequest& request, mesh::TetMesh& out,
                std::ostream& log) {
  mesh::GeneratedMesh generated;
  try {
    generated = mesh::generateMesh(request);
  } catch (const mesh::MeshGenerationError& e) {
    throw PhantomError(name + ": " + e.what());
  }
  out = std::move(generated.mesh);
  std::string problem;
  json figures = mesh::describeVolumeMesh(name, out, request.target_elements, log, problem);
  if (!problem.empty()) throw PhantomError(problem);
  return figures;
}

/// The dataset's scene: the insertion scene on this anatomy, the needle along the default
/// straight approach.
std::string datasetScene(const Anatomy& a, const Tumour& t) {
  const std::string patient = "../patient" + std::to_string(a.patient) + "/";
  std::ostringstream comment;
  comment << "DS" << t.dataset << " (made by haystack phantom, seed " << a.seed << "): patient "
          << a.patient << ", tumour " << (t.dataset - 1) % 3 + 1 << " of Table 1 (diameter "
          << format("%.0f", t.spec.diameter * 1e3) << " mm, volume "
          << format("%.0f", t.spec.volume * 1e9) << " mm3, "
          << (t.spec.close_to_vessels ? "close to" : "away from") << " vessels, "
          << (t.spec.close_to_skin ? "close to" : "away from") << " the skin; dataset.json has "
          << "the figures). The scene of scenes/insertion/needle_wall_liver.scn on this anatomy: "
          << "the needle enters the skin above the tumour along the skin's normal (a default "
          << "straight approach, for the planner to improve); the wall is fixed farther than 10 "
          << "cm from the entry, the liver in small balls where the large vessels enter (fixed) "
          << "and at the triangular ligaments (springs); the tumour and the vessels follow the "
          << "liver; the ribs are obstacles. The needle is placed by the URDF guide ../"
          << scene::kNeedleGuideFile
          << " (a copy of scenes/needle/needle_guide.urdf); the PlanningProblem at the end says "
          << "what the planner needs.";
  scene::InsertionScene s;
  s.comment = comment.str();
  s.wall_mesh = patient + "abdominal_wall.msh";
  s.liver_mesh = patient + "liver.msh";
  s.tumour_mesh = "tumour.msh";
  for (const FixedRegion& r : a.fixed) s.fixed_balls.push_back({r.centre, r.radius, r.stiffness});
  s.fixed_comment =
      "anchors: balls held fixed at the hilum (portal vein) and both ends of the vena cava; balls "
      "held by springs at the ends of the lobes (triangular ligaments)";
  s.mapped = {{"PortalVein", patient + "portal_vein.msh"},
              {"HepaticVeins", patient + "hepatic_veins.msh"},
              {"VenaCava", patient + "vena_cava.msh"}};
  s.skin_mesh = patient + "skin.msh";
  s.bones = {{"Ribs", patient + "ribs.msh"}};
  s.guide_file = std::string("../") + scene::kNeedleGuideFile;
  // The phantom's frame (anatomy.h): x to the patient's left (the right lobe at -x), y to the
  // head, z out of the front of the body.
  s.patient_axes = "L S A";
  s.entry = t.entry;
  s.direction = t.direction;
  s.max_depth = std::min(0.16, t.depth + t.radii[0] + 0.02);
  return scene::insertionSceneXml(s);
}

}  // namespace

void writePatient(const Anatomy& a, const PhantomOptions& options, std::ostream& log) {
  const fs::path root(options.out);
  const fs::path dir = root / ("patient" + std::to_string(a.patient));
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw PhantomError("cannot create \"" + dir.string() + "\": " + ec.message());
  log << "patient " << a.patient << " (seed " << a.seed << "): " << dir.string() << "\n";

  json statistics;
  mesh::MeshRequest wall_request;
  wall_request.shape = mesh::Shape::kSlab;
  wall_request.slab = a.wall;
  wall_request.target_elements = options.wall_elements;
  mesh::TetMesh wall;
  statistics["abdominal_wall"] = meshVolume("abdominal wall", wall_request, wall, log);
  std::string error;
  if (!mesh::writeVolumeMsh((dir / "abdominal_wall.msh").string(), wall, error))
    throw PhantomError(error);
  // The skin: the boundary faces on the outer cylinder.
  std::vector<mesh::Tri> skin;
  for (const mesh::Tri& t : mesh::boundaryTriangles(wall)) {
    bool outer = true;
    for (std::size_t v : t) outer &= std::abs(skinDistance(a.wall, wall.points[v])) < 1e-7;
    if (outer) skin.push_back(t);
  }
  if (!mesh::writeSurfaceMsh((dir / "skin.msh").string(), wall, skin, error))
    throw PhantomError(error);
  statistics["skin"] = {{"triangles", skin.size()}};

  mesh::MeshRequest liver_request;
  liver_request.shape = mesh::Shape::kOrgan;
  liver_request.organ = a.liver.shape;
  liver_request.target_elements = options.liver_elements;
  mesh::TetMesh liver;
  statistics["liver"] = meshVolume("liver", liver_request, liver, log);
  for (Vec3& p : liver.points) p = a.liver.toWorld(p);  // a rigid motion: orientation kept
  if (!mesh::writeVolumeMsh((dir / "liver.msh").string(), liver, error) ||
      !mesh::writeSurfaceMsh((dir / "liver_surface.msh").string(), liver,
                             mesh::boundaryTriangles(liver), error))
    throw PhantomError(error);

  json fixed = json::array();
  std::size_t fixed_total = 0, sprung_total = 0;
  std::vector<bool> is_fixed(liver.points.size(), false);
  for (const FixedRegion& r : a.fixed) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < liver.points.size(); ++i) {
      const Vec3& p = liver.points[i];
      const bool inside =
          std::hypot(p[0] - r.centre[0], p[1] - r.centre[1], p[2] - r.centre[2]) <= r.radius;
      n += inside;
      if (inside && !is_fixed[i])
        is_fixed[i] = true, ++(r.stiffness > 0 ? sprung_total : fixed_total);
    }
    if (n == 0) throw PhantomError("liver: the fixed region " + r.name + " holds no node");
    fixed.push_back({{"name", r.name},
                     {"centre", jpoint(r.centre)},
                     {"radius", r.radius},
                     {"spring_stiffness_per_node", r.stiffness},
                     {"nodes", n}});
  }
  statistics["liver"]["fixed_nodes"] = fixed_total;
  statistics["liver"]["sprung_nodes"] = sprung_total;

  writeSurface(dir / "ribs.msh", mesh::generateRibs(a.ribs));
  json vessels = json::object();
  for (const VesselTree& tree : a.vessels) {
    const mesh::SurfaceMesh s = vesselSurface(tree);
    writeSurface(dir / (tree.name + ".msh"), s);
    vessels[tree.name] = {{"branches", tree.branches.size()}, {"triangles", s.triangles.size()}};
  }

  // The needle guide the scenes name (../needle_guide.urdf): one copy for all the datasets.
  writeText(root / scene::kNeedleGuideFile, std::string(scene::needleGuideUrdf()));

  json patient = {{"patient", a.patient},
                  {"seed", a.seed},
                  {"units", "m"},
                  {"wall",
                   {{"outer_radius", a.wall.outer_radius},
                    {"thickness", a.wall.thickness},
                    {"length", a.wall.length},
                    {"outer_arc", a.wall.outer_arc}}},
                  {"liver",
                   {{"semi_axes", jpoint(a.liver.shape.semi_axes)},
                    {"taper", a.liver.shape.taper},
                    {"narrowing", a.liver.shape.narrowing},
                    {"lift", a.liver.shape.lift},
                    {"yaw_rad", a.liver.yaw},
                    {"offset", jpoint(a.liver.offset)}}},
                  {"ribs",
                   {{"count", a.ribs.count},
                    {"radius", a.ribs.radius},
                    {"spacing", a.ribs.spacing},
                    {"first_y", a.ribs.first_y},
                    {"droop", a.ribs.droop}}},
                  {"vessels", vessels},
                  {"fixed_regions", fixed},
                  {"meshes", statistics}};
  writeText(dir / "patient.json", patient.dump(2) + "\n");

  for (const Tumour& t : a.tumours) {
    const fs::path ds = root / ("DS" + std::to_string(t.dataset));
    fs::create_directories(ds, ec);
    if (ec) throw PhantomError("cannot create \"" + ds.string() + "\": " + ec.message());
    const mesh::SurfaceMesh surface = tumourSurface(t);
    writeSurface(ds / "tumour.msh", surface);
    writeText(ds / ("DS" + std::to_string(t.dataset) + ".scn"), datasetScene(a, t));
    double diameter = 0;
    for (const Vec3& p : surface.points)
      for (const Vec3& q : surface.points)
        diameter = std::max(diameter, std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]));
    const double volume = mesh::enclosedVolume(surface);
    json axes = json::array();
    for (const Vec3& axis : t.axes) axes.push_back(jpoint(axis));
    const json dataset = {{"dataset", "DS" + std::to_string(t.dataset)},
                          {"patient", a.patient},
                          {"seed", a.seed},
                          {"units", "m"},
                          {"table1",
                           {{"diameter", t.spec.diameter},
                            {"volume", t.spec.volume},
                            {"close_to_vessels", t.spec.close_to_vessels},
                            {"close_to_skin", t.spec.close_to_skin}}},
                          {"tumour",
                           {{"centre", jpoint(t.centre)},
                            {"axes", axes},
                            {"radii", jpoint(t.radii)},
                            {"diameter", diameter},
                            {"volume", volume},
                            {"vessel_distance", t.vessel_distance},
                            {"nearest_vessel", t.nearest_vessel},
                            {"skin_distance", t.skin_distance}}},
                          {"needle",
                           {{"entry", jpoint(t.entry)},
                            {"direction", jpoint(t.direction)},
                            {"depth_to_centre", t.depth},
                            {"rib_clearance", t.rib_clearance}}},
                          {"meshes", statistics}};
    writeText(ds / "dataset.json", dataset.dump(2) + "\n");
    log << "  DS" << t.dataset << ": tumour " << format("%.1f", diameter * 1e3) << " mm, "
        << format("%.0f", volume * 1e9) << " mm3, " << format("%.1f", t.vessel_distance * 1e3)
        << " mm from the " << t.nearest_vessel << ", " << format("%.1f", t.skin_distance * 1e3)
        << " mm under the skin, " << format("%.1f", t.depth * 1e3) << " mm deep\n";
  }
}

}  // namespace haystack::tools::phantom
