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

// Until this file builds its scenes with SceneGraphBuilder.
const char* const kDirectSolverXml = "<SparseLDLSolver name=\"solver\"/>";
const char* const kConvergedCGXml =
    "<CGLinearSolver name=\"solver\" iterations=\"2000\" tolerance=\"1e-14\" "
    "threshold=\"1e-300\"/>";

using components::BarycentricMapping;

class MappedSolverTest : public testing::DiagnosticsTest {};

/// A 3 x 2 x 2 cantilever of tetrahedra 0.1 m apart with springs on its edges (30 N per unit
/// length: 300 N/m on the 0.1 m edges), fixed at x = 0
/// (through a BoxROI), and a child node of mapped points holding `extra`. `block_extra` goes into
/// the block's node.
std::string cantilever(const std::string& solver, const std::vector<Vec3>& points,
                       const std::string& extra, const std::string& block_extra = "") {
  const testing::TetBlock block(3, 2, 2, 0.1);
  return R"(<Node name="root" dt="0.02" gravity="0 -9.81 0">
  <DefaultAnimationLoop/>
  <Node name="Block">
    <EulerImplicitSolver name="ode" rayleighMass="0.1" rayleighStiffness="0.01"/>
    )" + solver +
         R"(
    <MeshTopology name="topo" position=")" +
         block.positionText() + R"(" tetrahedra=")" + block.tetrahedraText() + R"("/>
    <MechanicalObject name="dofs"/>
    <UniformMass name="mass" totalMass="1"/>
    <MeshSpringForceField name="springs" stiffness="30" damping="0.01"/>
    <BoxROI name="roi" box="-0.01 -1 -1  0.01 1 1"/>
    <FixedConstraint name="fix" indices="@roi.indices"/>
    )" + block_extra +
         R"(
    <Node name="Points">
      <MechanicalObject name="points" position=")" +
         testing::TetBlock::join(points) + R"("/>
      <BarycentricMapping name="map"/>
      )" +
         extra +
         R"(
    </Node>
  </Node>
</Node>)";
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
  auto scene = loadText(cantilever(kDirectSolverXml, points, ""));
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
  const std::string force = "force=\"0.2 -0.5 0.3\"";
  auto direct = loadText(cantilever(kDirectSolverXml, {Vec3(0.25, 0.1, 0.1)}, "",
                                    "<ConstantForceField name=\"push\" indices=\"" +
                                        std::to_string(kTipNode) + "\" " + force + "/>"));
  auto mapped =
      loadText(cantilever(kDirectSolverXml, {Vec3(0.25, 0.1, 0.1), kTip},
                          "<ConstantForceField name=\"push\" indices=\"1\" " + force + "/>"));
  // The same, one mapping further down: Points → Copy (identity).
  auto chained = loadText(cantilever(kDirectSolverXml, {Vec3(0.25, 0.1, 0.1), kTip},
                                     "<Node name=\"Copy\"><MechanicalObject name=\"copy\" "
                                     "position=\"0.25 0.1 0.1  0.3 0.2 0.2\"/>"
                                     "<IdentityMapping name=\"same\"/>"
                                     "<ConstantForceField name=\"push\" indices=\"1\" " +
                                         force + "/></Node>"));
  for (auto* s : {direct.get(), mapped.get(), chained.get()}) s->step(20);
  const auto& reference = find<Vec3State>(*direct, "/Block/dofs")->x();
  EXPECT_GT((reference[kTipNode] - kTip).norm(), 1e-2) << "the force moves the tip";
  EXPECT_LT(maxDifference(find<Vec3State>(*mapped, "/Block/dofs")->x(), reference), 1e-12);
  EXPECT_LT(maxDifference(find<Vec3State>(*chained, "/Block/dofs")->x(), reference), 1e-12);
}

// A stretched spring between two mapped points, and a mass on the mapped points.
const char* kMappedSpringAndMass =
    "<StiffSpringForceField name=\"spring\" object1=\"@points\" object2=\"@points\" "
    "spring=\"0 1 500 0.2 0.05\"/>\n"
    "<UniformMass name=\"pointMass\" totalMass=\"0.3\"/>";
const std::vector<Vec3> kSpringEnds = {Vec3(0.28, 0.03, 0.05), Vec3(0.12, 0.17, 0.18)};

TEST_F(MappedSolverTest, AssembledJtKJMatchesTheMatrixFreeProducts) {
  auto scene = loadText(cantilever(kDirectSolverXml, kSpringEnds, kMappedSpringAndMass));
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
  auto ldl = loadText(cantilever(kDirectSolverXml, kSpringEnds, kMappedSpringAndMass));
  auto cg = loadText(cantilever(kConvergedCGXml, kSpringEnds, kMappedSpringAndMass));
  auto free_ends = loadText(cantilever(kDirectSolverXml, kSpringEnds, ""));
  for (auto* s : {ldl.get(), cg.get(), free_ends.get()}) s->step(15);
  const auto& x = find<Vec3State>(*ldl, "/Block/dofs")->x();
  EXPECT_LT(maxDifference(find<Vec3State>(*cg, "/Block/dofs")->x(), x), 1e-9);
  EXPECT_GT(maxDifference(find<Vec3State>(*free_ends, "/Block/dofs")->x(), x), 1e-3)
      << "the spring and the mass change the motion";
}

TEST_F(MappedSolverTest, ResetReplaysTheRunExactly) {
  auto scene = loadText(cantilever(kDirectSolverXml, kSpringEnds, kMappedSpringAndMass));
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
  std::string xml = cantilever(kDirectSolverXml, kSpringEnds, "");
  const std::string tag = "<BarycentricMapping";
  xml.replace(xml.find(tag), tag.size(), tag + " template=\"Vec3d,Vec3d\"");
  auto scene = loadText(xml);
  EXPECT_NE(dynamic_cast<BaseMapping*>(scene->root().findComponent("/Block/Points/map")), nullptr);
}

}  // namespace
}  // namespace haystack
