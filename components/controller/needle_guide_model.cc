#include "components/controller/needle_guide_model.h"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "framework/string_distance.h"

namespace haystack::components {

namespace {

/// urdfdom's messages during one parse (it prints them through console_bridge otherwise).
class CapturedConsole : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*file*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }
  std::vector<std::string> errors;
};

/// console_bridge's handler is global: one parse at a time.
std::mutex& parseMutex() {
  static std::mutex mutex;
  return mutex;
}

/// The lines of the elements messages refer to, from a first pass with tinyxml2 (urdfdom's
/// tinyxml does not keep them).
struct ElementLines {
  std::map<std::string, int> joints, links, cylinders;  // cylinder: by link name
};

ElementLines findLines(const tinyxml2::XMLElement& robot) {
  ElementLines lines;
  for (const auto* e = robot.FirstChildElement("joint"); e; e = e->NextSiblingElement("joint"))
    if (const char* name = e->Attribute("name")) lines.joints.emplace(name, e->GetLineNum());
  for (const auto* e = robot.FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
    const char* name = e->Attribute("name");
    if (!name) continue;
    lines.links.emplace(name, e->GetLineNum());
    // The cylinder the reader takes: the first <collision>'s, else the first <visual>'s.
    for (const char* kind : {"collision", "visual"}) {
      for (const auto* g = e->FirstChildElement(kind); g; g = g->NextSiblingElement(kind)) {
        const auto* geometry = g->FirstChildElement("geometry");
        const auto* cylinder = geometry ? geometry->FirstChildElement("cylinder") : nullptr;
        if (cylinder) {
          lines.cylinders.emplace(name, cylinder->GetLineNum());
          break;
        }
      }
      if (lines.cylinders.count(name)) break;
    }
  }
  return lines;
}

/// A joint that closes a loop of links (parent to child) and the link that is its own ancestor.
struct LoopJoint {
  const tinyxml2::XMLElement* joint = nullptr;
  std::string link;
};

/// The first loop of links the joints make, over every <joint>. urdfdom takes such a file, or
/// gives up on it half-way, with links that own each other: a walk up the chain that never ends,
/// a model never freed.
LoopJoint findLoop(const tinyxml2::XMLElement& robot) {
  std::map<std::string, std::vector<std::pair<std::string, const tinyxml2::XMLElement*>>> children;
  for (const auto* e = robot.FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    const auto* parent = e->FirstChildElement("parent");
    const auto* child = e->FirstChildElement("child");
    const char* parent_link = parent ? parent->Attribute("link") : nullptr;
    const char* child_link = child ? child->Attribute("link") : nullptr;
    if (parent_link && child_link) children[parent_link].emplace_back(child_link, e);
  }
  enum class State { kNew, kOpen, kDone };
  std::map<std::string, State> state;
  for (const auto& root : children) {
    if (state[root.first] != State::kNew) continue;
    // Depth first, with a stack of (link, its next child) rather than recursion.
    std::vector<std::pair<std::string, std::size_t>> stack{{root.first, 0}};
    state[root.first] = State::kOpen;
    while (!stack.empty()) {
      const std::string link = stack.back().first;
      const auto edges = children.find(link);
      if (edges == children.end() || stack.back().second == edges->second.size()) {
        state[link] = State::kDone;
        stack.pop_back();
        continue;
      }
      const auto& [child, joint] = edges->second[stack.back().second++];
      State& child_state = state[child];
      if (child_state == State::kOpen) return {joint, child};
      if (child_state == State::kNew) {
        child_state = State::kOpen;
        stack.emplace_back(child, 0);
      }
    }
  }
  return {};
}

/// The line of the first joint or link a urdfdom message names (`... for joint [depth]`).
int lineOfMessage(const std::string& message, const ElementLines& lines) {
  for (std::size_t open = message.find('['); open != std::string::npos;
       open = message.find('[', open + 1)) {
    const std::size_t close = message.find(']', open);
    if (close == std::string::npos) break;
    const std::string name = message.substr(open + 1, close - open - 1);
    std::string before = message.substr(0, open);
    for (char& c : before) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const bool about_link =
        before.size() >= 5 && before.compare(before.size() - 5, 5, "link ") == 0;
    const auto& map = about_link ? lines.links : lines.joints;
    if (auto it = map.find(name); it != map.end()) return it->second;
  }
  return 0;
}

std::string tinyxmlDetail(const tinyxml2::XMLDocument& document) {
  // ErrorStr() is "Error=NAME ErrorID=N (0xN) Line number=L: detail"; keep the name and detail.
  const std::string full = document.ErrorStr() ? document.ErrorStr() : "";
  std::string what = document.ErrorName();
  const std::size_t colon = full.find(": ");
  if (colon != std::string::npos && colon + 2 < full.size())
    what += " (" + full.substr(colon + 2) + ")";
  return what;
}

