#pragma once

#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Sparse>

#include "framework/base_force_field.h"
#include "framework/base_linear_solver.h"
#include "framework/base_mapping.h"
#include "framework/base_mass.h"
#include "framework/base_mechanical_state.h"
#include "framework/base_projective_constraint.h"

namespace haystack {

class Node;

/// The mechanical objects of one solver's subtree seen as one system with a global numbering of
/// its degrees of freedom: the plumbing that ODE solvers use to gather and scatter vectors, apply
/// and assemble M, B, K, and project out fixed DoFs. It computes nothing physical itself: every
/// force and matrix comes from the components.
///
/// Mapped states (outputs of mappings) have no DoFs of their own. Their positions and velocities
/// are mapped down from the inputs (parents before children) after every change of the DoFs;
/// forces and masses acting on them act on the DoFs through the mappings: f += Jᵀ f_mapped,
/// df += Jᵀ (M, B, K)_mapped J dx, and the assembled matrix gets Jᵀ (M, B, K)_mapped J, with J
/// the product of the mappings' Jacobians down to the DoFs.
class MechanicalSystem {
 public:
  struct Block {
    BaseMechanicalState* state;
    Index offset;  // first global DoF
  };

  /// Collects the states, masses, force fields, projective constraints and mappings of the
  /// subtree of `node`, leaving out child subtrees that have an ODE solver of their own.
  void build(Node& node);

  Index numDofs() const { return num_dofs_; }
  const std::vector<Block>& blocks() const { return blocks_; }
  const std::vector<BaseForceField*>& forceFields() const { return force_fields_; }
  const std::vector<BaseMass*>& masses() const { return masses_; }
  const std::vector<BaseMapping*>& mappings() const { return mappings_; }
  /// 1 for DoFs held fixed by projective constraints (numDofs()).
  const std::vector<char>& fixedMask() const { return fixed_; }
  /// Global offset of a state's first DoF, or -1.
  long offset(const BaseMechanicalState* state) const;

  /// Outputs of mappings whose input is in this system, parents before children.
  const std::vector<BaseMechanicalState*>& mappedStates() const { return mapped_; }

  /// Global vector from the states' deriv vectors, and back. Scattering velocities also maps them
  /// (with the positions) to the mapped states.
  void gather(DerivVec id, Eigen::VectorXd& out) const;
  void scatter(DerivVec id, const Eigen::VectorXd& in);
  /// Positions and velocities of the mapped states from the DoFs (every mapping, in order).
  void applyMappings();
  /// f(x, v): clears forces, adds every force field and gravity through the masses.
  void computeForce(Eigen::VectorXd& f);
  /// out = (m·M + b·B + k·K)·dx
  void applyMBK(const Eigen::VectorXd& dx, Eigen::VectorXd& out, double m, double b, double k);
  /// The assembled m·M + b·B + k·K.
  void assembleMBK(double m, double b, double k, Eigen::SparseMatrix<double>& out) const;
  /// Sets fixed DoFs of a vector to zero.
  void project(Eigen::VectorXd& v) const;
  /// Zeroes the rows and columns of fixed DoFs and puts 1 on their diagonal.
  void projectMatrix(Eigen::SparseMatrix<double>& matrix) const;
  /// x ← x ⊕ factor·dx for every state, then the mapped states follow.
  void addToPositions(const Eigen::VectorXd& dx, double factor);
  /// Recomputes the fixed-DoF mask (after a constraint's indices were edited).
  void updateFixedMask();

  double kineticEnergy() const;
  double potentialEnergy() const;

 private:
  void collect(Node& node, bool is_top);
  /// Orders the mappings (an input is a DoF state or the output of an earlier mapping) and
  /// numbers the mapped states after the DoFs.
  void orderMappings(std::vector<BaseMapping*> found);
  bool touchesMappedState(const std::vector<BaseMechanicalState*>& states) const;
  /// P = ∂(all states)/∂(DoFs): (numDofs() + mapped DoFs) x numDofs(), identity on the DoFs.
  void mappedProjection(Eigen::SparseMatrix<double>& P) const;

  std::vector<Block> blocks_;
  std::unordered_map<const BaseMechanicalState*, Index> offsets_;
  std::vector<BaseForceField*> force_fields_;
  std::vector<BaseMass*> masses_;
  std::vector<BaseProjectiveConstraint*> projective_;
  std::vector<BaseMapping*> mappings_;
  std::vector<BaseMechanicalState*> mapped_;
  // Offsets of DoF states and of mapped states (numbered from num_dofs_), for the assembly of
  // contributions that act on mapped states.
  std::unordered_map<const BaseMechanicalState*, Index> extended_offsets_;
  Index num_extended_dofs_ = 0;
  // Components acting on mapped states (so through the mappings), and the others.
  std::vector<BaseForceField*> direct_force_fields_, mapped_force_fields_;
  std::vector<BaseMass*> direct_masses_, mapped_masses_;
  std::vector<char> fixed_;
  // Kept between assemblies so the sparsity pattern is reused (assembly is logically const).
  mutable PatternCachedAccumulator direct_accumulator_;
  Index num_dofs_ = 0;
};

/// The operator m·M + b·B + k·K of a MechanicalSystem, projected: P A P + (I − P), so that fixed
/// DoFs have a unit diagonal and free ones see only free ones.
class ProjectedMBKSystem : public LinearSystem {
 public:
  ProjectedMBKSystem(MechanicalSystem& system, double m, double b, double k)
      : system_(system), m_(m), b_(b), k_(k) {}
  void setCoefficients(double m, double b, double k) {
    m_ = m;
    b_ = b;
    k_ = k;
  }
  Index size() const override { return system_.numDofs(); }
  void multiply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const override;
  void assemble(Eigen::SparseMatrix<double>& out) const override;
  long stateOffset(const BaseMechanicalState* state) const override {
    return system_.offset(state);
  }

 private:
  MechanicalSystem& system_;
  double m_, b_, k_;
};

}  // namespace haystack
