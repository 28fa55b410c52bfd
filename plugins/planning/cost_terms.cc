#include "plugins/planning/cost_terms.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "components/controller/obstacle_geometry.h"

namespace haystack::planning {

namespace {

std::string format(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

/// "12.3 mm" (lengths given in m); two decimals under a millimetre.
std::string millimetres(double metres) {
  const double mm = metres * 1000;
  return format(std::abs(mm) < 1 ? "%.2f mm" : "%.1f mm", mm);
}

/// "(x, y, z) mm" (a point given in m).
std::string pointMm(const Vec3& p) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.1f, %.1f, %.1f) mm", p.x() * 1000, p.y() * 1000,
                p.z() * 1000);
  return buffer;
}

std::string degrees(double radians) { return format("%.1f°", radians * 180 / std::numbers::pi); }

double solidAngle(const Vec3& pa, const Vec3& pb, const Vec3& pc) {
  const double la = pa.norm(), lb = pb.norm(), lc = pc.norm();
  const double numerator = pa.dot(pb.cross(pc));
  const double denominator = la * lb * lc + pa.dot(pb) * lc + pb.dot(pc) * la + pc.dot(pa) * lb;
  return 2 * std::atan2(numerator, denominator);
}

/// Barycentric coordinates of x (on or near the triangle's plane) in (a, b, c).
Vec3 barycentric(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 v0 = b - a, v1 = c - a, v2 = x - a;
  const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1);
  const double d20 = v2.dot(v0), d21 = v2.dot(v1);
  const double denominator = d00 * d11 - d01 * d01;
  if (!(denominator > 0)) return Vec3(1.0 / 3, 1.0 / 3, 1.0 / 3);
  const double v = (d11 * d20 - d01 * d21) / denominator;
  const double w = (d00 * d21 - d01 * d20) / denominator;
  return Vec3(1 - v - w, v, w);
}

/// Per point: its coordinate along the line (a) and its squared distance from it (r²).
void lineCoordinates(const std::vector<Vec3>& points, const Vec3& origin, const Vec3& direction,
                     std::vector<double>& along, std::vector<double>& radial2) {
  along.resize(points.size());
  radial2.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 d = points[i] - origin;
    const double a = d.dot(direction);
    along[i] = a;
    radial2[i] = std::max(0.0, d.squaredNorm() - a * a);
  }
}

double ellipsoidVolume(double aspect, double radius) {
  return 4.0 / 3.0 * std::numbers::pi * aspect * radius * radius * radius;
}

std::string obstacleKind(StrictConstraint c) {
  switch (c) {
    case StrictConstraint::kBoneClearance:
      return "a bone";
    case StrictConstraint::kVesselClearance:
      return "a vessel";
    case StrictConstraint::kOrganClearance:
      return "an organ";
    default:
      return "an obstacle";
  }
}

}  // namespace

EnclosedVolume enclosedVolume(const std::vector<Vec3>& points,
                              const std::vector<Triangle>& triangles) {
  EnclosedVolume result;
  if (points.empty() || triangles.empty()) return result;
  // Tetrahedra from a reference point rather than the origin: the same sums, less rounding far
  // from the origin.
  Vec3 o = Vec3::Zero();
  for (const Vec3& p : points) o += p;
  o /= static_cast<double>(points.size());
  double volume = 0;
  Vec3 moment = Vec3::Zero();
  for (const Triangle& t : triangles) {
    const Vec3 a = points[t[0]] - o, b = points[t[1]] - o, c = points[t[2]] - o;
    const double v = a.dot(b.cross(c)) / 6;
    volume += v;
    moment += v * (a + b + c) / 4;
  }
  if (volume == 0) {
    result.centroid = o;
    return result;
  }
  result.centroid = o + moment / volume;
  result.volume = std::abs(volume);
  result.outward = volume > 0;
  return result;
}

