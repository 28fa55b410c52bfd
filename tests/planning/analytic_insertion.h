#pragma once

// An analytic stand-in for the insertion simulator, for the deformable planners' tests: a flat
// skin z = 0 (outward normal +z), a spherical target of radius R at depth ~8 cm that the
// insertion moves, C_D = C + b + A (entry − x0) + push · direction (so the static plan misses),
// and a needle that bends sideways by bend · s² at depth s. Reached iff the tip is within R of
// C_D; then f = f0 + k_tip (|tip − C_D| / R)² + k_entry (|entry − preferred| / L)², below 1.
// Lengths in m, angles in rad.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "plugins/planning/candidate_evaluator.h"

namespace haystack::planning::analytic {

/// Entries inside this sphere fail or hit an obstacle.
struct FailureRegion {
  Vec3 centre = Vec3::Zero();  // m
  double radius = 0;           // m
  Outcome outcome = Outcome::kFailed;
  std::string reason = "the simulation diverged";
};

struct Parameters {
  Vec3 centre = Vec3(0, 0, -0.08);      // C, m: the static target's centre
  double radius = 0.005;                // R, m
  Vec3 reference_entry = Vec3::Zero();  // x0, m: the entry at which the target moves by b
  Mat3 drag = (Mat3() << 0.3, 0.1, 0, -0.1, 0.25, 0, 0, 0, 0).finished();  // A: 1
  Vec3 shift = Vec3(0.007, -0.004, 0);  // b, m: the lateral movement
  double push = 0.003;                  // m: the target is pushed this far along the needle
  double bend = 0.5;                    // 1/m: lateral deflection bend · s² at depth s
  Vec3 bend_towards = Vec3::UnitY();    // the side the needle bends to (made normal to it)
  int segments = 16;                    // of the needle's polyline
  double f0 = 0.1;                      // the best f (1)
  double k_tip = 0.5;                   // weight of the tip's offset from C_D (1)
  double k_entry = 0.2;                 // weight of the entry's distance from `preferred` (1)
  Vec3 preferred_entry = Vec3::Zero();  // m
  double entry_scale = 0.05;            // L, m
  std::vector<FailureRegion> failures;
  int concurrency = 1;    // what concurrency() reports
  bool parallel = false;  // one std::thread per candidate of a batch
};

/// The static anatomy: the plane z = 0; the depth rule puts the tip where the straight line
/// passes nearest the static centre C.
class FlatSkin : public PlanningSpace {
 public:
  explicit FlatSkin(const Vec3& centre) : centre_(centre) {}
  Vec3 projectOnSkin(const Vec3& p) const override { return Vec3(p.x(), p.y(), 0); }
  Vec3 skinNormal(const Vec3&) const override { return Vec3::UnitZ(); }
  double plannedDepth(const Vec3& entry, const Vec3& direction) const override {
    return std::max((centre_ - entry).dot(direction), 0.001);
  }

 private:
  Vec3 centre_;
};

class AnalyticInsertion : public CandidateEvaluator {
 public:
  explicit AnalyticInsertion(Parameters parameters) : p_(std::move(parameters)) {}

