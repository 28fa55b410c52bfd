#include "components/constraintsolver/active_set_refinement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace haystack::components {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Hysteresis at the bounds, in N (a force) or as the force W_ii⁻¹ d_i (a violation): a row solved
// to round-off on its bound would otherwise flip between held and free from one iteration to the
// next.
constexpr double kSlack = 1e-10;
// A sliding contact whose angle changes by less than this (rad) in a Newton step has settled.
constexpr double kAngleTolerance = 1e-10;

/// Where a bounded row is: -1 held at its lower bound, +1 at its upper one, 0 between (solved
/// for). local = λ_i − d_i / W_ii, the force that would zero the row's violation on its own.
int classifyRow(double local, double lo, double hi, int previous) {
  const double slack = previous == 0 ? kSlack : -kSlack;
  int state = local < lo - slack ? -1 : local > hi + slack ? 1 : 0;
  if (previous != 0 && state != 0) state = local < 0.5 * (lo + hi) ? -1 : 1;
  return state;
}

/// A Coulomb contact's state: its normal row as a bounded row [0, λ_max] (-1: apart, the whole
/// block's forces zero; 0: pressed, its gap solved to zero; +1: at λ_max, giving way), and, when
/// not apart, whether it slides, its tangential force then at the angle `angle` (rad) in the
/// tangent plane.
struct ContactState {
  int normal = 0;
  bool sliding = false;
  double angle = 0;
};

struct Contact {
  Eigen::Index row = 0;  // the normal's; the tangents follow
  double mu = 0;
  double max_normal = kInfinity;
  ContactState state;
};

Eigen::Vector2d direction(double angle) { return {std::cos(angle), std::sin(angle)}; }

/// A combination of up to three consecutive rows: a force's direction in λ (a unit row; a sliding
/// contact's [1, μ t̂] or ∂λ/∂angle = [0, μ λ_n t̂⊥]) or an equation on the violations (a row's
/// d_i; a sliding contact's slip across its force, t̂⊥ · d_t).
struct Rows {
  Eigen::Index first = 0;
  int size = 1;
  Eigen::Vector3d weights = Eigen::Vector3d(1, 0, 0);
};

/// One unknown of an iteration's Newton step: a force along `column` (or a sliding contact's
/// angle), chosen so that `equation` vanishes; `extra` adds to its diagonal entry of the Jacobian
/// (the part of the slip-across equation's derivative that W does not give).
struct Unknown {
  Rows column;
  Rows equation;
  double extra = 0;
  Contact* angle_of = nullptr;  // set for a sliding contact's angle
};

/// The next state of a contact from the trial forces f and violations d (its three rows each).
ContactState classifyContact(const Contact& contact, const Eigen::Vector3d& f,
                             const Eigen::Vector3d& d, const Eigen::Matrix3d& w_block) {
  ContactState next;
  const double w_nn = w_block(0, 0);
  const double local = w_nn > 0 ? f[0] - d[0] / w_nn : f[0];
  next.normal = classifyRow(local, 0.0, contact.max_normal, contact.state.normal);
  if (next.normal < 0 || contact.state.normal < 0) return next;  // newly pressed: sticking first
  const double normal_force = next.normal > 0 ? contact.max_normal : std::max(f[0], 0.0);
  const Eigen::Vector2d tangent = f.tail<2>();
  if (!contact.state.sliding) {
    if (tangent.norm() > contact.mu * normal_force + kSlack) {
      next.sliding = true;
      next.angle = std::atan2(tangent[1], tangent[0]);
    }
    return next;
  }
  // Sliding: the slip must oppose the force (slip = −κ t̂, κ ≥ 0); if it runs along it, the
  // contact would rather stick.
  const double slip_scale = kSlack * 0.5 * (w_block(1, 1) + w_block(2, 2));
  if (d.tail<2>().dot(direction(contact.state.angle)) > slip_scale) return next;
  next.sliding = true;
  next.angle = contact.state.angle;
  return next;
}

}  // namespace

