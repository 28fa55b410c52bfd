// Mapped states in the solver: mapped points follow a block that sags under gravity; a force on
// a mapped point moves the block as the same force on the node it sits on (also through a chain
// of two mappings); a spring and a mass on a mapped state give the same motion with the
// assembled Jᵀ K J (SparseLDL) as with the matrix-free products (CG), and the assembled matrix
// equals the products; reset() replays a run exactly.

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "components/mapping/barycentric_mapping.h"
#include "framework/mechanical_system.h"
#include "tests/mapping/tet_block.h"
#include "tests/spring_scenes.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using components::BarycentricMapping;

class MappedSolverTest : public testing::DiagnosticsTest {};

/// A 3 x 2 x 2 cantilever of tetrahedra 0.1 m apart with springs on its edges (30 N per unit
/// length: 300 N/m on the 0.1 m edges), fixed at x = 0
/// (through a BoxROI), and a child node of mapped points holding `extra`. `block_extra` goes into
/// the block's node; `mapping` are more attributes of the BarycentricMapping.
SceneGraphBuilder cantilever(const testing::NodeContent& solver, const std::vector<Vec3>& points,
                             const testing::NodeContent& extra = nullptr,
                             const testing::NodeContent& block_extra = nullptr,
                             const SceneAttributes& mapping = {}) {
  const testing::TetBlock block(3, 2, 2, 0.1);
  SceneGraphBuilder scene;
  scene.root().set("dt", 0.02).set("gravity", Vec3(0, -9.81, 0));
  scene.root().add("DefaultAnimationLoop");
  SceneNodeBuilder& body = scene.root().child("Block");
  body.add("EulerImplicitSolver", "ode").set("rayleighMass", 0.1).set("rayleighStiffness", 0.01);
  solver(body);
  body.add("MeshTopology", "topo")
      .set("position", block.points)
      .set("tetrahedra", block.tetrahedra);
  body.add("MechanicalObject", "dofs");
  body.add("UniformMass", "mass").set("totalMass", 1);
  body.add("MeshSpringForceField", "springs").set("stiffness", 30).set("damping", 0.01);
  body.add("BoxROI", "roi").set("box", std::vector<double>{-0.01, -1, -1, 0.01, 1, 1});
  body.add("FixedConstraint", "fix").set("indices", "@roi.indices");
  if (block_extra) block_extra(body);
  SceneNodeBuilder& mapped = body.child("Points");
  mapped.add("MechanicalObject", "points").set("position", points);
  mapped.add("BarycentricMapping", "map").set(mapping);
  if (extra) extra(mapped);
  return scene;
}

template <class T>
T* find(Scene& scene, const std::string& path) {
  auto* c = dynamic_cast<T*>(scene.root().findComponent(path));
  EXPECT_NE(c, nullptr) << path;
  return c;
}

double maxDifference(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).norm());
  return d;
}

// Free-end node (0.3, 0.2, 0.2) of the block: index (3·3 + 2)·3 + 2.
constexpr Index kTipNode = 35;
const Vec3 kTip(0.3, 0.2, 0.2);

TEST_F(MappedSolverTest, MappedPointsFollowTheSaggingBlock) {
  const std::vector<Vec3> points = {Vec3(0.25, 0.1, 0.1), Vec3(0.15, 0.05, 0.17), kTip};
  auto scene = load(cantilever(testing::kDirectSolver.add, points));
  auto* dofs = find<Vec3State>(*scene, "/Block/dofs");
  auto* out = find<Vec3State>(*scene, "/Block/Points/points");
  auto* map = find<BarycentricMapping>(*scene, "/Block/Points/map");
  scene->step(30);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& e = map->embeddings()[i];
    Vec3 x = Vec3::Zero(), v = Vec3::Zero();
    for (int k = 0; k < 4; ++k) {
      x += e.weights[k] * dofs->x()[e.nodes[k]];
      v += e.weights[k] * dofs->v()[e.nodes[k]];
    }
    EXPECT_LT((out->x()[i] - x).norm(), 1e-15) << "point " << i;
    EXPECT_LT((out->v()[i] - v).norm(), 1e-15) << "point " << i;
  }
  EXPECT_LT(out->x()[0].y(), points[0].y() - 1e-3) << "it sags with the block";
  EXPECT_LT((out->x()[2] - dofs->x()[kTipNode]).norm(), 1e-15) << "a point on a node is the node";
}

