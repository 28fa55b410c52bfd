#pragma once

#include <vector>

#include "framework/base_mapping.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// Points carried by rigid frames (SOFA's RigidMapping, Rigid3d → Vec3d). Output point i keeps
/// its offset p_i (m) in the body frame of input frame k(i):
///   x_i = c_k + R_k p_i,   v_i = v_k + ω_k × r_i   with r_i = R_k p_i (world),
/// and a force f_i on the point acts on the frame as f_k += f_i, τ_k += r_i × f_i (N, N·m).
/// J, per point: ∂x_i/∂(translation of k) = I, ∂x_i/∂(rotation of k) = −[r_i]× (for the
/// world-frame rotation increments of Rigid3d).
///
/// The offsets are taken once, when the scene is initialised, from the output's initial
/// positions: as local coordinates (SOFA's default), or, with `globalToLocalCoords`, as world
/// positions converted with the input frames' initial poses: p_i = R_kᵀ (x_i − c_k).
/// The frame of each point is `rigidIndexPerPoint[i]` when that list is given (one index per
/// output point), else `index`.
///
/// Links as SOFA's: `input` defaults to the MechanicalObject of the parent node, `output` to the
/// one of this node. The change of Jᵀ with the rotation under a force on the points (the
/// mapping's geometric stiffness) is not given to the solvers: SOFA leaves it out by default too.
class RigidMapping : public BaseMapping {
 public:
  RigidMapping();
  void init() override;
  void bwdInit() override;

  BaseMechanicalState* input() const override { return input_.get(); }
  BaseMechanicalState* output() const override { return output_.get(); }
  void apply() override;
  void applyJ() override;
  void applyJT(DerivVec id) override;
  void getJ(Eigen::SparseMatrix<double>& J) const override;

  /// Offset of each output point in its frame (body frame, m), and that frame's index.
  const std::vector<Vec3>& offsets() const { return offsets_; }
  const std::vector<Index>& frames() const { return frames_; }

 private:
  /// The offset of point i rotated into the world: r_i = R_k p_i, m.
  Vec3 lever(Index i) const;
  bool bind();

  Data<Index> index_;
  Data<std::vector<Index>> rigid_index_per_point_;
  Data<bool> global_to_local_;
  Link<MechanicalState<Rigid3Types>> input_;
  Link<MechanicalState<Vec3Types>> output_;
  std::vector<Vec3> offsets_;  // (n_out), body frame, m
  std::vector<Index> frames_;  // (n_out)
  bool bound_ = false;
};

}  // namespace haystack::components
