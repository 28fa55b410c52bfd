#include "tools/phantom/anatomy.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "tools/phantom/random.h"

namespace haystack::tools::phantom {

namespace {

constexpr double kPi = std::numbers::pi;

// Table 1 (diameters in mm, volumes in mm³).
const std::array<TumourSpec, 12> kTableOne = {{
    {0.014, 180e-9, false, true},
    {0.016, 397e-9, false, false},
    {0.016, 397e-9, true, false},
    {0.014, 198e-9, false, false},
    {0.014, 147e-9, true, false},
    {0.025, 885e-9, true, true},
    {0.018, 335e-9, false, false},
    {0.013, 128e-9, true, true},
    {0.017, 525e-9, true, true},
    {0.017, 275e-9, true, false},
    {0.016, 372e-9, false, false},
    {0.013, 218e-9, true, true},
}};

// The vessel trees' nodes in the unwarped ellipsoid's normalised frame (x/a, y/b, z/c), and
// their branches (node indices, radii at the first and last node, m). Drawn after the usual
// anatomy: the vena cava along y behind the right-middle liver; three hepatic veins fanning out
// from its upper end (right, middle, left) with side branches towards the anterior surface; the
// portal vein entering at the hilum (low, caudal) and splitting into right and left branches,
// each with two sub-branches.
struct NodeSpec {
  double x, y, z;
  bool fixed;  // roots and the cava: not jittered
};
const std::vector<NodeSpec> kNodes = {
    // vena cava 0-3
    {-0.20, -0.62, -0.38, true},
    {-0.20, -0.20, -0.42, true},
    {-0.18, 0.25, -0.40, true},
    {-0.15, 0.60, -0.32, true},
    // hepatic veins: right 4-6, middle 7-9, left 10-12, side branches' ends 13-14
    {-0.45, 0.35, -0.10, false},
    {-0.70, 0.10, 0.05, false},
    {-0.82, -0.15, 0.10, false},
    {-0.15, 0.20, 0.00, false},
    {-0.20, -0.20, 0.30, false},
    {-0.25, -0.45, 0.50, false},
    {0.15, 0.45, -0.05, false},
    {0.45, 0.30, 0.15, false},
    {0.68, 0.15, 0.25, false},
    {-0.60, 0.30, 0.40, false},
    {0.05, -0.05, 0.55, false},
    // portal vein: trunk 15-17, right 18, right anterior 19-20, right posterior 21-22,
    // left 23-24, left lateral 25-26, left medial 27-28
    {-0.05, -0.60, -0.45, true},
    {-0.10, -0.30, -0.30, false},
    {-0.12, -0.12, -0.22, false},
    {-0.40, -0.10, -0.12, false},
    {-0.55, -0.30, 0.20, false},
    {-0.62, -0.45, 0.50, false},
    {-0.65, 0.15, -0.25, false},
    {-0.80, 0.25, -0.20, false},
    {0.20, -0.15, -0.10, false},
    {0.40, -0.20, 0.00, false},
    {0.62, -0.35, 0.15, false},
    {0.75, -0.30, 0.20, false},
    {0.35, -0.40, 0.35, false},
    {0.30, -0.50, 0.55, false},
};
struct BranchSpec {
  int tree;  // 0 portal, 1 hepatic, 2 cava
  std::vector<int> nodes;
  double r0, r1;  // m
};
const std::vector<BranchSpec> kBranches = {
    {2, {0, 1, 2, 3}, 0.0085, 0.0085}, {1, {3, 4, 5, 6}, 0.0055, 0.0025},
    {1, {3, 7, 8, 9}, 0.0055, 0.0025}, {1, {3, 10, 11, 12}, 0.0050, 0.0025},
    {1, {4, 13}, 0.0030, 0.0020},      {1, {7, 14}, 0.0030, 0.0020},
    {0, {15, 16, 17}, 0.0065, 0.0060}, {0, {17, 18}, 0.0050, 0.0045},
    {0, {18, 19, 20}, 0.0035, 0.0020}, {0, {18, 21, 22}, 0.0035, 0.0020},
    {0, {17, 23, 24}, 0.0045, 0.0040}, {0, {24, 25, 26}, 0.0030, 0.0020},
    {0, {24, 27, 28}, 0.0030, 0.0020},
};
const std::array<const char*, 3> kTreeNames = {"portal_vein", "hepatic_veins", "vena_cava"};

/// Catmull-Rom through `nodes`, at most `step` between samples.
std::vector<Vec3> smooth(const std::vector<Vec3>& nodes, double step, std::vector<double>* s) {
  std::vector<Vec3> out{nodes.front()};
  s->assign(1, 0.0);
  const int n = int(nodes.size());
  for (int i = 0; i + 1 < n; ++i) {
    const Vec3 p0 = nodes[std::max(0, i - 1)], p1 = nodes[i], p2 = nodes[i + 1],
               p3 = nodes[std::min(n - 1, i + 2)];
    const int pieces = std::max(1, int(std::ceil((p2 - p1).norm() / step)));
    for (int j = 1; j <= pieces; ++j) {
      const double t = double(j) / pieces, t2 = t * t, t3 = t2 * t;
      out.push_back(0.5 * (2 * p1 + (-p0 + p2) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t2 +
                           (-p0 + 3 * p1 - 3 * p2 + p3) * t3));
      s->push_back(i + t);
    }
  }
  return out;
}

/// The support function of the ellipsoid: how far its surface reaches along unit `d`.
double reach(const std::array<Vec3, 3>& axes, const Vec3& radii, const Vec3& d) {
  double sum = 0;
  for (int k = 0; k < 3; ++k) sum += std::pow(radii[k] * axes[k].dot(d), 2);
  return std::sqrt(sum);
}

/// A uniformly random rotation (Shoemake's method), as three orthonormal axes.
std::array<Vec3, 3> randomAxes(Random& random) {
  const double u1 = random.uniform(), u2 = random.uniform(), u3 = random.uniform();
  const Eigen::Quaterniond q(
      std::sqrt(u1) * std::cos(2 * kPi * u3), std::sqrt(1 - u1) * std::sin(2 * kPi * u2),
      std::sqrt(1 - u1) * std::cos(2 * kPi * u2), std::sqrt(u1) * std::sin(2 * kPi * u3));
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  return {r.col(0), r.col(1), r.col(2)};
}

/// The tumour's surface points: the unit points `unit` on its ellipsoid, scaled by `scale`.
std::vector<Vec3> onTumour(const Tumour& t, const std::vector<Vec3>& unit, double scale = 1) {
  std::vector<Vec3> out;
  out.reserve(unit.size());
  for (const Vec3& u : unit) {
    Vec3 p = t.centre;
    for (int k = 0; k < 3; ++k) p += scale * t.radii[k] * u[k] * t.axes[k];
    out.push_back(p);
  }
  return out;
}

/// Distance from the segment a-b to `p`.
double segmentDistance(const Vec3& a, const Vec3& b, const Vec3& p) {
  const Vec3 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

}  // namespace

const TumourSpec& tableOne(int k) {
  if (k < 1 || k > 12) throw AnatomyError("dataset numbers are 1 to 12");
  return kTableOne[k - 1];
}

Vec3 LiverPose::toWorld(const Vec3& local) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * local[0] - s * local[1] + offset[0], s * local[0] + c * local[1] + offset[1],
          local[2] + offset[2]};
}

