#include "tools/scene/insertion_scene.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "needle_guide_urdf.h"  // generated: kNeedleGuideUrdfBytes

namespace haystack::tools::scene {

namespace {

std::string triple(const Vec3& p) {
  return sceneNumber(p[0]) + " " + sceneNumber(p[1]) + " " + sceneNumber(p[2]);
}

/// A SphereROI element over `balls`.
std::string sphereRoi(const std::string& name, const std::vector<FixedBall>& balls) {
  const std::string indent = "\n                            ";  // under the first centre
  std::string centres, radii;
  for (const FixedBall& b : balls) {
    centres += (centres.empty() ? "" : indent) + triple(b.centre);
    radii += (radii.empty() ? "" : " ") + sceneNumber(b.radius);
  }
  return "<SphereROI name=\"" + name + "\" centers=\"" + centres + "\"" + indent + "radii=\"" +
         radii + "\"/>";
}

/// The liver's anchors: the nodes held fixed (a ROI named "roi" and a FixedConstraint), and those
/// held by springs (a ROI named "ligaments" and a RestShapeSpringsForceField), in `indent`.
std::string anchors(const InsertionScene& s, const std::string& indent) {
  if (!s.fixed_boxes.empty()) {
    const std::string under = "\n                            ";  // under the first box
    std::string boxes;
    for (const FixedBox& b : s.fixed_boxes)
      boxes += (boxes.empty() ? "" : under) + triple(b.min) + "  " + triple(b.max);
    return indent + "<BoxROI name=\"roi\" box=\"" + boxes + "\"/>\n" + indent +
           "<FixedConstraint name=\"fixed\" indices=\"@roi.indices\"/>\n";
  }
  std::vector<FixedBall> rigid, sprung;
  for (const FixedBall& b : s.fixed_balls) (b.stiffness > 0 ? sprung : rigid).push_back(b);
  std::string out;
  if (!rigid.empty())
    out += indent + sphereRoi("roi", rigid) + "\n" + indent +
           "<FixedConstraint name=\"fixed\" indices=\"@roi.indices\"/>\n";
  if (!sprung.empty()) {
    out += indent + sphereRoi("ligaments", sprung) + "\n" + indent +
           "<RestShapeSpringsForceField name=\"ligamentSprings\" points=\"@ligaments.indices\" "
           "stiffness=\"" +
           sceneNumber(sprung.front().stiffness) + "\"/>\n";
  }
  return out;
}

void check(const InsertionScene& s) {
  if (s.fixed_boxes.empty() == s.fixed_balls.empty())
    throw std::invalid_argument("insertion scene: give the liver's fixed boxes or balls");
  // One stiffness for every spring: one per point would need each ball's node count, known
  // only once the ROI has run.
  double spring_stiffness = 0;  // N/m per node, of the first sprung ball
  for (const FixedBall& b : s.fixed_balls) {
    if (!(b.radius > 0)) throw std::invalid_argument("insertion scene: a fixed ball's radius <= 0");
    if (!(b.stiffness >= 0))
      throw std::invalid_argument("insertion scene: a ball's spring stiffness < 0");
    if (b.stiffness > 0 && spring_stiffness > 0 && b.stiffness != spring_stiffness)
      throw std::invalid_argument(
          "insertion scene: the sprung balls must share one stiffness (N/m per node)");
    if (spring_stiffness == 0) spring_stiffness = b.stiffness;
  }
  const double n = std::hypot(s.direction[0], s.direction[1], s.direction[2]);
  if (!(std::abs(n - 1) < 1e-9))
    throw std::invalid_argument("insertion scene: the direction is not a unit vector");
  if (!(s.max_depth > 0)) throw std::invalid_argument("insertion scene: max_depth <= 0");
  if (s.skin_mesh.empty()) throw std::invalid_argument("insertion scene: no skin mesh");
  if (s.guide_file.empty()) throw std::invalid_argument("insertion scene: no needle guide file");
  for (const std::string* text : {&s.comment, &s.fixed_comment})
    if (text->find("--") != std::string::npos)
      throw std::invalid_argument("insertion scene: \"--\" in an XML comment");
}

/// A Node holding a static triangulated surface, mapped to the liver or not.
void surfaceNode(std::ostream& s, const SceneSurface& surface, const std::string& indent,
                 bool mapped) {
  s << indent << "<Node name=\"" << surface.name << "\">\n"
    << indent << "  <MeshGmshLoader name=\"loader\" filename=\"" << surface.file << "\"/>\n"
    << indent << "  <MeshTopology name=\"topology\" src=\"@loader\"/>\n"
    << indent << "  <MechanicalObject name=\"surface\" template=\"Vec3d\" src=\"@loader\"/>\n";
  if (mapped)
    s << indent
      << "  <BarycentricMapping name=\"mapping\" input=\"@../dofs\" output=\"@surface\"/>\n";
  s << indent << "</Node>\n";
}

}  // namespace

std::string sceneNumber(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

std::string_view needleGuideUrdf() {
  return {reinterpret_cast<const char*>(kNeedleGuideUrdfBytes), sizeof kNeedleGuideUrdfBytes};
}

std::array<GuideSetting, 5> guideSettings(const Vec3& entry, const Vec3& d) {
  // tilt from atan2 rather than acos(-d_z): accurate near the vertical, where most needles are.
  const double across = std::hypot(d[0], d[1]);
  const double tilt = std::atan2(across, -d[2]);
  const double azimuth = across > 0 ? std::atan2(d[1], d[0]) + 0.0 : 0.0;  // + 0.0: no "-0"
  return {{{"entry_x", entry[0]},
           {"entry_y", entry[1]},
           {"entry_z", entry[2]},
           {"azimuth", azimuth},
           {"tilt", tilt}}};
}

std::string insertionSceneXml(const InsertionScene& scene) {
  check(scene);
  std::string joint_names, joint_values;
  const auto settings = guideSettings(scene.entry, scene.direction);
  for (std::size_t i = 0; i < settings.size(); ++i) {
    // The angles with 12 digits: 9 leave up to 5e-9 rad on an azimuth near pi (the axis that
    // far from the direction); the entry point with the scene's 9, as every other length.
    char angle[32];
    std::snprintf(angle, sizeof angle, "%.12g", settings[i].value);
    joint_names += (i ? " " : "") + std::string(settings[i].joint);
    joint_values += (i ? " " : "") + (i < 3 ? sceneNumber(settings[i].value) : angle);
  }
  // Links to the surfaces' states: from the Needle node (the controller) and from the root (the
  // planning problem).
  auto links = [](const std::vector<const std::vector<SceneSurface>*>& lists,
                  const std::string& prefix) {
    std::string out;
    for (const auto* list : lists)
      for (const SceneSurface& o : *list)
        out += (out.empty() ? "@" : " @") + prefix + o.name + "/surface";
    return out;
  };
  const std::string obstacles = links({&scene.bones, &scene.organs}, "../");
  const std::string bones = links({&scene.bones}, "");
  const std::string organs = links({&scene.organs}, "");
  const std::string vessels = links({&scene.mapped}, "Liver/");
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n"
    << "<!-- " << scene.comment << " -->\n"
    << "<Node name=\"root\" dt=\"0.01\" gravity=\"0 0 0\">\n"
    << "  <FreeMotionAnimationLoop parallelODESolving=\"true\"/>\n"
    << "  <GenericConstraintSolver name=\"constraintSolver\" maxIterations=\"1000\" "
       "tolerance=\"1e-8\" refineAfter=\"20\"/>\n"
    << "  <Node name=\"AbdominalWall\">\n"
    << "    <EulerImplicitSolver name=\"odeSolver\" rayleighMass=\"0.1\"/>\n"
    << "    <PCGLinearSolver name=\"linearSolver\" iterations=\"100\" tolerance=\"1e-6\" "
       "update_step=\"1000000\"\n"
    << "                     absoluteTolerance=\"1e-12\" preconditioner=\"@ldl\"/>\n"
    << "    <SparseLDLSolver name=\"ldl\"/>\n"
    << "    <MeshGmshLoader name=\"loader\" filename=\"" << scene.wall_mesh << "\"/>\n"
    << "    <TetrahedronSetTopologyContainer name=\"topology\" src=\"@loader\"/>\n"
    << "    <MechanicalObject name=\"dofs\" template=\"Vec3d\" src=\"@loader\"/>\n"
    << "    <MeshMatrixMass name=\"mass\" massDensity=\"1000\" lumping=\"true\"/>\n"
    << "    <TetrahedronFEMForceField name=\"FEM\" method=\"small\" youngModulus=\"5000\" "
       "poissonRatio=\"0.45\"/>\n"
    << "    <SphereROI name=\"nearEntry\" centers=\"" << triple(scene.entry)
    << "\" radii=\"0.10\"/>\n"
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
    << "    <MeshGmshLoader name=\"loader\" filename=\"" << scene.liver_mesh << "\"/>\n"
    << "    <TetrahedronSetTopologyContainer name=\"topology\" src=\"@loader\"/>\n"
    << "    <MechanicalObject name=\"dofs\" template=\"Vec3d\" src=\"@loader\"/>\n"
    << "    <MeshMatrixMass name=\"mass\" massDensity=\"1000\" lumping=\"true\"/>\n"
    << "    <TetrahedronFEMForceField name=\"FEM\" method=\"large\" youngModulus=\"1000\" "
       "poissonRatio=\"0.49\"/>\n"
    << "    <!-- " << scene.fixed_comment << " -->\n"
    << anchors(scene, "    ") << "    <LinearSolverConstraintCorrection/>\n"
    << "    <Node name=\"Tumour\">\n"
    << "      <MeshGmshLoader name=\"loader\" filename=\"" << scene.tumour_mesh << "\"/>\n"
    << "      <MeshTopology name=\"topology\" src=\"@loader\"/>\n"
    << "      <MechanicalObject name=\"surface\" template=\"Vec3d\" src=\"@loader\"/>\n"
    << "      <BarycentricMapping name=\"mapping\" input=\"@../dofs\" output=\"@surface\"/>\n"
    << "    </Node>\n";
  for (const SceneSurface& m : scene.mapped) surfaceNode(s, m, "    ", true);
  s << "  </Node>\n";
  surfaceNode(s, {"Skin", scene.skin_mesh}, "  ", false);
  for (const SceneSurface& o : scene.bones) surfaceNode(s, o, "  ", false);
  for (const SceneSurface& o : scene.organs) surfaceNode(s, o, "  ", false);
  s << "  <Node name=\"Needle\">\n"
    << "    <EulerImplicitSolver name=\"odeSolver\" rayleighMass=\"1\"/>\n"
    << "    <SparseLDLSolver name=\"linearSolver\"/>\n"
    << "    <!-- the needle and its guide (entry point, m; azimuth and tilt of the direction, "
       "rad),\n"
    << "         its tip 5 mm before the skin; before the frames, which copy its positions -->\n"
    << "    <URDFNeedleGuide name=\"guide\" filename=\"" << scene.guide_file
    << "\" standoff=\"0.005\"\n"
    << "                     jointNames=\"" << joint_names << "\"\n"
    << "                     jointValues=\"" << joint_values << "\"/>\n"
    << "    <MechanicalObject name=\"frames\" template=\"Rigid3d\" position=\"@guide.position\"/>\n"
    << "    <MeshTopology name=\"lines\" lines=\"@guide.edges\"/>\n"
    << "    <UniformMass name=\"mass\" totalMass=\"0.001389\" vertexMass=\"1 1 2.016e-07 0 0 0 "
       "6.12e-06 0 0 0 6.12e-06\"/>\n"
    << "    <FixedConstraint name=\"base\" indices=\"0\"/>\n"
    << "    <BeamFEMForceField name=\"beams\" radius=\"@guide.radius\" youngModulus=\"7.5e10\" "
       "poissonRatio=\"0.3\"/>\n"
    << "    <!-- pushes the base from where the guide put it, along the needle's axis -->\n"
    << "    <NeedleInsertionController name=\"controller\" speed=\"0.04\" maxDepth=\""
    << sceneNumber(scene.max_depth) << "\"\n"
    << "                               target=\"@../Liver/Tumour/surface\"";
  if (!obstacles.empty())
    s << "\n                               obstacles=\"" << obstacles
      << "\" obstacleMargin=\"@guide.radius\"";
  s << "/>\n"
    << "    <LinearSolverConstraintCorrection/>\n"
    << "  </Node>\n"
    << "  <!-- needle forces (scenes/insertion/README.md gives their sources), each spread over "
       "the\n"
    << "       tissue nodes within spreadRadius of its point -->\n"
    << "  <NeedleInsertionConstraint name=\"wallInsertion\" needle=\"@Needle/frames\" "
       "tissue=\"@AbdominalWall/dofs\"\n"
    << "      punctureForce=\"0.6\" cuttingForce=\"0.3\" frictionForce=\"0.02\" "
       "pointSpacing=\"0.005\" spreadRadius=\"0.01\"/>\n"
    << "  <NeedleInsertionConstraint name=\"liverInsertion\" needle=\"@Needle/frames\" "
       "tissue=\"@Liver/dofs\"\n"
    << "      punctureForce=\"0.5\" cuttingForce=\"0.5\" frictionForce=\"0.075\" "
       "pointSpacing=\"0.005\" spreadRadius=\"0.025\"/>\n"
    << "  <!-- what the planner needs (plugins/planning/planning_problem.h): the skin, the target, "
       "the\n"
    << "       obstacles by kind, the needle's guide and controller, the wall's free region -->\n"
    << "  <PlanningProblem name=\"problem\" skin=\"@Skin/surface\" "
       "target=\"@Liver/Tumour/surface\"";
  if (!bones.empty()) s << "\n      bones=\"" << bones << "\"";
  if (!vessels.empty()) s << "\n      vessels=\"" << vessels << "\"";
  if (!organs.empty()) s << "\n      organs=\"" << organs << "\"";
  s << "\n      guide=\"@Needle/guide\" controller=\"@Needle/controller\" "
       "wallRegion=\"@AbdominalWall/nearEntry\"";
  if (!scene.patient_axes.empty()) s << " patientAxes=\"" << scene.patient_axes << "\"";
  s << "/>\n"
    << "</Node>\n";
  return s.str();
}

}  // namespace haystack::tools::scene