std::vector<Vec3> vertexNormals(const std::vector<Vec3>& points,
                                const std::vector<Triangle>& triangles) {
  std::vector<Vec3> normals(points.size(), Vec3::Zero());
  for (const Triangle& t : triangles) {
    const Vec3 n = (points[t[1]] - points[t[0]]).cross(points[t[2]] - points[t[0]]);
    for (Index v : t) normals[v] += n;  // |n| = twice the area: area weighting
  }
  for (Vec3& n : normals) {
    const double l = n.norm();
    if (l > 0) n /= l;
  }
  return normals;
}

TriangleSurface inflateSurface(const TriangleSurface& surface, double margin) {
  TriangleSurface inflated = surface;
  if (margin == 0) return inflated;
  const double sign = enclosedVolume(surface.points, surface.triangles).outward ? 1.0 : -1.0;
  const std::vector<Vec3> normals = vertexNormals(surface.points, surface.triangles);
  for (std::size_t i = 0; i < inflated.points.size(); ++i)
    inflated.points[i] += sign * margin * normals[i];
  return inflated;
}

AblationZone fitAblationZone(const std::vector<Vec3>& points, const Vec3& origin,
                             const Vec3& direction, double aspect) {
  AblationZone zone;
  if (points.empty()) return zone;
  // Per-thread scratch: the fit runs for every sample and every Nelder–Mead step.
  thread_local std::vector<double> along, radial2;
  lineCoordinates(points, origin, direction, along, radial2);
  const double k2 = aspect * aspect;
  const std::size_t n = along.size();
  // G(t) = k² s(t)² = max_q g_q(t), g_q(t) = (a_q - t)² + k² r_q²: its value and active point.
  // Plain arrays: the thread_local vectors' addresses are not hoisted out of the loops.
  const double* a = along.data();
  std::vector<double>& c2 = radial2;
  for (double& x : c2) x *= k2;  // k² r_q²
  const double* c = c2.data();
  auto parabola = [a, c](std::size_t i, double t) {
    const double d = a[i] - t;
    return d * d + c[i];
  };
  auto evaluate = [&](double t, std::size_t& active) {
    double best = -1;
    for (std::size_t i = 0; i < n; ++i) {
      const double g = parabola(i, t);
      if (g > best) {
        best = g;
        active = i;
      }
    }
    return best;
  };
  // The minimiser lies in [min a_q, max a_q]: outside, every parabola grows away from it. A
  // bracket [lo, hi] with the parabolas active at its ends (slopes <= 0 at lo, >= 0 at hi); the
  // max of those two is below G and equal to it at the ends, so its minimiser m in the bracket is
  // t* when G(m) equals it; else the parabola active at m replaces the end on its side (a cutting
  // -plane method: a few passes over the points instead of bisection's thirty).
  double lo = *std::min_element(along.begin(), along.end());
  double hi = *std::max_element(along.begin(), along.end());
  std::size_t at_lo = 0, at_hi = 0;
  evaluate(lo, at_lo);
  evaluate(hi, at_hi);
  auto model = [&](double t) { return std::max(parabola(at_lo, t), parabola(at_hi, t)); };
  double t_star = lo;
  for (int iteration = 0; iteration < 200; ++iteration) {
    // The minimiser of the model on [lo, hi]: an end, a vertex, or where the two cross.
    double m = lo, best = model(lo);
    auto consider = [&](double t) {
      if (!(t >= lo && t <= hi)) return;
      const double v = model(t);
      if (v < best) {
        best = v;
        m = t;
      }
    };
    consider(hi);
    consider(a[at_lo]);
    consider(a[at_hi]);
    if (a[at_lo] != a[at_hi]) {
      const double c_lo = a[at_lo] * a[at_lo] + c[at_lo];
      const double c_hi = a[at_hi] * a[at_hi] + c[at_hi];
      consider((c_lo - c_hi) / (2 * (a[at_lo] - a[at_hi])));
    }
    std::size_t active = 0;
    const double g = evaluate(m, active);
    t_star = m;
    if (g <= best * (1 + 1e-14) || hi - lo <= 1e-12) break;
    const double slope = m - a[active];  // half G's derivative on the active parabola
    if (slope > 0) {
      hi = m;
      at_hi = active;
    } else if (slope < 0) {
      lo = m;
      at_lo = active;
    } else {
      break;  // the active parabola's vertex: the minimum
    }
  }
  std::size_t active = 0;
  const double g = evaluate(t_star, active);
  zone.depth = t_star;
  zone.radius = std::sqrt(g / k2);
  zone.volume = ellipsoidVolume(aspect, zone.radius);
  return zone;
}

