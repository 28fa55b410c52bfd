#include "components/controller/urdf_needle_guide.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <system_error>

#include "components/forcefield/beam_fem_force_field.h"
#include "framework/node.h"
#include "framework/resource_cache.h"
#include "framework/string_distance.h"

namespace haystack::components {

namespace {

std::optional<std::string> atLeastTwoFrames(const Index& n) {
  if (n < 2) return std::string("expected at least 2 frames (a base and a tip)");
  return std::nullopt;
}

std::string joinNames(const std::vector<const GuideJoint*>& joints) {
  std::string out;
  for (const GuideJoint* j : joints) out += (out.empty() ? "" : ", ") + j->name;
  return out;
}

}  // namespace

URDFNeedleGuide::URDFNeedleGuide()
    : filename_(this, "filename", "", "",
                "URDF file of the needle and its guide; a relative name is relative to the scene "
                "file's folder"),
      needle_link_(this, "needleLink", "needle", "",
                   "the URDF link that carries the needle's cylinder (its z: base to tip)"),
      joint_names_(this, "jointNames", {}, "",
                   "movable joints of the chain to the needle's link that are given a value "
                   "(default: all of them, in chain order)"),
      joint_values_(this, "jointValues", {}, "m or rad",
                    "their values, one per name (m for prismatic joints, rad for revolute ones), "
                    "within the joints' limits; a joint not listed is 0"),
      standoff_(this, "standoff", 0.0, "m",
                "the needle is moved back along its axis by this much from where the joints put "
                "it (e.g. so that its tip starts before the skin)",
                check::nonNegativeNumber),
      nb_frames_(this, "nbFrames", 21, "",
                 "number of frames of the needle, evenly spaced from its base to its tip",
                 atLeastTwoFrames),
      needle_(this, "needle", "MechanicalObject<Rigid3d>",
              "the needle's frames, which must take position=\"@<this guide>.position\" (default: "
              "the mechanical state of this node)"),
      position_(this, "position", {}, "m",
                "output: the needle's frames (nbFrames), base first, world frame; their x axis "
                "along the shaft, base to tip"),
      edges_(this, "edges", {}, "",
             "output: the beams, frame index pairs (nbFrames - 1 x 2), for a MeshTopology"),
      radius_(this, "radius", 0.0, "m", "output: the needle's radius, the URDF cylinder's"),
      length_(this, "length", 0.0, "m", "output: the needle's length, the URDF cylinder's"),
      direction_(this, "direction", Vec3::Zero(), "1",
                 "output: the unit insertion direction, base to tip, world frame"),
      tip_(this, "tip", Vec3::Zero(), "m", "output: the needle's tip, world frame") {
  // The file, link and joint values are this guide's; a src="@guide" copy takes only outputs.
  for (BaseData* input :
       {static_cast<BaseData*>(&filename_), static_cast<BaseData*>(&needle_link_),
        static_cast<BaseData*>(&joint_names_), static_cast<BaseData*>(&joint_values_),
        static_cast<BaseData*>(&standoff_), static_cast<BaseData*>(&nb_frames_)})
    input->excludeFromSourceLinks();
}

void URDFNeedleGuide::init() {
  if (!outputs_written_) {
    for (BaseData* output : {static_cast<BaseData*>(&position_), static_cast<BaseData*>(&edges_),
                             static_cast<BaseData*>(&radius_), static_cast<BaseData*>(&length_),
                             static_cast<BaseData*>(&direction_), static_cast<BaseData*>(&tip_)})
      if (output->isSet())
        error(*output,
              "is an output, computed from the URDF: it cannot be given (the radius and "
              "the length are the needle link's cylinder's)");
    if (errorCount() > 0) return;
  }
  model_.reset();
  q_.clear();
  if (!loadModel()) return;
  std::vector<double> q;
  if (!resolveJointValues(q)) return;
  q_ = std::move(q);

  const NeedleGuideModel& model = *model_;
  const Pose cylinder = model_->cylinderPose(q_);
  const Mat3 r = cylinder.linear();
  const Vec3 axis = r.col(2);
  const Vec3 centre = cylinder.translation() - *standoff_ * axis;
  const Vec3 base = centre - 0.5 * model.length * axis;
  const Vec3 tip = centre + 0.5 * model.length * axis;
  // Frames: x along the shaft (the cylinder's z), y the cylinder's y, z its -x.
  Mat3 frame;
  frame.col(0) = r.col(2);
  frame.col(1) = r.col(1);
  frame.col(2) = -r.col(0);
  Quat orientation(frame);
  orientation.normalize();
  if (orientation.w() < 0) orientation.coeffs() *= -1;  // one of the two, always the same

  const Index n = *nb_frames_;
  std::vector<Rigid3> frames(n);
  std::vector<Edge> edges(n - 1);
  for (Index i = 0; i < n; ++i) {
    frames[i].center = i + 1 == n ? tip : base + (double(i) / double(n - 1)) * (tip - base);
    frames[i].orientation = orientation;
    if (i + 1 < n) edges[i] = {i, i + 1};
  }
  position_.setValue(std::move(frames));
  edges_.setValue(std::move(edges));
  radius_.setValue(model.radius);
  length_.setValue(model.length);
  direction_.setValue(axis);
  tip_.setValue(tip);
  outputs_written_ = true;
  checkScene();
}

bool URDFNeedleGuide::loadModel() {
  namespace fs = std::filesystem;
  if (filename_->empty()) {
    error(filename_, "no URDF file given");
    return false;
  }
  if (needle_link_->empty()) {
    error(needle_link_, "no link name given");
    return false;
  }
  const std::string path = findInputFile(filename_, "URDF");
  if (path.empty()) return false;
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  const auto mtime = fs::last_write_time(path, ec).time_since_epoch().count();
  const std::string key = "urdf-needle:" + fs::absolute(path, ec).lexically_normal().string() +
                          ":" + std::to_string(size) + ":" + std::to_string(mtime) + ":" +
                          *needle_link_;
  std::string problem;
  GuideReadStatus status_read = GuideReadStatus::kOk;
  auto make = [&]() -> std::shared_ptr<const NeedleGuideModel> {
    auto model = std::make_shared<NeedleGuideModel>();
    status_read = readNeedleGuideModel(path, *needle_link_, *model, problem);
    if (status_read != GuideReadStatus::kOk) return nullptr;
    return model;
  };
  model_ = node() ? node()->resources().getOrMake<NeedleGuideModel>(key, make) : make();
  if (!model_) {
    if (status_read == GuideReadStatus::kBadNeedleLink)
      error(needle_link_, problem);
    else
      error(filename_, problem);
    return false;
  }
  return true;
}

bool URDFNeedleGuide::resolveJointValues(std::vector<double>& q) {
  const NeedleGuideModel& model = *model_;
  const std::vector<const GuideJoint*> movable = model.movableJoints();
  const auto& names = *joint_names_;
  const auto& values = *joint_values_;
  q.assign(movable.size(), 0.0);
  std::vector<bool> given(movable.size(), false);
  const int errors_before = errorCount();

  if (names.empty()) {
    if (!values.empty() && values.size() != movable.size()) {
      error(joint_values_, "expected " + std::to_string(movable.size()) +
                               " values, one per movable joint of the chain to link '" +
                               model.needle_link + "' (" + joinNames(movable) + "), got " +
                               std::to_string(values.size()));
      return false;
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      q[i] = values[i];
      given[i] = true;
    }
  } else {
    if (values.size() != names.size()) {
      error(joint_values_, "expected " + std::to_string(names.size()) +
                               " values, one per joint in jointNames, got " +
                               std::to_string(values.size()));
      return false;
    }
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::string& name = names[k];
      const auto it = std::find_if(movable.begin(), movable.end(),
                                   [&](const GuideJoint* j) { return j->name == name; });
      if (it == movable.end()) {
        if (const GuideJoint* fixed = model.joint(name)) {
          error(joint_names_, "joint '" + name + "' (" + model.where(fixed->line) +
                                  ") is fixed: it takes no value");
        } else if (std::find(model.joint_names.begin(), model.joint_names.end(), name) !=
                   model.joint_names.end()) {
          error(joint_names_, "joint '" + name + "' of " + model.file + " does not move link '" +
                                  model.needle_link + "' (its chain: " + joinNames(movable) + ")");
        } else {
          std::vector<std::string> candidates;
          for (const GuideJoint* j : movable) candidates.push_back(j->name);
          const std::string close = closestName(name, candidates);
          error(
              joint_names_,
              "no joint \"" + name + "\" in " + model.file +
                  (close.empty() ? " (the movable joints of its chain: " + joinNames(movable) + ")"
                                 : " (did you mean \"" + close + "\"?)"));
        }
        continue;
      }
      const std::size_t i = std::size_t(it - movable.begin());
      if (given[i]) {
        error(joint_names_, "joint '" + name + "' is listed twice");
        continue;
      }
      q[i] = values[k];
      given[i] = true;
    }
  }
  for (std::size_t i = 0; i < movable.size(); ++i) {
    const GuideJoint& j = *movable[i];
    const std::string limits = "[" + guideNumberText(j.lower) + ", " + guideNumberText(j.upper) +
                               "] " + j.unit() + " (" + model.where(j.line) + ")";
    if (given[i] && !std::isfinite(q[i])) {
      error(joint_values_,
            "joint '" + j.name + "': expected a finite value, got " + guideNumberText(q[i]));
    } else if (given[i] && !(j.lower <= q[i] && q[i] <= j.upper)) {
      error(joint_values_, "joint '" + j.name + "' = " + guideNumberText(q[i]) + " " + j.unit() +
                               " is outside its limits " + limits);
    } else if (!given[i] && !(j.lower <= 0 && 0 <= j.upper)) {
      error(joint_names_, "joint '" + j.name + "' is not given a value and its limits " + limits +
                              " exclude 0: list it with a value");
    }
  }
  return errorCount() == errors_before;
}

