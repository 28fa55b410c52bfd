#include "plugins/planning/nelder_mead.h"

#include <nlopt.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace haystack::planning {

namespace {

struct Objective {
  const std::function<double(const std::vector<double>&)>* f;
  std::vector<double> x;
  int evaluations = 0;
};

double callObjective(unsigned n, const double* x, double* /*gradient*/, void* data) {
  auto* objective = static_cast<Objective*>(data);
  objective->x.assign(x, x + n);
  ++objective->evaluations;
  return (*objective->f)(objective->x);
}

const char* stopReason(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS:
      return "converged";
    case NLOPT_STOPVAL_REACHED:
      return "stop value reached";
    case NLOPT_FTOL_REACHED:
      return "f tolerance";
    case NLOPT_XTOL_REACHED:
      return "x tolerance";
    case NLOPT_MAXEVAL_REACHED:
      return "evaluation budget";
    case NLOPT_MAXTIME_REACHED:
      return "time budget";
    case NLOPT_ROUNDOFF_LIMITED:
      return "round-off limited";
    case NLOPT_FORCED_STOP:
      return "forced stop";
    default:
      return "failed";
  }
}

}  // namespace

NelderMeadResult minimizeNelderMead(const std::function<double(const std::vector<double>&)>& f,
                                    const std::vector<double>& x0,
                                    const NelderMeadOptions& options) {
  const unsigned n = static_cast<unsigned>(x0.size());
  if (n == 0) throw std::invalid_argument("Nelder-Mead: no variables");
  if (options.initial_step.size() != n)
    throw std::invalid_argument("Nelder-Mead: one initial step per variable");
  if (options.max_evaluations <= 0)
    throw std::invalid_argument("Nelder-Mead: the evaluation budget must be positive");
  // NLopt would ignore a zero step (keeping its own) and read bounds of the wrong size past
  // their end.
  for (double step : options.initial_step)
    if (!(step != 0 && std::isfinite(step)))
      throw std::invalid_argument("Nelder-Mead: every initial step must be finite and non-zero");
  for (const auto* bounds : {&options.lower, &options.upper})
    if (!bounds->empty() && bounds->size() != n)
      throw std::invalid_argument("Nelder-Mead: bounds must be empty or one per variable");
  for (unsigned i = 0; i < n; ++i)
    if ((!options.lower.empty() && !(options.lower[i] <= x0[i])) ||
        (!options.upper.empty() && !(x0[i] <= options.upper[i])))
      throw std::invalid_argument("Nelder-Mead: x0 must lie within the bounds");
  if (!(options.f_tolerance >= 0) || !(options.x_tolerance >= 0))
    throw std::invalid_argument("Nelder-Mead: tolerances must be >= 0");
  nlopt_opt opt = nlopt_create(NLOPT_LN_NELDERMEAD, n);
  if (!opt) throw std::runtime_error("Nelder-Mead: NLopt could not create the optimiser");
  Objective objective{&f, {}, 0};
  nlopt_set_min_objective(opt, callObjective, &objective);
  nlopt_set_initial_step(opt, options.initial_step.data());
  if (!options.lower.empty()) nlopt_set_lower_bounds(opt, options.lower.data());
  if (!options.upper.empty()) nlopt_set_upper_bounds(opt, options.upper.data());
  if (options.f_tolerance > 0) nlopt_set_ftol_abs(opt, options.f_tolerance);
  if (options.x_tolerance > 0) nlopt_set_xtol_abs1(opt, options.x_tolerance);
  nlopt_set_maxeval(opt, options.max_evaluations);
  NelderMeadResult result;
  result.x = x0;
  double best = std::numeric_limits<double>::infinity();
  const nlopt_result status = nlopt_optimize(opt, result.x.data(), &best);
  nlopt_destroy(opt);
  result.f = best;
  result.evaluations = objective.evaluations;
  result.stop_reason = stopReason(status);
  if (status < 0 && status != NLOPT_ROUNDOFF_LIMITED && status != NLOPT_FORCED_STOP)
    throw std::runtime_error(std::string("Nelder-Mead: NLopt failed (") + stopReason(status) + ")");
  return result;
}

}  // namespace haystack::planning
