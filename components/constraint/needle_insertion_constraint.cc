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

namespace {

/// Barycentric weights of p in the tetrahedron (x0, x1, x2, x3); false if it is flat.
bool barycentric(const std::array<Vec3, 4>& x, const Vec3& p, std::array<double, 4>& w) {
  Mat3 m;
  m << x[1] - x[0], x[2] - x[0], x[3] - x[0];
  Eigen::FullPivLU<Mat3> lu(m);
  if (!lu.isInvertible()) return false;
  const Vec3 b = lu.solve(p - x[0]);
  w = {1 - b.sum(), b[0], b[1], b[2]};
  return true;
}

}  // namespace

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
  const auto& x0 = needle_->x0();
  if (x0.size() < 2) {
    error("attribute 'needle': " + needle_->path() + " has " + std::to_string(x0.size()) +
          " node(s); the shaft needs at least 2");
    needle_ = nullptr;
    return;
  }
  arc_.assign(x0.size(), 0.0);
  for (std::size_t i = 1; i < x0.size(); ++i) {
    const double length = (x0[i].center - x0[i - 1].center).norm();
    if (!(length > 0)) {
      error("attribute 'needle': nodes " + std::to_string(i - 1) + " and " + std::to_string(i) +
            " of " + needle_->path() + " coincide at rest");
      needle_ = nullptr;
      return;
    }
    arc_[i] = arc_[i - 1] + length;
  }
  // The coordinate axis most nearly perpendicular to the needle at rest: the lateral directions
  // are built from it, continuously as the needle bends (a choice per axis, as "the least
  // component of the current axis", flips where two components are equal, and the lateral
  // forces kept for the warm start and the friction state would then be in another basis).
  const Vec3 rest_axis = (x0.back().center - x0[x0.size() - 2].center).normalized();
  int least = 0;
  for (int c = 1; c < 3; ++c)
    if (std::abs(rest_axis[c]) < std::abs(rest_axis[least])) least = c;
  lateral_reference_ = Vec3::Unit(least);
  clearState();
}

void NeedleInsertionConstraint::clearState() {
  punctured_ = false;
  tip_outside_ = false;
  anchored_ = false;
  contact_point_ = {};
  contact_lambda_.setZero();
  tip_point_ = {};
  entry_ = {};
  tip_lambda_.setZero();
  shaft_.clear();
  needle_force_.setZero();
  built_.clear();
}

void NeedleInsertionConstraint::saveState(StateArchive& out) const {
  out.save(punctured_);
  out.save(tip_outside_);
  out.save(anchored_);
  out.save(contact_point_);
  out.save(contact_lambda_);
  out.save(tip_point_);
  out.save(entry_);
  out.save(tip_lambda_);
  out.save(shaft_);
  out.save(needle_force_);
  out.save(built_);
}

void NeedleInsertionConstraint::restoreState(const StateArchive& in) {
  in.restore(punctured_);
  in.restore(tip_outside_);
  in.restore(anchored_);
  in.restore(contact_point_);
  in.restore(contact_lambda_);
  in.restore(tip_point_);
  in.restore(entry_);
  in.restore(tip_lambda_);
  in.restore(shaft_);
  in.restore(needle_force_);
  in.restore(built_);
}

std::vector<NeedleInsertionConstraint::BuiltRows> NeedleInsertionConstraint::lastRows() const {
  std::vector<BuiltRows> rows;
  for (const auto& b : built_) rows.push_back({b.kind, static_cast<Index>(3 - b.first)});
  return rows;
}

double NeedleInsertionConstraint::axialForce() const {
  if (!needle_) return 0;
  return -elementAxis(static_cast<Index>(needle_->size() - 2)).dot(needle_force_);
}

Vec3 NeedleInsertionConstraint::position(const TissuePoint& p) const {
  if (!p.patch.nodes.empty()) return p.patch.position(tissue_->x());
  Vec3 x = Vec3::Zero();
  for (int k = 0; k < 4; ++k) x += p.weights[k] * tissue_->x()[p.nodes[k]];
  return x;
}