void URDFNeedleGuide::checkScene() {
  MechanicalState<Rigid3Types>* needle = needle_.get();
  if (!needle && node()) {
    auto* any = node()->get<BaseMechanicalState>();
    if (!any) return;  // the guide alone: it computes the frames, nothing to check
    needle = dynamic_cast<MechanicalState<Rigid3Types>*>(any);
    if (!needle) {
      error(needle_, "the mechanical state " + any->path() + " is " + any->templateName() +
                         ", expected Rigid3d (the needle's frames)");
      return;
    }
  }
  if (!needle) return;
  const std::string self = "@" + (needle->node() == node() ? name() : path()) + ".";
  const BaseData* position = needle->findField("position");
  if (!position || position->parent() != &position_) {
    error(needle_, needle->path() + " does not take its frames from this guide: write position=\"" +
                       self + "position\" on it");
    return;
  }
  // The mechanical object copies the frames at its init: it must come after this guide.
  bool seen_self = false, needle_first = false;
  node()->root().forEachComponent([&](Component& c) {
    if (&c == this) seen_self = true;
    if (&c == dynamic_cast<Component*>(needle) && !seen_self) needle_first = true;
  });
  if (needle_first)
    error("put this URDFNeedleGuide before " + needle->path() +
          " in the scene: the MechanicalObject copies the guide's frames at its own init");
  for (BeamFEMForceField* beam : needle->node()->getAll<BeamFEMForceField>()) {
    const auto* radius = dynamic_cast<const Data<double>*>(beam->findField("radius"));
    if (!radius || radius->parent() == &radius_) continue;
    if (std::abs(**radius - model_->radius) > 1e-12 * model_->radius)
      error("the needle's radius differs: " + guideNumberText(**radius) +
            " m in BeamFEMForceField " + beam->path() + ", " + guideNumberText(model_->radius) +
            " m in the cylinder of link '" + model_->needle_link + "' (" +
            model_->where(model_->cylinder_line) + "); write radius=\"" +
            (beam->node() == node() ? "@" + name() : "@" + path()) +
            ".radius\" on the force field");
  }
}

double URDFNeedleGuide::jointValue(const std::string& name) const {
  if (!model_) return std::numeric_limits<double>::quiet_NaN();
  const auto movable = model_->movableJoints();
  for (std::size_t i = 0; i < movable.size() && i < q_.size(); ++i)
    if (movable[i]->name == name) return q_[i];
  return std::numeric_limits<double>::quiet_NaN();
}

void URDFNeedleGuide::setJointValue(const std::string& name, double value) {
  std::vector<std::string> names = *joint_names_;
  std::vector<double> values = *joint_values_;
  if (names.empty() && model_) {
    // Make the implicit list (every movable joint, chain order) explicit, keeping the values.
    const auto movable = model_->movableJoints();
    values = q_;
    for (const GuideJoint* j : movable) names.push_back(j->name);
  }
  const auto it = std::find(names.begin(), names.end(), name);
  const std::size_t k = std::size_t(it - names.begin());
  if (it != names.end() && k < values.size()) {
    values[k] = value;
  } else {
    names.push_back(name);
    values.push_back(value);
  }
  joint_names_.setValue(std::move(names));
  joint_values_.setValue(std::move(values));
}

}  // namespace haystack::components
