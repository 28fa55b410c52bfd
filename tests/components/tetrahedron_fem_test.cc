// Tetrahedral FEM: SOFA's element oracle, derivatives by finite differences (small, large, polar,
// svd; at rest, deformed, rotated), the patch test, rigid rotations, a cantilever converging to
// beam theory, a column under its own weight, a large shear that corotation survives, and a
// needle-like load that converges under refinement when spread over a ball (tissue_patch.h).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>

#include "components/constraint/tissue_patch.h"
#include "components/forcefield/tetrahedron_fem_force_field.h"
#include "framework/matrix_accumulator.h"
#include "tests/derivative_checks.h"
#include "tests/fem_scenes.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using components::TetrahedronFEMForceField;
using testing::BoxMesh;

class TetrahedronFemTest : public testing::DiagnosticsTest {
 protected:
  /// A scene with one FEM body on a box mesh, no solver (tests drive the force field): Young's
  /// modulus in Pa, `extra` more attributes of the force field.
  std::unique_ptr<Scene> body(const BoxMesh& mesh, const std::string& method, double young = 1000,
                              double poisson = 0.3, const SceneAttributes& extra = {}) {
    SceneGraphBuilder scene;
    scene.root().set("gravity", Vec3(0, 0, 0));
    SceneNodeBuilder& node = scene.root().child("body");
    node.add("MeshTopology", "topology")
        .set("position", mesh.points)
        .set("tetrahedra", mesh.tetrahedra);
    node.add("MechanicalObject", "dofs");
    node.add("TetrahedronFEMForceField", "fem")
        .set("method", method)
        .set("youngModulus", young)
        .set("poissonRatio", poisson)
        .set(extra);
    return load(scene, "fem.scn");
  }
  static Vec3State& dofs(Scene& s) {
    return *dynamic_cast<Vec3State*>(s.root().findComponent("/body/dofs"));
  }
  static TetrahedronFEMForceField& fem(Scene& s) {
    return *dynamic_cast<TetrahedronFEMForceField*>(s.root().findComponent("/body/fem"));
  }
  static Eigen::VectorXd force(Scene& s) {
    dofs(s).clear(DerivVec::kForce);
    fem(s).addForce();
    return dofs(s).deriv(DerivVec::kForce);
  }
  static Eigen::SparseMatrix<double> stiffness(Scene& s) {
    force(s);  // rotations at the current state
    TripletAccumulator accumulator({{&dofs(s), 0}});
    fem(s).addToMatrix(accumulator, 1.0, 0.0);
    Eigen::SparseMatrix<double> k;
    accumulator.build(k, dofs(s).numDofs());
    return k;
  }
  /// Static equilibrium of the small-strain body with the DoFs in `fixed` held at their current
  /// values and `external` forces (N) applied: solves K u = −(f_int + f_ext) on the free DoFs.
  static void solveLinearStatics(Scene& s, const std::vector<char>& fixed,
                                 const Eigen::VectorXd& external) {
    const Eigen::SparseMatrix<double> k = stiffness(s);
    const Eigen::VectorXd r = force(s) + external;
    std::vector<int> free_index(k.rows(), -1);
    int n_free = 0;
    for (int i = 0; i < k.rows(); ++i)
      if (!fixed[i]) free_index[i] = n_free++;
    std::vector<Eigen::Triplet<double>> triplets;
    for (int c = 0; c < k.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(k, c); it; ++it)
        if (free_index[it.row()] >= 0 && free_index[it.col()] >= 0)
          triplets.emplace_back(free_index[it.row()], free_index[it.col()], -it.value());
    Eigen::SparseMatrix<double> kff(n_free, n_free);
    kff.setFromTriplets(triplets.begin(), triplets.end());
    Eigen::VectorXd rf(n_free);
    for (int i = 0; i < k.rows(); ++i)
      if (free_index[i] >= 0) rf[free_index[i]] = r[i];
    Eigen::VectorXd u;
    if (n_free <= 10000) {
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(kff);
      ASSERT_EQ(ldlt.info(), Eigen::Success);
      u = ldlt.solve(rf);
    } else {
      // Larger 3D meshes: a direct factor fills in too much; preconditioned CG to 1e-12.
      Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                               Eigen::IncompleteCholesky<double>>
          cg(kff);
      cg.setTolerance(1e-12);
      cg.setMaxIterations(20000);
      u = cg.solve(rf);
      ASSERT_EQ(cg.info(), Eigen::Success);
    }
    auto& x = dofs(s).x();
    for (std::size_t n = 0; n < x.size(); ++n)
      for (int c = 0; c < 3; ++c)
        if (free_index[3 * n + c] >= 0) x[n][c] += u[free_index[3 * n + c]];
  }
};

