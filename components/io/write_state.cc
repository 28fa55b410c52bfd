#include "components/io/write_state.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "framework/node.h"

namespace haystack::components {

WriteState::WriteState()
    : filename_(this, "filename", "", "", "output file (relative: to the working directory)"),
      write_x_(this, "writeX", true, "", "write positions"),
      write_x0_(this, "writeX0", false, "", "write rest positions"),
      write_v_(this, "writeV", false, "", "write velocities"),
      write_f_(this, "writeF", false, "", "write forces"),
      time_(this, "time", {}, "s", "times to write at", check::nonNegativeNumbers),
      period_(this, "period", 0.0, "s", "period of writing after the last listed time",
              check::nonNegativeNumber),
      mstate_(this, "mstate", "MechanicalObject", "the state (default: the node's)") {}

void WriteState::init() {
  if (!mstate_) {
    mstate_.set(node()->get<BaseMechanicalState>());
    if (!mstate_) {
      error("no MechanicalObject in this node to write");
      return;
    }
  }
  if (filename_->empty()) {
    error(filename_, "expected a file name");
    return;
  }
  if (period_.isSet() && *period_ <= 0) {
    error(period_, "expected a positive period");
    return;
  }
  for (std::size_t i = 1; i < time_->size(); ++i)
    if ((*time_)[i] <= (*time_)[i - 1]) {
      error(time_, "times must increase");
      return;
    }
  path_ = *filename_;
  out_ = std::make_unique<std::ofstream>(path_, std::ios::trunc);
  if (!*out_) {
    error(filename_, "cannot open \"" + path_ + "\" for writing");
    out_.reset();
    return;
  }
  periodic_ = period_.isSet() || !time_.isSet();
  period_used_ = period_.isSet() ? *period_ : node()->dt();
  next_time_index_ = 0;
  last_time_ = 0;
  first_written_ = false;
  bytes_ = 0;
}

void WriteState::saveState(StateArchive& out) const {
  out.save(next_time_index_);
  out.save(last_time_);
  out.save(first_written_);
  out.save(bytes_);
}

void WriteState::restoreState(const StateArchive& in) {
  in.restore(next_time_index_);
  in.restore(last_time_);
  in.restore(first_written_);
  const std::uintmax_t written = bytes_;
  in.restore(bytes_);
  if (!out_ || written == bytes_) return;
  // Back to the file as the restored run left it, so a rerun does not append to the first run.
  out_->close();
  std::error_code failed;
  const std::uintmax_t size = std::filesystem::file_size(path_, failed);
  if (failed || size < bytes_) {
    warning("\"" + path_ + "\" holds fewer bytes than the restored run wrote (" +
            std::to_string(failed ? 0 : size) + " < " + std::to_string(bytes_) +
            "): writing on from its end");
    bytes_ = failed ? 0 : size;
  } else {
    std::filesystem::resize_file(path_, bytes_, failed);
  }
  out_->open(path_, std::ios::app);
  if (!*out_ || failed) {
    error(filename_, "cannot reopen \"" + path_ + "\" for writing");
    out_.reset();
  }
}

void WriteState::onBeginStep(double time, double dt) {
  if (!out_) return;
  const double epsilon = 0.1 * dt;
  const std::vector<double> times = time_->empty() ? std::vector<double>{0.0} : *time_;
  bool write = false;
  if (next_time_index_ < times.size()) {
    last_time_ = times[next_time_index_];
    if (time > last_time_ || std::abs(time - last_time_) < epsilon) {
      write = true;
      first_written_ = true;
      ++next_time_index_;
    }
  } else if (first_written_ && periodic_) {
    const double next = last_time_ + period_used_;
    if (time > next || std::abs(time - next) < epsilon) {
      write = true;
      last_time_ = next;
    }
  }
  if (write) writeNow(time);
}

void WriteState::writeNow(double time) {
  if (!out_) return;
  std::ostringstream s;
  s << "T= " << time << "\n";
  if (*write_x_) s << "  X= " << mstate_->printPosition() << "\n";
  if (*write_x0_) s << "  X0= " << mstate_->printRestPosition() << "\n";
  if (*write_v_) s << "  V= " << mstate_->printVelocity() << "\n";
  if (*write_f_) {
    std::ostringstream f;
    const auto force = mstate_->deriv(DerivVec::kForce);
    for (Eigen::Index i = 0; i < force.size(); ++i) f << (i ? " " : "") << force[i];
    s << "  F= " << f.str() << "\n";
  }
  const std::string text = s.str();
  *out_ << text;
  out_->flush();
  bytes_ += text.size();
}

}  // namespace haystack::components
