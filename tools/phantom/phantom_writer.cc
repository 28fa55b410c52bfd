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
#include "tools/mesh/tet_mesh.h"

namespace haystack::tools::phantom {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string format(const char* pattern, double v) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, v);
  return text;
}
std::string num(double v) { return format("%.9g", v); }
std::string triple(const Point& p) { return num(p[0]) + " " + num(p[1]) + " " + num(p[2]); }
json jpoint(const Point& p) { return json::array({p[0], p[1], p[2]}); }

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
  const mesh::MeshQuality q = mesh::computeQuality(out);
  const std::size_t open = mesh::openEdgeCount(mesh::boundaryTriangles(out));
  log << "  " << name << ": " << out.tets.size() << " tetrahedra (target "
      << request.target_elements << "), " << out.points.size() << " nodes; radius ratio min "
      << format("%.3f", q.min_radius_ratio) << " mean " << format("%.3f", q.mean_radius_ratio)
      << "; dihedral angles " << format("%.2f", q.min_dihedral_deg) << " to "
      << format("%.2f", q.max_dihedral_deg) << " deg; " << q.inverted << " inverted\n";
  if (q.inverted > 0) throw PhantomError(name + ": inverted or flat tetrahedra");
  if (open > 0) throw PhantomError(name + ": the boundary is not closed");
  return {{"tetrahedra", out.tets.size()},
          {"nodes", out.points.size()},
          {"target", request.target_elements},
          {"min_radius_ratio", q.min_radius_ratio},
          {"mean_radius_ratio", q.mean_radius_ratio},
          {"min_dihedral_deg", q.min_dihedral_deg},
          {"max_dihedral_deg", q.max_dihedral_deg},
          {"volume_m3", q.volume}};
}

/// The needle's 21 frames, base first, the tip 5 mm outside the skin, x axes along `d`.
std::string needleFrames(const Tumour& t) {
  const double w = 1 + t.direction[0];  // quaternion turning +x onto d: (1 + x·d, x × d)
  double q[4] = {0, -t.direction[2], t.direction[1], w};
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  std::string out;
  for (int i = 0; i <= 20; ++i) {
    const double back = 0.005 + 0.0085 * (20 - i);
    Point p;
    for (int k = 0; k < 3; ++k) p[k] = t.entry[k] - back * t.direction[k];
    if (i) out += " ";
    out += triple(p) + " " + num(q[0] / n) + " " + num(q[1] / n) + " " + num(q[2] / n) + " " +
           num(q[3] / n);
  }
  return out;
}

