#include "components/topology/topology_container.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "components/topology/topology_algorithms.h"
#include "framework/node.h"
#include "framework/resource_cache.h"

namespace haystack::components {

namespace {

template <class T>
const std::vector<T>& valueOr(const Data<std::vector<T>>* field) {
  static const std::vector<T> kEmpty;
  return field ? field->value() : kEmpty;
}

/// FNV-1a over the bytes of a vector of plain values.
template <class T>
std::uint64_t hashOf(const std::vector<T>& values) {
  std::uint64_t h = 1469598103934665603ULL;
  const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
  for (std::size_t i = 0; i < values.size() * sizeof(T); ++i) h = (h ^ bytes[i]) * 1099511628211ULL;
  return h;
}

/// What is derived from the tetrahedra, shared between the instances of a scene.
struct DerivedFromTetrahedra {
  // The inputs, kept to check a cache hit against (the key is a hash).
  std::shared_ptr<const std::vector<Tetrahedron>> tetrahedra;
  std::shared_ptr<const std::vector<Vec3>> positions;
  std::shared_ptr<const std::vector<Edge>> edges;
  std::shared_ptr<const std::vector<Triangle>> faces;
  std::shared_ptr<const std::vector<Triangle>> boundary;
  std::string problem;
};

std::shared_ptr<const DerivedFromTetrahedra> deriveFromTetrahedra(
    std::shared_ptr<const std::vector<Tetrahedron>> tetrahedra,
    std::shared_ptr<const std::vector<Vec3>> positions) {
  auto out = std::make_shared<DerivedFromTetrahedra>();
  TetrahedronFaces faces = computeTetrahedronFaces(*tetrahedra, *positions);
  out->edges = std::make_shared<const std::vector<Edge>>(computeTetrahedronEdges(*tetrahedra));
  out->faces = std::make_shared<const std::vector<Triangle>>(std::move(faces.all));
  out->boundary = std::make_shared<const std::vector<Triangle>>(std::move(faces.boundary));
  out->problem = std::move(faces.problem);
  out->tetrahedra = std::move(tetrahedra);
  out->positions = std::move(positions);
  return out;
}

template <class T>
bool sameContent(const std::shared_ptr<const T>& a, const std::shared_ptr<const T>& b) {
  return a == b || *a == *b;
}

}  // namespace

const std::vector<Vec3>& TopologyContainer::positions() const { return valueOr(fields_.position); }
const std::vector<Edge>& TopologyContainer::edges() const { return valueOr(fields_.edges); }
const std::vector<Hexahedron>& TopologyContainer::hexahedra() const {
  return valueOr(fields_.hexahedra);
}
const std::vector<Triangle>& TopologyContainer::triangles() const {
  return valueOr(fields_.triangles);
}
const std::vector<Quad>& TopologyContainer::quads() const { return valueOr(fields_.quads); }
const std::vector<Tetrahedron>& TopologyContainer::tetrahedra() const {
  return valueOr(fields_.tetrahedra);
}

const std::vector<Triangle>& TopologyContainer::boundaryTriangles() const {
  static const std::vector<Triangle> kEmpty;
  return boundary_ ? *boundary_ : kEmpty;
}

void TopologyContainer::init() {
  boundary_.reset();
  num_points_ = 0;
  if (!countPoints()) return;
  bool ok = checkElements(fields_.edges, "edge");
  ok = checkElements(fields_.triangles, "triangle") && ok;
  ok = checkElements(fields_.quads, "quad") && ok;
  ok = checkElements(fields_.tetrahedra, "tetrahedron") && ok;
  ok = checkElements(fields_.hexahedra, "hexahedron") && ok;
  if (ok) derive();
}

bool TopologyContainer::countPoints() {
  const std::size_t given = positions().size();
  const Index nb = fields_.nb_points ? fields_.nb_points->value() : 0;
  if (given > 0) {
    if (nb != 0 && nb != given) {
      error(*fields_.nb_points, "nbPoints is " + std::to_string(nb) + ", but 'position' has " +
                                    std::to_string(given) + " points");
      return false;
    }
    num_points_ = static_cast<Index>(given);
    return true;
  }
  if (nb != 0) {
    num_points_ = nb;
    return true;
  }
  Index used = 0;
  auto scan = [&](const auto* field) {
    for (const auto& element : valueOr(field))
      for (Index v : element) used = std::max<Index>(used, v + 1);
  };
  scan(fields_.edges);
  scan(fields_.triangles);
  scan(fields_.quads);
  scan(fields_.tetrahedra);
  scan(fields_.hexahedra);
  num_points_ = used;
  return true;
}

template <std::size_t N>
bool TopologyContainer::checkElements(const Data<std::vector<std::array<Index, N>>>* field,
                                      const char* kind) {
  if (!field) return true;
  const auto& list = field->value();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto& e = list[i];
    for (std::size_t a = 0; a < N; ++a) {
      if (e[a] >= num_points_) {
        const char* source = !positions().empty() ? " (the size of 'position')" : " (nbPoints)";
        error(*field, std::string(kind) + " " + std::to_string(i) + " refers to point " +
                          std::to_string(e[a]) + ", but there are " + std::to_string(num_points_) +
                          " points" + source);
        return false;
      }
      for (std::size_t b = a + 1; b < N; ++b)
        if (e[a] == e[b]) {
          std::string text;
          for (Index v : e) text += (text.empty() ? "" : " ") + std::to_string(v);
          error(*field, std::string(kind) + " " + std::to_string(i) + " (" + text +
                            ") repeats point " + std::to_string(e[a]));
          return false;
        }
    }
  }
  return true;
}

