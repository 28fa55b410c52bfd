#include "components/constraint/needle_insertion_constraint.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Dense>

#include "components/constraintsolver/constraint_laws.h"
#include "components/topology/topology_container.h"
#include "framework/node.h"

namespace haystack::components {

NeedleInsertionConstraint::NeedleInsertionConstraint()
    : needle_link_(this, "needle", "mechanical state",
                   "the needle: MechanicalObject<Rigid3d>, nodes along the shaft, the last the "
                   "tip"),
      tissue_link_(this, "tissue", "mechanical state",
                   "the tissue: MechanicalObject<Vec3d> whose nodes the tetrahedra refer to"),
      topology_(this, "tissueTopology", "topology container",
                "the tissue's tetrahedra; their boundary is the puncturable surface (default: "
                "the topology of the tissue's node or above)"),
      puncture_force_(this, "punctureForce", 1.0, "N",
                      "contact force at which the tip punctures the tissue surface, >= 0",
                      check::nonNegativeNumber),
      cutting_force_(this, "cuttingForce", 0.5, "N",
                     "axial force the tissue opposes to the tip while it cuts a new path, >= 0",
                     check::nonNegativeNumber),
      friction_force_(this, "frictionForce", 0.05, "N",
                      "axial stick/slip threshold of each shaft point, >= 0 (the total friction "
                      "grows as depth / pointSpacing)",
                      check::nonNegativeNumber),
      point_spacing_(this, "pointSpacing", 0.005, "m",
                     "advance of the tip between two shaft points created along the path, > 0",
                     check::positiveNumber),
      tip_friction_(this, "tipFriction", 1.0, "",
                    "Coulomb coefficient between the tip and the surface before the puncture, "
                    ">= 0 (0: the tip slides freely on the surface)",
                    check::nonNegativeNumber),
      spread_radius_(this, "spreadRadius", 0.0, "m",
                     "radius of the ball of tissue nodes each row's force is spread over, "
                     "statically equivalent to the point force, >= 0 (0: the nodes of the "
                     "point's tetrahedron)",
                     check::nonNegativeNumber) {}

void NeedleInsertionConstraint::init() {
  needle_ = nullptr;
  tissue_ = nullptr;
  if (!needle_link_) {
    error("attribute 'needle': required (a MechanicalObject<Rigid3d>)");
    return;
  }
  if (!tissue_link_) {
    error("attribute 'tissue': required (a MechanicalObject<Vec3d>)");
    return;
  }
  needle_ = dynamic_cast<MechanicalState<Rigid3Types>*>(needle_link_.get());
  if (!needle_) {
    error("attribute 'needle': " + needle_link_->path() + " is " + needle_link_->templateName() +
          ", expected Rigid3d");
    return;
  }
  tissue_ = dynamic_cast<MechanicalState<Vec3Types>*>(tissue_link_.get());
  if (!tissue_) {
    needle_ = nullptr;
    error("attribute 'tissue': " + tissue_link_->path() + " is " + tissue_link_->templateName() +
          ", expected Vec3d");
    return;
  }
  if (!topology_)
    for (Node* n = tissue_->node(); n && !topology_; n = n->parent())
      if (auto* t = n->get<TopologyContainer>()) topology_.set(t);
}

void NeedleInsertionConstraint::bwdInit() {
  // After every init(): the states and the tissue's topology (filled by its loader) may sit in
  // child nodes, initialised after this one.
  if (!needle_ || !tissue_) return;
  if (!topology_ || topology_->tetrahedra().empty()) {
    error("the tissue " + tissue_->path() + " has no tetrahedra" +
          (topology_ ? " (topology " + topology_->path() + ")" : std::string()) +
          ": the needle cuts and slides in a tetrahedral mesh");
    needle_ = nullptr;
    return;
  }
  for (const auto& t : topology_->tetrahedra())
    for (Index v : t)
      if (v >= tissue_->size()) {
        error("the tetrahedra of " + topology_->path() + " refer to node " + std::to_string(v) +
              ", but " + tissue_->path() + " has " + std::to_string(tissue_->size()));
        needle_ = nullptr;
        return;
      }
  std::string problem;
  auto shaft = NeedleShaft::atRest(*needle_, problem);
  if (!shaft) {
    error("attribute 'needle': " + problem);
    needle_ = nullptr;
    return;
  }
  shaft_ = std::move(*shaft);
  locator_ = TissuePointLocator(*tissue_, *topology_.get(), *spread_radius_);
  state_.clear();
}

void NeedleInsertionConstraint::saveState(StateArchive& out) const { state_.save(out); }

void NeedleInsertionConstraint::restoreState(const StateArchive& in) { state_.restore(in); }

std::vector<NeedleInsertionConstraint::BuiltRows> NeedleInsertionConstraint::lastRows() const {
  std::vector<BuiltRows> rows;
  for (const auto& b : state_.built) rows.push_back({b.kind, static_cast<Index>(3 - b.first)});
  return rows;
}

double NeedleInsertionConstraint::axialForce() const {
  if (!needle_) return 0;
  return -shaft_.elementAxis(static_cast<Index>(needle_->size() - 2)).dot(state_.needle_force);
}

void NeedleInsertionConstraint::addPointRows(ConstraintSet& set, Index base, RowKind kind,
                                             Index point, const NeedlePoint& np,
                                             const TissuePoint& tp, double axial_threshold,
                                             bool one_sided, bool lateral, const Vec3& warm) {
  const Vec3 axis = rowAxis(np.element);
  const Vec3 e1 = shaft_.lateralDirection(axis), e2 = axis.cross(e1);
  const std::array<Vec3, 3> dir{e1, e2, -axis};
  const Vec3 gap = shaft_.position(np) - locator_.position(tp);
  const int first = lateral ? 0 : 2;  // rows: lateral 1, lateral 2, axial
  const Index row = lateral ? set.addBlock(std::make_unique<BilateralResolution>(2)) : 0;
  const Index axial_row = set.addBlock(std::make_unique<ThresholdResolution>(
      axial_threshold, one_sided ? ThresholdResolution::Sides::kPositiveOnly
                                 : ThresholdResolution::Sides::kBothDirections));
  for (int r = first; r < 3; ++r) {
    const Index i = r == 2 ? axial_row : row + static_cast<Index>(r);
    if (np.s < 1) set.addVec3(i, needle_, np.element, (1 - np.s) * dir[r]);
    if (np.s > 0) set.addVec3(i, needle_, np.element + 1, np.s * dir[r]);
    if (!tp.patch.nodes.empty()) {
      for (std::size_t k = 0; k < tp.patch.nodes.size(); ++k)
        set.addVec3(i, tissue_, tp.patch.nodes[k], -tp.patch.weights[k] * dir[r]);
    } else {
      for (int k = 0; k < 4; ++k)
        if (tp.weights[k] != 0) set.addVec3(i, tissue_, tp.nodes[k], -tp.weights[k] * dir[r]);
    }
    set.setViolation(i, dir[r].dot(gap));
    set.setInitialGuess(i, warm[r]);
  }
  state_.built.push_back({kind, (lateral ? row : axial_row) - base, point, first, dir, {}});
}

void NeedleInsertionConstraint::addPunctureRow(ConstraintSet& set, Index base) {
  const auto& triangles = topology_->boundaryTriangles();
  const Index tip_node = static_cast<Index>(needle_->size() - 1);
  const Vec3 tip = shaft_.tip();
  const Vec3 axis = rowAxis(tip_node - 1);
  SurfacePoint contact = state_.contact_point;
  if (!state_.anchored) {
    // The boundary triangle that the tip axis meets nearest to the tip, facing the needle: the
    // tip and the axis of the start of the step, as the tissue held them, not the free motion's
    // (the free needle springs back towards straight by a share that depends on dt, and the
    // lateral rows would then hold the tip where it sprang to).
    auto found = locator_.alongAxis(step_tip_.value_or(tip), axis);
    if (!found) return;
    contact = std::move(*found);
  }
  const auto& tri = triangles[contact.triangle];
  const Vec3 p = locator_.position(contact);
  const Vec3 e1 = shaft_.lateralDirection(axis), e2 = axis.cross(e1);
  const std::array<Vec3, 3> dir{-axis, e1, e2};
  const Index row = set.addBlock(
      std::make_unique<UnilateralWithFrictionResolution>(*tip_friction_, *puncture_force_));
  const Vec3& last = state_.contact_lambda;
  const Vec3 warm(std::min(last[0], *puncture_force_), last[1], last[2]);
  for (int r = 0; r < 3; ++r) {
    set.addVec3(row + r, needle_, tip_node, dir[r]);
    if (!contact.patch.nodes.empty()) {
      for (std::size_t k = 0; k < contact.patch.nodes.size(); ++k)
        set.addVec3(row + r, tissue_, contact.patch.nodes[k], -contact.patch.weights[k] * dir[r]);
    } else {
      for (int k = 0; k < 3; ++k)
        if (contact.weights[k] != 0)
          set.addVec3(row + r, tissue_, tri[k], -contact.weights[k] * dir[r]);
    }
    set.setViolation(row + r, dir[r].dot(tip - p));
    set.setInitialGuess(row + r, warm[r]);
  }
  state_.built.push_back({RowKind::kPuncture, row - base, 0, 0, dir, contact});
}

void NeedleInsertionConstraint::onBeginStep(double /*time*/, double /*dt*/) {
  step_axes_.clear();
  step_tip_.reset();
  if (!needle_ || !tissue_) return;
  for (Index e = 0; e + 1 < shaft_.nodes(); ++e) step_axes_.push_back(shaft_.elementAxis(e));
  step_tip_ = shaft_.tip();
}

Vec3 NeedleInsertionConstraint::rowAxis(Index element) const {
  return element < step_axes_.size() ? step_axes_[element] : shaft_.elementAxis(element);
}

void NeedleInsertionConstraint::buildConstraints(ConstraintSet& set) {
  state_.built.clear();
  if (!needle_ || !tissue_) return;
  const Index base = set.numRows();
  if (!state_.punctured) {
    addPunctureRow(set, base);
    return;
  }
  const Index n = static_cast<Index>(needle_->size());
  const auto& shaft = state_.shaft;
  // A shaft point just created at the tip (less than half a spacing behind it) holds the tip
  // laterally: the tip's own lateral rows would nearly repeat its rows (same tetrahedron, almost
  // the same weights and needle point), and Gauss-Seidel stalls on such near-redundant rows.
  const bool tip_lateral =
      shaft.empty() ||
      shaft_.elementAxis(n - 2).dot(shaft_.tip() - locator_.position(shaft.back().tissue)) >=
          0.5 * *point_spacing_;
  if (!state_.tip_outside)
    addPointRows(set, base, RowKind::kTip, 0, {n - 2, 1.0}, state_.tip_point, *cutting_force_, true,
                 tip_lateral, state_.tip_lambda);
  for (Index i = 0; i < shaft.size(); ++i)
    addPointRows(set, base, RowKind::kShaft, i, shaft_.pointAt(shaft[i].sigma), shaft[i].tissue,
                 *friction_force_, false, true, shaft[i].lambda);
}

void NeedleInsertionConstraint::finishStep(Index /*first_row*/,
                                           const Eigen::Ref<const Eigen::VectorXd>& lambda) {
  if (!needle_ || !tissue_) return;
  const NeedleInsertionState::Laws laws{*puncture_force_, *tip_friction_, *point_spacing_};
  state_.finishStep(lambda, laws, shaft_, locator_);
}

}  // namespace haystack::components
