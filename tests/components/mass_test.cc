// Masses: lumping over tetrahedra, triangles and edges gives the element measure times the
// density, spread equally over each element's nodes; totalMass and vertexMass work as in SOFA.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "components/mass/diagonal_mass.h"
#include "components/mass/uniform_mass.h"
#include "framework/base_mass.h"
#include "framework/scene_graph_builder.h"
#include "tests/derivative_checks.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

class MassTest : public testing::DiagnosticsTest {
 protected:
  const components::DiagonalMass* diagonal(Scene& scene) {
    return dynamic_cast<const components::DiagonalMass*>(scene.root().findComponent("/body/mass"));
  }
  /// Node "body": a MeshTopology of `topology`, MechanicalObject "dofs", a mass of class
  /// `mass_class` named "mass" with `mass`.
  std::unique_ptr<Scene> body(const SceneAttributes& topology, const std::string& mass_class,
                              const SceneAttributes& mass) {
    SceneGraphBuilder scene;
    SceneNodeBuilder& body = scene.root().child("body");
    body.add("MeshTopology").set(topology);
    body.add("MechanicalObject", "dofs");
    body.add(mass_class, "mass").set(mass);
    return load(scene);
  }
};

/// Two tetrahedra of the corner of a cube of edge 2 m, sharing a face.
SceneAttributes twoTetrahedra() {
  return {{"position", std::vector<Vec3>{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 2}, {2, 2, 2}}},
          {"tetrahedra", std::vector<Index>{0, 1, 2, 3, 1, 2, 3, 4}}};
}

TEST_F(MassTest, LumpsOverTetrahedra) {
  // Two tetrahedra of a unit cube corner: volumes 1/6 each (edge 2 m: 8/6).
  auto scene = body(twoTetrahedra(), "DiagonalMass", {{"massDensity", 1000}});
  const auto* mass = diagonal(*scene);
  ASSERT_NE(mass, nullptr);
  const double v1 = 8.0 / 6.0;
  // Second tetrahedron (1 2 3 4): |det| / 6 with edges from node 1.
  const Vec3 a(-2, 2, 0), b(-2, 0, 2), c(0, 2, 2);
  const double v2 = std::abs(a.dot(b.cross(c))) / 6.0;
  EXPECT_NEAR(mass->totalMass(), 1000 * (v1 + v2), 1e-9);
  EXPECT_NEAR(mass->nodeMasses()[0], 1000 * v1 / 4, 1e-9);
  EXPECT_NEAR(mass->nodeMasses()[1], 1000 * (v1 + v2) / 4, 1e-9);
  EXPECT_NEAR(mass->nodeMasses()[4], 1000 * v2 / 4, 1e-9);
}

TEST_F(MassTest, LumpsOverTrianglesAndEdgesAndTakesATotalMass) {
  auto triangles = body({{"position", std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
                         {"triangles", std::vector<Index>{0, 1, 2}}},
                        "DiagonalMass", {{"massDensity", 3}});
  EXPECT_NEAR(diagonal(*triangles)->totalMass(), 3 * 0.5, 1e-12);
  EXPECT_NEAR(diagonal(*triangles)->nodeMasses()[2], 0.5, 1e-12);
  auto edges = body({{"position", std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {3, 0, 0}}},
                     {"lines", std::vector<Index>{0, 1, 1, 2}}},
                    "DiagonalMass", {{"totalMass", 6}});
  // lengths 1 and 2: lumped 0.5, 1.5, 1 -> scaled to a total of 6 kg.
  EXPECT_NEAR(diagonal(*edges)->nodeMasses()[0], 1.0, 1e-12);
  EXPECT_NEAR(diagonal(*edges)->nodeMasses()[1], 3.0, 1e-12);
  EXPECT_NEAR(diagonal(*edges)->nodeMasses()[2], 2.0, 1e-12);
}

TEST_F(MassTest, UniformMassSpreadsTheTotal) {
  auto scene = loadText(R"(<Node name="root">
  <MechanicalObject name="dofs" position="0 0 0 1 0 0 2 0 0 3 0 0"/>
  <UniformMass name="mass" totalMass="2"/>
</Node>)");
  auto* mass =
      dynamic_cast<components::UniformMass<Vec3Types>*>(scene->root().findComponent("mass"));
  ASSERT_NE(mass, nullptr);
  EXPECT_DOUBLE_EQ(mass->nodeMass(), 0.5);
  EXPECT_DOUBLE_EQ(mass->totalMass(), 2.0);
}

