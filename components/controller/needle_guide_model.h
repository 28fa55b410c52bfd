#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "framework/types.h"

namespace haystack::components {

using Pose = Eigen::Isometry3d;

/// One joint of the chain from a URDF's root link to the needle's link, as URDF describes it:
/// the child link's frame is, in the parent link's frame, origin · motion(q), motion(q) a
/// rotation by q about `axis` (revolute, continuous) or a translation by q along it (prismatic).
struct GuideJoint {
  enum class Type { kFixed, kPrismatic, kRevolute, kContinuous };

  std::string name;
  Type type = Type::kFixed;
  Pose origin = Pose::Identity();  // the joint frame in the parent link's frame (<origin>)
  Vec3 axis = Vec3::UnitX();       // unit, in the joint frame (<axis>, normalised)
  double lower = 0, upper = 0;     // m or rad (<limit>); continuous: -inf, +inf
  int line = 0;                    // of its <joint> element in the file (0: unknown)

  bool movable() const { return type != Type::kFixed; }
  /// "m" (prismatic) or "rad".
  const char* unit() const { return type == Type::kPrismatic ? "m" : "rad"; }
  /// origin · motion(q).
  Pose transform(double q) const;
};

/// What URDFNeedleGuide needs of a URDF file (urdfdom 3): the serial chain from the root link to
/// the needle's link and the needle's cylinder. Read-only once made, shared between scene
/// instances.
struct NeedleGuideModel {
  std::string file;                      // the path it was read from
  std::string root_link;                 // the world (e.g. "patient")
  std::string needle_link;               // the link that carries the cylinder
  std::vector<GuideJoint> chain;         // root to needle link, fixed joints included
  Pose cylinder = Pose::Identity();      // the cylinder's frame in the needle link's frame; the
                                         // cylinder lies along its z, centred at its origin
  double radius = 0;                     // m, > 0
  double length = 0;                     // m, > 0
  int needle_line = 0;                   // of the needle's <link> element
  int cylinder_line = 0;                 // of its <cylinder> element
  std::vector<std::string> joint_names;  // every joint of the file, for messages

  /// The movable joints of the chain, in chain order.
  std::vector<const GuideJoint*> movableJoints() const;
  /// The joint of the chain called `name`, or nullptr.
  const GuideJoint* joint(const std::string& name) const;
  /// Pose of the cylinder's frame in the root link's frame for joint values `q` (one per
  /// movable joint, chain order; m or rad): its z is the needle's axis from base to tip.
  Pose cylinderPose(const std::vector<double>& q) const;
  /// "file:line" (or "file" when the line is unknown).
  std::string where(int line) const;
};

/// What went wrong in readNeedleGuideModel(): the file (missing element, not a URDF, a joint
/// that cannot be driven) or the needle's link (absent, or without a cylinder).
enum class GuideReadStatus { kOk, kBadFile, kBadNeedleLink };

/// Reads `path` (a URDF file) into `out`, the chain ending at the link `needle_link`. On failure
/// sets `error` to a phrase naming the file and, where known, the line:
/// `guide.urdf:12: not a valid URDF: joint limit: no velocity; ...`. Every error urdfdom reports
/// while parsing is a failure, even where urdfdom carries on (it drops a <collision> whose
/// numbers it cannot read). Thread-safe: urdfdom's console output is captured under a lock.
/// A number in the guide's messages (12 significant digits).
std::string guideNumberText(double v);

GuideReadStatus readNeedleGuideModel(const std::string& path, const std::string& needle_link,
                                     NeedleGuideModel& out, std::string& error);

}  // namespace haystack::components
