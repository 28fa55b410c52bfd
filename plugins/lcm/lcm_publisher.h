#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "framework/base_mechanical_state.h"
#include "framework/component.h"
#include "framework/data.h"
#include "framework/link.h"
#include "plugins/lcm/lcm_broadcaster.h"

namespace haystack::components {
class NeedleInsertionController;
class NeedleInsertionConstraint;
class GenericConstraintSolver;
}  // namespace haystack::components

namespace haystack::lcmio {

/// Broadcasts the scene over LCM (docs/lcm.md) after time steps, at most `rate` times a second of
/// wall time (0: after every step), on channels named `channelPrefix` + ...:
/// - NEEDLE (needle_state_t): the needle's frames, tip, depth, status, the target's centre and
///   the tip's distance to it, what each NeedleInsertionConstraint holds, the constraint solver's
///   last solve; from the scene's NeedleInsertionController (`controller`, default: the first).
/// - SURFACE_INIT (surface_init_t) for each surface when publishing starts and every
///   `initPeriod` s after, and SURFACE_UPDATE (surface_update_t) for each surface that moved since
///   it was last sent. Surfaces: the Vec3d states in `surfaces` (default: every Vec3d state whose
///   node has tetrahedra, sent as their boundary, or triangles), only the vertices the triangles
///   use.
/// `send` chooses among "needle" and "surfaces". The step's thread only copies what it sends;
/// encoding and publishing run on a thread of its own (LcmBroadcaster), paced to `bandwidth`: a
/// slow or absent receiver never blocks the step. With a rate, a state not sent yet when the next
/// one comes is replaced by it (counted); with rate 0 every step's is queued (a recording; the
/// queue's capacity bounds it, what overflows is dropped and counted).
/// A step where the insertion's status changes is always sent.
///
/// State: the number of steps seen (the messages' step numbers; their time is the scene's). The
/// clock of the rate, the broadcaster and the surfaces' last sent positions are caches.
class LCMPublisher : public Component {
 public:
  LCMPublisher();
  ~LCMPublisher() override;
  void init() override;
  void bwdInit() override;
  void saveState(StateArchive& out) const override;
  void restoreState(const StateArchive& in) override;
  void onStepCompleted(double time, double dt) override;

  /// Sends the last step if the rate held it back (after the last step of a run, so that a
  /// receiver sees where it ended).
  void publishHeldBack();
  /// Waits until what was handed over is sent (at most `timeout_seconds`); false on timeout.
  bool flush(double timeout_seconds);
  /// The broadcaster's figures (zero before init).
  LcmBroadcaster::Stats stats() const;
  /// Seconds the step's thread spent gathering and handing over messages.
  double gatheringSeconds() const { return gathering_seconds_; }
  /// The URL it publishes to, after defaults ("" before init).
  const std::string& url() const { return url_used_; }
  const std::string& channelPrefix() const { return *prefix_; }

 private:
  struct Surface {
    const MechanicalState<Vec3Types>* state = nullptr;
    std::int8_t kind = 0;
    std::vector<Index> vertices;                  // the state's points the triangles use
    std::vector<std::array<Index, 3>> triangles;  // indices into `vertices`
    std::vector<float> last_sent;
  };
  void findSurfaces();
  void publish(bool status_changed);
  void sendInits();
  void sendNeedle(bool status_changed);
  void sendSurfaces();
  LcmBroadcaster::Delivery stateDelivery() const;

  Data<std::string> url_;
  Data<std::string> prefix_;
  Data<double> rate_;
  Data<std::vector<std::string>> send_;
  Data<double> init_period_;
  Data<double> bandwidth_;
  Link<components::NeedleInsertionController> controller_;
  MultiLink<MechanicalState<Vec3Types>> surfaces_;

  std::unique_ptr<LcmBroadcaster> broadcaster_;
  std::string url_used_;
  bool send_needle_ = false;
  bool send_surfaces_ = false;
  std::vector<components::NeedleInsertionConstraint*> constraints_;
  components::GenericConstraintSolver* solver_ = nullptr;
  std::vector<Surface> surfaces_found_;
  std::int64_t steps_ = 0;  // state
  int last_status_ = -1;
  bool pending_ = false;  // a step not sent because of the rate
  std::chrono::steady_clock::time_point last_sent_{}, last_inits_{};
  bool inits_sent_ = false;
  double gathering_seconds_ = 0;
};

}  // namespace haystack::lcmio
