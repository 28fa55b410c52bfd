#pragma once

#include <memory>
#include <string>
#include <vector>

#include "components/controller/needle_guide_model.h"
#include "framework/base_mechanical_state.h"
#include "framework/component.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// Places a needle from a URDF description of the needle and its insertion guide (a robot, a
/// stereotactic frame): the needle's radius and length come from the cylinder of the URDF link
/// `needleLink`, and the insertion settings (docs/architecture.md §5: the point on the skin, the
/// direction as two angles, the depth) are the values of the chain's joints. A planner sets joint
/// values from code (setJointValue()), calls Scene::reinit(), and the needle follows.
/// scenes/needle/needle_guide.urdf is such a guide (its joints: entry_x, entry_y, entry_z,
/// azimuth, tilt, depth; all zero: the needle along the patient's -z with its tip at the origin).
///
/// It works as a SOFA engine: from the joint values, by forward kinematics over the URDF
/// joints' origins, axes and types (world = the URDF's root link = the scene's frame), it
/// computes the needle's `nbFrames` frames (output `position`, world frame, metres): evenly
/// spaced from the base (frame 0) to the tip (the last), all turned alike with their x axis
/// along the shaft, base to tip (the scene's needle convention: the frames' y is the cylinder's
/// y, their z its -x). The needle's MechanicalObject takes them as its initial and rest
/// positions:
///   <URDFNeedleGuide name="guide" filename="needle_guide.urdf" jointNames="entry_x tilt"
///                    jointValues="0.03 0.2" standoff="0.005"/>
///   <MechanicalObject template="Rigid3d" position="@guide.position"/>
///   <MeshTopology lines="@guide.edges"/>
///   <BeamFEMForceField radius="@guide.radius" .../>
///   <NeedleInsertionController .../>
/// Order: the guide comes before the MechanicalObject (which copies `position` at its own init
/// and reinit, as it does a loader's); the NeedleInsertionController, after them, then takes its
/// start (the base frame) and its direction (base to next frame) from the placed needle at its
/// init, so after an edit and Scene::reinit() it pushes from the new start along the new axis
/// (or give it direction="@guide.direction"; a direction written as numbers stays as written).
///
/// The needle's axis is the cylinder's z axis (URDF cylinders lie along their z), pointing from
/// the base to the tip: base = c − (L/2) z, tip = c + (L/2) z, c the cylinder's centre, both
/// then moved back along the axis by `standoff` (so the tip starts that far before the point the
/// joints put it at, e.g. before the skin).
///
/// Joint values: `jointNames` lists movable joints of the chain from the root link to
/// `needleLink`, `jointValues` their values (m for prismatic, rad for revolute and continuous),
/// one each; a joint not listed is 0. Without `jointNames`, `jointValues` gives every movable
/// joint in chain order (or none: all 0). Values must lie within the joints' <limit>s.
///
/// Checks against the scene: the needle's MechanicalObject (`needle`, default: the Rigid3d one
/// in this node) must take its positions from this guide, and a BeamFEMForceField in its node
/// must have the cylinder's radius (link it, radius="@guide.radius", or write the same number):
/// a different radius is an error naming both, never silently replaced.
///
/// Errors name the URDF file and line: a missing file, a file urdfdom cannot read ("not a valid
/// URDF: ..." with urdfdom's own messages, captured rather than printed), no link `needleLink`
/// or no cylinder on it, a floating, planar or mimic joint on the chain, an unknown or fixed
/// joint in jointNames, a wrong count of values, a value outside a joint's limits.
/// The parsed chain is shared between scene instances (ResourceCache, keyed by the file's path,
/// size, time and the link's name).
class URDFNeedleGuide : public Component {
 public:
  URDFNeedleGuide();
  void init() override;

  /// The chain and the cylinder as read; null until an init() succeeded.
  const std::shared_ptr<const NeedleGuideModel>& model() const { return model_; }
  /// m: the cylinder's radius and length (0 until init()).
  double radius() const { return *radius_; }
  double length() const { return *length_; }
  /// The frames of the needle, base first (nbFrames), world frame, m.
  const Data<std::vector<Rigid3>>& position() const { return position_; }
  /// Unit insertion direction (base to tip), world frame.
  const Vec3& direction() const { return *direction_; }
  /// m, world frame: the tip (the last frame) and the base (the first).
  const Vec3& tip() const { return *tip_; }
  Vec3 base() const { return position_->empty() ? Vec3::Zero() : position_->front().center; }

  /// The value of a movable joint of the chain as last applied (m or rad); NaN for a name the
  /// chain does not have.
  double jointValue(const std::string& name) const;
  /// Sets one joint's value from code (a planner), in m or rad; Scene::reinit() applies it and
  /// reports an unknown joint or a value outside the limits as an error.
  void setJointValue(const std::string& name, double value);

 private:
  /// Reads (or takes from the cache) the URDF; false after reporting an error.
  bool loadModel();
  /// The value of every movable joint (chain order) from jointNames/jointValues; false after
  /// reporting an error.
  bool resolveJointValues(std::vector<double>& q);
  /// The needle's MechanicalObject must read this guide's frames, after it; its beams must have
  /// the URDF's radius.
  void checkScene();

  Data<std::string> filename_;
  Data<std::string> needle_link_;
  Data<std::vector<std::string>> joint_names_;
  Data<std::vector<double>> joint_values_;
  Data<double> standoff_;
  Data<Index> nb_frames_;
  Link<MechanicalState<Rigid3Types>> needle_;

  Data<std::vector<Rigid3>> position_;
  Data<std::vector<Edge>> edges_;
  Data<double> radius_;
  Data<double> length_;
  Data<Vec3> direction_;
  Data<Vec3> tip_;

  std::shared_ptr<const NeedleGuideModel> model_;
  std::vector<double> q_;         // the joint values applied, one per movable joint, chain order
  bool outputs_written_ = false;  // until then, an output that is set was given in the scene
};

}  // namespace haystack::components
