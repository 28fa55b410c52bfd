#include "plugins/planning/planning_problem.h"

#include <cmath>
#include <numeric>
#include <sstream>

#include "framework/base_topology.h"
#include "framework/node.h"

namespace haystack::planning {

namespace {

std::optional<std::string> atLeastOne(const double& v) {
  if (!(v >= 1)) return std::string("expected a number >= 1");
  return std::nullopt;
}

std::optional<std::string> incidence(const double& v) {
  if (!(v > 0 && v < M_PI / 2)) return std::string("expected an angle in (0, pi/2) rad");
  return std::nullopt;
}

std::optional<std::string> threeWeights(const std::vector<double>& w) {
  if (w.size() != 4)
    return std::string("expected 4 weights (vessels, bones, ablation volume, insertion depth)");
  for (double x : w)
    if (!(x >= 0) || !std::isfinite(x)) return std::string("expected non-negative weights");
  if (w[0] + w[1] + w[2] + w[3] <= 0) return std::string("expected at least one positive weight");
  return std::nullopt;
}

/// The patient direction (L, R, P, A, S, I) of each scene axis as a unit vector in LPS; false
/// when `text` is not three of them, one per patient axis, forming a right-handed frame.
bool patientAxesInLps(const std::string& text, Mat3& columns) {
  std::istringstream words(text);
  std::vector<std::string> axes;
  for (std::string w; words >> w;) axes.push_back(w);
  if (axes.size() != 3) return false;
  for (int i = 0; i < 3; ++i) {
    if (axes[i].size() != 1) return false;
    const std::string letters = "LRPASI";
    const std::size_t k = letters.find(axes[i][0]);
    if (k == std::string::npos) return false;
    Vec3 v = Vec3::Zero();
    v[static_cast<int>(k / 2)] = k % 2 == 0 ? 1.0 : -1.0;
    columns.col(i) = v;
  }
  return std::abs(columns.determinant() - 1) < 1e-12;
}

std::optional<std::string> patientAxesText(const std::string& s) {
  Mat3 columns;
  if (!patientAxesInLps(s, columns))
    return std::string(
        "expected the patient directions of the scene's x, y and z, a right-handed frame of "
        "L/R, P/A, S/I (e.g. \"L P S\", \"R A S\", \"L S A\")");
  return std::nullopt;
}

TriangleSurface surfaceOf(const MechanicalState<Vec3Types>& state) {
  TriangleSurface s;
  s.name = state.path();
  s.points = state.points();
  if (const auto* topology = state.node()->get<BaseTopology>()) s.triangles = topology->triangles();
  return s;
}

}  // namespace

PlanningProblem::PlanningProblem()
    : skin_(this, "skin", "MechanicalObject<Vec3d>",
            "the skin's surface (points, with its triangles in its node): where the needle may "
            "enter"),
      target_(this, "target", "MechanicalObject<Vec3d>",
              "the target's closed surface (a tumour mapped on the liver, so that it moves)"),
      bones_(this, "bones", "MechanicalObject<Vec3d>",
             "bone surfaces (ribs, spine) the needle must not cross; f2 keeps the path away"),
      vessels_(this, "vessels", "MechanicalObject<Vec3d>",
               "vessel surfaces the needle must not cross; f1 keeps the path away"),
      organs_(this, "organs", "MechanicalObject<Vec3d>",
              "surfaces of other organs the needle must not cross"),
      guide_(this, "guide", "URDFNeedleGuide",
             "the needle's URDF guide: the planner sets its joints entry_x, entry_y, entry_z, "
             "azimuth and tilt"),
      controller_(this, "controller", "NeedleInsertionController",
                  "the needle's controller: the planner sets its maxDepth"),
      wall_region_(this, "wallRegion", "SphereROI",
                   "the abdominal wall's free region around the entry point (optional): the "
                   "planner moves its centre to the entry point"),
      needle_length_(this, "needleLength", 0.0, "m",
                     "the needle's length (0: the guide's cylinder's)", check::nonNegativeNumber),
      outside_length_(this, "outsideLength", 0.02, "m",
                      "the part of the needle that stays outside the skin (held by the hand or "
                      "the guide): the path from the skin to the tip is at most needleLength - "
                      "outsideLength",
                      check::nonNegativeNumber),
      ablation_margin_(this, "ablationMargin", 0.005, "m",
                       "the safety margin of healthy tissue the ablation must cover around the "
                       "target",
                       check::nonNegativeNumber),
      ablation_aspect_(this, "ablationAspect", 1.5, "1",
                       "the ablation ellipsoid's semi-axis along the needle over its radial "
                       "semi-axis (>= 1)",
                       atLeastOne),
      weights_(this, "weights", {1, 1, 1, 1}, "1",
               "Eq. 1's weights of f1 (vessels), f2 (bones), f3 (ablation volume) and f4 "
               "(insertion depth)",
               threeWeights),
      vessel_distance_(this, "vesselDistance", 0.02, "m",
                       "distance from the vessels at which f1 falls to 0", check::positiveNumber),
      bone_distance_(this, "boneDistance", 0.02, "m",
                     "distance from the bones at which f2 falls to 0", check::positiveNumber),
      max_incidence_(this, "maxIncidence", 1.0471975511965976, "rad",
                     "the largest angle between the needle and the skin's inward normal at the "
                     "entry point",
                     incidence),
      patient_axes_(this, "patientAxes", "L P S", "",
                    "where the scene's x, y and z point in the patient (each of L/R, P/A, "
                    "S/I; right-handed), for exports in patient coordinates (3D Slicer's LPS)",
                    patientAxesText) {}

bool PlanningProblem::checkSurface(const BaseLink& link, MechanicalState<Vec3Types>* state) const {
  const auto* topology = state->node()->get<BaseTopology>();
  if (!topology || topology->triangles().empty()) {
    error(link, state->path() +
                    " has no triangles: a surface needs a MeshTopology (or a triangle "
                    "container) with triangles in its node");
    return false;
  }
  for (const Triangle& t : topology->triangles())
    for (Index v : t)
      if (v >= state->size()) {
        error(link, "the triangles of " + topology->path() + " refer to point " +
                        std::to_string(v) + " of " + std::to_string(state->size()));
        return false;
      }
  return true;
}

void PlanningProblem::bwdInit() {
  for (const BaseLink* link :
       {static_cast<const BaseLink*>(&skin_), static_cast<const BaseLink*>(&target_),
        static_cast<const BaseLink*>(&guide_), static_cast<const BaseLink*>(&controller_)})
    if (!link->target()) error(*link, "is required (a link such as \"@Skin/surface\")");
  if (errorCount() > 0) return;
  checkSurface(skin_, skin_.get());
  checkSurface(target_, target_.get());
  for (const auto* list : {&bones_, &vessels_, &organs_})
    for (MechanicalState<Vec3Types>* state : *list) checkSurface(*list, state);
  // The joints the planner drives, from the guide's chain (whose values may be invalid: the
  // guide reports those itself).
  if (const auto& model = guide_->model())
    for (const char* name :
         {kEntryJoints[0], kEntryJoints[1], kEntryJoints[2], kAzimuthJoint, kTiltJoint}) {
      const components::GuideJoint* joint = model->joint(name);
      if (!joint || joint->type == components::GuideJoint::Type::kFixed)
        error(guide_, guide_->describe() + " has no movable joint '" + name +
                          "' (the planner sets entry_x, entry_y, entry_z, azimuth and tilt)");
    }
  if (*needle_length_ == 0 && !(guide_->length() > 0))
    error(needle_length_, "is 0 and the guide gives no length");
  else if (!(*needle_length_ == 0 || *needle_length_ > *outside_length_))
    error(outside_length_,
          "is not shorter than the needle (" + std::to_string(*needle_length_) + " m)");
  else if (*needle_length_ == 0 && !(guide_->length() > *outside_length_))
    error(outside_length_,
          "is not shorter than the guide's needle (" + std::to_string(guide_->length()) + " m)");
}

Mat3 PlanningProblem::sceneToLps() const {
  Mat3 columns = Mat3::Identity();
  patientAxesInLps(*patient_axes_, columns);
  return columns;
}

PlanningParameters PlanningProblem::parameters() const {
  PlanningParameters p;
  p.needle_radius = guide_ ? guide_->radius() : p.needle_radius;
  const double length = *needle_length_ > 0 ? *needle_length_ : (guide_ ? guide_->length() : 0);
  p.max_depth = length - *outside_length_;
  p.ablation_margin = *ablation_margin_;
  p.ablation_aspect = *ablation_aspect_;
  for (int i = 0; i < 4; ++i) p.weights[i] = (*weights_)[i];
  p.vessel_distance = *vessel_distance_;
  p.bone_distance = *bone_distance_;
  p.max_incidence = *max_incidence_;
  return p;
}

PlanningGeometry PlanningProblem::geometry() const {
  PlanningGeometry g;
  if (skin_) g.skin = surfaceOf(*skin_.get());
  if (target_) g.target = surfaceOf(*target_.get());
  for (auto* s : bones_) g.bones.push_back(surfaceOf(*s));
  for (auto* s : vessels_) g.vessels.push_back(surfaceOf(*s));
  for (auto* s : organs_) g.organs.push_back(surfaceOf(*s));
  return g;
}

}  // namespace haystack::planning