ActiveSetResult refineActiveSet(const ConstraintProblemView& problem, Eigen::VectorXd& lambda,
                                int max_iterations) {
  const Eigen::Index n = problem.d_free.size();
  ActiveSetResult result;
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(n, -kInfinity);
  Eigen::VectorXd hi = Eigen::VectorXd::Constant(n, kInfinity);
  std::vector<char> box(static_cast<std::size_t>(n), 0);
  std::vector<Contact> contacts;
  Eigen::Index row = 0;
  for (const auto& block : problem.blocks) {
    const int size = block->size();
    Contact contact;
    if (block->boxBounds(lo.segment(row, size), hi.segment(row, size))) {
      for (int r = 0; r < size; ++r)
        box[static_cast<std::size_t>(row + r)] = problem.W(row + r, row + r) > 0;
    } else if (size == 3 && block->coulombContact(contact.mu, contact.max_normal) &&
               problem.W(row, row) > 0) {
      contact.row = row;
      contacts.push_back(contact);
    }
    row += size;
  }
  for (Eigen::Index i = 0; i < n; ++i) result.solved_rows += box[static_cast<std::size_t>(i)];
  result.solved_rows += 3 * static_cast<Eigen::Index>(contacts.size());
  if (result.solved_rows == 0) return result;

  // The first partition, from the current forces. Rows of other laws (neither boxes nor Coulomb
  // contacts) are held at their current forces throughout.
  Eigen::VectorXd trial = lambda;
  Eigen::VectorXd d = problem.d_free + problem.W * trial;
  std::vector<int> state(static_cast<std::size_t>(n), 0);
  for (Eigen::Index i = 0; i < n; ++i)
    if (box[static_cast<std::size_t>(i)])
      state[static_cast<std::size_t>(i)] =
          classifyRow(trial[i] - d[i] / problem.W(i, i), lo[i], hi[i], 0);
  for (Contact& contact : contacts) {
    const Eigen::Index c = contact.row;
    contact.state.normal =
        classifyRow(trial[c] - d[c] / problem.W(c, c), 0.0, contact.max_normal, 0);
    const double normal_force = contact.state.normal > 0 ? contact.max_normal : trial[c];
    const Eigen::Vector2d tangent = trial.segment<2>(c + 1);
    if (contact.state.normal >= 0 && tangent.norm() > 0 &&
        tangent.norm() >= contact.mu * normal_force * (1 - 1e-9)) {
      contact.state.sliding = true;
      contact.state.angle = std::atan2(tangent[1], tangent[0]);
    }
  }

  const double shift = 1e-12 * problem.W.diagonal().maxCoeff();
  std::vector<Unknown> unknowns;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    result.iterations = iteration + 1;
    // The held forces, from the partition; the others keep their current values, from which the
    // Newton step starts.
    for (Eigen::Index i = 0; i < n; ++i) {
      const int s = state[static_cast<std::size_t>(i)];
      if (box[static_cast<std::size_t>(i)] && s != 0) trial[i] = s < 0 ? lo[i] : hi[i];
    }
    for (const Contact& contact : contacts) {
      const Eigen::Index c = contact.row;
      const ContactState& s = contact.state;
      if (s.normal < 0) trial.segment<3>(c).setZero();
      if (s.normal > 0) trial[c] = contact.max_normal;
      if (s.normal >= 0 && s.sliding)
        trial.segment<2>(c + 1) = contact.mu * trial[c] * direction(s.angle);
    }
    d = problem.d_free + problem.W * trial;

    // The unknowns and their equations.
    unknowns.clear();
    bool symmetric = true;
    for (Eigen::Index i = 0; i < n; ++i)
      if (box[static_cast<std::size_t>(i)] && state[static_cast<std::size_t>(i)] == 0)
        unknowns.push_back({{i}, {i}});
    for (Contact& contact : contacts) {
      const Eigen::Index c = contact.row;
      const ContactState& s = contact.state;
      if (s.normal < 0) continue;
      if (!s.sliding) {
        if (s.normal == 0) unknowns.push_back({{c}, {c}});
        unknowns.push_back({{c + 1}, {c + 1}});
        unknowns.push_back({{c + 2}, {c + 2}});
        continue;
      }
      symmetric = false;
      const Eigen::Vector2d t = direction(s.angle), across(-t[1], t[0]);
      if (s.normal == 0)
        unknowns.push_back({{c, 3, Eigen::Vector3d(1, contact.mu * t[0], contact.mu * t[1])}, {c}});
      const double force = contact.mu * trial[c];
      unknowns.push_back({{c, 3, Eigen::Vector3d(0, force * across[0], force * across[1])},
                          {c, 3, Eigen::Vector3d(0, across[0], across[1])},
                          -d.segment<2>(c + 1).dot(t),
                          &contact});
    }
    const auto m = static_cast<Eigen::Index>(unknowns.size());
    double largest_turn = 0;  // rad, of the sliding contacts' angles in this step
    if (m > 0) {
      // The Newton step J Δx = −R: R the equations' values, J their derivatives (W through the
      // columns, plus the extra terms).
      Eigen::MatrixXd w_columns(n, m);
      for (Eigen::Index k = 0; k < m; ++k) {
        const Rows& col = unknowns[static_cast<std::size_t>(k)].column;
        w_columns.col(k) = problem.W.middleCols(col.first, col.size) * col.weights.head(col.size);
      }
      Eigen::MatrixXd jacobian(m, m);
      Eigen::VectorXd rhs(m);
      for (Eigen::Index j = 0; j < m; ++j) {
        const Unknown& u = unknowns[static_cast<std::size_t>(j)];
        const Rows& eq = u.equation;
        jacobian.row(j) =
            eq.weights.head(eq.size).transpose() * w_columns.middleRows(eq.first, eq.size);
        jacobian(j, j) += u.extra + shift;
        rhs[j] = -eq.weights.head(eq.size).dot(d.segment(eq.first, eq.size));
      }
      const Eigen::VectorXd step = symmetric ? Eigen::VectorXd(jacobian.ldlt().solve(rhs))
                                             : Eigen::VectorXd(jacobian.partialPivLu().solve(rhs));
      if (!step.allFinite()) return result;
      for (Eigen::Index k = 0; k < m; ++k) {
        const Unknown& u = unknowns[static_cast<std::size_t>(k)];
        if (u.angle_of != nullptr) {
          // Newton on an angle may overshoot: at most a quarter turn per step.
          const double turn =
              std::clamp(step[k], -0.25 * std::numbers::pi, 0.25 * std::numbers::pi);
          u.angle_of->state.angle += turn;
          largest_turn = std::max(largest_turn, std::abs(turn));
        } else {
          trial.segment(u.column.first, u.column.size) +=
              step[k] * u.column.weights.head(u.column.size);
        }
      }
      // Sliding forces back onto their cones along their new angles.
      for (const Contact& contact : contacts)
        if (contact.state.normal >= 0 && contact.state.sliding)
          trial.segment<2>(contact.row + 1) =
              contact.mu * trial[contact.row] * direction(contact.state.angle);
    }
    d = problem.d_free + problem.W * trial;

    // The next partition.
    bool same = largest_turn <= kAngleTolerance;
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (!box[k]) continue;
      const int next = classifyRow(trial[i] - d[i] / problem.W(i, i), lo[i], hi[i], state[k]);
      same = same && next == state[k];
      state[k] = next;
    }
    for (Contact& contact : contacts) {
      const Eigen::Index c = contact.row;
      const ContactState next = classifyContact(contact, trial.segment<3>(c), d.segment<3>(c),
                                                problem.W.block<3, 3>(c, c));
      same = same && next.normal == contact.state.normal && next.sliding == contact.state.sliding;
      contact.state = next;
    }
    if (same) {
      result.exact = true;
      // Free rows may sit up to kSlack outside their bounds, a contact's forces as far outside
      // its cone.
      for (Eigen::Index i = 0; i < n; ++i)
        if (box[static_cast<std::size_t>(i)]) trial[i] = std::clamp(trial[i], lo[i], hi[i]);
      row = 0;
      for (const auto& block : problem.blocks) {
        block->project(trial.segment(row, block->size()));
        row += block->size();
      }
      lambda = trial;
      return result;
    }
  }
  return result;
}

}  // namespace haystack::components
