#pragma once

#include <ostream>
#include <random>
#include <vector>

#include "framework/scene_graph_builder.h"
#include "tests/test_support.h"

namespace haystack::testing {

/// A block of n x n x n nodes 0.1 m apart, joined by springs along the grid edges and the face
/// diagonals, with the nodes of the bottom face (y = 0) fixed, under gravity. Node positions are
/// jittered from a fixed seed so that the system has no symmetry. `solver` puts the linear
/// solver into node "Block"; `fix`, if given, holds the bottom face instead of the
/// FixedConstraint "fix" on its nodes. Time step `dt` (s).
inline SceneGraphBuilder springBlockScene(int n, const NodeContent& solver, double dt = 0.01,
                                          const NodeContent& fix = nullptr) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  std::vector<Vec3> positions;
  std::vector<Index> bottom, first, second;
  auto id = [n](int i, int j, int k) { return (i * n + j) * n + k; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        // The coordinates drawn in this order (x, y, z), as they always were.
        const double x = 0.1 * i + jitter(rng);
        const double y = j == 0 ? 0.0 : 0.1 * j + jitter(rng);
        const double z = 0.1 * k + jitter(rng);
        positions.emplace_back(x, y, z);
        if (j == 0) bottom.push_back(static_cast<Index>(id(i, j, k)));
      }
  auto spring = [&](int a, int b) {
    first.push_back(static_cast<Index>(a));
    second.push_back(static_cast<Index>(b));
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        if (i + 1 < n) spring(id(i, j, k), id(i + 1, j, k));
        if (j + 1 < n) spring(id(i, j, k), id(i, j + 1, k));
        if (k + 1 < n) spring(id(i, j, k), id(i, j, k + 1));
        if (i + 1 < n && j + 1 < n) spring(id(i, j, k), id(i + 1, j + 1, k));
        if (j + 1 < n && k + 1 < n) spring(id(i, j, k), id(i, j + 1, k + 1));
        if (i + 1 < n && k + 1 < n) spring(id(i, j, k), id(i + 1, j, k + 1));
      }
  SceneGraphBuilder scene;
  scene.root().set("dt", dt).set("gravity", Vec3(0, -9.81, 0));
  scene.root().add("DefaultAnimationLoop");
  SceneNodeBuilder& block = scene.root().child("Block");
  block.add("EulerImplicitSolver", "ode").set("rayleighMass", 0.1).set("rayleighStiffness", 0.01);
  solver(block);
  block.add("MechanicalObject", "dofs").set("position", positions);
  // 10 g a node, written with six digits as it always was.
  block.add("UniformMass", "mass").set("totalMass", SceneValue::number(0.01 * n * n * n, 6));
  if (fix)
    fix(block);
  else
    block.add("FixedConstraint", "fix").set("indices", bottom);
  block.add("StiffSpringForceField", "springs")
      .set("indices1", first)
      .set("indices2", second)
      .set("stiffness", 50.0)  // N/m
      .set("damping", 0.05);   // N·s/m
  return scene;
}

/// The linear solvers the block is solved with: a direct factorisation (SparseLDLSolver
/// "solver") and a conjugate gradient run to convergence (CGLinearSolver "solver").
struct LinearSolverCase {
  const char* label;
  NodeContent add;
};
inline const LinearSolverCase kDirectSolver{
    "SparseLDL", [](SceneNodeBuilder& node) { node.add("SparseLDLSolver", "solver"); }};
inline const LinearSolverCase kConvergedCG{"ConvergedCG", [](SceneNodeBuilder& node) {
                                             node.add("CGLinearSolver", "solver")
                                                 .set("iterations", 2000)
                                                 .set("tolerance", 1e-14)
                                                 .set("threshold", 1e-300);
                                           }};
inline void PrintTo(const LinearSolverCase& solver, std::ostream* out) { *out << solver.label; }

}  // namespace haystack::testing