TEST_F(TetrahedronFemTest, MaterialMatrixMatchesSofasOracle) {
  // SOFA stores D / (36 V); for E = 1000, ν = 0.3 on a tetrahedron of volume 1/6 its entries are
  // 224.359, 96.1538 and 64.1026.
  const Eigen::Matrix<double, 6, 6> d = components::isotropicElasticity(1000, 0.3) / (36.0 / 6.0);
  EXPECT_NEAR(d(0, 0), 224.359, 1e-3);
  EXPECT_NEAR(d(0, 1), 96.1538, 1e-4);
  EXPECT_NEAR(d(3, 3), 64.1026, 1e-4);
}

TEST_F(TetrahedronFemTest, StiffnessAnnihilatesRigidMotionsAndIsSymmetric) {
  BoxMesh mesh(2, 2, 2, 0.1, 0.1, 0.1);
  auto scene = body(mesh, "small");
  const Eigen::SparseMatrix<double> k = stiffness(*scene);
  const int n = static_cast<int>(mesh.points.size());
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::VectorXd t = Eigen::VectorXd::Zero(3 * n);
    for (int i = 0; i < n; ++i) t[3 * i + axis] = 1;
    EXPECT_LT((k * t).norm(), 1e-9 * k.norm()) << "translation " << axis;
    Eigen::VectorXd w(3 * n);
    const Vec3 omega = Vec3::Unit(axis);
    for (int i = 0; i < n; ++i) w.segment<3>(3 * i) = omega.cross(mesh.points[i]);
    EXPECT_LT((k * w).norm(), 1e-9 * k.norm()) << "infinitesimal rotation " << axis;
  }
  const Eigen::SparseMatrix<double> kt = k.transpose();
  EXPECT_LT((k - kt).norm(), 1e-12 * k.norm());
}

struct DerivativeCase {
  const char* method;
  const char* state;
};

class FemDerivativeTest : public TetrahedronFemTest,
                          public ::testing::WithParamInterface<DerivativeCase> {};

TEST_P(FemDerivativeTest, Derivatives_TetrahedronFEMForceField_Vec3d) {
  const auto [method, state] = GetParam();
  BoxMesh mesh(2, 2, 3, 0.1, 0.1, 0.15);
  auto scene = body(mesh, method, 1000, 0.3, {{"tangent", "exact"}});
  auto& x = dofs(*scene).x();
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> noise(-0.01, 0.01);  // m: 10% of an element
  const Mat3 rotation = Eigen::AngleAxisd(1.2, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (auto& p : x) {
    if (std::string(state) != "rest") p += Vec3(noise(rng), noise(rng), noise(rng));
    if (std::string(state) == "deformed+rotated") p = rotation * p + Vec3(0.3, -0.2, 0.1);
  }
  // K d as the solver would ask for it after addForce at this state, to compare with after the
  // checks (which must leave the rotations cached for the state, not for x − ε d).
  auto& dofs_state = dofs(*scene);
  auto stiffnessProduct = [&](bool add_force_first) {
    if (add_force_first) {
      dofs_state.clear(DerivVec::kForce);
      fem(*scene).addForce();
    }
    Eigen::VectorXd dx(dofs_state.numDofs());
    for (Index i = 0; i < dx.size(); ++i) dx[i] = std::sin(1.0 + i);
    dofs_state.deriv(DerivVec::kDx) = dx;
    dofs_state.clear(DerivVec::kDf);
    fem(*scene).addDForce(1.0, 0.0);
    return Eigen::VectorXd(dofs_state.deriv(DerivVec::kDf));
  };
  const Eigen::VectorXd kd_before = stiffnessProduct(true);
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const auto r = testing::checkDerivatives(fem(*scene), seed, 1e-7);
    EXPECT_LT(r.product_vs_fd, 2e-6) << method << " " << state << " seed " << seed;
    EXPECT_LT(r.matrix_vs_product, 1e-12);
    EXPECT_EQ(r.damping_norm, 0) << "no damping of its own (Rayleigh damping is the solver's)";
    EXPECT_EQ(r.damping_vs_fd, 0);
    // (At rest force and energy change are both ~0: nothing to compare.)
    // Only small strain's force is the energy's gradient: SOFA's rotations (the edge frame of
    // large, the edges' polar factors of polar and svd) are not F's polar factor, so the
    // rotation's change does not drop out of ∂E/∂x.
    if (std::string(method) == "small" && std::string(state) != "rest") {
      EXPECT_LT(r.force_vs_energy, 1e-6) << "f = −∂E/∂x: " << method << " " << state;
    }
    if (std::string(state) != "rest") {
      EXPECT_GT(r.force_norm, 1e-3);
    }
  }
  EXPECT_EQ(stiffnessProduct(false), kd_before) << "the caches are the state's again";
}