TEST_F(MassTest, AFallingBodyAcceleratesAtG) {
  auto scene = loadText(R"(<Node name="root" dt="0.01" gravity="0 0 -9.81">
  <Node name="body">
    <EulerImplicitSolver/>
    <SparseLDLSolver/>
    <MeshTopology position="0 0 0 1 0 0 0 1 0 0 0 1" tetrahedra="0 1 2 3"/>
    <MechanicalObject name="dofs"/>
    <DiagonalMass name="mass" massDensity="1000"/>
  </Node>
</Node>)");
  scene->step(10);
  auto* dofs = dynamic_cast<Vec3State*>(scene->root().findComponent("/body/dofs"));
  for (const auto& v : dofs->v()) EXPECT_NEAR(v.z(), -9.81 * 0.1, 1e-12);
}

// The derivative harness on each mass: M from its matrix, its product, its kinetic energy, its
// weight and its total agree, and M is symmetric positive definite.
void expectConsistent(const testing::MassReport& r, double total) {
  EXPECT_LT(r.matrix_vs_product, 1e-14);
  EXPECT_LT(r.matrix_asymmetry, 1e-15);
  EXPECT_GT(r.smallest_eigenvalue, 0);
  EXPECT_LT(r.kinetic_vs_matrix, 1e-14);
  EXPECT_LT(r.gravity_vs_matrix, 1e-14);
  EXPECT_LT(r.total_vs_matrix, 1e-14);
  EXPECT_NEAR(r.total_mass, total, 1e-12 * total);
}

TEST_F(MassTest, Derivatives_UniformMass_Vec3d) {
  auto scene = body({{"position", std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}}},
                    "UniformMass", {{"totalMass", 2}});
  auto* mass = dynamic_cast<BaseMass*>(scene->root().findComponent("/body/mass"));
  ASSERT_NE(mass, nullptr);
  expectConsistent(testing::checkMass(*mass, 1), 2.0);
}

TEST_F(MassTest, Derivatives_UniformMass_Rigid3d) {
  // Two turned frames of 2 kg, inertia diag(0.05, 0.1, 0.15) kg·m² in their frames: the
  // rotational block R I Rᵀ is full in the world frame.
  auto scene = loadText(R"(<Node name="root">
  <MechanicalObject name="frames" template="Rigid3d"
                    position="0 0 0 0 0.3826834 0 0.9238795  1 0 0 0.5 0.5 0.5 0.5"/>
  <UniformMass name="mass" vertexMass="2 1 0.05 0 0 0 0.1 0 0 0 0.15"/>
</Node>)");
  auto* mass = dynamic_cast<BaseMass*>(scene->root().findComponent("mass"));
  ASSERT_NE(mass, nullptr);
  expectConsistent(testing::checkMass(*mass, 2), 4.0);
}

TEST_F(MassTest, Derivatives_DiagonalMass_Vec3d) {
  auto scene = body(twoTetrahedra(), "DiagonalMass", {{"massDensity", 1000}});
  auto* mass = dynamic_cast<BaseMass*>(scene->root().findComponent("/body/mass"));
  ASSERT_NE(mass, nullptr);
  expectConsistent(testing::checkMass(*mass, 3), mass->totalMass());
  EXPECT_GT(mass->totalMass(), 1000.0);
}

TEST_F(MassTest, Derivatives_MeshMatrixMass_Vec3d) {
  // Consistent (a full matrix per element) and lumped: the same total.
  double totals[2] = {0, 0};
  for (int lumping : {0, 1}) {
    SCOPED_TRACE(lumping);
    auto scene =
        body(twoTetrahedra(), "MeshMatrixMass", {{"massDensity", 1000}, {"lumping", lumping}});
    auto* mass = dynamic_cast<BaseMass*>(scene->root().findComponent("/body/mass"));
    ASSERT_NE(mass, nullptr);
    totals[lumping] = mass->totalMass();
    expectConsistent(testing::checkMass(*mass, 4), totals[lumping]);
  }
  EXPECT_NEAR(totals[0], totals[1], 1e-12 * totals[0]);
}

}  // namespace
}  // namespace haystack
