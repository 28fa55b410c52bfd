#pragma once

#include <string>
#include <vector>

#include "components/controller/needle_insertion_controller.h"
#include "components/controller/urdf_needle_guide.h"
#include "components/engine/sphere_roi.h"
#include "framework/base_mechanical_state.h"
#include "framework/component.h"
#include "framework/data.h"
#include "framework/link.h"
#include "plugins/planning/planning_types.h"

namespace haystack::planning {

/// What a needle-insertion scene asks of the planner (docs/planning.md), written in the scene so
/// that no code names a scene's paths:
///
///   <PlanningProblem name="problem" skin="@Skin/surface" target="@Liver/Tumour/surface"
///       bones="@Ribs/surface" vessels="@Liver/PortalVein/surface @Liver/VenaCava/surface"
///       guide="@Needle/guide" controller="@Needle/controller"
///       wallRegion="@AbdominalWall/nearEntry" ablationMargin="0.005" weights="1 1 1 1"/>
///
/// Each surface is a Vec3d mechanical object whose node holds its triangles (a MeshTopology):
/// the skin (entry points; may be open), the target (closed; usually mapped on the liver, so that
/// it moves), and the obstacles by kind, which the needle must never cross: bones (f2 keeps the
/// path away from them), vessels (f1) and other organs. The needle is placed by its URDF guide
/// (whose joints entry_x, entry_y, entry_z, azimuth and tilt the planner sets) and pushed by its
/// controller (whose maxDepth the planner sets). `wallRegion`, a SphereROI, is the part of the
/// abdominal wall left free around the entry point: the planner moves its centre to each
/// candidate's entry point (the paper fixes the wall about 10 cm from the entry).
///
/// All lengths in m, angles in rad.
class PlanningProblem : public Component {
 public:
  PlanningProblem();
  void bwdInit() override;

  /// The clinical parameters (valid after init).
  PlanningParameters parameters() const;
  /// The surfaces as they are now: at init the static anatomy G_S; after an insertion has been
  /// simulated, the deformed one G_D (the skin and the bones as they are, static).
  PlanningGeometry geometry() const;

  components::URDFNeedleGuide& guide() const { return *guide_.get(); }
  components::NeedleInsertionController& controller() const { return *controller_.get(); }
  /// The wall's free region that follows the entry point; nullptr when the scene has none.
  components::SphereROI* wallRegion() const { return wall_region_.get(); }
  /// How the scene's axes point in the patient (`patientAxes`, e.g. "L P S": x towards the
  /// patient's left, y posterior, z superior), for exports in the patient's coordinates.
  const std::string& patientAxes() const { return *patient_axes_; }
  /// The rotation from the scene's frame to the patient's LPS frame (3D Slicer's files).
  Mat3 sceneToLps() const;

  /// The movable joints of the guide the planner drives, by name.
  static constexpr const char* kEntryJoints[3] = {"entry_x", "entry_y", "entry_z"};
  static constexpr const char* kAzimuthJoint = "azimuth";
  static constexpr const char* kTiltJoint = "tilt";

 private:
  /// The surface of `state`, from the topology of its node; false after reporting when it has
  /// no triangles.
  bool checkSurface(const BaseLink& link, MechanicalState<Vec3Types>* state) const;

  Link<MechanicalState<Vec3Types>> skin_;
  Link<MechanicalState<Vec3Types>> target_;
  MultiLink<MechanicalState<Vec3Types>> bones_;
  MultiLink<MechanicalState<Vec3Types>> vessels_;
  MultiLink<MechanicalState<Vec3Types>> organs_;
  Link<components::URDFNeedleGuide> guide_;
  Link<components::NeedleInsertionController> controller_;
  Link<components::SphereROI> wall_region_;
  Data<double> needle_length_;
  Data<double> outside_length_;
  Data<double> ablation_margin_;
  Data<double> ablation_aspect_;
  Data<std::vector<double>> weights_;
  Data<double> vessel_distance_;
  Data<double> bone_distance_;
  Data<double> max_incidence_;
  Data<std::string> patient_axes_;
};

}  // namespace haystack::planning
