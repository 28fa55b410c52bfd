#include "components/mapping/barycentric_mapping.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "framework/node.h"

namespace haystack::components {

namespace {

/// Squared distance from p to the triangle (a, b, c) (Ericson, Real-Time Collision Detection,
/// §5.1.5: the closest point by Voronoi regions).
double squaredDistanceToTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.squaredNorm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).squaredNorm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).squaredNorm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).squaredNorm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).squaredNorm();
}

/// The tetrahedra of the rest configuration, prepared for point location: the inverse of each
/// edge matrix [p1−p0 p2−p0 p3−p0], and a uniform grid of buckets listing the tetrahedra whose
/// bounding box meets each cell.
class TetrahedronLocator {
 public:
  TetrahedronLocator(const std::vector<Vec3>& x, const std::vector<Tetrahedron>& tets)
      : x_(x), tets_(tets) {
    const std::size_t n = tets.size();
    inverse_.resize(n);
    valid_.assign(n, 0);
    lo_ = Vec3::Constant(std::numeric_limits<double>::max());
    hi_ = -lo_;
    double extent_sum = 0;
    std::vector<Vec3> tlo(n), thi(n);
    for (std::size_t t = 0; t < n; ++t) {
      const auto& e = tets[t];
      Mat3 m;
      m << x[e[1]] - x[e[0]], x[e[2]] - x[e[0]], x[e[3]] - x[e[0]];
      const double scale = std::max({m.col(0).norm(), m.col(1).norm(), m.col(2).norm()});
      // Degenerate (flat) tetrahedra cannot hold a point: leave them out of the search.
      if (scale > 0 && std::abs(m.determinant()) > 1e-12 * scale * scale * scale) {
        inverse_[t] = m.inverse();
        valid_[t] = 1;
      }
      tlo[t] = thi[t] = x[e[0]];
      for (int k = 1; k < 4; ++k) {
        tlo[t] = tlo[t].cwiseMin(x[e[k]]);
        thi[t] = thi[t].cwiseMax(x[e[k]]);
      }
      lo_ = lo_.cwiseMin(tlo[t]);
      hi_ = hi_.cwiseMax(thi[t]);
      extent_sum += (thi[t] - tlo[t]).maxCoeff();
    }
    // Cells about the size of a tetrahedron, and not many more cells than tetrahedra.
    const Vec3 size = (hi_ - lo_).cwiseMax(1e-300);
    cell_ = std::max(extent_sum / static_cast<double>(n), 1e-300);
    while (true) {
      for (int k = 0; k < 3; ++k)
        dims_[k] = std::max(1, static_cast<int>(std::ceil(size[k] / cell_)));
      if (static_cast<double>(dims_[0]) * dims_[1] * dims_[2] <= 8.0 * static_cast<double>(n) + 64)
        break;
      cell_ *= 1.5;
    }
    const std::size_t cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
    start_.assign(cells + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<Index> fill;
      if (pass == 1) {
        for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
        entries_.resize(start_[cells]);
        fill.assign(start_.begin(), start_.end() - 1);
      }
      for (std::size_t t = 0; t < n; ++t) {
        if (!valid_[t]) continue;
        const auto a = cellOf(tlo[t]), b = cellOf(thi[t]);
        for (int i = a[0]; i <= b[0]; ++i)
          for (int j = a[1]; j <= b[1]; ++j)
            for (int k = a[2]; k <= b[2]; ++k) {
              const std::size_t c = linear(i, j, k);
              if (pass == 0)
                ++start_[c + 1];
              else
                entries_[fill[c]++] = static_cast<Index>(t);
            }
      }
    }
  }

  /// Barycentric coordinates of p in tetrahedron t (sum 1; all ≥ 0 inside).
  std::array<double, 4> coordinates(Index t, const Vec3& p) const {
    const Vec3 b = inverse_[t] * (p - x_[tets_[t][0]]);
    return {1.0 - b.sum(), b[0], b[1], b[2]};
  }

