// Corotational Timoshenko beams (BeamFEMForceField): the element matrix, a cantilever needle
// against Timoshenko's tip deflection for 1 to 40 elements (solid and tube), the shear term on a
// stubby beam, exact pure bending, tension and torsion, large deflections against the elastica,
// derivatives by finite differences (at rest, deformed, rotated; exact, symmetric and corotated
// tangents), rigid motions, the implicit solver (SparseLDL and CG), UniformMass over the frames
// and a needle under its own weight, bad input, and the shipped needle scene.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <Eigen/SparseLU>

#include "components/forcefield/beam_fem_force_field.h"
#include "framework/base_mass.h"
#include "framework/matrix_accumulator.h"
#include "framework/mechanical_system.h"
#include "tests/derivative_checks.h"
#include "tests/spring_scenes.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using components::BeamFEMForceField;
using components::Mat12;

/// A straight beam of `elements` elements along x from the origin, frames aligned with the world
/// (x along the beam, as SOFA's needles), node 0 fixed unless `fixed` is false.
struct Needle {
  int elements = 10;
  double length = 0.17;      // m
  double radius = 0.635e-3;  // m, 18 G
  double inner = 0;          // m
  double young = 75e9;       // Pa
  double poisson = 0.3;
  std::string tangent = "exact";
  bool fixed = true;
  testing::NodeContent extra;    // more components in the needle's node
  Vec3 gravity = Vec3(0, 0, 0);  // m/s²
  double dt = 0.01;              // s

  SceneGraphBuilder scene() const {
    std::vector<double> position;  // frames: centre, then the identity quaternion
    for (int i = 0; i <= elements; ++i)
      position.insert(position.end(), {length * i / elements, 0, 0, 0, 0, 0, 1});
    std::vector<Index> lines;
    for (int i = 0; i < elements; ++i) lines.insert(lines.end(), {Index(i), Index(i + 1)});
    SceneGraphBuilder builder;
    builder.root().set("dt", dt).set("gravity", gravity);
    SceneNodeBuilder& needle = builder.root().child("needle");
    needle.add("MechanicalObject", "dofs").set("template", "Rigid3d").set("position", position);
    needle.add("MeshTopology", "lines").set("lines", lines);
    if (fixed) needle.add("FixedConstraint", "fix").set("indices", 0);
    needle.add("BeamFEMForceField", "beam")
        .set("radius", radius)
        .set("radiusInner", inner)
        .set("youngModulus", young)
        .set("poissonRatio", poisson)
        .set("tangent", tangent);
    if (extra) extra(needle);
    return builder;
  }
  double momentOfArea() const { return EIGEN_PI * (std::pow(radius, 4) - std::pow(inner, 4)) / 4; }
  double area() const { return EIGEN_PI * (radius * radius - inner * inner); }
  double shearModulus() const { return young / (2 * (1 + poisson)); }
  double kappa() const {
    const double m2 = inner * inner / (radius * radius), p = (1 + m2) * (1 + m2);
    return 6 * (1 + poisson) * p / ((7 + 6 * poisson) * p + (20 + 12 * poisson) * m2);
  }
  /// Timoshenko's tip deflection under a tip load P: PL³/(3EI) + PL/(κGA).
  double tipDeflection(double p) const {
    return p * std::pow(length, 3) / (3 * young * momentOfArea()) +
           p * length / (kappa() * shearModulus() * area());
  }
};

class BeamFemTest : public testing::DiagnosticsTest {
 protected:
  using testing::DiagnosticsTest::load;  // a scene; load() below is a nodal load

  static Rigid3State& dofs(Scene& s) {
    return *dynamic_cast<Rigid3State*>(s.root().findComponent("/needle/dofs"));
  }
  static BeamFEMForceField& beam(Scene& s) {
    return *dynamic_cast<BeamFEMForceField*>(s.root().findComponent("/needle/beam"));
  }