Vec3 LiverPose::toLocal(const Vec3& world) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double x = world[0] - offset[0], y = world[1] - offset[1];
  return {c * x + s * y, -s * x + c * y, world[2] - offset[2]};
}

double LiverPose::implicit(const Vec3& world) const {
  const Vec3 p = mesh::unwarpOrgan(toLocal(world), shape);
  double f = 0;
  for (int k = 0; k < 3; ++k) f += std::pow(p[k] / shape.semi_axes[k], 2);
  return f;
}

double vesselDistance(const std::vector<VesselTree>& trees, const Vec3& q, std::string* tree) {
  const Vec3 p = q;
  double best = std::numeric_limits<double>::infinity();
  for (const VesselTree& t : trees)
    for (const VesselBranch& b : t.branches)
      for (std::size_t i = 0; i + 1 < b.centreline.size(); ++i) {
        const Vec3 a = b.centreline[i], ab = b.centreline[i + 1] - a;
        const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        const double d =
            (a + s * ab - p).norm() - (b.radius[i] + s * (b.radius[i + 1] - b.radius[i]));
        if (d < best) {
          best = d;
          if (tree) *tree = t.name;
        }
      }
  return best;
}

double skinDistance(const mesh::SlabShape& wall, const Vec3& p) {
  return wall.outer_radius - std::hypot(p[1], p[2] + wall.outer_radius);
}

