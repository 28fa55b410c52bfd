#include "plugins/planning/static_planner.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <map>
#include <numeric>
#include <unordered_map>

#include "components/controller/obstacle_geometry.h"
#include "plugins/planning/nelder_mead.h"

namespace haystack::planning {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// "12,345".
std::string withThousands(long long n) {
  std::string digits = std::to_string(n < 0 ? -n : n);
  std::string out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return n < 0 ? "-" + out : out;
}

std::uint64_t edgeKey(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}

struct Mesh {
  std::vector<Vec3> points;
  std::vector<Triangle> triangles;
};

/// The skin's triangles that come within `reach` of c, with their own vertex numbering.
Mesh trianglesWithin(const TriangleSurface& skin, const Vec3& c, double reach) {
  Mesh mesh;
  std::unordered_map<Index, Index> local;
  for (const Triangle& t : skin.triangles) {
    const Vec3 y = components::closestPointOnTriangle(c, skin.points[t[0]], skin.points[t[1]],
                                                      skin.points[t[2]]);
    if (!((y - c).norm() <= reach)) continue;
    Triangle lt;
    for (int k = 0; k < 3; ++k) {
      auto [it, inserted] = local.emplace(t[k], static_cast<Index>(mesh.points.size()));
      if (inserted) mesh.points.push_back(skin.points[t[k]]);
      lt[k] = it->second;
    }
    mesh.triangles.push_back(lt);
  }
  return mesh;
}

/// Splits every edge longer than `spacing` at its midpoint, the triangles around it split to
/// match (1, 2 or 3 split edges: into 2, 3 or 4), until no edge is longer: a conforming mesh
/// whose vertices all lie on the original triangles.
void subdivide(Mesh& mesh, double spacing) {
  for (int pass = 0; pass < 64; ++pass) {
    std::unordered_map<std::uint64_t, Index> midpoints;
    for (const Triangle& t : mesh.triangles)
      for (int k = 0; k < 3; ++k) {
        const Index a = t[k], b = t[(k + 1) % 3];
        if ((mesh.points[a] - mesh.points[b]).norm() <= spacing) continue;
        auto [it, inserted] = midpoints.emplace(edgeKey(a, b), Index(0));
        if (inserted) {
          it->second = static_cast<Index>(mesh.points.size());
          mesh.points.push_back(0.5 * (mesh.points[a] + mesh.points[b]));
        }
      }
    if (midpoints.empty()) return;
    std::vector<Triangle> next;
    next.reserve(mesh.triangles.size() * 3);
    for (const Triangle& t : mesh.triangles) {
      std::array<int, 3> mid{-1, -1, -1};  // the midpoint of edge (t[k], t[k+1]), or -1
      int split = 0;
      for (int k = 0; k < 3; ++k) {
        const auto it = midpoints.find(edgeKey(t[k], t[(k + 1) % 3]));
        if (it != midpoints.end()) {
          mid[k] = static_cast<int>(it->second);
          ++split;
        }
      }
      auto m = [&](int k) { return static_cast<Index>(mid[k % 3]); };
      if (split == 0) {
        next.push_back(t);
      } else if (split == 3) {
        next.push_back({t[0], m(0), m(2)});
        next.push_back({t[1], m(1), m(0)});
        next.push_back({t[2], m(2), m(1)});
        next.push_back({m(0), m(1), m(2)});
      } else if (split == 1) {
        const int k = mid[0] >= 0 ? 0 : mid[1] >= 0 ? 1 : 2;
        const Index a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
        next.push_back({a, m(k), c});
        next.push_back({m(k), b, c});
      } else {
        // Edge k (a, b) whole; (b, c) and (c, a) split at m1 and m2.
        const int k = mid[0] < 0 ? 0 : mid[1] < 0 ? 1 : 2;
        const Index a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
        const Index m1 = m(k + 1), m2 = m(k + 2);
        next.push_back({m1, c, m2});
        // The quadrilateral (a, b, m1, m2) along its shorter diagonal.
        if ((mesh.points[a] - mesh.points[m1]).norm() <=
            (mesh.points[b] - mesh.points[m2]).norm()) {
          next.push_back({a, b, m1});
          next.push_back({a, m1, m2});
        } else {
          next.push_back({a, b, m2});
          next.push_back({b, m1, m2});
        }
      }
    }
    mesh.triangles = std::move(next);
  }
}

/// A tally phrase ("cross a bone ...", "pass within ...") with its verb in the singular.
std::string singular(const std::string& phrase) {
  const std::size_t space = phrase.find(' ');
  const std::string verb = phrase.substr(0, space);
  if (verb == "would") return phrase;
  const std::string rest = space == std::string::npos ? "" : phrase.substr(space);
  return verb + (verb.back() == 's' ? "es" : "s") + rest;
}

/// "A", "A and B", "A, B and C".
std::string joinPhrases(const std::vector<std::string>& parts) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) out += i + 1 == parts.size() ? " and " : ", ";
    out += parts[i];
  }
  return out;
}

