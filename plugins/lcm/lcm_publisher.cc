#include "plugins/lcm/lcm_publisher.h"

#include <algorithm>
#include <cctype>
#include <limits>
#include <map>
#include <optional>

#include "components/constraint/needle_insertion_constraint.h"
#include "components/constraintsolver/generic_constraint_solver.h"
#include "components/controller/needle_insertion_controller.h"
#include "components/topology/topology_container.h"
#include "framework/base_mapping.h"
#include "framework/base_topology.h"
#include "framework/node.h"
#include "haystack_msgs/needle_state_t.hpp"
#include "haystack_msgs/surface_init_t.hpp"
#include "haystack_msgs/surface_update_t.hpp"
#include "plugins/lcm/lcm_connection.h"
#include "plugins/lcm/message_fields.h"

namespace haystack::lcmio {

namespace {

using Clock = std::chrono::steady_clock;
using components::InsertionStatus;
using components::NeedleInsertionController;

std::optional<std::string> lcmUrl(const std::string& url) {
  if (url.empty()) return std::nullopt;  // the default
  const std::string problem = checkLcmUrl(url);
  if (problem.empty()) return std::nullopt;
  return "malformed LCM URL: " + problem;
}

std::optional<std::string> checkChannelPrefix(const std::string& prefix) {
  for (char c : prefix)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.' &&
        c != '/')
      return "expected letters, digits and _ - . / in a channel prefix";
  return std::nullopt;
}

std::optional<std::string> sendChoices(const std::vector<std::string>& words) {
  for (const auto& w : words)
    if (w != "needle" && w != "surfaces")
      return "expected \"needle\" and/or \"surfaces\", not \"" + w + "\"";
  return std::nullopt;
}

constexpr Index kUnused = std::numeric_limits<Index>::max();

std::optional<std::string> checkBandwidth(const double& megabytes_per_second) {
  if (megabytes_per_second == 0 || megabytes_per_second >= 0.001) return std::nullopt;
  return "expected 0 (no pacing) or at least 0.001 MB/s";
}

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

LCMPublisher::LCMPublisher()
    : url_(this, "url", "", "",
           "LCM URL, e.g. udpm://239.255.76.67:7667?ttl=0 (\"\": $LCM_DEFAULT_URL, else that one)",
           lcmUrl),
      prefix_(this, "channelPrefix", "HAYSTACK_", "", "prefix of the channels' names",
              checkChannelPrefix),
      rate_(this, "rate", 30.0, "Hz",
            "most messages a second of wall time on each channel (0: after every step)",
            check::nonNegativeNumber),
      send_(this, "send", {"needle", "surfaces"}, "", "what to send: needle, surfaces",
            sendChoices),
      init_period_(this, "initPeriod", 2.0, "s",
                   "the surfaces' triangles are sent again this often, for receivers that join "
                   "late (0: once)",
                   check::nonNegativeNumber),
      bandwidth_(this, "bandwidth", LcmBroadcaster::kDefaultPace / 1e6, "MB/s",
                 "most bytes a second sent: bursts spread out so that receivers' socket buffers "
                 "do not overflow (0: no pacing)",
                 checkBandwidth),
      controller_(this, "controller", "NeedleInsertionController",
                  "the needle's controller (default: the scene's first)"),
      surfaces_(this, "surfaces", "MechanicalObject",
                "Vec3d states to send as surfaces (default: those with tetrahedra or triangles)") {}

LCMPublisher::~LCMPublisher() = default;

void LCMPublisher::init() {
  send_needle_ = std::find(send_->begin(), send_->end(), "needle") != send_->end();
  send_surfaces_ = std::find(send_->begin(), send_->end(), "surfaces") != send_->end();
  url_used_ = url_->empty() ? defaultLcmUrl() : *url_;
  if (!broadcaster_ || broadcaster_->url() != url_used_ ||
      broadcaster_->pace() != *bandwidth_ * 1e6) {
    broadcaster_.reset();
    try {
      broadcaster_ = std::make_unique<LcmBroadcaster>(url_used_, *bandwidth_ * 1e6);
    } catch (const LcmError& e) {
      if (url_.isSet())
        error(url_, e.what());
      else
        error(e.what());
      return;
    }
  }
  steps_ = 0;
  pending_ = false;
  inits_sent_ = false;
  last_status_ = -1;
}

void LCMPublisher::bwdInit() {
  Node& root = node()->root();
  if (!controller_) {
    const auto controllers = root.getAll<NeedleInsertionController>(Search::kDown);
    if (!controllers.empty()) controller_.set(controllers.front());
  }
  if (send_needle_ && !controller_)
    warning("no NeedleInsertionController in the scene: no needle state is sent");
  constraints_ = root.getAll<components::NeedleInsertionConstraint>(Search::kDown);
  const auto solvers = root.getAll<components::GenericConstraintSolver>(Search::kDown);
  solver_ = solvers.empty() ? nullptr : solvers.front();
  findSurfaces();
}

void LCMPublisher::findSurfaces() {
  surfaces_found_.clear();
  std::vector<const MechanicalState<Vec3Types>*> states;
  if (!surfaces_.empty()) {
    for (auto* s : surfaces_) states.push_back(s);
  } else {
    for (auto* s : node()->root().getAll<MechanicalState<Vec3Types>>(Search::kDown))
      states.push_back(s);
  }
  for (const auto* state : states) {
    Surface surface;
    surface.state = state;
    const auto* topology = state->node()->get<BaseTopology>();
    std::vector<std::array<Index, 3>> triangles;
    if (topology && !topology->tetrahedra().empty()) {
      if (const auto* container = dynamic_cast<const components::TopologyContainer*>(topology))
        for (const auto& t : container->boundaryTriangles())
          triangles.push_back({t[0], t[1], t[2]});
      surface.kind = haystack_msgs::surface_init_t::KIND_TISSUE;
    } else if (topology) {
      for (const auto& t : topology->triangles()) triangles.push_back({t[0], t[1], t[2]});
      surface.kind = state->node()->get<BaseMapping>() ? haystack_msgs::surface_init_t::KIND_MAPPED
                                                       : haystack_msgs::surface_init_t::KIND_STATIC;
    }
    if (triangles.empty()) {
      if (!surfaces_.empty())
        warning(state->path() + " has no triangles or tetrahedra in its node: not sent");
      continue;
    }
    // Only the points the triangles use, renumbered in the state's order.
    bool valid = true;
    std::vector<Index> compact(state->size(), kUnused);
    for (const auto& t : triangles)
      for (Index v : t) {
        if (v >= state->size())
          valid = false;
        else
          compact[v] = 0;  // used
      }
    if (!valid) {
      warning(state->path() + ": its triangles use points it does not have: not sent");
      continue;
    }
    for (Index v = 0; v < state->size(); ++v)
      if (compact[v] != kUnused) {
        compact[v] = static_cast<Index>(surface.vertices.size());
        surface.vertices.push_back(v);
      }
    for (const auto& t : triangles)
      surface.triangles.push_back({compact[t[0]], compact[t[1]], compact[t[2]]});
    surfaces_found_.push_back(std::move(surface));
  }
}

void LCMPublisher::saveState(StateArchive& out) const { out.save(steps_); }

void LCMPublisher::restoreState(const StateArchive& in) {
  in.restore(steps_);
  pending_ = false;
  last_status_ = -1;
  for (auto& s : surfaces_found_) s.last_sent.clear();
}

void LCMPublisher::onStepCompleted(double /*time*/, double /*dt*/) {
  ++steps_;
  if (!broadcaster_) return;
  const int status = controller_ ? static_cast<int>(controller_->status()) : -1;
  const bool status_changed = status != last_status_;
  const auto now = Clock::now();
  const bool due = *rate_ <= 0 || seconds(now - last_sent_) >= 1.0 / *rate_;
  if (!due && !status_changed) {
    pending_ = true;
    return;
  }
  last_sent_ = now;
  publish(status_changed);
}

void LCMPublisher::publishHeldBack() {
  if (broadcaster_ && pending_) publish(false);
}

void LCMPublisher::publish(bool status_changed) {
  const auto start = Clock::now();
  pending_ = false;
  if (controller_) last_status_ = static_cast<int>(controller_->status());
  if (send_surfaces_ &&
      (!inits_sent_ || (*init_period_ > 0 && seconds(start - last_inits_) >= *init_period_)))
    sendInits();
  if (send_needle_ && controller_) sendNeedle(status_changed);
  if (send_surfaces_) sendSurfaces();
  gathering_seconds_ += seconds(Clock::now() - start);
}

void LCMPublisher::sendInits() {
  last_inits_ = Clock::now();
  inits_sent_ = true;
  for (auto& s : surfaces_found_) {
    haystack_msgs::surface_init_t m;
    m.utime = wallMicroseconds();
    m.name = s.state->path();
    m.kind = s.kind;
    m.num_vertices = static_cast<std::int32_t>(s.vertices.size());
    const auto& x = s.state->x();
    m.position.reserve(s.vertices.size());
    for (Index v : s.vertices) m.position.push_back({x[v].x(), x[v].y(), x[v].z()});
    m.num_triangles = static_cast<std::int32_t>(s.triangles.size());
    m.triangles.reserve(s.triangles.size());
    for (const auto& t : s.triangles)
      m.triangles.push_back({static_cast<std::int32_t>(t[0]), static_cast<std::int32_t>(t[1]),
                             static_cast<std::int32_t>(t[2])});
    // The init holds the current positions: updates follow when they change.
    s.last_sent.clear();
    for (const auto& p : m.position)
      for (double c : p) s.last_sent.push_back(static_cast<float>(c));
    broadcaster_->send(*prefix_ + "SURFACE_INIT", std::move(m), LcmBroadcaster::Delivery::kEvery);
  }
}

void LCMPublisher::sendSurfaces() {
  for (auto& s : surfaces_found_) {
    std::vector<float> positions;
    positions.reserve(3 * s.vertices.size());
    const auto& x = s.state->x();
    for (Index v : s.vertices)
      for (int i = 0; i < 3; ++i) positions.push_back(static_cast<float>(x[v][i]));
    if (positions == s.last_sent) continue;  // it has not moved
    s.last_sent = positions;
    haystack_msgs::surface_update_t m;
    m.utime = wallMicroseconds();
    m.step = steps_;
    m.time = node()->time();
    m.name = s.state->path();
    m.num_vertices = static_cast<std::int32_t>(s.vertices.size());
    m.num_values = static_cast<std::int32_t>(positions.size());
    m.position = std::move(positions);
    // One channel for every surface, each surface its own latest state.
    const std::string channel = *prefix_ + "SURFACE_UPDATE";
    broadcaster_->send(channel, std::move(m), stateDelivery(), channel + " " + s.state->path());
  }
}

void LCMPublisher::sendNeedle(bool status_changed) {
  const NeedleInsertionController& c = *controller_.get();
  const auto* needle = c.needle();
  haystack_msgs::needle_state_t m;
  m.utime = wallMicroseconds();
  m.step = steps_;
  m.time = node()->time();
  m.scene = node()->sceneFile();
  const auto& frames = needle ? needle->x() : std::vector<Rigid3>{};
  m.num_frames = static_cast<std::int32_t>(frames.size());
  for (const auto& f : frames) {
    m.position.push_back({f.center.x(), f.center.y(), f.center.z()});
    m.orientation.push_back(
        {f.orientation.w(), f.orientation.x(), f.orientation.y(), f.orientation.z()});
  }
  const Vec3 tip = frames.empty() ? Vec3::Zero() : frames.back().center;
  setVec3(m.tip, tip);
  Vec3 direction = Vec3::Zero();
  if (frames.size() >= 2) direction = (frames.back().center - frames[frames.size() - 2].center);
  if (direction.norm() > 0) direction.normalize();
  setVec3(m.tip_direction, direction);
  m.depth = c.depth();
  m.max_depth = c.maxDepth();
  m.status = static_cast<std::int8_t>(c.status());
  m.status_name = components::insertionStatusName(c.status());
  m.entered_target = c.enteredTarget();
  const auto* target = c.target();
  m.has_target = target && target->size() > 0;
  Vec3 centre = Vec3::Zero();
  if (m.has_target) {
    for (const auto& p : target->x()) centre += p;
    centre /= static_cast<double>(target->size());
  }
  setVec3(m.target_centre, centre);
  m.tip_to_target = m.has_target ? (tip - centre).norm() : -1.0;
  m.num_tissues = static_cast<std::int32_t>(constraints_.size());
  for (const auto* k : constraints_) {
    haystack_msgs::needle_tissue_t t;
    t.name = k->path();
    t.tissue = k->tissue() ? k->tissue()->path() : "";
    t.punctured = k->punctured();
    t.tip_outside = k->tipOutside();
    t.in_contact = k->inContact();
    t.shaft_points = static_cast<std::int32_t>(k->shaftPoints().size());
    t.contact_force = k->contactForce();
    t.cutting_force = k->cuttingResistance();
    t.axial_force = k->axialForce();
    setVec3(t.needle_force, k->needleForce());
    m.tissues.push_back(std::move(t));
  }
  if (solver_) {
    m.solver_iterations = solver_->lastResult().iterations;
    m.solver_error = solver_->lastResult().residual;
    m.solver_converged = solver_->lastResult().converged;
  } else {
    m.solver_iterations = 0;
    m.solver_error = 0;
    m.solver_converged = true;
  }
  // The step where the status changed is an event: no newer state may replace it.
  broadcaster_->send(*prefix_ + "NEEDLE", std::move(m),
                     status_changed ? LcmBroadcaster::Delivery::kEvery : stateDelivery());
}

LcmBroadcaster::Delivery LCMPublisher::stateDelivery() const {
  // Every step asked for: every step queued (a recording); else the newest state wins.
  return *rate_ <= 0 ? LcmBroadcaster::Delivery::kEvery : LcmBroadcaster::Delivery::kLatest;
}

bool LCMPublisher::flush(double timeout_seconds) {
  return !broadcaster_ || broadcaster_->flush(timeout_seconds);
}

LcmBroadcaster::Stats LCMPublisher::stats() const {
  return broadcaster_ ? broadcaster_->stats() : LcmBroadcaster::Stats{};
}

}  // namespace haystack::lcmio