INSTANTIATE_TEST_SUITE_P(
    MethodsAndStates, FemDerivativeTest,
    ::testing::Values(DerivativeCase{"small", "rest"}, DerivativeCase{"small", "deformed"},
                      DerivativeCase{"large", "rest"}, DerivativeCase{"large", "deformed"},
                      DerivativeCase{"large", "deformed+rotated"},
                      DerivativeCase{"polar", "deformed"},
                      DerivativeCase{"polar", "deformed+rotated"},
                      DerivativeCase{"svd", "deformed+rotated"}),
    [](const auto& param_info) {
      std::string name = std::string(param_info.param.method) + "_" + param_info.param.state;
      for (char& c : name)
        if (c == '+') c = '_';
      return name;
    });

TEST_F(TetrahedronFemTest, CorotatedTangentIsExactForRigidlyRotatedUndeformedElements) {
  // SOFA's R K0 Rᵀ leaves out dR/dx, whose term is proportional to the stress: zero when the
  // element is only rotated.
  for (const char* method : {"large", "polar", "svd"}) {
    BoxMesh mesh(2, 2, 2, 0.1, 0.1, 0.1);
    auto scene = body(mesh, method);
    const Mat3 rotation = Eigen::AngleAxisd(0.9, Vec3(0, 1, 1).normalized()).toRotationMatrix();
    for (auto& p : dofs(*scene).x()) p = rotation * p;
    const auto r = testing::checkDerivatives(fem(*scene), 5, 1e-7);
    EXPECT_LT(r.product_vs_fd, 1e-5) << method;
    EXPECT_LT(r.matrix_asymmetry, 1e-12) << method;
  }
}

TEST_F(TetrahedronFemTest, PolarRotationIsSofasPolarOfTheEdges) {
  // SOFA's polar (and svd, for an element that is not inverted) rotation: the polar factor of
  // the current edges times that of the rest edges, R = P(Ds) P(Dm)ᵀ, which is not the polar
  // factor of F = Ds Dm⁻¹ for a sheared rest element; both are the rotation itself for a rigid
  // motion.
  const std::vector<Vec3> rest = {{0, 0, 0}, {1, 0, 0}, {0.7, 1, 0}, {0.2, 0.3, 1}};
  auto polar = [](const Mat3& m) {
    Eigen::JacobiSVD<Mat3> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
    return Mat3(svd.matrixU() * svd.matrixV().transpose());
  };
  auto edges = [](const std::vector<Vec3>& p) {
    Mat3 d;
    d << p[1] - p[0], p[2] - p[0], p[3] - p[0];
    return d;
  };
  Mat3 stretch;
  stretch << 1.1, 0.2, 0, 0, 0.9, 0.1, 0.05, 0, 1.05;
  const Mat3 turn = Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  for (const char* method : {"polar", "svd"}) {
    for (const bool rigid : {false, true}) {
      SceneGraphBuilder builder;
      builder.root().set("gravity", Vec3(0, 0, 0));
      SceneNodeBuilder& node = builder.root().child("body");
      node.add("MeshTopology")
          .set("position", rest)
          .set("tetrahedra", std::vector<Index>{0, 1, 2, 3});
      node.add("MechanicalObject", "dofs");
      node.add("TetrahedronFEMForceField", "fem").set("method", method);
      auto scene = load(builder, "one.scn");
      std::vector<Vec3> now(4);
      for (int i = 0; i < 4; ++i) now[i] = turn * ((rigid ? Mat3::Identity() : stretch) * rest[i]);
      dofs(*scene).x() = now;
      force(*scene);
      const Mat3 sofa = polar(edges(now)) * polar(edges(rest)).transpose();
      EXPECT_LT((fem(*scene).rotation(0) - sofa).norm(), 1e-12) << method;
      const Mat3 of_f = polar(edges(now) * edges(rest).inverse());
      if (rigid)
        EXPECT_LT((fem(*scene).rotation(0) - turn).norm(), 1e-12) << method;
      else
        EXPECT_GT((sofa - of_f).norm(), 1e-3) << "the shear makes the two rotations differ";
    }
  }
}