Pose toPose(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Pose pose = Pose::Identity();
  pose.linear() = Quat(w, x, y, z).normalized().toRotationMatrix();
  pose.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  return pose;
}

const char* jointTypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
  }
  return "of unknown type";
}

}  // namespace

Pose GuideJoint::transform(double q) const {
  switch (type) {
    case Type::kFixed:
      return origin;
    case Type::kPrismatic:
      return origin * Eigen::Translation3d(q * axis);
    case Type::kRevolute:
    case Type::kContinuous:
      return origin * Eigen::AngleAxisd(q, axis);
  }
  return origin;
}

std::vector<const GuideJoint*> NeedleGuideModel::movableJoints() const {
  std::vector<const GuideJoint*> out;
  for (const auto& j : chain)
    if (j.movable()) out.push_back(&j);
  return out;
}

const GuideJoint* NeedleGuideModel::joint(const std::string& name) const {
  for (const auto& j : chain)
    if (j.name == name) return &j;
  return nullptr;
}

Pose NeedleGuideModel::cylinderPose(const std::vector<double>& q) const {
  Pose pose = Pose::Identity();
  std::size_t k = 0;
  for (const auto& j : chain) pose = pose * j.transform(j.movable() ? q.at(k++) : 0.0);
  return pose * cylinder;
}

