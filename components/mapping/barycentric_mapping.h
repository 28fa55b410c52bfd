#pragma once

#include <array>
#include <memory>
#include <vector>

#include "components/mapping/vec3_mapping.h"
#include "framework/base_topology.h"

namespace haystack::components {

/// Output points embedded in the tetrahedra of the input (SOFA's BarycentricMapping, Vec3d to
/// Vec3d): each output point keeps the barycentric coordinates it had, at init, in the tetrahedron
/// of the input's rest positions (x0) that contains it, so it follows the tetrahedron's
/// deformation: x_out = Σ_k w_k x_in[n_k], J = [w_k I₃] (affine inside each tetrahedron).
///
/// The tetrahedra are those of the BaseTopology in the input's node or the nearest above (as
/// SOFA's: a mapped copy of a mesh uses its parent's). A point outside every
/// tetrahedron takes the nearest one (Euclidean distance) with extrapolated coordinates; this is
/// reported once as an info with the count and the largest distance. The search uses a uniform
/// grid of buckets over the tetrahedra's bounding boxes; its result is shared, through the
/// scene's ResourceCache, by the instances of a scene and across reinit() (keyed by the rest
/// positions, the tetrahedra and the points).
class BarycentricMapping : public Vec3Mapping {
 public:
  /// Where one output point is: the input nodes of its tetrahedron and their weights (sum 1).
  struct Embedding {
    Index tetrahedron = 0;
    std::array<Index, 4> nodes{};
    std::array<double, 4> weights{};
  };

  void apply() override;
  void applyJ() override;
  void applyJT(DerivVec id) override;
  void getJ(Eigen::SparseMatrix<double>& J) const override;

  /// What binding the points computes; read-only once made.
  struct Binding {
    std::vector<Vec3> rest, points;  // the inputs, to check a cache hit (the key is a hash)
    std::vector<Tetrahedron> tetrahedra;
    std::vector<Embedding> embeddings;  // one per point
    Index outside_count = 0;
    double largest_outside_distance = 0;  // m
    bool degenerate = false;              // every tetrahedron is flat
  };

  /// One per output point (output()->size()).
  const std::vector<Embedding>& embeddings() const { return binding_->embeddings; }
  /// How many output points were outside every tetrahedron at init, and the largest distance, m.
  Index outsideCount() const { return binding_->outside_count; }
  double largestOutsideDistance() const { return binding_->largest_outside_distance; }

 protected:
  bool bind() override;

 private:
  std::shared_ptr<const Binding> binding_ = std::make_shared<const Binding>();
};

}  // namespace haystack::components