mesh::SurfaceMesh tumourSurface(const Tumour& tumour, int levels) {
  mesh::SurfaceMesh unit = mesh::icosphere(levels);
  mesh::SurfaceMesh out = unit;
  auto place = [&](double scale) {
    const auto p = onTumour(tumour, unit.points, scale);
    for (std::size_t i = 0; i < p.size(); ++i) out.points[i] = p[i];
  };
  place(1);
  // Centred volumes scale as the cube of the radii.
  place(std::cbrt(tumour.spec.volume / mesh::enclosedVolume(out)));
  return out;
}

mesh::SurfaceMesh vesselSurface(const VesselTree& tree, int around) {
  mesh::SurfaceMesh out;
  for (const VesselBranch& b : tree.branches) {
    const std::size_t n = b.centreline.size(), base = out.points.size();
    std::vector<Vec3> c;
    for (const Vec3& p : b.centreline) c.push_back(p);
    // Sections in frames carried along the centreline by parallel transport (no twist).
    Vec3 tangent = (c[1] - c[0]).normalized();
    Vec3 normal = tangent.unitOrthogonal();
    for (std::size_t j = 0; j < n; ++j) {
      const Vec3 next_tangent =
          (j == 0) ? tangent
                   : (j + 1 == n ? (c[j] - c[j - 1]) : (c[j + 1] - c[j - 1])).normalized();
      normal = (normal - normal.dot(next_tangent) * next_tangent).normalized();
      tangent = next_tangent;
      const Vec3 binormal = tangent.cross(normal);
      for (int i = 0; i < around; ++i) {
        const double phi = 2 * kPi * i / around;
        out.points.push_back(c[j] +
                             b.radius[j] * (std::cos(phi) * normal + std::sin(phi) * binormal));
      }
    }
    auto vertex = [&](std::size_t j, int i) { return base + j * around + i % around; };
    // (a, b, c): a→b around the section (from the normal to the binormal, counter-clockwise
    // about the tangent), a→c along the tube: (b - a) × (c - a) points outwards.
    for (std::size_t j = 0; j + 1 < n; ++j)
      for (int i = 0; i < around; ++i) {
        const std::size_t v00 = vertex(j, i), v01 = vertex(j, i + 1), v10 = vertex(j + 1, i),
                          v11 = vertex(j + 1, i + 1);
        out.triangles.push_back({v00, v01, v10});
        out.triangles.push_back({v01, v11, v10});
      }
    for (int end = 0; end < 2; ++end) {
      const std::size_t j = end == 0 ? 0 : n - 1;
      const std::size_t centre = out.points.size();
      out.points.push_back(b.centreline[j]);
      for (int i = 0; i < around; ++i) {
        if (end == 0)
          out.triangles.push_back({centre, vertex(j, i + 1), vertex(j, i)});
        else
          out.triangles.push_back({centre, vertex(j, i), vertex(j, i + 1)});
      }
    }
  }
  return out;
}

