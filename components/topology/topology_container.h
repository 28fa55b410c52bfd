#pragma once

#include <memory>
#include <string>
#include <vector>

#include "components/topology/hexahedron.h"
#include "framework/base_topology.h"
#include "framework/data.h"
#include "framework/types.h"

namespace haystack::components {

/// The common part of the topology containers (MeshTopology and the *SetTopologyContainer
/// family): checks the connectivity given by the scene (usually `src="@loader"`), counts the
/// points, and derives what SOFA derives when it is not given:
/// - edges, when empty: from the tetrahedra if any, else from the triangles and quads;
/// - triangles, when empty and the container has tetrahedra: every face of the tetrahedra;
/// - quads, when empty and the container has hexahedra: every face of the hexahedra (once);
/// - boundaryTriangles(): the faces of exactly one tetrahedron, oriented outward.
/// Derived arrays are written into the container's fields (so `@topology.edges` sees them) and
/// shared between scene instances through the ResourceCache.
///
/// Checks (errors on the field): every index < the number of points; no element repeats a point;
/// no face shared by more than two tetrahedra; nbPoints, when given with positions, equal to their
/// number.
class TopologyContainer : public BaseTopology {
 public:
  void init() override;

  const std::vector<Vec3>& positions() const override;
  const std::vector<Edge>& edges() const override;
  const std::vector<Triangle>& triangles() const override;
  const std::vector<Quad>& quads() const override;
  const std::vector<Tetrahedron>& tetrahedra() const override;
  /// Empty for the containers without hexahedra.
  const std::vector<Hexahedron>& hexahedra() const;
  /// positions().size() when positions are given, else nbPoints if set, else largest index + 1.
  Index numPoints() const override { return num_points_; }
  /// The boundary of the tetrahedra: faces of exactly one tetrahedron, normals (right-hand rule)
  /// pointing out of the volume (judged from the signed volume of each tetrahedron when positions
  /// are given, else from the index order). Empty without tetrahedra. Computed at init().
  const std::vector<Triangle>& boundaryTriangles() const;

 protected:
  /// The fields a container has; those it does not have stay null and read as empty.
  struct Fields {
    Data<std::vector<Vec3>>* position = nullptr;
    Data<Index>* nb_points = nullptr;
    Data<std::vector<Edge>>* edges = nullptr;
    Data<std::vector<Triangle>>* triangles = nullptr;
    Data<std::vector<Quad>>* quads = nullptr;
    Data<std::vector<Tetrahedron>>* tetrahedra = nullptr;
    Data<std::vector<Hexahedron>>* hexahedra = nullptr;
  };
  /// Called by each container's constructor.
  void setFields(const Fields& fields) { fields_ = fields; }

 private:
  bool countPoints();
  template <std::size_t N>
  bool checkElements(const Data<std::vector<std::array<Index, N>>>* field, const char* kind);
  void derive();

  Fields fields_;
  Index num_points_ = 0;
  std::shared_ptr<const std::vector<Triangle>> boundary_;
  // What this container derived and wrote into its fields: derived again at reinit() unless the
  // field was given another value in between.
  std::shared_ptr<const std::vector<Edge>> derived_edges_;
  std::shared_ptr<const std::vector<Triangle>> derived_triangles_;
  std::shared_ptr<const std::vector<Quad>> derived_quads_;
};

}  // namespace haystack::components