  struct Statics {
    int iterations = 0;      // Newton iterations, all load steps
    int worst_step = 0;      // most iterations in one load step
    bool converged = false;  // every load step converged
  };
  /// Static equilibrium f(x) + λ·external = 0 by Newton's method with the force fields' tangent
  /// (assembled, projected on the free DoFs, solved by sparse LU so that an unsymmetric tangent
  /// is used as it is), λ going to 1 in `load_steps` equal steps. `external` is a global force
  /// vector (N, N·m) in the numbering of the scene's MechanicalSystem.
  static Statics solveStatics(Scene& scene, const Eigen::VectorXd& external, int load_steps = 1) {
    MechanicalSystem system;
    system.build(scene.root());
    Statics out;
    out.converged = true;
    for (int step = 1; step <= load_steps; ++step) {
      const double lambda = static_cast<double>(step) / load_steps;
      bool done = false;
      int it = 0;
      for (; it < 40 && !done; ++it) {
        Eigen::VectorXd f;
        system.computeForce(f);
        f += lambda * external;
        system.project(f);
        Eigen::SparseMatrix<double> k;
        system.assembleMBK(0, 0, -1, k);  // −∂f/∂x
        system.projectMatrix(k);
        k.makeCompressed();
        Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(k);
        if (lu.info() != Eigen::Success) return out.converged = false, out;
        const Eigen::VectorXd dx = lu.solve(f);
        system.addToPositions(dx, 1.0);
        done = dx.norm() < 1e-13;
      }
      out.iterations += it;
      out.worst_step = std::max(out.worst_step, it);
      out.converged &= done;
    }
    return out;
  }
  /// A global load vector with `load` (force, torque) on node `node` of the needle.
  static Eigen::VectorXd nodeLoad(Scene& scene, Index node, const Vec6& load) {
    Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs(scene).numDofs());
    f.segment<6>(6 * node) = load;
    return f;
  }
  static Vec6 load(const Vec3& force, const Vec3& torque = Vec3::Zero()) {
    Vec6 v;
    v << force, torque;
    return v;
  }
};

TEST_F(BeamFemTest, SectionAndElementMatrixAreTimoshenkos) {
  Needle spec;
  spec.elements = 1;
  spec.length = 0.1;
  spec.radius = 0.02;
  spec.young = 1e9;
  spec.poisson = 0.3;
  auto scene = load(spec.scene());
  const auto& ff = beam(*scene);
  const double e = spec.young, g = spec.shearModulus(), i = spec.momentOfArea(), l = spec.length;
  EXPECT_NEAR(ff.area(), EIGEN_PI * 4e-4, 1e-18);
  EXPECT_NEAR(ff.momentOfArea(), EIGEN_PI * 1.6e-7 / 4, 1e-22);
  EXPECT_NEAR(ff.torsionConstant(), 2 * ff.momentOfArea(), 1e-22);
  EXPECT_NEAR(ff.shearCoefficient(), 6 * 1.3 / (7 + 1.8), 1e-15);
  // Cowper's tube coefficient: solid and thin-walled limits.
  EXPECT_NEAR(components::circularShearCoefficient(0.3, 0.0), 7.8 / 8.8, 1e-15);
  EXPECT_NEAR(components::circularShearCoefficient(0.3, 1.0), 2 * 1.3 / (4 + 0.9), 1e-15);
  const double phi = 12 * e * i / (ff.shearCoefficient() * g * ff.area() * l * l);
  EXPECT_GT(phi, 0.3) << "a stubby beam, where shear matters";
  const Mat12 k = ff.localStiffness(0);
  const double c = e * i / (l * l * l * (1 + phi));
  EXPECT_NEAR(k(0, 0), e * ff.area() / l, 1e-6 * k(0, 0));
  EXPECT_NEAR(k(3, 9), -g * 2 * i / l, 1e-6 * k(3, 3));
  EXPECT_NEAR(k(1, 1), 12 * c, 1e-9 * k(1, 1));
  EXPECT_NEAR(k(5, 5), (4 + phi) * l * l * c, 1e-9 * k(5, 5));
  EXPECT_NEAR(k(5, 11), (2 - phi) * l * l * c, 1e-9 * k(5, 5));
  EXPECT_NEAR(k(4, 10), (2 - phi) * l * l * c, 1e-9 * k(5, 5));
  EXPECT_NEAR(k(2, 4), -6 * l * c, 1e-9 * k(1, 1));
  EXPECT_NEAR(k(1, 5), 6 * l * c, 1e-9 * k(1, 1));
  EXPECT_LT((k - k.transpose()).norm(), 1e-15 * k.norm());
  // Rigid modes of the element: translations and rotations about node a.
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Matrix<double, 12, 1> t = Eigen::Matrix<double, 12, 1>::Zero();
    t[axis] = t[6 + axis] = 1;
    EXPECT_LT((k * t).norm(), 1e-12 * k.norm());
    Eigen::Matrix<double, 12, 1> w = Eigen::Matrix<double, 12, 1>::Zero();
    w.segment<3>(3) = w.segment<3>(9) = Vec3::Unit(axis);
    w.segment<3>(6) = Vec3::Unit(axis).cross(Vec3(l, 0, 0));
    EXPECT_LT((k * w).norm(), 1e-12 * k.norm() * l);
  }
}