Anatomy makeAnatomy(std::uint32_t seed, int patient) {
  if (patient < 1 || patient > 4) throw AnatomyError("patients are numbered 1 to 4");
  Anatomy a;
  a.patient = patient;
  a.seed = seed;
  Random random(seed * 4u + std::uint32_t(patient - 1) * 2654435761u);

  // Body: the wall's curvature and thickness.
  a.wall.outer_radius = random.uniform(0.15, 0.19);
  a.wall.thickness = random.uniform(0.018, 0.026);
  a.wall.length = 0.30;
  a.wall.outer_arc = 0.24;

  // Liver: size, shape, turn and shift; then lowered until it clears the wall's inner surface
  // by `gap` everywhere (sampled on the warped ellipsoid's surface).
  LiverPose& liver = a.liver;
  liver.shape.semi_axes = {random.uniform(0.09, 0.11), random.uniform(0.065, 0.08),
                           random.uniform(0.045, 0.055)};
  liver.shape.taper = random.uniform(0.2, 0.35);
  liver.shape.narrowing = random.uniform(0.05, 0.15);
  liver.shape.lift = random.uniform(0.005, 0.012);
  liver.yaw = random.uniform(-0.12, 0.12);
  liver.offset = {random.uniform(-0.02, 0.02), random.uniform(-0.015, 0.01), 0};
  const double gap = random.uniform(0.008, 0.010);
  const double inner = a.wall.outer_radius - a.wall.thickness - gap;
  double lowest = std::numeric_limits<double>::infinity();
  Vec3 lo{1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9};
  Vec3 rightmost{1e9, 0, 0};  // the surface's point of least x: the right lobe's end
  Vec3 leftmost{-1e9, 0, 0};  // of largest x: the left lobe's end
  for (int i = 0; i <= 100; ++i)
    for (int j = 0; j < 200; ++j) {
      const double th = kPi * i / 100, ph = 2 * kPi * j / 200;
      const auto& s = liver.shape.semi_axes;
      const Vec3 w =
          liver.toWorld(mesh::warpOrgan({s[0] * std::sin(th) * std::cos(ph),
                                         s[1] * std::sin(th) * std::sin(ph), s[2] * std::cos(th)},
                                        liver.shape));
      if (std::abs(w[1]) >= inner) throw AnatomyError("the liver is wider than the body");
      lowest =
          std::min(lowest, std::sqrt(inner * inner - w[1] * w[1]) - a.wall.outer_radius - w[2]);
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], w[k]), hi[k] = std::max(hi[k], w[k]);
      if (w[0] < rightmost[0]) rightmost = w;
      if (w[0] > leftmost[0]) leftmost = w;
    }
  liver.offset[2] = lowest;
  lo[2] += lowest, hi[2] += lowest;
  rightmost[2] += lowest;
  leftmost[2] += lowest;

  // Ribs in this body's wall.
  a.ribs.slab = a.wall;
  a.ribs.radius = random.uniform(0.0045, 0.0055);
  a.ribs.spacing = random.uniform(0.020, 0.024);
  a.ribs.first_y = random.uniform(0.036, 0.044);
  a.ribs.droop = random.uniform(0.010, 0.020);
  try {
    (void)mesh::generateRibs(a.ribs);  // validates the layout
  } catch (const mesh::RibError& e) {
    throw AnatomyError(std::string("ribs: ") + e.what());
  }

  // Vessels: jitter the nodes, pull each in until its tube stays 2 mm inside the liver.
  std::vector<Vec3> nodes;
  for (const NodeSpec& n : kNodes) {
    Vec3 v(n.x, n.y, n.z);
    if (!n.fixed)
      for (int k = 0; k < 3; ++k) v[k] += random.uniform(-0.04, 0.04);
    nodes.push_back(v);
  }
  auto world = [&](const Vec3& n) {
    const auto& s = liver.shape.semi_axes;
    return Vec3(
        liver.toWorld(mesh::warpOrgan({n.x() * s[0], n.y() * s[1], n.z() * s[2]}, liver.shape)));
  };
  for (int tree = 0; tree < 3; ++tree) a.vessels.push_back({kTreeNames[tree], {}});
  for (const BranchSpec& spec : kBranches) {
    std::vector<Vec3> w;
    for (int index : spec.nodes) {
      const double radius = spec.r0;
      for (int iteration = 0; iteration < 40; ++iteration) {
        bool inside = true;
        const Vec3 p = world(nodes[index]);
        for (int k = 0; k < 6; ++k) {
          Vec3 q = p;
          q[k / 2] += (k % 2 ? 1 : -1) * (radius + 0.002);
          inside &= liver.implicit(q) < 1;
        }
        if (inside) break;
        nodes[index] *= 0.97;
      }
      w.push_back(world(nodes[index]));
    }
    std::vector<double> s;
    VesselBranch branch;
    for (const Vec3& p : smooth(w, 0.004, &s)) branch.centreline.push_back(p);
    const double last = double(spec.nodes.size() - 1);
    for (double t : s) branch.radius.push_back(spec.r0 + (spec.r1 - spec.r0) * t / last);
    a.vessels[spec.tree].branches.push_back(std::move(branch));
  }

  // Fixed regions, balls where the paper anchors the liver (§5.1): the hilum (the portal vein's
  // entry), both ends of the vena cava (the hepatic veins' outlet at the top, the infrahepatic
  // cava at the bottom) and the lobes' ends (the right and left triangular ligaments). About 4% of
  // the nodes: the organ can turn and shift about them. The ligaments hold by springs of 20 N/m
  // per node (400-1,100 N/m per ligament with its 20-56 nodes: a few mm under the needle's 1 N;
  // our choice, docs/deformation.md §2).
  constexpr double kVesselAnchor = 0.015, kLigamentAnchor = 0.02;  // m
  constexpr double kLigamentStiffness = 20;                        // N/m per node
  const auto& cava = a.vessels[2].branches[0].centreline;
  a.fixed.push_back({"hilum", a.vessels[0].branches[0].centreline.front(), kVesselAnchor});
  a.fixed.push_back({"hepatic_veins_outlet", cava.back(), kVesselAnchor});
  a.fixed.push_back({"infrahepatic_vena_cava", cava.front(), kVesselAnchor});
  a.fixed.push_back({"right_triangular_ligament", rightmost, kLigamentAnchor, kLigamentStiffness});
  a.fixed.push_back({"left_triangular_ligament", leftmost, kLigamentAnchor, kLigamentStiffness});

  // Tumours: rejection sampling, each constraint checked on 162 points of the surface.
  const std::vector<Vec3> probe = mesh::icosphere(2).points;
  std::vector<std::pair<const VesselBranch*, std::size_t>> segments;
  for (const VesselTree& t : a.vessels)
    for (const VesselBranch& b : t.branches)
      for (std::size_t i = 0; i + 1 < b.centreline.size(); ++i) segments.push_back({&b, i});
  const double half_angle = a.wall.outer_arc / 2 / a.wall.outer_radius;
  for (int m = 0; m < 3; ++m) {
    const int k = 3 * (patient - 1) + m + 1;
    Tumour t;
    t.dataset = k;
    t.spec = tableOne(k);
    bool placed = false;
    for (int attempt = 0; attempt < 200000 && !placed; ++attempt) {
      const double ra = t.spec.diameter / 2;
      const double bc = 3 * t.spec.volume / (4 * kPi * ra);
      const double rb = std::min(ra, std::sqrt(bc * random.uniform(1.0, 1.6)));
      t.radii = {ra, rb, bc / rb};
      const auto axes = randomAxes(random);
      Vec3 centre;
      if (t.spec.close_to_vessels) {
        const auto [branch, i] = segments[random.index(segments.size())];
        const Vec3 p0 = branch->centreline[i], p1 = branch->centreline[i + 1];
        const double s = random.uniform();
        const Vec3 axis = (p1 - p0).normalized();
        const Vec3 u = axis.unitOrthogonal(), v = axis.cross(u);
        const double phi = random.uniform(0, 2 * kPi);
        const Vec3 d = std::cos(phi) * u + std::sin(phi) * v;
        const double r = branch->radius[i] + s * (branch->radius[i + 1] - branch->radius[i]);
        centre =
            p0 + s * (p1 - p0) + (r + random.uniform(0.001, 0.0035) + reach(axes, t.radii, d)) * d;
      } else {
        centre = Vec3(random.uniform(lo[0], hi[0]), random.uniform(lo[1], hi[1]),
                      random.uniform(lo[2], hi[2]));
      }
      t.centre = centre;
      for (int j = 0; j < 3; ++j) t.axes[j] = axes[j];
      // The straight approach: along the skin's normal, through the wall's axis.
      const Vec3 radial(0, centre.y(), centre.z() + a.wall.outer_radius);
      const double rho = radial.norm();
      const double angle = std::atan2(radial.y(), radial.z());
      if (std::abs(centre.x()) > a.wall.length / 2 - 0.04 ||
          std::abs(angle) > half_angle - 0.04 / a.wall.outer_radius)
        continue;
      const auto surface = onTumour(t, probe);
      bool ok = true;
      double skin = std::numeric_limits<double>::infinity();
      for (const Vec3& p : surface) {
        ok &= liver.implicit(p + 0.003 * (p - centre).normalized()) < 1;
        skin = std::min(skin, skinDistance(a.wall, p));
      }
      if (!ok) continue;
      if (t.spec.close_to_skin ? skin > kCloseToSkin - 0.002 : skin < kFarFromSkin + 0.002)
        continue;
      const Vec3 out = radial / rho;
      const Vec3 entry(centre.x(), a.wall.outer_radius * out.y(),
                       a.wall.outer_radius * out.z() - a.wall.outer_radius);
      double ribs = std::numeric_limits<double>::infinity();
      for (int r = 0; r < a.ribs.count; ++r)
        for (double x = centre.x() - 0.03; x <= centre.x() + 0.03; x += 0.001) {
          if (std::abs(x) > a.ribs.half_length) continue;
          ribs =
              std::min(ribs, segmentDistance(entry, centre, Vec3(mesh::ribCentre(a.ribs, r, x))) -
                                 a.ribs.radius);
        }
      if (ribs < 0.004) continue;
      double vessel = std::numeric_limits<double>::infinity();
      std::string nearest;
      for (const Vec3& p : surface) {
        std::string name;
        const double d = vesselDistance(a.vessels, p, &name);
        if (d < vessel) vessel = d, nearest = name;
      }
      if (t.spec.close_to_vessels ? (vessel < 0.0005 || vessel > kCloseToVessel - 0.0005)
                                  : vessel < kFarFromVessel + 0.001)
        continue;
      t.entry = entry;
      t.direction = -out;
      t.depth = a.wall.outer_radius - rho;
      t.rib_clearance = ribs;
      placed = true;
    }
    if (!placed)
      throw AnatomyError("DS" + std::to_string(k) + ": no tumour position satisfies Table 1");
    // The final measures, on the triangulated surface that will be written.
    t.vessel_distance = std::numeric_limits<double>::infinity();
    t.skin_distance = std::numeric_limits<double>::infinity();
    for (const Vec3& p : tumourSurface(t).points) {
      std::string name;
      const double d = vesselDistance(a.vessels, p, &name);
      if (d < t.vessel_distance) t.vessel_distance = d, t.nearest_vessel = name;
      t.skin_distance = std::min(t.skin_distance, skinDistance(a.wall, p));
    }
    a.tumours[m] = t;
  }
  return a;
}

}  // namespace haystack::tools::phantom