/// Union–find with sizes.
class Components {
 public:
  explicit Components(std::size_t n) : parent_(n), size_(n, 1) {
    std::iota(parent_.begin(), parent_.end(), Index{0});
  }
  Index find(Index i) {
    while (parent_[i] != i) {
      parent_[i] = parent_[parent_[i]];
      i = parent_[i];
    }
    return i;
  }
  /// Joins the sets of a and b; returns the new root (or the common one).
  Index join(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a == b) return a;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
    return a;
  }
  Index size(Index i) { return size_[find(i)]; }

 private:
  std::vector<Index> parent_;
  std::vector<Index> size_;
};

void entryAndDirection(const StaticEnvironment& environment, const EntryFrame& frame,
                       const std::vector<double>& x, Vec3& entry, Vec3& direction) {
  entry = environment.projectOnSkin(frame.origin + x[0] * frame.e1 + x[1] * frame.e2);
  const Vec3 towards = environment.targetCentre() - entry;
  const double length = towards.norm();
  const Vec3 vc = length > 0 ? Vec3(towards / length) : Vec3(-frame.normal);
  // Axes across vc that follow it continuously: e1 (else e2) made orthogonal to it.
  Vec3 b1 = frame.e1 - frame.e1.dot(vc) * vc;
  if (b1.norm() < 1e-6) b1 = frame.e2 - frame.e2.dot(vc) * vc;
  b1.normalize();
  const Vec3 b2 = vc.cross(b1);
  direction = (vc + std::tan(x[2]) * b1 + std::tan(x[3]) * b2).normalized();
}

}  // namespace

InsertionZone computeInsertionZone(const StaticEnvironment& environment,
                                   const StaticPlannerOptions& options) {
  const auto start = Clock::now();
  if (!(options.spacing > 0))
    throw std::invalid_argument("static planner: the spacing must be positive");
  const PlanningParameters& p = environment.parameters();
  const Vec3& c = environment.targetCentre();
  Mesh mesh = trianglesWithin(environment.geometry().skin, c, p.max_depth);
  subdivide(mesh, options.spacing);

  InsertionZone zone;
  // Samples: the vertices within reach of C.
  std::vector<std::int64_t> sample_of(mesh.points.size(), -1);
  for (std::size_t i = 0; i < mesh.points.size(); ++i) {
    if (!((mesh.points[i] - c).norm() <= p.max_depth)) continue;
    sample_of[i] = static_cast<std::int64_t>(zone.samples.size());
    ZoneSample s;
    s.point = mesh.points[i];
    zone.samples.push_back(s);
  }
  // The graph: the mesh's edges between samples, each once.
  std::vector<std::vector<Index>> adjacency(zone.samples.size());
  for (const Triangle& t : mesh.triangles) {
    const std::int64_t a = sample_of[t[0]], b = sample_of[t[1]], d = sample_of[t[2]];
    if (a >= 0 && b >= 0 && d >= 0) zone.triangles.push_back({Index(a), Index(b), Index(d)});
    for (int k = 0; k < 3; ++k) {
      const std::int64_t u = sample_of[t[k]], v = sample_of[t[(k + 1) % 3]];
      if (u < 0 || v < 0) continue;
      adjacency[std::size_t(u)].push_back(Index(v));
      adjacency[std::size_t(v)].push_back(Index(u));
    }
  }
  zone.neighbour_start.assign(1, 0);
  for (auto& list : adjacency) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    zone.neighbours.insert(zone.neighbours.end(), list.begin(), list.end());
    zone.neighbour_start.push_back(static_cast<Index>(zone.neighbours.size()));
  }

  // Each sample's straight path towards C, at t*.
  std::map<std::string, std::size_t> tally_index;
  for (ZoneSample& s : zone.samples) {
    const Vec3 towards = c - s.point;
    s.direction = towards.norm() > 0 ? Vec3(towards.normalized()) : Vec3(-Vec3::UnitZ());
    s.violation = environment.checkIncidence(s.point, s.direction);
    if (!s.violation) {
      s.ablation = environment.ablationZone(s.point, s.direction);
      s.violation = environment.checkAlongPath(s.point, s.direction, s.ablation.depth);
    }
    if (!s.violation) {
      ++zone.feasible;
      continue;
    }
    const ConstraintViolation& v = *s.violation;
    auto [it, inserted] = tally_index.emplace(v.tally, zone.removed.size());
    if (inserted) zone.removed.push_back({v.constraint, v.obstacle, v.crossed, v.tally, 0});
    ++zone.removed[it->second].samples;
  }
  std::stable_sort(
      zone.removed.begin(), zone.removed.end(),
      [](const ConstraintTally& a, const ConstraintTally& b) { return a.samples > b.samples; });
  zone.seconds = secondsSince(start);
  if (zone.samples.empty()) {
    char reach[32];
    std::snprintf(reach, sizeof reach, "%.1f mm", p.max_depth * 1000);
    throw PlanningError("the insertion zone is empty: no skin point (" +
                        environment.geometry().skin.name + ") is within the needle's reach (" +
                        reach + ") of the target's centre");
  }
  if (zone.feasible == 0) {
    std::vector<std::string> parts;
    for (std::size_t i = 0; i < zone.removed.size(); ++i) {
      const int count = zone.removed[i].samples;
      const std::string noun = i > 0 ? " " : count == 1 ? " path " : " paths ";
      parts.push_back(withThousands(count) + noun +
                      (count == 1 ? singular(zone.removed[i].tally) : zone.removed[i].tally));
    }
    throw PlanningError("the insertion zone is empty: of " +
                        withThousands(static_cast<long long>(zone.samples.size())) +
                        " skin points within reach, " + joinPhrases(parts));
  }
  return zone;
}