AblationZone ablationZoneAt(const std::vector<Vec3>& points, const Vec3& origin,
                            const Vec3& direction, double aspect, double depth) {
  AblationZone zone;
  zone.depth = depth;
  if (points.empty()) return zone;
  const double k2 = aspect * aspect;
  double s2 = 0;
  for (const Vec3& q : points) {
    const Vec3 d = q - origin;
    const double a = d.dot(direction);
    const double r2 = std::max(0.0, d.squaredNorm() - a * a);
    s2 = std::max(s2, (a - depth) * (a - depth) / k2 + r2);
  }
  zone.radius = std::sqrt(s2);
  zone.volume = ellipsoidVolume(aspect, zone.radius);
  return zone;
}

double ablationCost(double target_volume, double ablation_volume) {
  if (!(ablation_volume > 0)) return 1;
  return std::clamp(1 - target_volume / ablation_volume, 0.0, 1.0);
}

double proximityCost(double clearance, double reach) {
  if (!(clearance < kInfinity)) return 0;
  return std::clamp(1 - clearance / reach, 0.0, 1.0);
}

const char* constraintName(StrictConstraint constraint) {
  switch (constraint) {
    case StrictConstraint::kIncidence:
      return "incidence";
    case StrictConstraint::kMaxDepth:
      return "max depth";
    case StrictConstraint::kTipInTarget:
      return "tip in target";
    case StrictConstraint::kSkinCrossing:
      return "skin";
    case StrictConstraint::kBoneClearance:
      return "bones";
    case StrictConstraint::kVesselClearance:
      return "vessels";
    case StrictConstraint::kOrganClearance:
      return "organs";
  }
  return "?";
}

StaticEnvironment::StaticEnvironment(PlanningGeometry geometry, PlanningParameters parameters)
    : geometry_(std::move(geometry)), parameters_(parameters) {
  const PlanningParameters& p = parameters_;
  if (geometry_.skin.triangles.empty())
    throw std::invalid_argument("static planner: the skin has no triangles");
  if (geometry_.target.triangles.empty())
    throw std::invalid_argument("static planner: the target has no triangles");
  if (!(p.needle_radius > 0) || !(p.max_depth > 0) || !(p.ablation_margin >= 0) ||
      !(p.ablation_aspect >= 1) || !(p.vessel_distance > 0) || !(p.bone_distance > 0) ||
      !(p.max_incidence > 0 && p.max_incidence < std::numbers::pi / 2))
    throw std::invalid_argument("static planner: a planning parameter is out of its range");
  if (!(p.weights[0] >= 0 && p.weights[1] >= 0 && p.weights[2] >= 0 && p.weights[3] >= 0) ||
      !(p.weights[0] + p.weights[1] + p.weights[2] + p.weights[3] > 0))
    throw std::invalid_argument("static planner: the weights must be >= 0 and not all 0");
  target_volume_ = enclosedVolume(geometry_.target.points, geometry_.target.triangles);
  if (!(target_volume_.volume > 0))
    throw std::invalid_argument("static planner: the target (" + geometry_.target.name +
                                ") encloses no volume");
  skin_ = SurfaceIndex(geometry_.skin);
  target_ = SurfaceIndex(geometry_.target);
  for (const TriangleSurface& s : geometry_.bones) bones_.emplace_back(s);
  for (const TriangleSurface& s : geometry_.vessels) vessels_.emplace_back(s);
  for (const TriangleSurface& s : geometry_.organs) organs_.emplace_back(s);
  ablation_set_ = inflateSurface(geometry_.target, p.ablation_margin);
  ablation_set_volume_ = enclosedVolume(ablation_set_.points, ablation_set_.triangles).volume;
  orientSkin();
}