TEST_F(MappedSolverTest, ForceOnAMappedPointActsLikeTheForceOnItsNode) {
  const Vec3 force(0.2, -0.5, 0.3);  // N
  auto direct = load(cantilever(
      testing::kDirectSolver.add, {Vec3(0.25, 0.1, 0.1)}, nullptr, [&](SceneNodeBuilder& block) {
        block.add("ConstantForceField", "push").set("indices", kTipNode).set("force", force);
      }));
  auto mapped = load(cantilever(
      testing::kDirectSolver.add, {Vec3(0.25, 0.1, 0.1), kTip}, [&](SceneNodeBuilder& points) {
        points.add("ConstantForceField", "push").set("indices", 1).set("force", force);
      }));
  // The same, one mapping further down: Points → Copy (identity).
  auto chained = load(cantilever(
      testing::kDirectSolver.add, {Vec3(0.25, 0.1, 0.1), kTip}, [&](SceneNodeBuilder& points) {
        SceneNodeBuilder& copy = points.child("Copy");
        copy.add("MechanicalObject", "copy")
            .set("position", std::vector<Vec3>{Vec3(0.25, 0.1, 0.1), Vec3(0.3, 0.2, 0.2)});
        copy.add("IdentityMapping", "same");
        copy.add("ConstantForceField", "push").set("indices", 1).set("force", force);
      }));
  for (auto* s : {direct.get(), mapped.get(), chained.get()}) s->step(20);
  const auto& reference = find<Vec3State>(*direct, "/Block/dofs")->x();
  EXPECT_GT((reference[kTipNode] - kTip).norm(), 1e-2) << "the force moves the tip";
  EXPECT_LT(maxDifference(find<Vec3State>(*mapped, "/Block/dofs")->x(), reference), 1e-12);
  EXPECT_LT(maxDifference(find<Vec3State>(*chained, "/Block/dofs")->x(), reference), 1e-12);
}

// A stretched spring between two mapped points, and a mass on the mapped points.
void mappedSpringAndMass(SceneNodeBuilder& points) {
  points.add("StiffSpringForceField", "spring")
      .set("object1", "@points")
      .set("object2", "@points")
      .set("spring", "0 1 500 0.2 0.05");  // points 0 and 1, 500 N/m, damping 0.2, rest 0.05 m
  points.add("UniformMass", "pointMass").set("totalMass", 0.3);
}
const std::vector<Vec3> kSpringEnds = {Vec3(0.28, 0.03, 0.05), Vec3(0.12, 0.17, 0.18)};

TEST_F(MappedSolverTest, AssembledJtKJMatchesTheMatrixFreeProducts) {
  auto scene = load(cantilever(testing::kDirectSolver.add, kSpringEnds, mappedSpringAndMass));
  scene->step(5);  // a deformed state, with velocities
  Node* block = scene->root().findNode("Block");
  MechanicalSystem system;
  system.build(*block);
  ASSERT_EQ(system.mappedStates().size(), 1u);
  EXPECT_EQ(system.numDofs(), 36u * 3);
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  Eigen::VectorXd dx(system.numDofs()), product;
  for (Eigen::Index i = 0; i < dx.size(); ++i) dx[i] = g(rng);
  for (const auto& [m, b, k] : {std::array<double, 3>{1.0, 0.0, 0.0},
                                {0.0, 0.0, 1.0},
                                {0.0, 1.0, 0.0},
                                {1.3, -0.02, -0.0004}}) {
    system.applyMBK(dx, product, m, b, k);
    Eigen::SparseMatrix<double> A;
    system.assembleMBK(m, b, k, A);
    const Eigen::VectorXd assembled = A * dx;
    EXPECT_LT((assembled - product).norm(), 1e-12 * product.norm())
        << "m " << m << " b " << b << " k " << k;
  }
}

TEST_F(MappedSolverTest, DirectAndIterativeSolversAgreeWithAForceFieldOnAMappedState) {
  auto ldl = load(cantilever(testing::kDirectSolver.add, kSpringEnds, mappedSpringAndMass));
  auto cg = load(cantilever(testing::kConvergedCG.add, kSpringEnds, mappedSpringAndMass));
  auto free_ends = load(cantilever(testing::kDirectSolver.add, kSpringEnds));
  for (auto* s : {ldl.get(), cg.get(), free_ends.get()}) s->step(15);
  const auto& x = find<Vec3State>(*ldl, "/Block/dofs")->x();
  EXPECT_LT(maxDifference(find<Vec3State>(*cg, "/Block/dofs")->x(), x), 1e-9);
  EXPECT_GT(maxDifference(find<Vec3State>(*free_ends, "/Block/dofs")->x(), x), 1e-3)
      << "the spring and the mass change the motion";
}

TEST_F(MappedSolverTest, ResetReplaysTheRunExactly) {
  auto scene = load(cantilever(testing::kDirectSolver.add, kSpringEnds, mappedSpringAndMass));
  auto* points = find<Vec3State>(*scene, "/Block/Points/points");
  scene->step(10);
  const std::vector<Vec3> first = points->x();
  scene->reset();
  EXPECT_EQ(points->x(), kSpringEnds);
  scene->step(10);
  EXPECT_EQ(points->x(), first);
  // reinit() binds the points again (to the same tetrahedra) and the run is the same.
  scene->reinit();
  EXPECT_EQ(points->x(), kSpringEnds);
  scene->step(10);
  EXPECT_EQ(points->x(), first);
}

TEST_F(MappedSolverTest, SofaTemplateSpellingIsAccepted) {
  auto scene = load(cantilever(testing::kDirectSolver.add, kSpringEnds, nullptr, nullptr,
                               {{"template", "Vec3d,Vec3d"}}));
  EXPECT_NE(dynamic_cast<BaseMapping*>(scene->root().findComponent("/Block/Points/map")), nullptr);
}

}  // namespace
}  // namespace haystack