  /// The tetrahedron containing p, or the nearest one; `distance` is 0 inside, else metres.
  Index locate(const Vec3& p, double& distance) const {
    const auto c = cellOf(p);
    // Inside: the point's own cell lists every tetrahedron whose box contains it. Among several
    // (a point on a shared face), the one it is deepest in.
    Index best = kNone;
    double best_depth = -kInsideTolerance;
    for (Index e = start_[linear(c[0], c[1], c[2])]; e < start_[linear(c[0], c[1], c[2]) + 1];
         ++e) {
      const auto w = coordinates(entries_[e], p);
      const double depth = *std::min_element(w.begin(), w.end());
      if (depth >= best_depth) {
        best_depth = depth;
        best = entries_[e];
      }
    }
    if (best != kNone) {
      distance = 0;
      return best;
    }
    // Outside: rings of cells around p's cell until no farther ring can hold a closer one.
    double best_d2 = std::numeric_limits<double>::max();
    const int max_ring = std::max({dims_[0], dims_[1], dims_[2]});
    for (int r = 0; r <= max_ring; ++r) {
      for (int i = c[0] - r; i <= c[0] + r; ++i)
        for (int j = c[1] - r; j <= c[1] + r; ++j)
          for (int k = c[2] - r; k <= c[2] + r; ++k) {
            if (std::max({std::abs(i - c[0]), std::abs(j - c[1]), std::abs(k - c[2])}) != r)
              continue;  // inner rings were seen already
            if (i < 0 || j < 0 || k < 0 || i >= dims_[0] || j >= dims_[1] || k >= dims_[2])
              continue;
            const std::size_t cell = linear(i, j, k);
            for (Index e = start_[cell]; e < start_[cell + 1]; ++e) {
              const double d2 = squaredDistance(entries_[e], p);
              if (d2 < best_d2 || (d2 == best_d2 && entries_[e] < best)) {
                best_d2 = d2;
                best = entries_[e];
              }
            }
          }
      // Tetrahedra first met in ring r + 1 or beyond are at least r cells away.
      if (best != kNone && std::sqrt(best_d2) <= r * cell_) break;
    }
    distance = best == kNone ? 0 : std::sqrt(best_d2);
    return best;
  }

  static constexpr Index kNone = std::numeric_limits<Index>::max();

 private:
  // Points this close outside a face (in barycentric units) count as inside: round-off only.
  static constexpr double kInsideTolerance = 1e-12;

  double squaredDistance(Index t, const Vec3& p) const {
    const auto& e = tets_[t];
    const Vec3 &a = x_[e[0]], &b = x_[e[1]], &c = x_[e[2]], &d = x_[e[3]];
    return std::min({squaredDistanceToTriangle(p, a, b, c), squaredDistanceToTriangle(p, a, b, d),
                     squaredDistanceToTriangle(p, a, c, d), squaredDistanceToTriangle(p, b, c, d)});
  }
  std::array<int, 3> cellOf(const Vec3& p) const {
    std::array<int, 3> c{};
    for (int k = 0; k < 3; ++k) {
      const double f = std::floor((p[k] - lo_[k]) / cell_);
      c[k] = static_cast<int>(std::clamp(f, 0.0, static_cast<double>(dims_[k] - 1)));
    }
    return c;
  }
  std::size_t linear(int i, int j, int k) const {
    return (static_cast<std::size_t>(i) * dims_[1] + j) * dims_[2] + k;
  }

  const std::vector<Vec3>& x_;
  const std::vector<Tetrahedron>& tets_;
  std::vector<Mat3> inverse_;
  std::vector<char> valid_;
  Vec3 lo_, hi_;
  double cell_ = 1;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<Index> start_;    // (cells + 1) offsets into entries_
  std::vector<Index> entries_;  // tetrahedron indices, bucket by bucket
};

/// FNV-1a over the bytes of a vector of plain values (Vec3, Tetrahedron: no padding).
template <class T>
std::uint64_t hashOf(const std::vector<T>& values) {
  std::uint64_t h = 1469598103934665603ull;
  const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
  for (std::size_t i = 0; i < values.size() * sizeof(T); ++i) h = (h ^ bytes[i]) * 1099511628211ull;
  return h;
}

}  // namespace