  std::vector<Evaluation> evaluate(const std::vector<InsertionSettings>& candidates) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      batches_.push_back(candidates);
    }
    std::vector<Evaluation> results(candidates.size());
    if (p_.parallel && candidates.size() > 1) {
      std::vector<std::thread> threads;
      for (std::size_t k = 0; k < candidates.size(); ++k)
        threads.emplace_back([&, k] { results[k] = simulate(candidates[k]); });
      for (auto& t : threads) t.join();
    } else {
      for (std::size_t k = 0; k < candidates.size(); ++k) results[k] = simulate(candidates[k]);
    }
    return results;
  }
  int concurrency() const override { return p_.concurrency; }

  /// C_D for a candidate.
  Vec3 movedCentre(const InsertionSettings& s) const {
    return p_.centre + p_.shift + p_.drag * (s.entry - p_.reference_entry) +
           p_.push * s.direction.normalized();
  }
  /// The needle's axis, entry first.
  std::vector<Vec3> needle(const InsertionSettings& s) const {
    const Vec3 v = s.direction.normalized();
    const Vec3 side = (p_.bend_towards - p_.bend_towards.dot(v) * v).normalized();
    std::vector<Vec3> points;
    for (int k = 0; k <= p_.segments; ++k) {
      const double depth = s.depth * k / p_.segments;
      points.push_back(s.entry + depth * v + p_.bend * depth * depth * side);
    }
    return points;
  }
  /// Settings from `entry` whose tip ends exactly at C_D (fixed-point iteration): f = f0 when
  /// entry is the preferred one.
  InsertionSettings onCentre(const Vec3& entry) const {
    InsertionSettings s;
    s.entry = entry;
    s.direction = (p_.centre - entry).normalized();
    s.depth = (p_.centre - entry).norm();
    for (int k = 0; k < 200; ++k) {
      const Vec3 tip_offset = needle(s).back() - (s.entry + s.depth * s.direction);
      const Vec3 along = movedCentre(s) - entry - tip_offset;
      s.direction = along.normalized();
      s.depth = along.norm();
    }
    return s;
  }

  Evaluation simulate(const InsertionSettings& s) const {
    ++count_;
    Evaluation e;
    e.settings = s;
    e.target_centre_before = p_.centre;
    for (const FailureRegion& region : p_.failures) {
      if ((s.entry - region.centre).norm() < region.radius && region.outcome == Outcome::kFailed) {
        e.outcome = Outcome::kFailed;
        e.reason = region.reason;
        return e;
      }
    }
    e.needle = needle(s);
    e.tip = e.needle.back();
    e.target_centre_after = movedCentre(s);
    e.distance_to_centre = kInfinity;
    for (std::size_t k = 0; k + 1 < e.needle.size(); ++k) {
      const Vec3 a = e.needle[k];
      const Vec3 d = e.needle[k + 1] - a;
      const double t = std::clamp((e.target_centre_after - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      const Vec3 q = a + t * d;
      if ((q - e.target_centre_after).norm() < e.distance_to_centre) {
        e.distance_to_centre = (q - e.target_centre_after).norm();
        e.closest_on_path = q;
      }
    }
    e.steps = 1;
    for (const FailureRegion& region : p_.failures) {
      if ((s.entry - region.centre).norm() < region.radius) {
        e.outcome = region.outcome;
        e.reason = region.reason;
        return e;
      }
    }
    const double miss = (e.tip - e.target_centre_after).norm();
    if (miss > p_.radius) {
      e.outcome = Outcome::kMissedTarget;
      e.reason =
          "the tip is " + std::to_string(1000 * (miss - p_.radius)) + " mm outside the target";
      return e;
    }
    e.outcome = Outcome::kReachedTarget;
    const double s_tip = miss / p_.radius;
    const double s_entry = (s.entry - p_.preferred_entry).norm() / p_.entry_scale;
    const double f =
        std::min(p_.f0 + p_.k_tip * s_tip * s_tip + p_.k_entry * s_entry * s_entry, 0.999);
    e.terms.vessels = e.terms.bones = e.terms.ablation = e.terms.total = f;
    return e;
  }

  int evaluations() const { return count_; }
  std::vector<std::vector<InsertionSettings>> batches() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return batches_;
  }
  const Parameters& parameters() const { return p_; }

 private:
  Parameters p_;
  mutable std::atomic<int> count_{0};
  mutable std::mutex mutex_;
  std::vector<std::vector<InsertionSettings>> batches_;
};

/// The static plan of the tests: straight down from x0 to the static centre.
inline InsertionSettings staticPlan(const Parameters& p) {
  InsertionSettings s;
  s.entry = p.reference_entry;
  s.direction = (p.centre - p.reference_entry).normalized();
  s.depth = (p.centre - p.reference_entry).norm();
  return s;
}

/// Two plans are the same bit for bit: every evaluation's settings, outcome and f, in order.
inline void expectSamePlan(const DeformablePlan& a, const DeformablePlan& b) {
  ASSERT_EQ(a.evaluations.size(), b.evaluations.size());
  for (std::size_t k = 0; k < a.evaluations.size(); ++k) {
    const Evaluation& x = a.evaluations[k];
    const Evaluation& y = b.evaluations[k];
    EXPECT_EQ(x.settings.entry, y.settings.entry) << "evaluation " << k + 1;
    EXPECT_EQ(x.settings.direction, y.settings.direction) << "evaluation " << k + 1;
    EXPECT_EQ(x.settings.depth, y.settings.depth) << "evaluation " << k + 1;
    EXPECT_EQ(x.f(), y.f()) << "evaluation " << k + 1;
    EXPECT_EQ(x.outcome, y.outcome) << "evaluation " << k + 1;
    EXPECT_EQ(x.phase, y.phase) << "evaluation " << k + 1;
    EXPECT_EQ(x.iteration, y.iteration) << "evaluation " << k + 1;
  }
  EXPECT_EQ(a.best.index, b.best.index);
  EXPECT_EQ(a.stop_reason, b.stop_reason);
}

}  // namespace haystack::planning::analytic
