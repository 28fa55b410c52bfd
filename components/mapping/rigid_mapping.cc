#include "components/mapping/rigid_mapping.h"

#include <string>

#include "framework/node.h"

namespace haystack::components {

namespace {

/// The first mechanical state of `node` with the type T; reports on `mapping` otherwise.
template <class Types>
MechanicalState<Types>* stateOf(const Component& mapping, const Node& node, const char* which) {
  auto* any = node.get<BaseMechanicalState>();
  if (!any) return nullptr;
  auto* typed = dynamic_cast<MechanicalState<Types>*>(any);
  if (!typed)
    mapping.error(std::string("the ") + which + " " + any->path() + " is " + any->templateName() +
                  ", expected " + Types::kName);
  return typed;
}

std::string countFrames(Index n) { return std::to_string(n) + (n == 1 ? " frame" : " frames"); }

}  // namespace

RigidMapping::RigidMapping()
    : index_(this, "index", 0, "", "the input frame that carries every point"),
      rigid_index_per_point_(this, "rigidIndexPerPoint", {}, "",
                             "the input frame of each output point (n_out), instead of index"),
      global_to_local_(this, "globalToLocalCoords", false, "",
                       "the output's initial positions are world positions (converted to "
                       "offsets in the frames at init), not offsets in the frames"),
      input_(this, "input", "Rigid3d MechanicalObject",
             "the frames mapped from (default: the MechanicalObject of the parent node)"),
      output_(this, "output", "Vec3d MechanicalObject",
              "the points mapped to (default: the MechanicalObject of this node)") {}

void RigidMapping::init() {
  bound_ = false;
  if (!input_) {
    if (!node()->parent()) {
      error("no input: this node has no parent; give input=\"@path\"");
      return;
    }
    if (auto* s = stateOf<Rigid3Types>(*this, *node()->parent(), "input")) {
      input_.set(s);
    } else if (errorCount() == 0) {
      error("no input: no MechanicalObject in the parent node " + node()->parent()->path() +
            "; give input=\"@path\"");
    }
  }
  if (!output_) {
    if (auto* s = stateOf<Vec3Types>(*this, *node(), "output")) {
      output_.set(s);
    } else if (errorCount() == 0) {
      error("no output: no MechanicalObject in this node; give output=\"@path\"");
    }
  }
}

void RigidMapping::bwdInit() {
  if (!input_ || !output_) return;
  // Bound once per init(), as Vec3Mapping: a later bwdInit must not bind the mapped positions.
  if (!bound_) bound_ = bind();
  if (bound_) apply();
}

bool RigidMapping::bind() {
  offsets_.clear();
  frames_.clear();
  const Index n_in = input_->size(), n_out = output_->size();
  const auto& per_point = *rigid_index_per_point_;
  if (!per_point.empty()) {
    if (per_point.size() != n_out) {
      error(rigid_index_per_point_, "expected " + std::to_string(n_out) +
                                        " indices (one per point of " + output_->path() +
                                        "), got " + std::to_string(per_point.size()));
      return false;
    }
    for (std::size_t i = 0; i < per_point.size(); ++i)
      if (per_point[i] >= n_in) {
        error(rigid_index_per_point_, "point " + std::to_string(i) + " refers to frame " +
                                          std::to_string(per_point[i]) + ", but " + input_->path() +
                                          " has " + countFrames(n_in));
        return false;
      }
    frames_ = per_point;
  } else {
    if (*index_ >= n_in) {
      error(index_, "frame " + std::to_string(*index_) + " does not exist: " + input_->path() +
                        " has " + countFrames(n_in));
      return false;
    }
    frames_.assign(n_out, *index_);
  }
  const auto& points = output_->x();
  const auto& frame = input_->x();
  offsets_.resize(n_out);
  for (Index i = 0; i < n_out; ++i) {
    const Rigid3& f = frame[frames_[i]];
    offsets_[i] =
        *global_to_local_ ? Vec3(f.orientation.conjugate() * (points[i] - f.center)) : points[i];
  }
  return true;
}

Vec3 RigidMapping::lever(Index i) const {
  return input_->x()[frames_[i]].orientation * offsets_[i];
}

void RigidMapping::apply() {
  const auto& xin = input_->x();
  const auto& vin = input_->vec(DerivVec::kVelocity);
  auto& xout = output_->x();
  auto& vout = output_->vec(DerivVec::kVelocity);
  for (Index i = 0; i < static_cast<Index>(offsets_.size()); ++i) {
    const Index k = frames_[i];
    const Vec3 r = lever(i);
    xout[i] = xin[k].center + r;
    vout[i] = vin[k].head<3>() + vin[k].tail<3>().cross(r);
  }
}

void RigidMapping::applyJ() {
  const auto& din = input_->vec(DerivVec::kDx);
  auto& dout = output_->vec(DerivVec::kDx);
  for (Index i = 0; i < static_cast<Index>(offsets_.size()); ++i) {
    const Vec6& d = din[frames_[i]];
    dout[i] = d.head<3>() + d.tail<3>().cross(lever(i));
  }
}

void RigidMapping::applyJT(DerivVec id) {
  const auto& fout = output_->vec(id);
  auto& fin = input_->vec(id);
  for (Index i = 0; i < static_cast<Index>(offsets_.size()); ++i) {
    Vec6& f = fin[frames_[i]];
    f.head<3>() += fout[i];
    f.tail<3>() += lever(i).cross(fout[i]);
  }
}

void RigidMapping::getJ(Eigen::SparseMatrix<double>& J) const {
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(offsets_.size() * 9);
  for (Index i = 0; i < static_cast<Index>(offsets_.size()); ++i) {
    const int row = static_cast<int>(3 * i), col = static_cast<int>(6 * frames_[i]);
    const Vec3 r = lever(i);
    for (int d = 0; d < 3; ++d) triplets.emplace_back(row + d, col + d, 1.0);
    // −[r]×: the rows of ω ↦ ω × r.
    triplets.emplace_back(row, col + 4, r.z());
    triplets.emplace_back(row, col + 5, -r.y());
    triplets.emplace_back(row + 1, col + 3, -r.z());
    triplets.emplace_back(row + 1, col + 5, r.x());
    triplets.emplace_back(row + 2, col + 3, r.y());
    triplets.emplace_back(row + 2, col + 4, -r.x());
  }
  J.resize(output_->numDofs(), input_->numDofs());
  J.setFromTriplets(triplets.begin(), triplets.end());
}

}  // namespace haystack::components