bool BarycentricMapping::bind() {
  binding_ = std::make_shared<const Binding>();
  // As SOFA's, the input's topology is its node's or the nearest one above (a mapped copy of a
  // mesh has its parent's).
  BaseTopology* topology = in()->node()->get<BaseTopology>(Search::kUp);
  if (!topology) {
    error("no topology in the input's node " + in()->node()->path() + " or above" +
          " (add a MeshTopology or TetrahedronSetTopologyContainer beside " + in()->path() + ")");
    return false;
  }
  const auto& tets = topology->tetrahedra();
  if (tets.empty()) {
    error(topology->path() + " has no tetrahedra: only tetrahedral meshes are supported");
    return false;
  }
  const auto& x0 = in()->x0();
  for (const auto& t : tets)
    for (Index v : t)
      if (v >= x0.size()) {
        error(topology->path() + " refers to point " + std::to_string(v) + ", but the input " +
              in()->path() + " has " + std::to_string(x0.size()) + " points");
        return false;
      }

  const auto& points = *use_rest_position_ ? out()->x0() : out()->x();
  auto make = [&] {
    auto b = std::make_shared<Binding>();
    b->rest = x0;
    b->points = points;
    b->tetrahedra = tets;
    TetrahedronLocator locator(x0, tets);
    b->embeddings.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      double distance = 0;
      const Index t = locator.locate(points[i], distance);
      if (t == TetrahedronLocator::kNone) {
        b->degenerate = true;
        break;
      }
      if (distance > 0) {
        ++b->outside_count;
        b->largest_outside_distance = std::max(b->largest_outside_distance, distance);
      }
      b->embeddings[i] = {t, tets[t], locator.coordinates(t, points[i])};
    }
    return std::shared_ptr<const Binding>(std::move(b));
  };
  const std::string key = "barycentric:" + std::to_string(hashOf(x0)) + ":" +
                          std::to_string(x0.size()) + ":" + std::to_string(hashOf(tets)) + ":" +
                          std::to_string(tets.size()) + ":" + std::to_string(hashOf(points)) + ":" +
                          std::to_string(points.size());
  auto binding = node()->resources().getOrMake<Binding>(key, make);
  // The key is a hash: on the (unlikely) collision, compute without the cache.
  if (binding->rest != x0 || binding->tetrahedra != tets || binding->points != points)
    binding = make();
  if (binding->degenerate) {
    error(topology->path() + " has only degenerate (flat) tetrahedra");
    return false;
  }
  binding_ = std::move(binding);
  if (outsideCount() > 0) {
    std::string largest;
    detail::appendDouble(largest, largestOutsideDistance());
    info(std::to_string(outsideCount()) + " of " + std::to_string(points.size()) +
         " points are outside the tetrahedra of " + topology->path() +
         ": mapped to the nearest tetrahedron with extrapolated coordinates (largest distance " +
         largest + " m)");
  }
  return true;
}

void BarycentricMapping::apply() {
  const auto& embeddings = binding_->embeddings;
  const auto& xin = in()->x();
  const auto& vin = in()->vec(DerivVec::kVelocity);
  auto& xout = out()->x();
  auto& vout = out()->vec(DerivVec::kVelocity);
  for (std::size_t i = 0; i < embeddings.size(); ++i) {
    const auto& e = embeddings[i];
    Vec3 x = Vec3::Zero(), v = Vec3::Zero();
    for (int k = 0; k < 4; ++k) {
      x += e.weights[k] * xin[e.nodes[k]];
      v += e.weights[k] * vin[e.nodes[k]];
    }
    xout[i] = x;
    vout[i] = v;
  }
}

void BarycentricMapping::applyJ() {
  const auto& embeddings = binding_->embeddings;
  const auto& din = in()->vec(DerivVec::kDx);
  auto& dout = out()->vec(DerivVec::kDx);
  for (std::size_t i = 0; i < embeddings.size(); ++i) {
    const auto& e = embeddings[i];
    Vec3 d = Vec3::Zero();
    for (int k = 0; k < 4; ++k) d += e.weights[k] * din[e.nodes[k]];
    dout[i] = d;
  }
}

void BarycentricMapping::applyJT(DerivVec id) {
  const auto& embeddings = binding_->embeddings;
  const auto& fout = out()->vec(id);
  auto& fin = in()->vec(id);
  for (std::size_t i = 0; i < embeddings.size(); ++i) {
    const auto& e = embeddings[i];
    for (int k = 0; k < 4; ++k) fin[e.nodes[k]] += e.weights[k] * fout[i];
  }
}

void BarycentricMapping::getJ(Eigen::SparseMatrix<double>& J) const {
  const auto& embeddings = binding_->embeddings;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(embeddings.size() * 12);
  for (std::size_t i = 0; i < embeddings.size(); ++i) {
    const auto& e = embeddings[i];
    for (int k = 0; k < 4; ++k)
      for (int d = 0; d < 3; ++d)
        triplets.emplace_back(static_cast<int>(3 * i + d), static_cast<int>(3 * e.nodes[k] + d),
                              e.weights[k]);
  }
  J.resize(out()->numDofs(), in()->numDofs());
  J.setFromTriplets(triplets.begin(), triplets.end());
}

}  // namespace haystack::components
