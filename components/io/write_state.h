#pragma once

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
class WriteState : public Component {
 public:
  WriteState();
  void init() override;
  void reset() override;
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
  bool periodic_ = false;
  double period_used_ = 0;
};

}  // namespace haystack::components