void StaticEnvironment::orientSkin() {
  const TriangleSurface& skin = geometry_.skin;
  const std::size_t n = skin.triangles.size();
  // The triangles on each edge, with the direction they run along it.
  std::map<std::pair<Index, Index>, std::vector<std::pair<Index, bool>>> edges;
  for (Index t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) {
      const Index u = skin.triangles[t][k], v = skin.triangles[t][(k + 1) % 3];
      edges[{std::min(u, v), std::max(u, v)}].push_back({t, u < v});
    }
  std::vector<std::vector<std::pair<Index, bool>>> neighbours(n);  // (triangle, same direction)
  for (const auto& [edge, uses] : edges) {
    if (uses.size() != 2) continue;  // a border, or a non-manifold edge: no propagation
    const bool same = uses[0].second == uses[1].second;
    neighbours[uses[0].first].push_back({uses[1].first, same});
    neighbours[uses[1].first].push_back({uses[0].first, same});
  }
  // Consistent orientation per connected piece (flip[t]: reverse t), by breadth-first search;
  // two triangles agree when they run along their common edge in opposite directions.
  std::vector<int> flip(n, -1);
  std::vector<Index> queue;
  std::vector<signed char> sign(n, 1);
  const Vec3& c = targetCentre();
  for (Index seed = 0; seed < n; ++seed) {
    if (flip[seed] >= 0) continue;
    queue.assign(1, seed);
    flip[seed] = 0;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const Index t = queue[head];
      for (const auto& [other, same] : neighbours[t]) {
        if (flip[other] >= 0) continue;
        flip[other] = same ? 1 - flip[t] : flip[t];
        queue.push_back(other);
      }
    }
    // Turn the piece so that it faces away from the target: its solid angle seen from C is
    // positive then (the tie-break for a piece seen edge-on: its area-weighted normals).
    double solid = 0, facing = 0;
    for (Index t : queue) {
      const Triangle& tri = skin.triangles[t];
      const Vec3 &a = skin.points[tri[0]], &b = skin.points[tri[1]], &d = skin.points[tri[2]];
      const double s = flip[t] ? -1.0 : 1.0;
      solid += s * solidAngle(a - c, b - c, d - c);
      facing += s * (b - a).cross(d - a).dot((a + b + d) / 3 - c);
    }
    const bool turn = std::abs(solid) > 1e-9 ? solid < 0 : facing < 0;
    for (Index t : queue) sign[t] = static_cast<signed char>((flip[t] != 0) != turn ? -1 : 1);
  }
  skin_normals_.assign(skin.points.size(), Vec3::Zero());
  for (Index t = 0; t < n; ++t) {
    const Triangle& tri = skin.triangles[t];
    const Vec3 normal = sign[t] * (skin.points[tri[1]] - skin.points[tri[0]])
                                      .cross(skin.points[tri[2]] - skin.points[tri[0]]);
    for (Index v : tri) skin_normals_[v] += normal;
  }
  for (Vec3& v : skin_normals_)
    if (v.norm() > 0) v.normalize();
  skin_sign_ = std::move(sign);
}

Vec3 StaticEnvironment::projectOnSkin(const Vec3& p) const { return skin_.closestPoint(p).point; }

Vec3 StaticEnvironment::skinNormal(const Vec3& on_skin) const {
  const SurfacePoint s = skin_.closestPoint(on_skin);
  const Triangle& tri = geometry_.skin.triangles[s.triangle];
  const Vec3 &a = geometry_.skin.points[tri[0]], &b = geometry_.skin.points[tri[1]],
             &c = geometry_.skin.points[tri[2]];
  const Vec3 w = barycentric(s.point, a, b, c);
  const Vec3 n =
      w[0] * skin_normals_[tri[0]] + w[1] * skin_normals_[tri[1]] + w[2] * skin_normals_[tri[2]];
  if (n.norm() > 1e-6) return n.normalized();
  return skin_sign_[s.triangle] * s.normal;
}