TEST_F(TetrahedronFemTest, PatchTestReproducesAnAffineField) {
  // Boundary nodes moved by an affine map, interior nodes solved for: they must land on the same
  // affine map to round-off, for any linear element.
  BoxMesh mesh(3, 3, 3, 0.3, 0.3, 0.3);
  auto scene = body(mesh, "small", 3000, 0.4);
  Mat3 a;
  a << 1.01, 0.02, -0.01, 0.005, 0.98, 0.015, -0.02, 0.01, 1.03;
  const Vec3 c(0.001, -0.002, 0.003);
  auto affine = [&](const Vec3& p) { return Vec3(a * p + c); };
  std::vector<char> fixed(3 * mesh.points.size(), 0);
  auto& x = dofs(*scene).x();
  int interior = 0;
  for (int i = 0; i <= 3; ++i)
    for (int j = 0; j <= 3; ++j)
      for (int k = 0; k <= 3; ++k) {
        const Index n = mesh.node(i, j, k);
        const bool boundary = i == 0 || i == 3 || j == 0 || j == 3 || k == 0 || k == 3;
        if (boundary) {
          x[n] = affine(mesh.points[n]);
          fixed[3 * n] = fixed[3 * n + 1] = fixed[3 * n + 2] = 1;
        } else {
          ++interior;
        }
      }
  ASSERT_EQ(interior, 8);
  solveLinearStatics(*scene, fixed, Eigen::VectorXd::Zero(fixed.size()));
  double worst = 0;
  for (std::size_t n = 0; n < x.size(); ++n)
    worst = std::max(worst, (x[n] - affine(mesh.points[n])).norm());
  EXPECT_LT(worst, 1e-14);
  // And an affine state has no internal force at interior nodes, corotated or not.
  for (const char* method : {"small", "large", "polar"}) {
    auto s = body(mesh, method, 3000, 0.4);
    for (std::size_t n = 0; n < x.size(); ++n) dofs(*s).x()[n] = affine(mesh.points[n]);
    const Eigen::VectorXd f = force(*s);
    const Index inner = mesh.node(1, 2, 1);
    EXPECT_LT(f.segment<3>(3 * inner).norm(), 1e-12) << method;
  }
}