std::string NeedleGuideModel::where(int line) const {
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

GuideReadStatus readNeedleGuideModel(const std::string& path, const std::string& needle_link,
                                     NeedleGuideModel& out, std::string& error) {
  out = NeedleGuideModel{};
  out.file = path;
  out.needle_link = needle_link;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "cannot read " + path;
    return GuideReadStatus::kBadFile;
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();

  // tinyxml2 first: XML errors and the lines of the elements, which urdfdom does not give.
  tinyxml2::XMLDocument document;
  if (document.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS) {
    error = out.where(document.ErrorLineNum()) +
            ": not a valid URDF: malformed XML: " + tinyxmlDetail(document);
    return GuideReadStatus::kBadFile;
  }
  const tinyxml2::XMLElement* robot = document.RootElement();
  if (!robot || std::string(robot->Name()) != "robot") {
    error = out.where(robot ? robot->GetLineNum() : 1) +
            ": not a valid URDF: the root element is " +
            (robot ? "<" + std::string(robot->Name()) + ">" : std::string("missing")) +
            ", expected <robot>";
    return GuideReadStatus::kBadFile;
  }
  const ElementLines lines = findLines(*robot);
  if (const LoopJoint loop = findLoop(*robot); loop.joint) {
    const char* name = loop.joint->Attribute("name");
    error = out.where(loop.joint->GetLineNum()) + ": not a valid URDF: joint '" +
            (name ? name : "") + "' closes a loop: link '" + loop.link +
            "' is its own ancestor (the links must form a tree)";
    return GuideReadStatus::kBadFile;
  }

  urdf::ModelInterfaceSharedPtr model;
  // urdfdom's links own their children: a loop that findLoop did not see (urdfdom's TinyXML reads
  // "a&b" as "ab", tinyxml2 keeps it) would keep the model alive; the links let go of each other
  // once it is read.
  struct ReleaseLinks {
    urdf::ModelInterfaceSharedPtr& model;
    ~ReleaseLinks() {
      if (!model) return;
      for (auto& entry : model->links_)
        if (entry.second) entry.second->child_links.clear();
    }
  } release_links{model};
  CapturedConsole console;
  {
    std::lock_guard<std::mutex> lock(parseMutex());
    console_bridge::useOutputHandler(&console);
    model = urdf::parseURDF(text);
    console_bridge::restorePreviousOutputHandler();
  }
  if (!model || !console.errors.empty()) {
    int line = 0;
    std::string messages;
    for (const auto& message : console.errors) {
      if (!line) line = lineOfMessage(message, lines);
      if (!messages.empty()) messages += "; ";
      messages += message;
    }
    if (messages.empty()) messages = "urdfdom rejected it";
    error = out.where(line) + ": not a valid URDF: " + messages;
    return GuideReadStatus::kBadFile;
  }
  for (const auto& [name, joint] : model->joints_) out.joint_names.push_back(name);

  urdf::LinkConstSharedPtr link = model->getLink(needle_link);
  if (!link) {
    std::vector<std::string> names;
    for (const auto& [name, l] : model->links_) names.push_back(name);
    const std::string close = closestName(needle_link, names);
    std::string all;
    for (const auto& name : names) all += (all.empty() ? "" : ", ") + name;
    error = path + ": no link \"" + needle_link + "\"" +
            (close.empty() ? " (its links: " + all + ")" : " (did you mean \"" + close + "\"?)");
    return GuideReadStatus::kBadNeedleLink;
  }
  out.needle_line = lines.links.count(needle_link) ? lines.links.at(needle_link) : 0;

  // The needle's cylinder: the first collision cylinder, else the first visual one.
  bool found = false;
  auto take = [&](const urdf::GeometrySharedPtr& geometry, const urdf::Pose& origin) {
    if (found || !geometry || geometry->type != urdf::Geometry::CYLINDER) return;
    const auto& cylinder = static_cast<const urdf::Cylinder&>(*geometry);
    out.radius = cylinder.radius;
    out.length = cylinder.length;
    out.cylinder = toPose(origin);
    found = true;
  };
  for (const auto& c : link->collision_array)
    if (c) take(c->geometry, c->origin);
  for (const auto& v : link->visual_array)
    if (v) take(v->geometry, v->origin);
  if (!found) {
    error = out.where(out.needle_line) + ": link '" + needle_link +
            "' has no cylinder geometry (expected <collision> or <visual> holding <geometry> "
            "<cylinder radius=\"...\" length=\"...\"/>)";
    return GuideReadStatus::kBadNeedleLink;
  }
  out.cylinder_line = lines.cylinders.count(needle_link) ? lines.cylinders.at(needle_link) : 0;
  if (!(out.radius > 0 && std::isfinite(out.radius) && out.length > 0 &&
        std::isfinite(out.length))) {
    error = out.where(out.cylinder_line) + ": the cylinder of link '" + needle_link +
            "' has radius " + guideNumberText(out.radius) + " m and length " +
            guideNumberText(out.length) + " m: both must be positive";
    return GuideReadStatus::kBadNeedleLink;
  }

  // The chain, from the needle's link up to the root, then turned round; each link met once
  // (findLoop refused the loops tinyxml2 sees, ReleaseLinks is for the others).
  std::set<std::string> met;
  for (urdf::LinkConstSharedPtr l = link; l && l->parent_joint; l = l->getParent()) {
    const urdf::Joint& j = *l->parent_joint;
    if (!met.insert(l->name).second) {
      error = out.where(lines.joints.count(j.name) ? lines.joints.at(j.name) : 0) +
              ": not a valid URDF: joint '" + j.name + "' closes a loop: link '" + l->name +
              "' is its own ancestor (the links must form a tree)";
      return GuideReadStatus::kBadFile;
    }
    GuideJoint joint;
    joint.name = j.name;
    joint.line = lines.joints.count(j.name) ? lines.joints.at(j.name) : 0;
    joint.origin = toPose(j.parent_to_joint_origin_transform);
    const std::string at = out.where(joint.line) + ": joint '" + j.name + "'";
    switch (j.type) {
      case urdf::Joint::FIXED:
        joint.type = GuideJoint::Type::kFixed;
        break;
      case urdf::Joint::PRISMATIC:
        joint.type = GuideJoint::Type::kPrismatic;
        break;
      case urdf::Joint::REVOLUTE:
        joint.type = GuideJoint::Type::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        joint.type = GuideJoint::Type::kContinuous;
        break;
      default:
        error = at + " is " + jointTypeName(j.type) + ": the needle's chain may hold fixed, " +
                "prismatic, revolute and continuous joints only";
        return GuideReadStatus::kBadFile;
    }
    if (j.mimic) {
      error = at + " mimics joint '" + j.mimic->joint_name + "': mimic joints are not supported";
      return GuideReadStatus::kBadFile;
    }
    if (joint.movable()) {
      const Vec3 axis(j.axis.x, j.axis.y, j.axis.z);
      if (!(axis.norm() > 0) || !axis.allFinite()) {
        error = at + " has a zero axis";
        return GuideReadStatus::kBadFile;
      }
      joint.axis = axis.normalized();
    }
    if (joint.type == GuideJoint::Type::kContinuous) {
      joint.lower = -std::numeric_limits<double>::infinity();
      joint.upper = std::numeric_limits<double>::infinity();
    } else if (joint.movable() && j.limits) {
      joint.lower = j.limits->lower;
      joint.upper = j.limits->upper;
      if (!(joint.lower <= joint.upper)) {
        error = at + " has its lower limit " + guideNumberText(joint.lower) +
                " above its upper limit " + guideNumberText(joint.upper);
        return GuideReadStatus::kBadFile;
      }
    }
    out.chain.push_back(std::move(joint));
  }
  std::reverse(out.chain.begin(), out.chain.end());
  out.root_link = model->getRoot() ? model->getRoot()->name : std::string();
  return GuideReadStatus::kOk;
}

std::string guideNumberText(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}

}  // namespace haystack::components