TEST_F(BeamFemTest, TangentAtRestIsTheRotatedElementMatrixForEveryForm) {
  // One oblique element whose node frames do not point along it: at rest every form of the
  // tangent is −T K_l Tᵀ, T the rest element frame on each 3-block.
  const Vec3 xa(0.1, -0.2, 0.3), xb = xa + Vec3(0.03, 0.04, -0.05);
  const Quat qa(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  const Quat qb(Eigen::AngleAxisd(-1.1, Vec3(0, 1, -1).normalized()));
  for (const char* form : {"corotated", "symmetric", "exact"}) {
    // The two frames: centre, then quaternion (x y z w, as Eigen's coeffs()).
    const std::vector<double> position = {xa.x(), xa.y(), xa.z(), qa.x(), qa.y(), qa.z(), qa.w(),
                                          xb.x(), xb.y(), xb.z(), qb.x(), qb.y(), qb.z(), qb.w()};
    SceneGraphBuilder builder;
    SceneNodeBuilder& needle = builder.root().child("needle");
    needle.add("MechanicalObject", "dofs").set("template", "Rigid3d").set("position", position);
    needle.add("MeshTopology").set("lines", std::vector<Index>{0, 1});
    needle.add("BeamFEMForceField", "beam")
        .set("radius", 0.01)
        .set("youngModulus", 2e8)
        .set("poissonRatio", 0.35)
        .set("tangent", form);
    auto scene = load(builder);
    auto& ff = beam(*scene);
    TripletAccumulator acc({{&dofs(*scene), 0}});
    ff.addForce();
    ff.addToMatrix(acc, 1.0, 0.0);
    Eigen::SparseMatrix<double> k;
    acc.build(k, 12);
    // The rest frame: x along the chord; the section is round, so y and z are any pair: compare
    // with the x axis fixed and the frame's own y, z taken from the rotation that turns qa's x.
    const Vec3 axis = (xb - xa).normalized();
    const Mat3 frame =
        (Quat::FromTwoVectors(qa * Vec3::UnitX(), axis) * qa).normalized().toRotationMatrix();
    Mat12 t = Mat12::Zero();
    for (int b = 0; b < 4; ++b) t.block<3, 3>(3 * b, 3 * b) = frame;
    const Mat12 expected = -t * ff.localStiffness(0) * t.transpose();
    const Mat12 got = Mat12(k);
    EXPECT_LT((got - expected).norm(), 1e-10 * expected.norm()) << form;
  }
}

TEST_F(BeamFemTest, CantileverNeedleMatchesTimoshenkoForAnyMesh) {
  // 18 G needle (r = 0.635 mm), E = 75 GPa, ν = 0.3, L = 17 cm, P = 0.01 N at the tip; solid and
  // a regular-wall tube (inner diameter 0.84 mm).
  Needle reference;
  EXPECT_NEAR(reference.tipDeflection(0.01), 1.710e-3, 0.0005e-3) << "docs/references.md's figure";
  std::printf("  %-6s %8s %14s %14s %10s\n", "case", "elements", "tip (mm)", "Timoshenko", "error");
  for (double inner : {0.0, 0.42e-3}) {
    for (int n : {1, 2, 5, 10, 20, 40}) {
      Needle spec;
      spec.elements = n;
      spec.inner = inner;
      auto scene = load(spec.scene());
      const double p = 0.01;
      const auto result = solveStatics(*scene, nodeLoad(*scene, n, load(Vec3(0, -p, 0))));
      ASSERT_TRUE(result.converged) << n;
      const Vec3 tip = dofs(*scene).x()[n].center;
      const double expected = spec.tipDeflection(p);
      const double error = (-tip.y() - expected) / expected;
      std::printf("  %-6s %8d %14.6f %14.6f %9.4f%%\n", inner > 0 ? "tube" : "solid", n,
                  -tip.y() * 1e3, expected * 1e3, 100 * error);
      EXPECT_LT(std::abs(error), 0.005) << (inner > 0 ? "tube " : "solid ") << n;
      EXPECT_NEAR(tip.z(), 0.0, 1e-15);
      EXPECT_LE(result.worst_step, 6) << "Newton with the exact tangent converges fast";
    }
  }
}

TEST_F(BeamFemTest, ShearTermOfAStubbyBeam) {
  // L/r = 5: the shear deflection is ~9% of the bending one. One element and four give
  // Timoshenko's δ (exact nodal values for end loads), not Euler-Bernoulli's.
  for (int n : {1, 4}) {
    for (double inner : {0.0, 0.012}) {
      Needle spec;
      spec.elements = n;
      spec.length = 0.1;
      spec.radius = 0.02;
      spec.inner = inner;
      spec.young = 1e9;
      auto scene = load(spec.scene());
      const double p = 1e-3 * spec.young * spec.momentOfArea() / std::pow(spec.length, 2);
      ASSERT_TRUE(solveStatics(*scene, nodeLoad(*scene, n, load(Vec3(0, 0, p)))).converged);
      const double tip = dofs(*scene).x()[n].center.z();
      const double bending = p * std::pow(spec.length, 3) / (3 * spec.young * spec.momentOfArea());
      EXPECT_NEAR(tip, spec.tipDeflection(p), 2e-6 * tip) << n << " inner " << inner;
      EXPECT_GT(tip, 1.05 * bending) << "shear adds to the deflection";
    }
  }
}

TEST_F(BeamFemTest, PureBendingHasExactCurvature) {
  // A tip moment M bends the needle into a circular arc of curvature M/EI: a quarter circle here.
  // Each element turns by exactly M L_e / EI; the nodes lie on a circle whose chords are L_e.
  Needle spec;
  spec.elements = 20;
  auto scene = load(spec.scene());
  const double ei = spec.young * spec.momentOfArea();
  const double curvature = EIGEN_PI / 2 / spec.length, moment = curvature * ei;
  const auto result =
      solveStatics(*scene, nodeLoad(*scene, 20, load(Vec3::Zero(), Vec3(0, 0, moment))), 4);
  ASSERT_TRUE(result.converged);
  const auto& x = dofs(*scene).x();
  const double le = spec.length / spec.elements;
  const double radius = le / (2 * std::sin(curvature * le / 2));  // the discrete arc
  for (int i = 0; i <= spec.elements; ++i) {
    const Eigen::AngleAxisd r(x[i].orientation);
    EXPECT_NEAR(r.angle() * (i ? r.axis().z() : 1.0), curvature * le * i, 1e-9) << i;
    EXPECT_NEAR((x[i].center - Vec3(0, radius, 0)).norm(), radius, 1e-12) << i;
  }
  // Against the continuous arc: the discrete radius is larger by (κ L_e)² / 24 (2.6e-4 here).
  const Vec3 exact(std::sin(EIGEN_PI / 2) / curvature, (1 - std::cos(EIGEN_PI / 2)) / curvature, 0);
  const double error = (x[20].center - exact).norm() / spec.length;
  std::printf("  quarter circle, 20 elements: tip off the arc by %.3g L\n", error);
  EXPECT_LT(error, 3e-4);
}

TEST_F(BeamFemTest, TensionAndTorsionAreExact) {
  for (int n : {1, 7}) {
    Needle spec;
    spec.elements = n;
    auto scene = load(spec.scene());
    const double p = 20.0;  // N: strain 2e-4
    ASSERT_TRUE(solveStatics(*scene, nodeLoad(*scene, n, load(Vec3(p, 0, 0)))).converged);
    const double stretch = dofs(*scene).x()[n].center.x() - spec.length;
    EXPECT_NEAR(stretch, p * spec.length / (spec.young * spec.area()), 1e-12 * stretch) << n;

    auto twisted = load(spec.scene());
    const double gj = spec.shearModulus() * 2 * spec.momentOfArea();
    const double torque = 1.0 * gj / spec.length;  // one radian at the tip
    ASSERT_TRUE(
        solveStatics(*twisted, nodeLoad(*twisted, n, load(Vec3::Zero(), Vec3(torque, 0, 0))), 2)
            .converged);
    const Eigen::AngleAxisd tip(dofs(*twisted).x()[n].orientation);
    EXPECT_NEAR(tip.angle() * tip.axis().x(), torque * spec.length / gj, 1e-10) << n;
    EXPECT_LT((dofs(*twisted).x()[n].center - Vec3(spec.length, 0, 0)).norm(), 1e-15);
  }
}

TEST_F(BeamFemTest, LargeDeflectionMatchesTheElastica) {
  // A dead tip load P with PL²/EI = 1 and 2. Reference: the elastica θ'' = −α cos θ,
  // θ(0) = 0, θ'(L) = 0, integrated by shooting (RK4, 4000 steps): tip drop δ/L 0.30172 and
  // 0.49346, shortening 0.05643 and 0.16064 (Bisshopping & Drucker's table: 0.3017, 0.0566;
  // 0.4934, 0.1606).
  struct Case {
    double alpha, drop, shortening;
  };
  for (const Case c : {Case{1.0, 0.301721, 0.056433}, Case{2.0, 0.493457, 0.160642}}) {
    Needle spec;
    spec.elements = 40;
    auto scene = load(spec.scene());
    const double p = c.alpha * spec.young * spec.momentOfArea() / (spec.length * spec.length);
    const auto result = solveStatics(*scene, nodeLoad(*scene, 40, load(Vec3(0, -p, 0))), 5);
    ASSERT_TRUE(result.converged) << c.alpha;
    const Vec3 tip = dofs(*scene).x()[40].center;
    const double drop = -tip.y() / spec.length, shortening = 1 - tip.x() / spec.length;
    std::printf(
        "  PL2/EI = %.0f: drop %.5f L (%.3f%%), shortening %.5f L (%.3f%%), %d Newton "
        "iterations in 5 load steps\n",
        c.alpha, drop, 100 * (drop / c.drop - 1), shortening, 100 * (shortening / c.shortening - 1),
        result.iterations);
    EXPECT_NEAR(drop, c.drop, 0.01 * c.drop);
    EXPECT_NEAR(shortening, c.shortening, 0.01 * c.shortening);
    EXPECT_LE(result.worst_step, 10);
  }
}

// Random deformations of a 4-element stubby beam (so shear is not negligible), with nodes moved
// by ~5% of an element and turned by up to ~0.3 rad; "rotated" adds a rigid motion of 1.3 rad.
struct DerivativeCase {
  const char* tangent;
  const char* state;
};

class BeamDerivativeTest : public BeamFemTest,
                           public ::testing::WithParamInterface<DerivativeCase> {
 protected:
  std::unique_ptr<Scene> deformed(const std::string& tangent, const std::string& state,
                                  unsigned seed = 2024) {
    Needle spec;
    spec.elements = 4;
    spec.length = 0.2;
    spec.radius = 0.01;
    spec.young = 1e6;
    spec.poisson = 0.35;
    spec.fixed = false;
    spec.tangent = tangent;
    auto scene = load(spec.scene());
    auto& x = dofs(*scene).x();
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> noise(-1, 1);
    const Quat rigid(Eigen::AngleAxisd(1.3, Vec3(1, -2, 0.5).normalized()));
    for (auto& frame : x) {
      if (state == "deformed" || state == "rotated") {
        frame.center += 0.0025 * Vec3(noise(rng), noise(rng), noise(rng));
        const Vec3 w = 0.3 * Vec3(noise(rng), noise(rng), noise(rng));
        frame.orientation =
            (Quat(Eigen::AngleAxisd(w.norm(), w.normalized())) * frame.orientation).normalized();
      }
      if (state == "rotated" || state == "rigidly_rotated") {
        frame.center = rigid * frame.center + Vec3(0.3, -0.1, 0.2);
        frame.orientation = (rigid * frame.orientation).normalized();
      }
    }
    return scene;
  }
};

TEST_P(BeamDerivativeTest, Derivatives_BeamFEMForceField_Rigid3d) {
  const auto [tangent, state] = GetParam();
  auto scene = deformed(tangent, state);
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const auto r = testing::checkDerivatives(beam(*scene), seed, 1e-6);
    // (Without deformation f and dE are both ~0: their ratio means nothing and is not shown.)
    char energy[32] = "-";
    if (r.force_norm > 1e-9) std::snprintf(energy, sizeof(energy), "%.1e", r.force_vs_energy);
    std::printf("  %-9s %-15s seed %u: K d vs FD %.2e, matrix vs product %.1e, f vs -dE %s\n",
                tangent, state, seed, r.product_vs_fd, r.matrix_vs_product, energy);
    EXPECT_LT(r.product_vs_fd, 1e-6) << tangent << " " << state << " seed " << seed;
    EXPECT_LT(r.matrix_vs_product, 1e-12);
    EXPECT_EQ(r.damping_norm, 0) << "no damping of its own";
    EXPECT_EQ(r.damping_vs_fd, 0);
    if (std::string(state) == "deformed" || std::string(state) == "rotated") {
      EXPECT_LT(r.force_vs_energy, 1e-6) << "f = −∂E/∂x: " << state;
      EXPECT_GT(r.force_norm, 1e-3);
    } else {
      EXPECT_LT(r.force_norm, 1e-12) << "no force without deformation";
    }
    if (std::string(tangent) != "exact") {
      EXPECT_LT(r.matrix_asymmetry, 1e-14);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(TangentsAndStates, BeamDerivativeTest,
                         ::testing::Values(DerivativeCase{"exact", "rest"},
                                           DerivativeCase{"exact", "deformed"},
                                           DerivativeCase{"exact", "rotated"},
                                           DerivativeCase{"exact", "rigidly_rotated"},
                                           DerivativeCase{"corotated", "rest"},
                                           DerivativeCase{"corotated", "rigidly_rotated"},
                                           DerivativeCase{"symmetric", "rigidly_rotated"}),
                         [](const auto& param_info) {
                           return std::string(param_info.param.tangent) + "_" +
                                  param_info.param.state;
                         });

TEST_F(BeamDerivativeTest, SymmetricAndCorotatedTangentsAreApproximationsAwayFromRest) {
  // What the two cheaper forms leave out, on the deformed state: for the record, and so that the
  // exact tests above are not vacuous.
  for (const char* form : {"symmetric", "corotated"}) {
    auto scene = deformed(form, "deformed");
    const auto r = testing::checkDerivatives(beam(*scene), 1, 1e-6);
    std::printf("  %-9s deformed: K d vs FD %.2e\n", form, r.product_vs_fd);
    EXPECT_GT(r.product_vs_fd, std::string(form) == "symmetric" ? 1e-6 : 1e-4) << form;
    EXPECT_LT(r.matrix_asymmetry, 1e-14) << form;
  }
}

TEST_F(BeamFemTest, SymmetricTangentIsExactAtEquilibriumWithoutAppliedTorques) {
  // The exact tangent differs from its symmetric part by ½[τ]× on each node's rotation block,
  // τ the net torque the beams put on the node: zero at equilibrium where no torque is applied.
  Needle spec;
  spec.elements = 10;
  auto scene = load(spec.scene());
  const double p = spec.young * spec.momentOfArea() / (spec.length * spec.length);
  ASSERT_TRUE(solveStatics(*scene, nodeLoad(*scene, 10, load(Vec3(0, -p, 0.3 * p))), 4).converged);
  auto matrix = [&](const char* form) {
    std::string problem;
    EXPECT_TRUE(beam(*scene).findField("tangent")->read(form, problem)) << problem;
    beam(*scene).reinit();
    dofs(*scene).clear(DerivVec::kForce);
    beam(*scene).addForce();
    TripletAccumulator acc({{&dofs(*scene), 0}});
    beam(*scene).addToMatrix(acc, 1.0, 0.0);
    Eigen::SparseMatrix<double> k;
    acc.build(k, dofs(*scene).numDofs());
    // Free DoFs only: node 0 is fixed (and carries the reaction torque).
    return Eigen::MatrixXd(Eigen::MatrixXd(k).bottomRightCorner(60, 60));
  };
  const Eigen::MatrixXd exact = matrix("exact"), symmetric = matrix("symmetric");
  EXPECT_LT((exact - symmetric).norm(), 1e-9 * exact.norm());
  // Not a trivial equality: leaving out the geometric stiffness (corotated) changes the
  // compliance of the loaded needle to a further tip force by far more.
  Eigen::VectorXd push = Eigen::VectorXd::Zero(60);
  push[60 - 6 + 1] = 1;  // the tip, along y
  const Eigen::VectorXd u_exact = exact.lu().solve(push);
  const Eigen::VectorXd u_symmetric = symmetric.lu().solve(push);
  const Eigen::VectorXd u_corotated = matrix("corotated").lu().solve(push);
  EXPECT_LT((u_symmetric - u_exact).norm(), 1e-8 * u_exact.norm());
  EXPECT_GT((u_corotated - u_exact).norm(), 1e-2 * u_exact.norm()) << "geometric stiffness";
}

TEST_F(BeamFemTest, RigidMotionGivesNoForceAndForcesTurnWithTheBeam) {
  Needle spec;
  spec.elements = 6;
  spec.fixed = false;
  auto scene = load(spec.scene());
  auto& x = dofs(*scene).x();
  const Quat g(Eigen::AngleAxisd(2.5, Vec3(0.3, -1, 2).normalized()));
  const Vec3 shift(0.4, -0.7, 1.1);
  auto moveRigidly = [&] {
    for (auto& frame : x) {
      frame.center = g * frame.center + shift;
      frame.orientation = (g * frame.orientation).normalized();
    }
  };
  auto force = [&] {
    dofs(*scene).clear(DerivVec::kForce);
    beam(*scene).addForce();
    return Eigen::VectorXd(dofs(*scene).deriv(DerivVec::kForce));
  };
  moveRigidly();
  EXPECT_LT(force().norm(), 1e-8) << "N and N·m; EA alone is 9.5e4 N";
  EXPECT_LT(beam(*scene).potentialEnergy(), 1e-20);
  // A deformed state moved rigidly: the same forces, turned.
  scene->reset();  // back to the initial positions
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-1, 1);
  for (auto& frame : x) {
    frame.center += 1e-4 * Vec3(noise(rng), noise(rng), noise(rng));
    const Vec3 w = 0.05 * Vec3(noise(rng), noise(rng), noise(rng));
    frame.orientation = Quat(Eigen::AngleAxisd(w.norm(), w.normalized())) * frame.orientation;
  }
  const Eigen::VectorXd before = force();
  const double energy = beam(*scene).potentialEnergy();
  moveRigidly();
  const Eigen::VectorXd after = force();
  Eigen::VectorXd turned(before.size());
  for (Eigen::Index i = 0; i < before.size(); i += 3)
    turned.segment<3>(i) = g * before.segment<3>(i);
  EXPECT_GT(before.norm(), 1.0);
  EXPECT_LT((after - turned).norm(), 1e-9 * before.norm());
  EXPECT_NEAR(beam(*scene).potentialEnergy(), energy, 1e-9 * energy);
}

/// The needle's frames: UniformMass with the total mass of a nitinol needle (6450 kg/m³) and,
/// per unit mass, the inertia of a segment of length L/n about its centre.
void addNeedleMass(SceneNodeBuilder& node, const Needle& spec) {
  const double total = 6450 * spec.area() * spec.length;
  const double l = spec.length / spec.elements, r2 = spec.radius * spec.radius;
  const double axial = r2 / 2, transverse = l * l / 12 + r2 / 4;
  node.add("UniformMass", "mass")
      .set("totalMass", total)
      .set("vertexMass",
           std::vector<double>{1, 1, axial, 0, 0, 0, transverse, 0, 0, 0, transverse});
}

TEST_F(BeamFemTest, ImplicitSolverReachesTheStaticLargeDeflection) {
  // EulerImplicitSolver (one linearisation per step) with SparseLDLSolver or CG, the load of
  // PL²/EI = 1 applied at once to the straight needle: it settles on Newton's static answer.
  // With the default (corotated) tangent the step can be long; with the symmetric tangent
  // (geometric stiffness included) a step of 0.02 s or more diverges under this sudden load.
  Needle spec;
  spec.elements = 40;
  const double p = spec.young * spec.momentOfArea() / (spec.length * spec.length);
  auto newton = load(spec.scene());
  ASSERT_TRUE(solveStatics(*newton, nodeLoad(*newton, 40, load(Vec3(0, -p, 0))), 5).converged);
  const Vec3 expected = dofs(*newton).x()[40].center;
  struct Run {
    const char* tangent;
    double dt;
    const char* solver;  // its class, for the table
    const testing::LinearSolverCase& linear;
  };
  for (const Run& run : {Run{"corotated", 0.05, "SparseLDLSolver", testing::kDirectSolver},
                         Run{"corotated", 0.01, "SparseLDLSolver", testing::kDirectSolver},
                         Run{"symmetric", 0.01, "SparseLDLSolver", testing::kDirectSolver},
                         Run{"corotated", 0.05, "CGLinearSolver", testing::kConvergedCG}}) {
    Needle s = spec;
    s.tangent = run.tangent;
    s.dt = run.dt;
    s.extra = [&](SceneNodeBuilder& node) {
      node.add("EulerImplicitSolver");
      run.linear.add(node);
      addNeedleMass(node, s);
      node.add("ConstantForceField")
          .set("indices", 40)
          .set("force", std::vector<double>{0, -p, 0, 0, 0, 0});  // N, N·m
    };
    auto scene = load(s.scene());
    int steps = 0;
    double move = 1;
    for (; steps < 100 && move > 1e-12; ++steps) {
      const Vec3 before = dofs(*scene).x()[40].center;
      scene->step(1);
      move = (dofs(*scene).x()[40].center - before).norm();
    }
    const Vec3 tip = dofs(*scene).x()[40].center;
    std::printf("  %-9s dt %.2f %-15s: %3d steps to a still tip, off Newton's by %.1e m\n",
                run.tangent, run.dt, run.solver, steps, (tip - expected).norm());
    EXPECT_LT(steps, 100) << run.tangent << " " << run.dt;
    EXPECT_LT((tip - expected).norm(), 1e-8 * spec.length) << run.tangent << " " << run.dt;
  }
}

TEST_F(BeamFemTest, UniformMassSharesATotalMassOverTheFramesWithTheGivenInertia) {
  // SOFA's rule for Rigid3d: totalMass gives each frame's mass, vertexMass ("mass volume I")
  // the inertia per unit mass; reported once as info.
  Needle spec;
  spec.elements = 4;
  spec.fixed = false;
  spec.extra = [](SceneNodeBuilder& node) {
    node.add("UniformMass", "mass")
        .set("totalMass", 0.5)
        .set("vertexMass", std::vector<double>{7, 1, 0.2, 0, 0, 0, 0.3, 0, 0, 0, 0.4});
  };
  auto scene = load(spec.scene());
  auto* mass = dynamic_cast<BaseMass*>(scene->root().findComponent("/needle/mass"));
  ASSERT_NE(mass, nullptr);
  EXPECT_DOUBLE_EQ(mass->totalMass(), 0.5);
  TripletAccumulator acc({{&dofs(*scene), 0}});
  mass->addToMatrix(acc, 1.0);
  Eigen::SparseMatrix<double> m;
  acc.build(m, dofs(*scene).numDofs());
  const double node = 0.5 / 5;
  for (int i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(m.coeff(6 * i, 6 * i), node);
    EXPECT_DOUBLE_EQ(m.coeff(6 * i + 3, 6 * i + 3), 0.2 * node);
    EXPECT_DOUBLE_EQ(m.coeff(6 * i + 5, 6 * i + 5), 0.4 * node);
  }
  bool reported = false;
  for (const auto& d : seen())
    reported |= d.message.find("totalMass gives each frame's mass") != std::string::npos;
  EXPECT_TRUE(reported);
}

TEST_F(BeamFemTest, NeedleSagsUnderItsOwnWeight) {
  // A 20-frame nitinol needle clamped at one end, its weight spread by UniformMass over the 21
  // frames, released from straight with implicit Euler (dt = 5 ms) and Rayleigh damping: it
  // settles, in 1 s, on the static sag of 20 equal nodal loads m g (superposed Timoshenko
  // cantilever deflections, exact at the nodes for this element). reset() replays the run.
  Needle spec;
  spec.elements = 20;
  spec.dt = 0.005;
  spec.gravity = Vec3(0, -9.81, 0);
  spec.tangent = "corotated";
  spec.extra = [&spec](SceneNodeBuilder& node) {
    node.add("EulerImplicitSolver").set("rayleighMass", 5);
    node.add("SparseLDLSolver");
    addNeedleMass(node, spec);
  };
  auto scene = load(spec.scene());
  scene->step(200);
  const double node_mass = 6450 * spec.area() * spec.length / 21,
               ei = spec.young * spec.momentOfArea();
  const double kga = spec.kappa() * spec.shearModulus() * spec.area();
  double expected = 0;
  for (int i = 1; i <= 20; ++i) {
    const double xi = spec.length * i / 20, weight = node_mass * 9.81;
    expected += weight * xi * xi * (3 * spec.length - xi) / (6 * ei) + weight * xi / kga;
  }
  const auto& x = dofs(*scene).x();
  const double sag = -x[20].center.y();
  std::printf("  needle under its weight: tip sag %.4f mm, nodal-load statics %.4f mm (%.3f%%)\n",
              sag * 1e3, expected * 1e3, 100 * (sag / expected - 1));
  EXPECT_NEAR(sag, expected, 0.005 * expected);
  EXPECT_LT(dofs(*scene).v()[20].head<3>().norm(), 1e-6) << "settled";
  const Vec3 tip = x[20].center;
  scene->reset();
  EXPECT_EQ(x[20].center, Vec3(spec.length, 0, 0));
  scene->step(200);
  EXPECT_EQ(x[20].center, tip);
}

TEST_F(BeamFemTest, BadInputGetsAClearError) {
  // (The scene files under tests/data/malformed/ cover radiusInner >= radius, a negative Young's
  // modulus, an edge out of range, no topology, and points instead of frames.)
  auto scene =
      [](const SceneAttributes& topology, const SceneAttributes& beam_attributes,
         const std::vector<double>& positions = {0, 0, 0, 0, 0, 0, 1, 0.1, 0, 0, 0, 0, 0, 1}) {
        SceneGraphBuilder builder;
        builder.root()
            .add("MechanicalObject", "dofs")
            .set("template", "Rigid3d")
            .set("position", positions);
        builder.root().add("MeshTopology", "topo").set(topology);
        builder.root().add("BeamFEMForceField", "beam").set(beam_attributes);
        return builder;
      };
  const SceneAttributes one_edge = {{"lines", std::vector<Index>{0, 1}}};
  EXPECT_NE(loadError(scene({{"lines", std::vector<Index>{0, 1, 1, 1}}}, {}))
                .find("BeamFEMForceField 'beam': edge 1 (1, 1) joins a node to itself"),
            std::string::npos);
  EXPECT_NE(loadError(scene(one_edge, {}, {0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1}))
                .find("BeamFEMForceField 'beam': edge 0 (0, 1) has zero length: its nodes are at "
                      "the same rest position"),
            std::string::npos);
  EXPECT_NE(loadError(scene(one_edge, {{"radius", 0}}))
                .find("attribute 'radius': expected a positive number, got \"0\""),
            std::string::npos);
  EXPECT_NE(loadError(scene(one_edge, {{"radius", 0.001}, {"radiusInner", 0.001}}))
                .find("attribute 'radiusInner': must be smaller than radius (0.001 m), got 0.001"),
            std::string::npos);
  EXPECT_NE(loadError(scene(one_edge, {{"poissonRatio", 0.5}})).find("poissonRatio"),
            std::string::npos);
  EXPECT_NE(loadError(scene(one_edge, {{"tangent", "exactly"}})).find("attribute 'tangent'"),
            std::string::npos);
  EXPECT_NE(loadError(scene({{"position", std::vector<double>{0, 0, 0, 0.1, 0, 0}}}, {}))
                .find("BeamFEMForceField 'beam': the topology /topo has no edges: the beams are "
                      "its lines"),
            std::string::npos);
}

TEST_F(BeamFemTest, ShippedNeedleSceneSettlesOnTimoshenkosDeflection) {
  // scenes/examples/needle_cantilever.scn, as a SOFA user writes it: the tip load comes through a
  // point carried by the tip frame.
  auto scene =
      instantiateScene(parseSceneFile(HAYSTACK_SCENES_DIR "/examples/needle_cantilever.scn"),
                       testing::testFactory());
  scene->step(40);
  auto* tip = dynamic_cast<Vec3State*>(scene->root().findComponent("/Needle/Tip/tip"));
  ASSERT_NE(tip, nullptr);
  EXPECT_NEAR(-tip->x()[0].y(), Needle().tipDeflection(0.01), 1e-3 * 1.71e-3);
}

}  // namespace
}  // namespace haystack