TEST_F(TetrahedronFemTest, RigidRotationByNinetyDegrees) {
  BoxMesh mesh(2, 2, 2, 0.1, 0.1, 0.1);
  const Mat3 rotation = Eigen::AngleAxisd(EIGEN_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  for (const char* method : {"large", "polar", "svd", "small"}) {
    auto scene = body(mesh, method);
    for (auto& p : dofs(*scene).x()) p = rotation * p + Vec3(1, 2, 3);
    const double f = force(*scene).norm();
    const double e = fem(*scene).potentialEnergy();
    if (std::string(method) == "small") {
      // Small strain mistakes a rotation for a deformation: forces of the order of E·L².
      EXPECT_GT(f, 1.0) << "small-strain elements resist a rigid rotation";
      EXPECT_GT(e, 0.01);
    } else {
      EXPECT_LT(f, 1e-10) << method;
      EXPECT_LT(e, 1e-10) << method << ": zero to round-off (E L^3 = 1 J)";
    }
  }
}

TEST_F(TetrahedronFemTest, CantileverConvergesToBeamTheory) {
  // A 0.5 m x 0.1 m x 0.1 m beam clamped at x = 0, a tip load P along -y spread over the tip face.
  // Timoshenko: δ = P L³ / (3 E I) + P L / (κ G A), κ = 5/6 for a rectangle (ν = 0).
  // Linear tetrahedra lock in bending: their error falls as 1/n² with n the elements across the
  // bending direction (y). With ν = 0 nothing varies across the width (z), so two layers there
  // suffice and the refinement goes where the error is: n = 3..24 in y, cubes' aspect kept in x.
  const double length = 0.5, h = 0.1, young = 1e6, poisson = 0.0, load = 1.0;
  const double inertia = h * h * h * h / 12, area = h * h;
  const double g = young / (2 * (1 + poisson));
  const double expected = load * length * length * length / (3 * young * inertia) +
                          load * length / (5.0 / 6.0 * g * area);
  std::printf("  %-12s %10s %12s %10s\n", "mesh", "tetrahedra", "tip (mm)", "error");
  double error = 1;
  double previous = 1e9;
  for (int n : {3, 6, 12, 24}) {
    const int nx = 5 * n, nz = 2;
    BoxMesh mesh(nx, n, nz, length, h, h);
    auto scene = body(mesh, "small", young, poisson);
    std::vector<char> fixed(3 * mesh.points.size(), 0);
    Eigen::VectorXd external = Eigen::VectorXd::Zero(fixed.size());
    int tip_nodes = 0;
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= nz; ++k) {
        const Index root = mesh.node(0, j, k);
        fixed[3 * root] = fixed[3 * root + 1] = fixed[3 * root + 2] = 1;
        ++tip_nodes;
      }
    // Consistent nodal loads of a uniform traction on the tip face (bilinear weights).
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= nz; ++k) {
        const double wj = (j == 0 || j == n) ? 0.5 : 1.0, wk = (k == 0 || k == nz) ? 0.5 : 1.0;
        external[3 * mesh.node(nx, j, k) + 1] = -load * wj * wk / (n * nz);
      }
    solveLinearStatics(*scene, fixed, external);
    // The tip deflection of beam theory: the mean over the tip face.
    double tip = 0;
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= nz; ++k) {
        const Index t = mesh.node(nx, j, k);
        tip += dofs(*scene).x()[t].y() - mesh.points[t].y();
      }
    tip = -tip / tip_nodes;
    error = std::abs(tip - expected) / expected;
    std::printf("  %3dx%dx%-6d %10zu %12.4f %9.2f%%\n", nx, n, nz, mesh.tetrahedra.size(),
                tip * 1e3, 100 * error);
    EXPECT_LT(error, previous) << "the error falls as the mesh is refined";
    if (n >= 12) {
      const double order = std::log2(previous / error);
      std::printf("  %42s order %.2f\n", "", order);
      EXPECT_NEAR(order, 2.0, 0.25) << "linear elements converge at second order in h";
    }
    previous = error;
  }
  std::printf("  beam theory %23.4f\n", expected * 1e3);
  EXPECT_LT(error, 0.02) << "finest mesh within 2% of Timoshenko";
}