double StaticEnvironment::plannedDepth(const Vec3& entry, const Vec3& direction) const {
  return ablationZone(entry, direction).depth;
}

AblationZone StaticEnvironment::ablationZone(const Vec3& entry, const Vec3& direction) const {
  return fitAblationZone(ablation_set_.points, entry, direction.normalized(),
                         parameters_.ablation_aspect);
}

std::optional<ConstraintViolation> StaticEnvironment::checkConstraints(const Vec3& entry,
                                                                       const Vec3& direction,
                                                                       double depth) const {
  if (auto v = checkIncidence(entry, direction)) return v;
  return checkAlongPath(entry, direction, depth);
}

std::optional<ConstraintViolation> StaticEnvironment::checkIncidence(const Vec3& entry,
                                                                     const Vec3& direction) const {
  const PlanningParameters& p = parameters_;
  const Vec3 v = direction.normalized();
  const double incidence = std::acos(std::clamp(-v.dot(skinNormal(entry)), -1.0, 1.0));
  if (incidence <= p.max_incidence) return std::nullopt;
  ConstraintViolation violation;
  violation.constraint = StrictConstraint::kIncidence;
  violation.where = entry;
  violation.value = incidence;
  violation.message = "enters " + degrees(incidence) + " from the skin's inward normal (" +
                      degrees(p.max_incidence) + " at most)";
  violation.tally = "enter more than " + degrees(p.max_incidence) + " from the skin's normal";
  return violation;
}

std::optional<ConstraintViolation> StaticEnvironment::checkAlongPath(const Vec3& entry,
                                                                     const Vec3& direction,
                                                                     double depth) const {
  const PlanningParameters& p = parameters_;
  const Vec3 v = direction.normalized();
  const Vec3 tip = entry + depth * v;
  ConstraintViolation violation;
  if (depth > p.max_depth) {
    violation.constraint = StrictConstraint::kMaxDepth;
    violation.where = tip;
    violation.value = depth;
    violation.message = "the tip would be " + millimetres(depth) + " deep, more than the " +
                        millimetres(p.max_depth) + " the needle reaches";
    violation.tally = "would be deeper than " + millimetres(p.max_depth);
    return violation;
  }
  if (!target_.contains(tip)) {
    violation.constraint = StrictConstraint::kTipInTarget;
    violation.where = tip;
    violation.value = depth;
    violation.message =
        "the tip " + pointMm(tip) + " is outside the target (" + geometry_.target.name + ")";
    violation.tally = "end outside the target (" + geometry_.target.name + ")";
    return violation;
  }
  if (depth > kSkinIgnoredLength) {
    const SegmentContact c = skin_.firstContact(entry + kSkinIgnoredLength * v, tip, 0);
    if (c.found) {
      violation.constraint = StrictConstraint::kSkinCrossing;
      violation.obstacle = geometry_.skin.name;
      violation.crossed = true;
      violation.where = c.point;
      violation.value = (c.point - entry).norm();
      violation.message = "comes out through the skin (" + geometry_.skin.name + ") at " +
                          pointMm(c.point) + ", " + millimetres(violation.value) +
                          " from the entry";
      violation.tally = "cross the skin again (" + geometry_.skin.name + ")";
      return violation;
    }
  }
  const struct {
    StrictConstraint constraint;
    const std::vector<SurfaceIndex>* indexes;
    const std::vector<TriangleSurface>* surfaces;
  } groups[] = {{StrictConstraint::kBoneClearance, &bones_, &geometry_.bones},
                {StrictConstraint::kVesselClearance, &vessels_, &geometry_.vessels},
                {StrictConstraint::kOrganClearance, &organs_, &geometry_.organs}};
  for (const auto& group : groups) {
    // The surface the shaft meets first along the path.
    SegmentContact first;
    std::size_t which = 0;
    for (std::size_t i = 0; i < group.indexes->size(); ++i) {
      const SegmentContact c = (*group.indexes)[i].firstContact(entry, tip, p.needle_radius);
      if (c.found && (!first.found || c.segment_parameter < first.segment_parameter)) {
        first = c;
        which = i;
      }
    }
    if (!first.found) continue;
    // Whether the axis crosses it (and where first), or how near it passes.
    const SurfaceIndex& index = (*group.indexes)[which];
    const SegmentSurfaceDistance nearest = index.segmentDistance(entry, tip, p.needle_radius);
    const double distance = nearest.found() ? nearest.distance : first.distance;
    const std::string& name = (*group.surfaces)[which].name;
    const std::string kind = obstacleKind(group.constraint);
    violation.constraint = group.constraint;
    violation.obstacle = name;
    violation.crossed = distance <= components::kTouchTolerance;
    violation.value = distance;
    if (violation.crossed) {
      const SegmentContact crossing = index.firstContact(entry, tip, 0);
      violation.where = crossing.found ? crossing.point : nearest.on_segment;
      violation.message = "crosses " + kind + " (" + name + ") at " + pointMm(violation.where);
      violation.tally = "cross " + kind + " (" + name + ")";
    } else {
      violation.where = nearest.found() ? nearest.on_segment : first.point;
      violation.message = "passes " + millimetres(distance) + " from " + kind + " (" + name +
                          "), within the needle's radius " + millimetres(p.needle_radius) +
                          ", at " + pointMm(violation.where);
      violation.tally =
          "pass within " + millimetres(p.needle_radius) + " of " + kind + " (" + name + ")";
    }
    return violation;
  }
  return std::nullopt;
}

