#include "components/topology/topology_algorithms.h"

#include <algorithm>
#include <cstdint>
#include <set>

namespace haystack::components {

namespace {

/// An open-addressing map from a sorted index tuple to a number, for the deduplication passes:
/// std::unordered_map allocates a node per entry and is several times slower on meshes of
/// 10^5 tetrahedra.
template <std::size_t K>
class TupleMap {
 public:
  explicit TupleMap(std::size_t expected) {
    std::size_t capacity = 16;
    while (capacity < 2 * expected) capacity *= 2;
    mask_ = capacity - 1;
    keys_.resize(capacity);
    values_.assign(capacity, kEmpty);
  }

  /// The value stored for `key`, or stores `value` and returns it; `inserted` says which.
  std::size_t findOrInsert(const std::array<Index, K>& key, std::size_t value, bool& inserted) {
    for (std::size_t slot = hash(key) & mask_;; slot = (slot + 1) & mask_) {
      if (values_[slot] == kEmpty) {
        keys_[slot] = key;
        values_[slot] = value;
        inserted = true;
        return value;
      }
      if (keys_[slot] == key) {
        inserted = false;
        return values_[slot];
      }
    }
  }

 private:
  static constexpr std::size_t kEmpty = ~std::size_t{0};

  static std::size_t hash(const std::array<Index, K>& key) {
    std::uint64_t h = 0x9E3779B97F4A7C15ULL;
    for (Index v : key) {
      h ^= v;
      h *= 0xBF58476D1CE4E5B9ULL;
      h ^= h >> 31;
    }
    return static_cast<std::size_t>(h);
  }

  std::size_t mask_ = 0;
  std::vector<std::array<Index, K>> keys_;
  std::vector<std::size_t> values_;
};

std::array<Index, 2> sortedPair(Index a, Index b) {
  return a < b ? std::array<Index, 2>{a, b} : std::array<Index, 2>{b, a};
}

std::array<Index, 3> sortedTriple(const Triangle& t) {
  std::array<Index, 3> key = t;
  if (key[0] > key[1]) std::swap(key[0], key[1]);
  if (key[1] > key[2]) std::swap(key[1], key[2]);
  if (key[0] > key[1]) std::swap(key[0], key[1]);
  return key;
}

/// The triangle rotated (orientation kept) so that it starts at its smallest index, as SOFA does.
Triangle rotateToSmallest(Triangle t) {
  while (t[0] > t[1] || t[0] > t[2]) t = {t[1], t[2], t[0]};
  return t;
}

}  // namespace

double signedVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return (b - a).cross(c - a).dot(d - a) / 6.0;
}

TetrahedronFaces computeTetrahedronFaces(const std::vector<Tetrahedron>& tetrahedra,
                                         const std::vector<Vec3>& positions) {
  TetrahedronFaces out;
  const std::size_t expected = tetrahedra.size() * 2 + 4;  // a mesh has about 2 faces per tet
  TupleMap<3> faces(expected);
  out.all.reserve(expected);
  // Per face of `all`: how many tetrahedra have it, and the first two of them.
  std::vector<int> count;
  std::vector<std::size_t> first, second;
  count.reserve(expected);
  first.reserve(expected);
  second.reserve(expected);
  for (std::size_t i = 0; i < tetrahedra.size(); ++i) {
    const Tetrahedron& t = tetrahedra[i];
    for (const auto& f : kTetrahedronFaces) {
      const Triangle face = rotateToSmallest({t[f[0]], t[f[1]], t[f[2]]});
      bool inserted = false;
      const std::size_t k = faces.findOrInsert(sortedTriple(face), out.all.size(), inserted);
      if (inserted) {
        out.all.push_back(face);
        count.push_back(1);
        first.push_back(i);
        second.push_back(0);
      } else if (++count[k] == 2) {
        second[k] = i;
      } else if (out.problem.empty()) {
        const auto key = sortedTriple(face);
        out.problem = "the face (" + std::to_string(key[0]) + " " + std::to_string(key[1]) + " " +
                      std::to_string(key[2]) + ") belongs to tetrahedra " +
                      std::to_string(first[k]) + ", " + std::to_string(second[k]) + " and " +
                      std::to_string(i) + "; a face belongs to at most 2";
      }
    }
  }
  for (std::size_t k = 0; k < out.all.size(); ++k) {
    if (count[k] != 1) continue;
    Triangle face = out.all[k];
    if (!positions.empty()) {
      const Tetrahedron& t = tetrahedra[first[k]];
      if (signedVolume(positions[t[0]], positions[t[1]], positions[t[2]], positions[t[3]]) < 0)
        std::swap(face[1], face[2]);  // an inverted tetrahedron: its "outward" faces point in
    }
    out.boundary.push_back(rotateToSmallest(face));
  }
  return out;
}

std::vector<Edge> computeTetrahedronEdges(const std::vector<Tetrahedron>& tetrahedra) {
  std::vector<Edge> edges;
  const std::size_t expected = tetrahedra.size() * 2 + 6;  // about 1.2 edges per tet in a mesh
  TupleMap<2> seen(expected);
  edges.reserve(expected);
  bool inserted = false;
  for (const Tetrahedron& t : tetrahedra)
    for (const auto& e : kTetrahedronEdges) {
      const auto key = sortedPair(t[e[0]], t[e[1]]);
      seen.findOrInsert(key, 0, inserted);
      if (inserted) edges.push_back(key);
    }
  return edges;
}

std::vector<Edge> computeSurfaceEdges(const std::vector<Triangle>& triangles,
                                      const std::vector<Quad>& quads) {
  std::vector<Edge> edges;
  TupleMap<2> seen(triangles.size() * 2 + quads.size() * 2 + 4);
  bool inserted = false;
  for (const Triangle& t : triangles)
    for (int j = 0; j < 3; ++j) {
      const Index a = t[(j + 1) % 3], b = t[(j + 2) % 3];
      seen.findOrInsert(sortedPair(a, b), 0, inserted);
      if (inserted) edges.push_back({a, b});
    }
  for (const Quad& q : quads)
    for (int j = 0; j < 4; ++j) {
      const auto key = sortedPair(q[(j + 1) % 4], q[(j + 2) % 4]);
      seen.findOrInsert(key, 0, inserted);
      if (inserted) edges.push_back(key);
    }
  return edges;
}

std::vector<Quad> hexahedronFaces(const std::vector<Hexahedron>& hexahedra) {
  static constexpr int kFaces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                       {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  std::vector<Quad> faces;
  std::set<Quad> seen;
  for (const Hexahedron& h : hexahedra)
    for (const auto& f : kFaces) {
      const Quad face{h[f[0]], h[f[1]], h[f[2]], h[f[3]]};
      Quad key = face;
      std::sort(key.begin(), key.end());
      if (seen.insert(key).second) faces.push_back(face);
    }
  return faces;
}

}  // namespace haystack::components