TEST_F(TetrahedronFemTest, ColumnUnderItsOwnWeightStretchesAsTheory) {
  // A column hanging from its top: δ = ρ g L² / (2 E) at the free end (ν = 0: no lateral effect).
  const double length = 1.0, side = 0.1, young = 1e6, density = 1000, g = 9.81;
  BoxMesh mesh(2, 20, 2, side, length, side);
  auto scene = body(mesh, "small", young, 0.0);
  std::vector<char> fixed(3 * mesh.points.size(), 0);
  Eigen::VectorXd weight = Eigen::VectorXd::Zero(fixed.size());
  for (int i = 0; i <= 2; ++i)
    for (int k = 0; k <= 2; ++k) {
      const Index top = mesh.node(i, 20, k);
      fixed[3 * top] = fixed[3 * top + 1] = fixed[3 * top + 2] = 1;
    }
  // Lumped weights: ρ V / 4 per node per tetrahedron.
  for (const auto& t : mesh.tetrahedra) {
    const auto& p = mesh.points;
    const double v = (p[t[1]] - p[t[0]]).dot((p[t[2]] - p[t[0]]).cross(p[t[3]] - p[t[0]])) / 6;
    for (Index n : t) weight[3 * n + 1] -= density * g * v / 4;
  }
  solveLinearStatics(*scene, fixed, weight);
  const double expected = density * g * length * length / (2 * young);
  double bottom = 0;
  for (int i = 0; i <= 2; ++i)
    for (int k = 0; k <= 2; ++k)
      bottom += mesh.points[mesh.node(i, 0, k)].y() - dofs(*scene).x()[mesh.node(i, 0, k)].y();
  bottom /= 9;
  EXPECT_NEAR(bottom, expected, 0.01 * expected);
}

TEST_F(TetrahedronFemTest, LoadSpreadOverABallConvergesUnderRefinementWhereAPointLoadDoesNot) {
  // A 10 cm cube of 1 kPa tissue on a clamped base, pressed down by 0.1 N at the centre of its
  // top face, as a needle's tip presses a capsule. Applied at one node (what a force on one
  // material point of a mesh is), the load's displacement grows as the mesh is refined (the
  // continuum's is infinite: u ~ F / (E h)); spread over a ball of 2 cm with the statically
  // equivalent weights of spreadOverBall, it converges.
  const double side = 0.1, young = 1000, poisson = 0.45, load = 0.1, radius = 0.02;
  std::printf("  %6s %10s %16s %16s\n", "cells", "tetrahedra", "point load (mm)", "spread (mm)");
  std::vector<double> point_u, spread_u;
  for (int n : {6, 12, 18}) {
    BoxMesh mesh(n, n, n, side, side, side);
    auto scene = body(mesh, "small", young, poisson);
    std::vector<char> fixed(3 * mesh.points.size(), 0);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        const Index base = mesh.node(i, j, 0);
        fixed[3 * base] = fixed[3 * base + 1] = fixed[3 * base + 2] = 1;
      }
    const Index centre = mesh.node(n / 2, n / 2, n);
    const Vec3 p = mesh.points[centre];
    // The point load.
    Eigen::VectorXd external = Eigen::VectorXd::Zero(fixed.size());
    external[3 * centre + 2] = -load;
    solveLinearStatics(*scene, fixed, external);
    point_u.push_back(p.z() - dofs(*scene).x()[centre].z());
    // The spread load, on the same mesh from rest.
    dofs(*scene).x() = mesh.points;
    const auto patch = components::spreadOverBall(mesh.points, p, radius);
    ASSERT_TRUE(patch.has_value());
    double total = 0;
    Vec3 moment = Vec3::Zero();
    external.setZero();
    for (std::size_t k = 0; k < patch->nodes.size(); ++k) {
      external[3 * patch->nodes[k] + 2] = -load * patch->weights[k];
      total += patch->weights[k];
      moment += patch->weights[k] * (mesh.points[patch->nodes[k]] - p);
    }
    EXPECT_NEAR(total, 1.0, 1e-12) << "the nodal forces sum to the load";
    EXPECT_LT(moment.norm(), 1e-14) << "and have no moment about its point";
    solveLinearStatics(*scene, fixed, external);
    spread_u.push_back(p.z() - patch->position(dofs(*scene).x()).z());
    std::printf("  %6d %10zu %16.3f %16.3f\n", n, mesh.tetrahedra.size(), 1e3 * point_u.back(),
                1e3 * spread_u.back());
  }
  EXPECT_GT(point_u[2], 1.3 * point_u[1]) << "a point load sinks deeper at every refinement";
  EXPECT_GT(point_u[1], 1.3 * point_u[0]);
  const double first = std::abs(spread_u[1] - spread_u[0]);
  const double second = std::abs(spread_u[2] - spread_u[1]);
  EXPECT_LT(second, 0.5 * first) << "the spread load's displacement converges";
  EXPECT_LT(second, 0.05 * spread_u[2]);
}

