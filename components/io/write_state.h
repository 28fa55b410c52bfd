#pragma once

#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "framework/base_mechanical_state.h"
#include "framework/component.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// Writes the state of the node's mechanical object to a text file in SOFA's WriteState format,
/// at the start of a step when its time comes:
///   T= 0.01
///     X= x0 y0 z0 x1 y1 z1 ...
///     V= ...
/// Times: those in `time`, then every `period` after the last of them; with neither, every step
/// from t = 0 (SOFA's behaviour). Numbers have 6 significant digits, as SOFA writes them, so a
/// run can be compared line by line with SOFA's output.
///
/// State: where the schedule is, and how many bytes of the file the run has written. Restoring
/// a state cuts the file back to that length (and writing goes on from there), so the file is
/// what the restored run writes: reset() starts it again, a restore at step k drops what the
/// saving run wrote after step k. This needs the file to still hold what the saving run wrote
/// (this instance's file, or the file of another instance of the same scene that has not
/// rewritten it); when it is shorter, a warning says so and writing goes on from its end.
class WriteState : public Component {
 public:
  WriteState();
  void init() override;
  void saveState(StateArchive& out) const override;
  void restoreState(const StateArchive& in) override;
  void onBeginStep(double time, double dt) override;
  /// Writes now (used at the end of a run so the last state is in the file too).
  void writeNow(double time);

 private:
  Data<std::string> filename_;
  Data<bool> write_x_;
  Data<bool> write_x0_;
  Data<bool> write_v_;
  Data<bool> write_f_;
  Data<std::vector<double>> time_;
  Data<double> period_;
  Link<BaseMechanicalState> mstate_;
  std::unique_ptr<std::ofstream> out_;
  std::string path_;
  std::size_t next_time_index_ = 0;
  double last_time_ = 0;
  bool first_written_ = false;
  std::uintmax_t bytes_ = 0;  // of the file, written by this run
  bool periodic_ = false;
  double period_used_ = 0;
};

}  // namespace haystack::components