void TopologyContainer::derive() {
  // A field is ours to fill when it is empty, or still holds what we put there at the last init.
  auto ours = [](const auto* field, const auto& derived) {
    return field && (field->value().empty() || (derived && field->shared() == derived));
  };
  // Quads from hexahedra (SOFA's MeshTopology does the same when none are given).
  const auto& hexahedra = valueOr(fields_.hexahedra);
  if (!hexahedra.empty() && ours(fields_.quads, derived_quads_)) {
    auto quads = std::make_shared<const std::vector<Quad>>(hexahedronFaces(hexahedra));
    fields_.quads->setShared(quads);
    derived_quads_ = quads;
  } else if (hexahedra.empty() && derived_quads_ && fields_.quads &&
             fields_.quads->shared() == derived_quads_) {
    fields_.quads->setValue({});
    derived_quads_.reset();
  }
  const auto* tetrahedra_field = fields_.tetrahedra;
  if (tetrahedra_field && !tetrahedra_field->value().empty()) {
    auto tetrahedra = tetrahedra_field->shared();
    auto points =
        fields_.position ? fields_.position->shared() : std::make_shared<const std::vector<Vec3>>();
    std::shared_ptr<const DerivedFromTetrahedra> derived;
    if (node()) {
      const std::string key = "topology:tetrahedra:" + std::to_string(hashOf(*tetrahedra)) + ":" +
                              std::to_string(tetrahedra->size()) + ":" +
                              std::to_string(hashOf(*points)) + ":" +
                              std::to_string(points->size());
      derived = node()->resources().getOrMake<DerivedFromTetrahedra>(
          key, [&] { return deriveFromTetrahedra(tetrahedra, points); });
      // The key is a hash: on the (unlikely) collision, compute without the cache.
      if (!sameContent(derived->tetrahedra, tetrahedra) || !sameContent(derived->positions, points))
        derived = deriveFromTetrahedra(tetrahedra, points);
    } else {
      derived = deriveFromTetrahedra(tetrahedra, points);
    }
    if (!derived->problem.empty()) {
      error(*tetrahedra_field, derived->problem);
      return;
    }
    boundary_ = derived->boundary;
    if (ours(fields_.triangles, derived_triangles_)) {
      fields_.triangles->setShared(derived->faces);
      derived_triangles_ = derived->faces;
    }
    if (ours(fields_.edges, derived_edges_)) {
      fields_.edges->setShared(derived->edges);
      derived_edges_ = derived->edges;
    }
    return;
  }
  // No tetrahedra (any more): faces derived from earlier ones are stale.
  if (derived_triangles_ && fields_.triangles && fields_.triangles->shared() == derived_triangles_)
    fields_.triangles->setValue({});
  derived_triangles_.reset();
  if (ours(fields_.edges, derived_edges_)) {
    const auto& triangles = valueOr(fields_.triangles);
    const auto& quads = valueOr(fields_.quads);
    if (triangles.empty() && quads.empty()) return;
    auto edges = std::make_shared<const std::vector<Edge>>(computeSurfaceEdges(triangles, quads));
    fields_.edges->setShared(edges);
    derived_edges_ = edges;
  }
}

}  // namespace haystack::components