TEST_F(TetrahedronFemTest, LargeDeformationStaysStableAndCorotationConservesVolume) {
  // A soft cantilever (10 x 2 x 2 cm, E = 20 kPa) sagging under gravity until its tip has dropped
  // by more than 30% of its length: corotational elements keep the volume (ν = 0.45), small-strain
  // ones mistake the rotation for stretching and swell.
  auto run = [&](const char* method, double& tip_drop) {
    BoxMesh mesh(20, 4, 4, 0.1, 0.02, 0.02);
    std::vector<Index> clamped;
    for (int j = 0; j <= 4; ++j)
      for (int k = 0; k <= 4; ++k) clamped.push_back(mesh.node(0, j, k));
    SceneGraphBuilder builder;
    builder.root().set("dt", 0.02).set("gravity", Vec3(0, -9.81, 0));
    SceneNodeBuilder& node = builder.root().child("body");
    node.add("EulerImplicitSolver").set("rayleighMass", 5);
    node.add("SparseLDLSolver");
    node.add("MeshTopology", "topology")
        .set("position", mesh.points)
        .set("tetrahedra", mesh.tetrahedra);
    node.add("MechanicalObject", "dofs");
    node.add("MeshMatrixMass").set("massDensity", 1000);
    node.add("FixedConstraint").set("indices", clamped);
    node.add("TetrahedronFEMForceField", "fem")
        .set("method", method)
        .set("youngModulus", 20000)
        .set("poissonRatio", 0.45);
    auto scene = load(builder, "sag.scn");
    scene->step(150);
    double volume = 0, rest = 0;
    const auto& x = dofs(*scene).x();
    for (const auto& t : mesh.tetrahedra) {
      volume += (x[t[1]] - x[t[0]]).dot((x[t[2]] - x[t[0]]).cross(x[t[3]] - x[t[0]])) / 6;
      const auto& p = mesh.points;
      rest += (p[t[1]] - p[t[0]]).dot((p[t[2]] - p[t[0]]).cross(p[t[3]] - p[t[0]])) / 6;
    }
    for (const auto& p : x) EXPECT_TRUE(p.allFinite()) << method;
    const Index tip = mesh.node(20, 2, 2);
    tip_drop = mesh.points[tip].y() - x[tip].y();
    return (volume - rest) / rest;
  };
  double drop_corotational = 0, drop_linear = 0;
  const double corotational = run("large", drop_corotational);
  const double linear = run("small", drop_linear);
  std::printf("  tip drop: corotational %.1f mm, small strain %.1f mm\n", drop_corotational * 1e3,
              drop_linear * 1e3);
  std::printf("  volume change: corotational %+.3f%%, small strain %+.3f%%\n", 100 * corotational,
              100 * linear);
  EXPECT_GT(drop_corotational, 0.03) << "a large deformation: more than 30% of the length";
  EXPECT_LT(std::abs(corotational), 0.01);
  EXPECT_LT(std::abs(corotational), 0.25 * std::abs(linear));
}

TEST_F(TetrahedronFemTest, RejectsBadParameters) {
  BoxMesh mesh(1, 1, 1, 0.1, 0.1, 0.1);
  SceneGraphBuilder scene;
  scene.root().add("MeshTopology").set("position", mesh.points).set("tetrahedra", mesh.tetrahedra);
  scene.root().add("MechanicalObject");
  scene.root()
      .add("TetrahedronFEMForceField", "FEM")
      .set("method", "lage")
      .set("youngModulus", -3)
      .set("poissonRatio", 0.5);
  const std::string error = loadError(scene);
  EXPECT_NE(error.find("bad.scn:6: error: TetrahedronFEMForceField 'FEM': attribute 'method': "
                       "expected one of small, large, polar, svd, got \"lage\" (did you mean "
                       "\"large\"?)"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("attribute 'youngModulus': expected positive numbers, got \"-3\""),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("attribute 'poissonRatio': expected a Poisson ratio in (-1, 0.5), got "
                       "\"0.5\""),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace haystack