NeedleInsertionConstraint::NeedlePoint NeedleInsertionConstraint::needlePointAt(
    double sigma) const {
  const Index last = static_cast<Index>(arc_.size() - 2);
  Index e = 0;
  while (e < last && sigma > arc_[e + 1]) ++e;
  const double s = (sigma - arc_[e]) / (arc_[e + 1] - arc_[e]);
  return {e, std::clamp(s, 0.0, 1.0)};
}

Vec3 NeedleInsertionConstraint::needlePosition(const NeedlePoint& p) const {
  const auto& x = needle_->x();
  return (1 - p.s) * x[p.element].center + p.s * x[p.element + 1].center;
}

Vec3 NeedleInsertionConstraint::lateralDirection(const Vec3& axis) const {
  return axis.cross(lateral_reference_).normalized();
}

Vec3 NeedleInsertionConstraint::elementAxis(Index element) const {
  const auto& x = needle_->x();
  return (x[element + 1].center - x[element].center).normalized();
}

NeedleInsertionConstraint::TissuePoint NeedleInsertionConstraint::locate(const Vec3& p, Index hint,
                                                                         bool boxed) const {
  const auto& tets = topology_->tetrahedra();
  const auto& x = tissue_->x();
  TissuePoint best;
  best.weights.fill(-std::numeric_limits<double>::infinity());
  double best_min = -std::numeric_limits<double>::infinity();
  auto tryTet = [&](Index t) {
    const auto& tet = tets[t];
    if (boxed) {
      // Only a tetrahedron whose bounding box holds p can hold it (1 nm of slack: a weight of
      // -1e-9 is a distance of about 1e-11 m in centimetre elements): a cheap rejection.
      for (int c = 0; c < 3; ++c) {
        const double lo = std::min({x[tet[0]][c], x[tet[1]][c], x[tet[2]][c], x[tet[3]][c]});
        const double hi = std::max({x[tet[0]][c], x[tet[1]][c], x[tet[2]][c], x[tet[3]][c]});
        if (p[c] < lo - 1e-9 || p[c] > hi + 1e-9) return false;
      }
    }
    std::array<double, 4> w;
    if (!barycentric({x[tet[0]], x[tet[1]], x[tet[2]], x[tet[3]]}, p, w)) return false;
    const double least = *std::min_element(w.begin(), w.end());
    if (least > best_min) {
      best_min = least;
      best = {t, {tet[0], tet[1], tet[2], tet[3]}, w, {}};
    }
    return least >= -1e-12;
  };
  if (hint < tets.size() && tryTet(hint)) return best;
  for (Index t = 0; t < tets.size(); ++t)
    if (tryTet(t)) return best;
  return best;
}

std::optional<NeedleInsertionConstraint::TissuePoint> NeedleInsertionConstraint::containing(
    const Vec3& p, Index hint) const {
  TissuePoint found = locate(p, hint, true);
  if (*std::min_element(found.weights.begin(), found.weights.end()) < -1e-9) return std::nullopt;
  return found;
}

NeedleInsertionConstraint::TissuePoint NeedleInsertionConstraint::nearest(const Vec3& p,
                                                                          Index hint) const {
  if (auto inside = containing(p, hint)) return *inside;
  return locate(p, hint, false);
}

NeedleInsertionConstraint::TissuePoint NeedleInsertionConstraint::spread(TissuePoint point) const {
  point.patch = {};
  if (*spread_radius_ > 0)
    if (auto patch = spreadOverBall(tissue_->x(), position(point), *spread_radius_))
      point.patch = std::move(*patch);
  return point;
}

double NeedleInsertionConstraint::project(const Vec3& p) const {
  const auto& x = needle_->x();
  double best_sigma = 0, best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e + 1 < x.size(); ++e) {
    const Vec3 a = x[e].center, ab = x[e + 1].center - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const double distance = (a + t * ab - p).squaredNorm();
    if (distance < best_distance) {
      best_distance = distance;
      best_sigma = arc_[e] + t * (arc_[e + 1] - arc_[e]);
    }
  }
  return best_sigma;
}

void NeedleInsertionConstraint::addPointRows(ConstraintSet& set, Index base, RowKind kind,
                                             Index point, const NeedlePoint& np,
                                             const TissuePoint& tp, double axial_threshold,
                                             bool one_sided, bool lateral, const Vec3& warm) {
  const Vec3 axis = elementAxis(np.element);
  const Vec3 e1 = lateralDirection(axis), e2 = axis.cross(e1);
  const std::array<Vec3, 3> dir{e1, e2, -axis};
  const Vec3 gap = needlePosition(np) - position(tp);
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
  built_.push_back({kind, (lateral ? row : axial_row) - base, point, first, dir, {}});
}

