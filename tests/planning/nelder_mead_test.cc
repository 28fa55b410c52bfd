// minimizeNelderMead (NLopt's LN_NELDERMEAD): known minima, bounds, the evaluation budget and
// the options it rejects.

#include "plugins/planning/nelder_mead.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace haystack::planning {
namespace {

double rosenbrock(const std::vector<double>& x) {
  return 100 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1 - x[0], 2);
}

// Σ w_i (x_i − c_i)²: minimum 0 at c.
const std::vector<double> kCentre = {0.3, -1.7, 2.5, 0.01};
double shiftedQuadratic(const std::vector<double>& x) {
  const double w[4] = {1, 2, 5, 10};
  double f = 0;
  for (int i = 0; i < 4; ++i) f += w[i] * (x[i] - kCentre[i]) * (x[i] - kCentre[i]);
  return f;
}

TEST(PlanningNelderMead, RosenbrockReachesTheMinimum) {
  NelderMeadOptions options;
  options.initial_step = {0.5, 0.5};
  options.f_tolerance = 1e-20;
  options.x_tolerance = 1e-12;
  options.max_evaluations = 20000;
  int calls = 0;
  const auto f = [&](const std::vector<double>& x) {
    ++calls;
    return rosenbrock(x);
  };
  const NelderMeadResult r = minimizeNelderMead(f, {-1.2, 1}, options);
  EXPECT_NEAR(r.x[0], 1, 1e-4);
  EXPECT_NEAR(r.x[1], 1, 1e-4);
  EXPECT_LT(r.f, 1e-8);
  EXPECT_EQ(r.f, rosenbrock(r.x));
  EXPECT_EQ(r.evaluations, calls);
  EXPECT_LT(r.evaluations, options.max_evaluations);
  EXPECT_NE(r.stop_reason, "evaluation budget");
}

TEST(PlanningNelderMead, ShiftedQuadraticIn4Variables) {
  NelderMeadOptions options;
  options.initial_step = {1, 1, 1, 1};
  options.f_tolerance = 1e-18;
  options.max_evaluations = 20000;
  const NelderMeadResult r = minimizeNelderMead(shiftedQuadratic, {0, 0, 0, 0}, options);
  ASSERT_EQ(r.x.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.x[i], kCentre[i], 1e-4) << "variable " << i;
  EXPECT_LT(r.f, 1e-8);
  EXPECT_EQ(r.stop_reason, "f tolerance");
}

TEST(PlanningNelderMead, BoundsAreRespected) {
  // The minimum lies outside the box in x0 (0.3 > 0.1) and in x1 (-1.7 < -1): the best point is
  // on the bounds there, and no evaluation leaves the box.
  NelderMeadOptions options;
  options.initial_step = {0.05, 0.5, 1, 1};
  options.lower = {-1, -1, -5, -5};
  options.upper = {0.1, 1, 5, 5};
  options.f_tolerance = 1e-18;
  options.max_evaluations = 20000;
  bool inside = true;
  const auto f = [&](const std::vector<double>& x) {
    for (int i = 0; i < 4; ++i)
      inside = inside && options.lower[i] <= x[i] && x[i] <= options.upper[i];
    return shiftedQuadratic(x);
  };
  const NelderMeadResult r = minimizeNelderMead(f, {0, 0, 0, 0}, options);
  EXPECT_TRUE(inside);
  EXPECT_NEAR(r.x[0], 0.1, 1e-4);
  EXPECT_NEAR(r.x[1], -1, 1e-4);
  EXPECT_NEAR(r.x[2], kCentre[2], 1e-4);
  EXPECT_NEAR(r.x[3], kCentre[3], 1e-4);
}

TEST(PlanningNelderMead, BudgetIsHonoured) {
  NelderMeadOptions options;
  options.initial_step = {0.5, 0.5};
  options.f_tolerance = 0;
  options.max_evaluations = 25;
  int calls = 0;
  const auto f = [&](const std::vector<double>& x) {
    ++calls;
    return rosenbrock(x);
  };
  const NelderMeadResult r = minimizeNelderMead(f, {-1.2, 1}, options);
  EXPECT_EQ(calls, 25);
  EXPECT_EQ(r.evaluations, 25);
  EXPECT_EQ(r.stop_reason, "evaluation budget");
  EXPECT_GT(r.f, 1e-3);  // 25 evaluations are far from enough on Rosenbrock
}

TEST(PlanningNelderMead, BadOptionsAreRejected) {
  const auto f = [](const std::vector<double>& x) { return x[0] * x[0]; };
  NelderMeadOptions good;
  good.initial_step = {1};
  EXPECT_NO_THROW(minimizeNelderMead(f, {1}, good));
  auto rejects = [&](const char* what, NelderMeadOptions o, std::vector<double> x0) {
    SCOPED_TRACE(what);
    EXPECT_THROW(minimizeNelderMead(f, x0, o), std::invalid_argument);
  };
  rejects("no variables", good, {});
  rejects("one step for two variables", good, {1, 2});
  NelderMeadOptions o = good;
  o.max_evaluations = 0;
  rejects("no evaluations", o, {1});
  o = good;
  o.initial_step = {0};
  rejects("a zero step", o, {1});
  o = good;
  o.initial_step = {NAN};
  rejects("a NaN step", o, {1});
  o = good;
  o.lower = {0, 0};
  rejects("bounds of the wrong size", o, {1});
  o = good;
  o.lower = {2};
  rejects("x0 below the lower bound", o, {1});
  o = good;
  o.f_tolerance = -1;
  rejects("a negative tolerance", o, {1});
}

}  // namespace
}  // namespace haystack::planning