std::string scene(const Anatomy& a, const Tumour& t) {
  const std::string patient = "../patient" + std::to_string(a.patient) + "/";
  std::string boxes;
  for (const FixedRegion& r : a.fixed)
    boxes += (boxes.empty() ? "" : "\n                            ") + triple(r.min) + "  " +
             triple(r.max);
  std::string lines;
  for (int i = 0; i < 20; ++i)
    lines += (i ? " " : "") + std::to_string(i) + " " + std::to_string(i + 1);
  const double max_depth = std::min(0.16, t.depth + t.radii[0] + 0.02);
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n"
    << "<!-- DS" << t.dataset << " (made by `haystack phantom --seed " << a.seed << "`): patient "
    << a.patient << ", tumour " << (t.dataset - 1) % 3 + 1 << " of Table 1 (diameter "
    << format("%.0f", t.spec.diameter * 1e3) << " mm, volume "
    << format("%.0f", t.spec.volume * 1e9) << " mm3, "
    << (t.spec.close_to_vessels ? "close to" : "away from") << " vessels, "
    << (t.spec.close_to_skin ? "close to" : "away from") << " the skin; dataset.json has the "
    << "figures). The scene of scenes/insertion/needle_wall_liver.scn on this anatomy: the "
    << "needle enters the skin above the tumour along the skin's normal (a default straight "
    << "approach, for the planner to improve); the wall is fixed farther than 10 cm from the "
    << "entry, the liver where the large vessels enter and at the right triangular ligament; "
    << "the tumour and the vessels follow the liver; the ribs are obstacles. -->\n"
    << "<Node name=\"root\" dt=\"0.01\" gravity=\"0 0 0\">\n"
    << "  <FreeMotionAnimationLoop parallelODESolving=\"true\"/>\n"
    << "  <GenericConstraintSolver name=\"constraintSolver\" maxIterations=\"1000\" "
       "tolerance=\"1e-8\"/>\n"
    << "  <Node name=\"AbdominalWall\">\n"
    << "    <EulerImplicitSolver name=\"odeSolver\" rayleighMass=\"0.1\"/>\n"
    << "    <PCGLinearSolver name=\"linearSolver\" iterations=\"100\" tolerance=\"1e-6\" "
       "update_step=\"1000000\"\n"
    << "                     absoluteTolerance=\"1e-12\" preconditioner=\"@ldl\"/>\n"
    << "    <SparseLDLSolver name=\"ldl\"/>\n"
    << "    <MeshGmshLoader name=\"loader\" filename=\"" << patient << "abdominal_wall.msh\"/>\n"
    << "    <TetrahedronSetTopologyContainer name=\"topology\" src=\"@loader\"/>\n"
    << "    <MechanicalObject name=\"dofs\" template=\"Vec3d\" src=\"@loader\"/>\n"
    << "    <MeshMatrixMass name=\"mass\" massDensity=\"1000\" lumping=\"true\"/>\n"
    << "    <TetrahedronFEMForceField name=\"FEM\" method=\"small\" youngModulus=\"5000\" "
       "poissonRatio=\"0.45\"/>\n"
    << "    <SphereROI name=\"nearEntry\" centers=\"" << triple(t.entry) << "\" radii=\"0.10\"/>\n"
    << "    <ComplementaryROI name=\"farFromEntry\" nbSet=\"1\" setS1=\"@nearEntry.indices\"/>\n"
    << "    <FixedConstraint name=\"fixed\" indices=\"@farFromEntry.indices\"/>\n"
    << "    <LinearSolverConstraintCorrection/>\n"
    << "  </Node>\n"
    << "  <Node name=\"Liver\">\n"
    << "    <EulerImplicitSolver name=\"odeSolver\" rayleighMass=\"0.1\"/>\n"
    << "    <PCGLinearSolver name=\"linearSolver\" iterations=\"200\" tolerance=\"1e-3\" "
       "update_step=\"1000000\"\n"
    << "                     refresh_iterations=\"3\" absoluteTolerance=\"1e-12\" "
       "preconditioner=\"@warp\"/>\n"
    << "    <WarpPreconditioner name=\"warp\" linearSolver=\"@ldl\"/>\n"
    << "    <SparseLDLSolver name=\"ldl\"/>\n"
    << "    <MeshGmshLoader name=\"loader\" filename=\"" << patient << "liver.msh\"/>\n"
    << "    <TetrahedronSetTopologyContainer name=\"topology\" src=\"@loader\"/>\n"
    << "    <MechanicalObject name=\"dofs\" template=\"Vec3d\" src=\"@loader\"/>\n"
    << "    <MeshMatrixMass name=\"mass\" massDensity=\"1000\" lumping=\"true\"/>\n"
    << "    <TetrahedronFEMForceField name=\"FEM\" method=\"large\" youngModulus=\"1000\" "
       "poissonRatio=\"0.45\"/>\n"
    << "    <!-- the hilum (portal vein), along the vena cava, the right lobe's end -->\n"
    << "    <BoxROI name=\"roi\" box=\"" << boxes << "\"/>\n"
    << "    <FixedConstraint name=\"fixed\" indices=\"@roi.indices\"/>\n"
    << "    <LinearSolverConstraintCorrection/>\n"
    << "    <Node name=\"Tumour\">\n"
    << "      <MeshGmshLoader name=\"loader\" filename=\"tumour.msh\"/>\n"
    << "      <MeshTopology name=\"topology\" src=\"@loader\"/>\n"
    << "      <MechanicalObject name=\"surface\" template=\"Vec3d\" src=\"@loader\"/>\n"
    << "      <BarycentricMapping name=\"mapping\" input=\"@../dofs\" output=\"@surface\"/>\n"
    << "    </Node>\n";
  for (const auto& [node, file] : {std::pair{"PortalVein", "portal_vein"},
                                   {"HepaticVeins", "hepatic_veins"},
                                   {"VenaCava", "vena_cava"}})
    s << "    <Node name=\"" << node << "\">\n"
      << "      <MeshGmshLoader name=\"loader\" filename=\"" << patient << file << ".msh\"/>\n"
      << "      <MeshTopology name=\"topology\" src=\"@loader\"/>\n"
      << "      <MechanicalObject name=\"surface\" template=\"Vec3d\" src=\"@loader\"/>\n"
      << "      <BarycentricMapping name=\"mapping\" input=\"@../dofs\" output=\"@surface\"/>\n"
      << "    </Node>\n";
  s << "  </Node>\n"
    << "  <Node name=\"Ribs\">\n"
    << "    <MeshGmshLoader name=\"loader\" filename=\"" << patient << "ribs.msh\"/>\n"
    << "    <MeshTopology name=\"topology\" src=\"@loader\"/>\n"
    << "    <MechanicalObject name=\"surface\" template=\"Vec3d\" src=\"@loader\"/>\n"
    << "  </Node>\n"
    << "  <Node name=\"Needle\">\n"
    << "    <EulerImplicitSolver name=\"odeSolver\" rayleighMass=\"1\"/>\n"
    << "    <SparseLDLSolver name=\"linearSolver\"/>\n"
    << "    <MechanicalObject name=\"frames\" template=\"Rigid3d\" position=\"" << needleFrames(t)
    << "\"/>\n"
    << "    <MeshTopology name=\"lines\" lines=\"" << lines << "\"/>\n"
    << "    <UniformMass name=\"mass\" totalMass=\"0.001389\" vertexMass=\"1 1 2.016e-07 0 0 0 "
       "6.12e-06 0 0 0 6.12e-06\"/>\n"
    << "    <FixedConstraint name=\"base\" indices=\"0\"/>\n"
    << "    <BeamFEMForceField name=\"beams\" radius=\"0.000635\" youngModulus=\"7.5e10\" "
       "poissonRatio=\"0.3\"/>\n"
    << "    <NeedleInsertionController name=\"controller\" speed=\"0.04\" direction=\""
    << triple(t.direction) << "\" maxDepth=\"" << num(max_depth) << "\"\n"
    << "                               target=\"@../Liver/Tumour/surface\"\n"
    << "                               obstacles=\"@../Ribs/surface\" "
       "obstacleMargin=\"0.000635\"/>\n"
    << "    <LinearSolverConstraintCorrection/>\n"
    << "  </Node>\n"
    << "  <NeedleInsertionConstraint name=\"wallInsertion\" needle=\"@Needle/frames\" "
       "tissue=\"@AbdominalWall/dofs\"\n"
    << "      punctureForce=\"0.6\" cuttingForce=\"0.3\" frictionForce=\"0.02\" "
       "pointSpacing=\"0.005\"/>\n"
    << "  <NeedleInsertionConstraint name=\"liverInsertion\" needle=\"@Needle/frames\" "
       "tissue=\"@Liver/dofs\"\n"
    << "      punctureForce=\"0.15\" cuttingForce=\"0.08\" frictionForce=\"0.01\" "
       "pointSpacing=\"0.005\"/>\n"
    << "</Node>\n";
  return s.str();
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
  for (Point& p : liver.points) p = a.liver.toWorld(p);  // a rigid motion: orientation kept
  if (!mesh::writeVolumeMsh((dir / "liver.msh").string(), liver, error) ||
      !mesh::writeSurfaceMsh((dir / "liver_surface.msh").string(), liver,
                             mesh::boundaryTriangles(liver), error))
    throw PhantomError(error);

  json fixed = json::array();
  std::size_t fixed_total = 0;
  std::vector<bool> is_fixed(liver.points.size(), false);
  for (const FixedRegion& r : a.fixed) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < liver.points.size(); ++i) {
      const Point& p = liver.points[i];
      bool inside = true;
      for (int k = 0; k < 3; ++k) inside &= p[k] >= r.min[k] && p[k] <= r.max[k];
      n += inside;
      if (inside && !is_fixed[i]) is_fixed[i] = true, ++fixed_total;
    }
    if (n == 0) throw PhantomError("liver: the fixed region " + r.name + " holds no node");
    fixed.push_back(
        {{"name", r.name}, {"min", jpoint(r.min)}, {"max", jpoint(r.max)}, {"nodes", n}});
  }
  statistics["liver"]["fixed_nodes"] = fixed_total;

  writeSurface(dir / "ribs.msh", mesh::generateRibs(a.ribs));
  json vessels = json::object();
  for (const VesselTree& tree : a.vessels) {
    const mesh::SurfaceMesh s = vesselSurface(tree);
    writeSurface(dir / (tree.name + ".msh"), s);
    vessels[tree.name] = {{"branches", tree.branches.size()}, {"triangles", s.triangles.size()}};
  }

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
    writeText(ds / ("DS" + std::to_string(t.dataset) + ".scn"), scene(a, t));
    double diameter = 0, volume = 0;
    for (const Point& p : surface.points)
      for (const Point& q : surface.points)
        diameter = std::max(diameter, std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]));
    for (const mesh::Tri& tri : surface.triangles) {
      const Point &p = surface.points[tri[0]], &q = surface.points[tri[1]],
                  &r = surface.points[tri[2]];
      volume += (p[0] * (q[1] * r[2] - q[2] * r[1]) - p[1] * (q[0] * r[2] - q[2] * r[0]) +
                 p[2] * (q[0] * r[1] - q[1] * r[0])) /
                6;
    }
    json axes = json::array();
    for (const Point& axis : t.axes) axes.push_back(jpoint(axis));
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