void NeedleInsertionConstraint::addPunctureRow(ConstraintSet& set, Index base) {
  const auto& x = tissue_->x();
  const auto& nx = needle_->x();
  const auto& triangles = topology_->boundaryTriangles();
  const Index tip_node = static_cast<Index>(nx.size() - 1);
  const Vec3 tip = nx[tip_node].center;
  const Vec3 axis = elementAxis(tip_node - 1);
  SurfacePoint contact = contact_point_;
  if (!anchored_) {
    // The boundary triangle that the tip axis meets nearest to the tip, facing the needle, and
    // the point where it meets it.
    double best_t = std::numeric_limits<double>::infinity();
    bool found = false;
    for (Index i = 0; i < triangles.size(); ++i) {
      const auto& tri = triangles[i];
      const Vec3 a = x[tri[0]], b = x[tri[1]], c = x[tri[2]];
      const Vec3 n = (b - a).cross(c - a);
      const double facing = n.dot(axis);
      if (!(facing < 0)) continue;
      const double t = n.dot(a - tip) / facing;
      if (std::abs(t) >= best_t) continue;
      const Vec3 q = tip + t * axis;
      // Barycentric weights of q; inside up to a tolerance (the axis through an edge or a
      // vertex).
      const double area = n.squaredNorm();
      const double wa = (c - b).cross(q - b).dot(n) / area;
      const double wb = (a - c).cross(q - c).dot(n) / area;
      const double wc = 1 - wa - wb;
      if (wa < -1e-9 || wb < -1e-9 || wc < -1e-9) continue;
      best_t = std::abs(t);
      contact = {i, {wa, wb, wc}, {}};
      found = true;
    }
    if (!found) return;
    contact.patch = {};
    if (*spread_radius_ > 0) {
      const auto& tri = triangles[contact.triangle];
      Vec3 q = Vec3::Zero();
      for (int k = 0; k < 3; ++k) q += contact.weights[k] * x[tri[k]];
      if (auto patch = spreadOverBall(x, q, *spread_radius_)) contact.patch = std::move(*patch);
    }
  }
  const auto& tri = triangles[contact.triangle];
  Vec3 p = Vec3::Zero();
  for (int k = 0; k < 3; ++k) p += contact.weights[k] * x[tri[k]];
  if (!contact.patch.nodes.empty()) p = contact.patch.position(x);
  const Vec3 e1 = lateralDirection(axis), e2 = axis.cross(e1);
  const std::array<Vec3, 3> dir{-axis, e1, e2};
  const Index row = set.addBlock(
      std::make_unique<UnilateralWithFrictionResolution>(*tip_friction_, *puncture_force_));
  const Vec3 warm(std::min(contact_lambda_[0], *puncture_force_), contact_lambda_[1],
                  contact_lambda_[2]);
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
  built_.push_back({RowKind::kPuncture, row - base, 0, 0, dir, contact});
}

void NeedleInsertionConstraint::buildConstraints(ConstraintSet& set) {
  built_.clear();
  if (!needle_ || !tissue_) return;
  const Index base = set.numRows();
  if (!punctured_) {
    addPunctureRow(set, base);
    return;
  }
  const Index n = static_cast<Index>(needle_->size());
  // A shaft point just created at the tip (less than half a spacing behind it) holds the tip
  // laterally: the tip's own lateral rows would nearly repeat its rows (same tetrahedron, almost
  // the same weights and needle point), and Gauss-Seidel stalls on such near-redundant rows.
  const bool tip_lateral =
      shaft_.empty() ||
      elementAxis(n - 2).dot(needle_->x()[n - 1].center - position(shaft_.back().tissue)) >=
          0.5 * *point_spacing_;
  if (!tip_outside_)
    addPointRows(set, base, RowKind::kTip, 0, {n - 2, 1.0}, tip_point_, *cutting_force_, true,
                 tip_lateral, tip_lambda_);
  for (Index i = 0; i < shaft_.size(); ++i)
    addPointRows(set, base, RowKind::kShaft, i, needlePointAt(shaft_[i].sigma), shaft_[i].tissue,
                 *friction_force_, false, true, shaft_[i].lambda);
}

