#include "components/animationloop/free_motion_animation_loop.h"

#include <algorithm>
#include <functional>
#include <set>

#include "components/animationloop/default_animation_loop.h"
#include "framework/base_mapping.h"
#include "framework/base_ode_solver.h"
#include "framework/node.h"
#include "framework/thread_pool.h"
#include "framework/timing.h"

namespace haystack::components {

namespace {

template <class T>
void collectActive(Node& node, std::vector<T*>& out) {
  if (!node.isActive()) return;
  for (auto* c : node.getAll<T>()) out.push_back(c);
  for (const auto& child : node.children()) collectActive(*child, out);
}

/// The ODE solvers of the active nodes, in the order DefaultAnimationLoop::integrateActive runs
/// them; empty when one sits below another's node (the outer one's solve covers the inner one's
/// states: they cannot run side by side).
std::vector<BaseOdeSolver*> independentOdeSolvers(Node& root) {
  std::vector<BaseOdeSolver*> solvers;
  collectActive(root, solvers);
  std::set<const Node*> solver_nodes;
  for (auto* solver : solvers) solver_nodes.insert(solver->node());
  for (auto* solver : solvers)
    for (const Node* n = solver->node()->parent(); n; n = n->parent())
      if (solver_nodes.count(n)) return {};
  return solvers;
}

}  // namespace

FreeMotionAnimationLoop::FreeMotionAnimationLoop()
    : refinements_(this, "refinements", 3, "1",
                   "at most this many passes when the rows did not move by W λ (approximate W)",
                   check::nonNegativeInteger),
      refinement_tolerance_(this, "refinementTolerance", 1e-8, "m",
                            "a refinement pass is made while a row's motion differs from W λ "
                            "by more than this",
                            check::nonNegativeNumber),
      parallel_ode_solving_(
          this, "parallelODESolving", false, "",
          "solve each object's free motion, compliance and correction as tasks on the scene's "
          "thread pool (the results are the same, bit for bit, as one after the other)"),
      constraint_solver_(this, "constraintSolver", "constraint solver",
                         "the solver of the constraint forces (default: the one in this node)") {}

void FreeMotionAnimationLoop::init() {
  if (!constraint_solver_) constraint_solver_.set(node()->get<BaseConstraintSolver>());
  if (!constraint_solver_)
    error("no constraint solver in this node (add a GenericConstraintSolver)");
}

void FreeMotionAnimationLoop::restoreState(const StateArchive& /*in*/) {
  set_.clear();
  w_.resize(0, 0);
  lambda_.resize(0);
  last_refinements_ = 0;
  last_parallel_tasks_ = 0;
}

std::vector<std::pair<BaseConstraintCorrection*, ConstraintJacobian>>
FreeMotionAnimationLoop::respondingObjects(Node& root) {
  std::vector<BaseConstraintCorrection*> corrections;
  collectActive(root, corrections);
  // The mappings are looked at only for rows on a state without a correction (mapped points).
  std::vector<BaseMapping*> mappings;
  bool mappings_collected = false;
  auto correctionOf = [&](const BaseMechanicalState* state) -> BaseConstraintCorrection* {
    BaseConstraintCorrection* found = nullptr;
    for (auto* c : corrections)
      if (c->state() == state) found = c;
    return found;
  };
  auto mappingTo = [&](const BaseMechanicalState* state) -> BaseMapping* {
    if (!mappings_collected) {
      collectActive(root, mappings);
      mappings_collected = true;
    }
    for (auto* m : mappings)
      if (m->output() == state && m->input()) return m;
    return nullptr;
  };
  std::vector<std::pair<BaseConstraintCorrection*, ConstraintJacobian>> responders;
  // Rows still to be placed, (state, H of that state), in the order the states were first used.
  std::vector<std::pair<BaseMechanicalState*, ConstraintJacobian>> pending;
  std::vector<std::size_t> hops;  // mappings passed through so far, per pending entry
  for (auto* state : set_.states()) {
    pending.emplace_back(state, set_.jacobian(state));
    hops.push_back(0);
  }
  for (std::size_t next = 0; next < pending.size(); ++next) {
    BaseMechanicalState* state = pending[next].first;
    ConstraintJacobian h = std::move(pending[next].second);
    if (mappings_collected && hops[next] > mappings.size()) {
      error("the mappings above " + state->path() + " form a cycle");
      continue;
    }
    if (BaseConstraintCorrection* correction = correctionOf(state)) {
      auto same = std::find_if(responders.begin(), responders.end(),
                               [&](const auto& r) { return r.first == correction; });
      if (same == responders.end())
        responders.emplace_back(correction, std::move(h));
      else
        same->second += h;
      continue;
    }
    if (BaseMapping* mapping = mappingTo(state)) {
      // A mapped state's rows act on its input through the mapping: H_in = H_out J (SOFA's
      // mappings apply Jᵀ to the constraint matrix), until a state that responds.
      Eigen::SparseMatrix<double> j;
      mapping->getJ(j);
      ConstraintJacobian mapped = h * j;
      pending.emplace_back(mapping->input(), std::move(mapped));
      hops.push_back(hops[next] + 1);
      continue;
    }
    if (!state->node() || state->node()->get<BaseOdeSolver>(Search::kUp) == nullptr) {
      // Nothing integrates it: it stays where it is, a fixed anchor for the rows.
      if (anchors_reported_.insert(state).second)
        info("constraint rows on " + state->describe() + " (" + state->path() +
             "), which no ODE solver integrates: it is held where it is");
      continue;
    }
    error("constraint rows act on " + state->describe() + " (" + state->path() +
          "), which has no constraint correction (add a LinearSolverConstraintCorrection or an "
          "UncoupledConstraintCorrection beside it, or beside the input of its mapping)");
  }
  return responders;
}

void FreeMotionAnimationLoop::step(Node& root, double dt) {
  const double t = root.time();
  TimingStats& timing = root.timing();
  check_.begin(root);
  root.forEachComponent([&](Component& c) { c.onBeginStep(t, dt); });
  const bool parallel = *parallel_ode_solving_;
  last_parallel_tasks_ = 0;
  {
    ScopedTiming s(timing, "free motion");
    const std::vector<BaseOdeSolver*> solvers =
        parallel ? independentOdeSolvers(root) : std::vector<BaseOdeSolver*>{};
    if (solvers.size() > 1) {
      std::vector<std::function<void()>> tasks;
      for (auto* solver : solvers) tasks.emplace_back([solver, dt] { solver->solve(dt); });
      runTasks(root.threadPool(), tasks);
      last_parallel_tasks_ = std::max(last_parallel_tasks_, static_cast<int>(tasks.size()));
    } else {
      DefaultAnimationLoop::integrateActive(root, dt);
    }
  }
  std::vector<BaseConstraint*> constraints;
  collectActive(root, constraints);
  std::vector<Index> first_rows;
  set_.clear();
  {
    ScopedTiming s(timing, "constraints: build");
    for (auto* c : constraints) {
      first_rows.push_back(set_.numRows());
      c->buildConstraints(set_);
    }
  }
  const Index rows = set_.numRows();
  lambda_.setZero(rows);
  w_.setZero(rows, rows);
  if (rows > 0 && constraint_solver_) {
    const std::vector<std::pair<BaseConstraintCorrection*, ConstraintJacobian>> responders =
        respondingObjects(root);
    // Each object adds its H A⁻¹ Hᵀ to W and its rows' motion to `moved`: side by side, each into
    // a zero matrix or vector of its own, then summed in the objects' order (each entry gets
    // the same additions in the same order as one after the other).
    w_parts_.resize(responders.size());
    moved_parts_.resize(responders.size());
    // Calls add(k, target) for every responding object k: into `total` one after the other, or
    // side by side into parts[k] (zeroed by `zero`) then summed into `total` in order.
    auto perObject = [&](auto& parts, auto& total, auto zero, auto add) {
      if (!parallel) {
        for (std::size_t k = 0; k < responders.size(); ++k) add(k, total);
        return;
      }
      std::vector<std::function<void()>> tasks;
      for (std::size_t k = 0; k < responders.size(); ++k)
        tasks.emplace_back([&, k] {
          zero(parts[k]);
          add(k, parts[k]);
        });
      runTasks(root.threadPool(), tasks);
      last_parallel_tasks_ = std::max(last_parallel_tasks_, static_cast<int>(tasks.size()));
      for (const auto& part : parts) total += part;
    };
    auto correct = [&](const Eigen::VectorXd& forces, Eigen::VectorXd& moved) {
      perObject(
          moved_parts_, moved, [&](Eigen::VectorXd& v) { v.setZero(rows); },
          [&](std::size_t k, Eigen::VectorXd& out) {
            responders[k].first->applyCorrection(responders[k].second, forces, out);
          });
    };
    {
      ScopedTiming s(timing, "constraints: compliance W");
      perObject(
          w_parts_, w_, [&](Eigen::MatrixXd& m) { m.setZero(rows, rows); },
          [&](std::size_t k, Eigen::MatrixXd& out) {
            responders[k].first->addCompliance(responders[k].second, out);
          });
    }
    lambda_ = set_.initialGuess();
    bool solved = false;
    {
      ScopedTiming s(timing, "constraints: solve");
      solved = constraint_solver_->solveConstraints(w_, set_, lambda_);
    }
    last_refinements_ = 0;
    if (solved) {
      Eigen::VectorXd moved = Eigen::VectorXd::Zero(rows);
      {
        ScopedTiming s(timing, "constraints: correction");
        correct(lambda_, moved);
      }
      // The rows moved by `moved`; W predicted W λ. While they differ (an approximate W),
      // solve again from the current λ for the violations as they are, d = base + W λ with
      // base = actual − W λ (W improved by the corrections that can), and move by the change
      // of λ.
      const Eigen::VectorXd free_violations = set_.violations();
      Eigen::VectorXd actual = free_violations + moved;
      Eigen::VectorXd mismatch = moved - w_ * lambda_;
      while (last_refinements_ < *refinements_ &&
             mismatch.lpNorm<Eigen::Infinity>() > *refinement_tolerance_) {
        ScopedTiming s(timing, "constraints: refinement");
        ++last_refinements_;
        // Corrections that solved for their rows now give W as the rows actually move.
        for (auto& [correction, h] : responders) correction->improveCompliance(h, w_);
        set_.replaceViolations(actual - w_ * lambda_);
        Eigen::VectorXd next = lambda_;
        if (!constraint_solver_->solveConstraints(w_, set_, next)) break;
        const Eigen::VectorXd change = next - lambda_;
        moved.setZero(rows);
        correct(change, moved);
        actual += moved;
        mismatch = moved - w_ * change;
        lambda_ = next;
      }
      set_.replaceViolations(free_violations);
    } else {
      lambda_.setZero(rows);
    }
  }
  for (std::size_t i = 0; i < constraints.size(); ++i) {
    const Index first = first_rows[i];
    const Index end = i + 1 < constraints.size() ? first_rows[i + 1] : rows;
    constraints[i]->finishStep(first, lambda_.segment(first, end - first));
  }
  root.setTime(t + dt);
  if (!check_.end(root)) return;  // a broken state: no end-step event acts on it
  root.forEachComponent([&](Component& c) { c.onEndStep(t + dt, dt); });
  root.forEachComponent([&](Component& c) { c.onStepCompleted(t + dt, dt); });
}

}  // namespace haystack::components