void computeCostMap(const StaticEnvironment& environment, InsertionZone& zone) {
  for (ZoneSample& s : zone.samples) {
    if (!s.feasible()) {
      s.terms = CostTerms{};
      continue;
    }
    s.terms = environment.costs(s.point, s.direction, s.ablation);
  }
}

ComponentSelection selectComponents(const InsertionZone& zone, const PlanningSpace& space,
                                    const StaticPlannerOptions& options) {
  ComponentSelection selection;
  std::vector<Index> order;
  for (Index i = 0; i < zone.samples.size(); ++i)
    if (zone.samples[i].feasible()) order.push_back(i);
  if (order.empty()) return selection;
  auto f = [&](Index i) { return zone.samples[i].terms.total; };
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return f(a) < f(b); });
  const std::size_t n = order.size();
  const auto min_size = static_cast<Index>(std::min<double>(
      double(n), std::max<double>(options.min_component_samples,
                                  std::ceil(options.min_component_fraction * double(n)))));
  const std::size_t max_region = std::max<std::size_t>(
      min_size, static_cast<std::size_t>(std::floor(options.max_region_fraction * double(n))));
  selection.f_min = f(order[0]);
  selection.min_size = static_cast<int>(min_size);

  // The sweep: count the components of at least min_size after each distinct f.
  Components sets(zone.samples.size());
  std::vector<char> swept(zone.samples.size(), 0);
  int big = 0, best_count = 0;
  std::size_t best_end = 0;  // the swept prefix [0, best_end) of the choice
  for (std::size_t k = 0; k < n && k < max_region; ++k) {
    const Index s = order[k];
    swept[s] = 1;
    if (1 >= min_size) ++big;
    for (Index j = zone.neighbour_start[s]; j < zone.neighbour_start[s + 1]; ++j) {
      const Index other = zone.neighbours[j];
      if (!swept[other] || sets.find(other) == sets.find(s)) continue;
      const bool big_a = sets.size(s) >= min_size, big_b = sets.size(other) >= min_size;
      sets.join(s, other);
      big += (sets.size(s) >= min_size ? 1 : 0) - (big_a ? 1 : 0) - (big_b ? 1 : 0);
    }
    if (k + 1 < n && f(order[k + 1]) == f(s)) continue;  // no threshold between equal costs
    if (big <= options.max_components && big > best_count) {
      best_count = big;
      best_end = k + 1;
    }
  }
  // None big enough within the region (scattered pieces): the whole zone, every piece counted.
  Index counted = min_size;
  if (best_count == 0) {
    best_end = n;
    counted = 1;
  }
  selection.selected = static_cast<int>(best_end);
  selection.epsilon1 = f(order[best_end - 1]) - selection.f_min;

  // The components of the chosen set.
  Components chosen(zone.samples.size());
  std::vector<char> in(zone.samples.size(), 0);
  for (std::size_t k = 0; k < best_end; ++k) in[order[k]] = 1;
  for (std::size_t k = 0; k < best_end; ++k) {
    const Index s = order[k];
    for (Index j = zone.neighbour_start[s]; j < zone.neighbour_start[s + 1]; ++j)
      if (in[zone.neighbours[j]]) chosen.join(s, zone.neighbours[j]);
  }
  std::map<Index, std::size_t> component_of_root;
  for (std::size_t k = 0; k < best_end; ++k) {  // in increasing f: the first is the best
    const Index s = order[k];
    const Index root = chosen.find(s);
    if (chosen.size(root) < counted) continue;
    auto [it, inserted] = component_of_root.emplace(root, selection.components.size());
    if (inserted) {
      ZoneComponent component;
      component.best_sample = s;
      component.best_f = f(s);
      selection.components.push_back(component);
    }
    ZoneComponent& component = selection.components[it->second];
    component.samples.push_back(s);
    component.barycentre += zone.samples[s].point;
  }
  for (ZoneComponent& component : selection.components) {
    component.barycentre /= static_cast<double>(component.samples.size());
    component.start = space.projectOnSkin(component.barycentre);
  }
  if (static_cast<int>(selection.components.size()) > options.max_components)
    selection.components.resize(static_cast<std::size_t>(options.max_components));
  return selection;
}