void NeedleInsertionConstraint::storeLambda(Index /*first_row*/,
                                            const Eigen::Ref<const Eigen::VectorXd>& lambda) {
  if (!needle_ || !tissue_) return;
  needle_force_.setZero();
  bool puncture_now = false;
  bool contact_built = false;
  for (const auto& b : built_) {
    if (b.offset >= lambda.size()) continue;
    switch (b.kind) {
      case RowKind::kPuncture: {
        contact_built = true;
        const Vec3 f = lambda.segment<3>(b.offset);
        contact_lambda_ = f;
        for (int r = 0; r < 3; ++r) needle_force_ += f[r] * b.dir[r];
        // Saturated at the puncture force (up to the solver's round-off): the surface gives way.
        puncture_now = f[0] >= *puncture_force_ * (1 - 1e-9);
        // The tip holds the material point while it presses and sticks; it lets go when it
        // separates or slides (on the friction cone: searched again along the axis next step).
        const bool sliding = f.tail<2>().norm() >= *tip_friction_ * f[0] * (1 - 1e-9);
        anchored_ = !puncture_now && f[0] > 0 && !sliding;
        contact_point_ = b.contact;
        break;
      }
      case RowKind::kTip:
      case RowKind::kShaft: {
        Vec3 f = Vec3::Zero();
        for (int r = b.first; r < 3; ++r) f[r] = lambda[b.offset + r - b.first];
        (b.kind == RowKind::kTip ? tip_lambda_ : shaft_[b.point].lambda) = f;
        for (int r = 0; r < 3; ++r) needle_force_ += f[r] * b.dir[r];
        break;
      }
    }
  }
  if (!contact_built && !punctured_) {
    anchored_ = false;
    contact_lambda_.setZero();
  }
  if (puncture_now) {
    punctured_ = true;
    anchored_ = false;
    contact_lambda_.setZero();
    const Index tip_node = static_cast<Index>(needle_->size() - 1);
    tip_point_ = spread(nearest(needle_->x()[tip_node].center, 0));
    entry_ = tip_point_;
    tip_lambda_.setZero();
    return;
  }
  if (punctured_) advance();
}

void NeedleInsertionConstraint::advance() {
  const Index tip_node = static_cast<Index>(needle_->size() - 1);
  const Vec3 tip = needle_->x()[tip_node].center;
  const Vec3 axis = elementAxis(tip_node - 1);
  const double spacing = *point_spacing_;
  // The cut extends: the tip went ahead of the point where it last cut, unless it has come out
  // of the tissue through its far side (then it is free until it is pulled back in).
  if (tip_outside_ || axis.dot(tip - position(tip_point_)) > 0) {
    const auto at_tip = containing(tip, tip_point_.tetrahedron);
    tip_outside_ = !at_tip;
    if (tip_outside_) {
      tip_lambda_.setZero();
    } else {
      tip_point_ = spread(*at_tip);
    }
  }
  // Shaft points: re-projected on the shaft; those ahead of the tip (retraction) removed.
  const double length = arc_.back();
  std::erase_if(shaft_, [&](const ShaftPoint& p) {
    return axis.dot(position(p.tissue) - tip) > 1e-3 * spacing;
  });
  for (auto& p : shaft_) p.sigma = std::min(project(position(p.tissue)), length);
  // A new point each time the tip has advanced pointSpacing past the newest one (or the entry),
  // placed on the cut path exactly pointSpacing past it rather than at the tip: where the points
  // fall, and so the friction, then does not depend on the time step (at the tip they would lie
  // up to one step's advance too far).
  const Vec3 newest = shaft_.empty() ? position(entry_) : position(shaft_.back().tissue);
  const double ahead = axis.dot(tip - newest);
  if (!tip_outside_ && ahead >= spacing) {
    const Vec3 at = tip - (ahead - spacing) * axis;
    ShaftPoint p;
    p.tissue = spread(nearest(at, tip_point_.tetrahedron));
    p.sigma = std::min(project(at), length);
    shaft_.push_back(p);
  }
}

}  // namespace haystack::components