CostTerms StaticEnvironment::costs(const Vec3& entry, const Vec3& direction,
                                   const AblationZone& ablation, double* vessel_clearance,
                                   double* bone_clearance) const {
  const PlanningParameters& p = parameters_;
  const Vec3 v = direction.normalized();
  const Vec3 tip = entry + ablation.depth * v;
  // Only distances under reach + the needle's radius matter: bounded queries.
  auto clearance = [&](const std::vector<SurfaceIndex>& indexes, double reach) {
    double bound = reach + p.needle_radius;
    double best = kInfinity;
    for (const SurfaceIndex& index : indexes) {
      const SegmentSurfaceDistance d = index.segmentDistance(entry, tip, bound);
      if (d.found() && d.distance < best) best = bound = d.distance;
    }
    return best < kInfinity ? std::max(0.0, best - p.needle_radius) : kInfinity;
  };
  const double vc = clearance(vessels_, p.vessel_distance);
  const double bc = clearance(bones_, p.bone_distance);
  if (vessel_clearance) *vessel_clearance = vc;
  if (bone_clearance) *bone_clearance = bc;
  CostTerms terms;
  terms.vessels = proximityCost(vc, p.vessel_distance);
  terms.bones = proximityCost(bc, p.bone_distance);
  terms.ablation = ablationCost(ablation_set_volume_, ablation.volume);
  terms.depth = depthCost(ablation.depth, p.max_depth);
  terms.total = weightedCost(terms, p.weights);
  return terms;
}

PathEvaluation StaticEnvironment::evaluate(const Vec3& entry, const Vec3& direction) const {
  PathEvaluation e;
  const Vec3 v = direction.normalized();
  e.settings.entry = entry;
  e.settings.direction = v;
  e.violation = checkIncidence(entry, v);
  if (e.violation) return e;  // f = 1
  e.ablation = ablationZone(entry, v);
  e.settings.depth = e.ablation.depth;
  e.violation = checkAlongPath(entry, v, e.ablation.depth);
  if (e.violation) return e;
  e.terms = costs(entry, v, e.ablation, &e.vessel_clearance, &e.bone_clearance);
  return e;
}

}  // namespace haystack::planning