EntryFrame entryFrame(const StaticEnvironment& environment, const Vec3& on_skin) {
  EntryFrame frame;
  frame.origin = on_skin;
  frame.normal = environment.skinNormal(on_skin);
  // e1 across the normal from the world axis least aligned with it.
  int axis = 0;
  frame.normal.cwiseAbs().minCoeff(&axis);
  frame.e1 = frame.normal.cross(Vec3::Unit(axis)).normalized();
  frame.e2 = frame.normal.cross(frame.e1);
  return frame;
}

InsertionSettings settingsFromVariables(const StaticEnvironment& environment,
                                        const EntryFrame& frame, const std::vector<double>& x) {
  InsertionSettings settings;
  entryAndDirection(environment, frame, x, settings.entry, settings.direction);
  settings.depth = environment.plannedDepth(settings.entry, settings.direction);
  return settings;
}

ComponentOptimum optimiseFrom(const StaticEnvironment& environment, const Vec3& start,
                              const Vec3& fallback, const StaticPlannerOptions& options) {
  ComponentOptimum result;
  const Vec3 c = environment.targetCentre();
  auto straight = [&](const Vec3& p) { return environment.evaluate(p, c - p); };
  result.start = environment.projectOnSkin(start);
  result.initial = straight(result.start);
  if (!result.initial.feasible()) {
    result.from_best_sample = true;
    result.start = fallback;
    result.initial = straight(result.start);
  }
  const EntryFrame frame = entryFrame(environment, result.start);
  auto objective = [&](const std::vector<double>& x) {
    Vec3 entry, direction;
    entryAndDirection(environment, frame, x, entry, direction);
    return environment.evaluate(entry, direction).f();
  };
  NelderMeadOptions nm;
  nm.initial_step = {options.offset_step, options.offset_step, options.angle_step,
                     options.angle_step};
  const double reach = environment.parameters().max_depth;
  nm.lower = {-reach, -reach, -1.2, -1.2};  // rad: more than max_incidence < π/2 can use
  nm.upper = {reach, reach, 1.2, 1.2};
  nm.f_tolerance = options.f_tolerance;
  nm.x_tolerance = options.x_tolerance;
  nm.max_evaluations = options.max_evaluations;
  const NelderMeadResult r = minimizeNelderMead(objective, {0, 0, 0, 0}, nm);
  result.x = r.x;
  result.evaluations = r.evaluations;
  result.stop_reason = r.stop_reason;
  Vec3 entry, direction;
  entryAndDirection(environment, frame, r.x, entry, direction);
  result.optimum = environment.evaluate(entry, direction);
  // NLopt returns its best point; the start is one of them, so this only guards rounding.
  if (result.initial.f() < result.optimum.f()) {
    result.optimum = result.initial;
    result.x = {0, 0, 0, 0};
  }
  return result;
}

StaticPlan planStatic(const StaticEnvironment& environment, const StaticPlannerOptions& options) {
  const auto start = Clock::now();
  const std::clock_t cpu_start = std::clock();
  StaticPlan plan;
  plan.zone = computeInsertionZone(environment, options);
  const auto phase2 = Clock::now();
  computeCostMap(environment, plan.zone);
  plan.selection = selectComponents(plan.zone, environment, options);
  plan.selection.seconds = secondsSince(phase2);
  const auto phase3 = Clock::now();
  for (const ZoneComponent& component : plan.selection.components) {
    plan.optima.push_back(optimiseFrom(environment, component.start,
                                       plan.zone.samples[component.best_sample].point, options));
    plan.evaluations += plan.optima.back().evaluations;
  }
  plan.optimisation_seconds = secondsSince(phase3);
  for (std::size_t i = 0; i < plan.optima.size(); ++i)
    if (plan.best < 0 || plan.optima[i].optimum.f() < plan.bestOptimum().optimum.f())
      plan.best = static_cast<int>(i);
  plan.seconds = secondsSince(start);
  plan.cpu_seconds = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  return plan;
}

}  // namespace haystack::planning
