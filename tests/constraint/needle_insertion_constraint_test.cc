// NeedleInsertionConstraint: a stiff needle driven along x into a soft block fixed at its far
// side. Puncture, cutting at the tip, friction along the shaft, the Jacobians of every row kind
// against finite differences, and reset.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "components/constraint/needle_insertion_constraint.h"
#include "framework/base_mechanical_state.h"
#include "framework/constraint_set.h"
#include "framework/scene_graph_builder.h"
#include "tests/derivative_checks.h"
#include "tests/fem_scenes.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using components::NeedleInsertionConstraint;
using RowKind = NeedleInsertionConstraint::RowKind;
using testing::BoxMesh;

struct Forces {
  double puncture = 0.2, cutting = 0.1, friction = 0.02, spacing = 0.004;
  double spread = 0;  // spreadRadius, m
};

/// The block: turned about the z axis through the entry point (the face x = 0 then meets the
/// needle obliquely), with a layer of another Young's modulus under that face.
struct Block {
  double tilt = 0;               // rad
  double layer_depth = 0;        // m, tetrahedra whose centroid (before the turn) has x below it
  double layer_modulus = 2e4;    // Pa (the rest of the block: 20 kPa)
  double needle_modulus = 2e11;  // Pa
};

class NeedleInsertionTest : public testing::DiagnosticsTest {
 protected:
  // 2 cm cube, 4x4x4 cells (384 tetrahedra), its face x = 0.02 fixed.
  BoxMesh mesh_{4, 4, 4, 0.02, 0.02, 0.02};
  static constexpr int kNodes = 5;           // needle frames
  static constexpr double kSegment = 0.005;  // m
  static constexpr double kGap = 0.002;      // tip to surface at start, m
  static constexpr double kStep = 2e-4;      // base advance per step, m (2 cm/s at dt = 0.01)
  // An entry off the mesh's vertices and edges (a path along a line of edges would put several
  // shaft points on one edge, whose lateral rows are then redundant).
  static constexpr double kY = 0.0113, kZ = 0.0087;

  std::unique_ptr<Scene> scene(const Forces& f, double y = 0.01, double z = 0.01,
                               const Block& block = {}) {
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(block.tilt, Vec3::UnitZ()).toRotationMatrix();
    const Vec3 entry(0, y, z);
    std::vector<Vec3> points;
    for (const Vec3& p : mesh_.points) points.push_back(entry + turn * (p - entry));
    std::vector<double> moduli;  // Pa, per tetrahedron
    for (const auto& t : mesh_.tetrahedra) {
      const double x =
          0.25 *
          (mesh_.points[t[0]] + mesh_.points[t[1]] + mesh_.points[t[2]] + mesh_.points[t[3]]).x();
      moduli.push_back(x < block.layer_depth ? block.layer_modulus : 2e4);
    }
    std::vector<Index> far;  // the face x = 0.02
    for (int j = 0; j <= mesh_.ny; ++j)
      for (int k = 0; k <= mesh_.nz; ++k) far.push_back(mesh_.node(mesh_.nx, j, k));
    std::vector<double> frames;  // centre, then the identity quaternion (x y z w)
    for (int i = 0; i < kNodes; ++i)
      frames.insert(frames.end(), {-kGap - (kNodes - 1 - i) * kSegment, y, z, 0, 0, 0, 1});
    std::vector<Index> lines;
    for (Index i = 0; i + 1 < kNodes; ++i) {
      lines.push_back(i);
      lines.push_back(i + 1);
    }

    SceneGraphBuilder built;
    SceneNodeBuilder& root = built.root();
    root.set("dt", 0.01).set("gravity", Vec3(0, 0, 0));
    root.add("FreeMotionAnimationLoop");
    root.add("GenericConstraintSolver", "gs").set("tolerance", 1e-12).set("maxIterations", 2000);
    SceneNodeBuilder& tissue_node = root.child("tissue");
    tissue_node.add("EulerImplicitSolver").set("rayleighMass", 0.1).set("rayleighStiffness", 0);
    tissue_node.add("SparseLDLSolver");
    tissue_node.add("MeshTopology", "topo")
        .set("position", points)
        .set("tetrahedra", mesh_.tetrahedra);
    tissue_node.add("MechanicalObject", "dofs");
    tissue_node.add("MeshMatrixMass").set("massDensity", 1000).set("lumping", true);
    tissue_node.add("FixedConstraint").set("indices", far);
    tissue_node.add("TetrahedronFEMForceField")
        .set("method", "small")
        .set("youngModulus", moduli)
        .set("poissonRatio", 0.45);
    tissue_node.add("LinearSolverConstraintCorrection");
    SceneNodeBuilder& needle_node = root.child("needle");
    needle_node.add("EulerImplicitSolver").set("rayleighMass", 1);
    needle_node.add("SparseLDLSolver");
    needle_node.add("MechanicalObject", "frames")
        .set("template", "Rigid3d")
        .set("position", frames);
    needle_node.add("MeshTopology").set("lines", lines);
    // SOFA's "mass volume I11 ... I33": the inertia per unit mass (m²), row by row.
    needle_node.add("UniformMass")
        .set("totalMass", 0.0002)
        .set("vertexMass", std::vector<double>{1, 1, 2.016e-7, 0, 0, 0, 2.18e-6, 0, 0, 0, 2.18e-6});
    needle_node.add("FixedConstraint").set("indices", 0);
    needle_node.add("BeamFEMForceField")
        .set("radius", 0.000635)
        .set("youngModulus", block.needle_modulus)
        .set("poissonRatio", 0.3);
    needle_node.add("LinearSolverConstraintCorrection");
    root.add("NeedleInsertionConstraint", "insertion")
        .set("needle", "@needle/frames")
        .set("tissue", "@tissue/dofs")
        .set("punctureForce", f.puncture)
        .set("cuttingForce", f.cutting)
        .set("frictionForce", f.friction)
        .set("pointSpacing", f.spacing)
        .set("spreadRadius", f.spread);
    return load(built, "needle.scn");
  }
  static Rigid3State& needle(Scene& s) {
    return *dynamic_cast<Rigid3State*>(s.root().findComponent("/needle/frames"));
  }
  static Vec3State& tissue(Scene& s) {
    return *dynamic_cast<Vec3State*>(s.root().findComponent("/tissue/dofs"));
  }
  static NeedleInsertionConstraint& insertion(Scene& s) {
    return *dynamic_cast<NeedleInsertionConstraint*>(s.root().findComponent("insertion"));
  }
  /// Step `k` (from 0) of the drive: the base is put at its start + (k + 1) kStep along x.
  static void drive(Scene& s, int k) {
    Rigid3State& n = needle(s);
    n.x()[0].center.x() = n.x0()[0].center.x() + (k + 1) * kStep;
    s.step();
  }
  static Vec3 tip(Scene& s) { return needle(s).x().back().center; }
};

TEST_F(NeedleInsertionTest, ContactForceGrowsWithIndentationUntilPuncture) {
  auto s = scene({});
  auto& c = insertion(*s);
  const Index surface = mesh_.node(0, 2, 2);  // the node the needle aims at
  double last_force = 0, indent_at_puncture = 0;
  int puncture_step = -1, contact_steps = 0;
  for (int k = 0; k < 60 && puncture_step < 0; ++k) {
    drive(*s, k);
    if (c.punctured()) {
      puncture_step = k;
      indent_at_puncture = tip(*s).x();
      break;
    }
    const double force = c.contactForce();
    EXPECT_LT(force, 0.2) << "no puncture before the puncture force, step " << k;
    if (force > 0) {
      ++contact_steps;
      EXPECT_GT(force, last_force) << "the force grows with indentation, step " << k;
      // The tip stays on the surface, which it pushes in.
      // (Within a few µm: the contact is with the plane of one of the triangles around the node,
      // which tilt as the surface is pushed in.)
      EXPECT_NEAR(tip(*s).x(), tissue(*s).x()[surface].x(), 1e-5);
      EXPECT_GT(tissue(*s).x()[surface].x(), 0.0);
    }
    last_force = force;
  }
  ASSERT_GE(puncture_step, 0);
  EXPECT_GE(contact_steps, 5) << "the force builds up over several steps";
  EXPECT_GT(last_force, 0.15);
  EXPECT_GT(indent_at_puncture, 0.0);
  RecordProperty("contact_steps", contact_steps);
  std::printf("puncture at step %d, force before %.4f N, tip x %.3f mm, %d contact steps\n",
              puncture_step, last_force, 1e3 * indent_at_puncture, contact_steps);
}

TEST_F(NeedleInsertionTest, InsideTheTipCutsAtTheCuttingForceAndGoesStraight) {
  auto s = scene({.puncture = 0.2, .cutting = 0.1, .friction = 0.0, .spacing = 0.004}, kY, kZ);
  auto& c = insertion(*s);
  int k = 0;
  for (; k < 60 && !c.punctured(); ++k) drive(*s, k);
  ASSERT_TRUE(c.punctured());
  int cutting_steps = 0;
  double deviation = 0;
  for (int i = 0; i < 40; ++i, ++k) {
    drive(*s, k);
    const Vec3 t = tip(*s);
    deviation = std::max(deviation, std::hypot(t.y() - kY, t.z() - kZ));
    if (i >= 5) {
      EXPECT_NEAR(c.cuttingResistance(), 0.1, 1e-9) << "step " << i;
      EXPECT_NEAR(c.axialForce(), 0.1, 1e-5) << "no friction: the axial force is the cutting";
      ++cutting_steps;
    }
  }
  EXPECT_GT(tip(*s).x(), 0.007) << "the tip went well inside";
  EXPECT_LT(deviation, 1e-4);
  std::printf("cutting: axial force %.6f N, tip x %.2f mm, lateral deviation %.3g mm\n",
              c.axialForce(), 1e3 * tip(*s).x(), 1e3 * deviation);
}

TEST_F(NeedleInsertionTest, AnObliqueEntryThroughAStifferLayerBendsTheNeedle) {
  // The same push along x, through a 5 mm layer ten times stiffer than the block (200 kPa under
  // the entry face), the block straight or turned by 30 degrees about z. Entering obliquely,
  // the stiff layer, held laterally where it was cut, is pushed along the needle's axis, which
  // is not its normal: it gives way mostly along its normal and drags the shaft sideways (in the
  // turn's plane, y), so the needle bends; entering square, it stays straight. The 2 cm needle
  // stands for the free length of a long one: E = 2 GPa gives it a lateral tip stiffness of
  // 3EI/L³ = 96 N/m, that of a 7 cm 18 G nitinol needle.
  auto deviation = [&](double tilt, double layer = 2e5) {
    auto s =
        scene({.puncture = 0.2, .cutting = 0.1, .friction = 0.02, .spacing = 0.004}, kY, kZ,
              {.tilt = tilt, .layer_depth = 0.005, .layer_modulus = layer, .needle_modulus = 2e9});
    auto& c = insertion(*s);
    int k = 0;
    for (; k < 80 && !c.punctured(); ++k) drive(*s, k);
    EXPECT_TRUE(c.punctured()) << "tilt " << tilt;
    for (int i = 0; i < 40; ++i, ++k) drive(*s, k);
    EXPECT_GE(c.shaftPoints().size(), 1u);
    const Vec3 t = tip(*s);
    return Eigen::Vector2d(t.y() - kY, t.z() - kZ);
  };
  // Measured: square 0.054 mm; oblique 0.308 mm (0.266 mm without the stiff layer).
  const Eigen::Vector2d square = deviation(0), oblique = deviation(M_PI / 6);
  const Eigen::Vector2d uniform = deviation(M_PI / 6, 2e4);
  std::printf(
      "tip off the push line: square %.4f mm, oblique (30 deg) %.4f mm (y %.4f, z %.4f), "
      "oblique without the layer %.4f mm\n",
      1e3 * square.norm(), 1e3 * oblique.norm(), 1e3 * oblique.x(), 1e3 * oblique.y(),
      1e3 * uniform.norm());
  EXPECT_LT(square.norm(), 1e-4);
  EXPECT_GT(oblique.norm(), 4 * square.norm());
  EXPECT_GT(std::abs(oblique.x()), 20 * std::abs(oblique.y())) << "in the plane of the turn";
  EXPECT_GT(oblique.norm(), uniform.norm()) << "the stiffer layer drags the shaft more";
}

TEST_F(NeedleInsertionTest, RetractionRemovesPointsAndOnlyFrictionHoldsTheNeedle) {
  auto s = scene({.puncture = 0.2, .cutting = 0.1, .friction = 0.02, .spacing = 0.004}, kY, kZ);
  auto& c = insertion(*s);
  int k = 0;
  for (; k < 60 && !c.punctured(); ++k) drive(*s, k);
  ASSERT_TRUE(c.punctured());
  for (int i = 0; i < 70; ++i, ++k) drive(*s, k);
  const std::size_t inserted = c.shaftPoints().size();
  ASSERT_GE(inserted, 3u);
  // Pull back at the same speed: the base goes back step by step.
  Rigid3State& n = needle(*s);
  double base = n.x()[0].center.x();
  std::size_t fewest = inserted;
  for (int i = 0; i < 40; ++i) {
    base -= kStep;
    n.x()[0].center.x() = base;
    s->step();
    fewest = std::min(fewest, c.shaftPoints().size());
    if (i > 5) {
      // Friction now pulls the needle in (negative resistance); the tip does not cut.
      EXPECT_LT(c.axialForce(), 0.0) << "retraction step " << i;
      EXPECT_NEAR(c.cuttingResistance(), 0.0, 1e-12) << "retraction step " << i;
    }
  }
  EXPECT_LT(fewest, inserted) << "points ahead of the retracting tip are removed";
  for (const auto& point : c.shaftPoints()) {
    const Vec3 p = c.position(point.tissue);
    EXPECT_LT(p.x(), tip(*s).x() + 1e-6) << "no point is left ahead of the tip";
  }
}

TEST_F(NeedleInsertionTest, TheTipComesOutThroughTheFarSideAndGoesFree) {
  // Through the whole 2 cm block and 4 mm beyond, as through an abdominal wall.
  auto s = scene({.puncture = 0.2, .cutting = 0.1, .friction = 0.02, .spacing = 0.004}, kY, kZ);
  auto& c = insertion(*s);
  int k = 0;
  for (; k < 300 && tip(*s).x() < 0.024; ++k) drive(*s, k);
  ASSERT_GT(tip(*s).x(), 0.024) << "the needle went through";
  EXPECT_TRUE(c.punctured());
  EXPECT_TRUE(c.tipOutside());
  for (const auto& rows : c.lastRows()) EXPECT_NE(rows.kind, RowKind::kTip) << "the tip is free";
  EXPECT_NEAR(c.cuttingResistance(), 0.0, 1e-12);
  ASSERT_FALSE(c.shaftPoints().empty());
  for (const auto& point : c.shaftPoints())
    EXPECT_LT(c.position(point.tissue).x(), 0.02 + 1e-9) << "every shaft point is in the block";
  // What holds the needle back now is the friction of its shaft points only.
  EXPECT_LE(c.axialForce(), 0.02 * static_cast<double>(c.shaftPoints().size()) + 1e-6);
  // Pulled back in, the tip is inside again.
  Rigid3State& n = needle(*s);
  for (int i = 0; i < 40; ++i) {
    n.x()[0].center.x() -= kStep;
    s->step();
  }
  EXPECT_LT(tip(*s).x(), 0.02);
  EXPECT_FALSE(c.tipOutside());
}

TEST_F(NeedleInsertionTest, TheShaftPointsAtTheFarSideDoNotDependOnTheStep) {
  // Points fall every spacing along the path, so how many the block holds once the tip is out
  // must not depend on how far the base moves per step, also when the tip passes the last point
  // and the far side within one step (it did with 7 kStep per step: the point was not made).
  auto pointsOnceThrough = [&](int stride) {
    auto s = scene({.puncture = 0.2, .cutting = 0.1, .friction = 0.02, .spacing = 0.0045}, kY, kZ);
    auto& c = insertion(*s);
    Rigid3State& n = needle(*s);
    for (int k = 0; k < 400 && !c.tipOutside(); ++k) {
      n.x()[0].center.x() = n.x0()[0].center.x() + (k + 1) * stride * kStep;
      s->step();
    }
    EXPECT_TRUE(c.tipOutside()) << stride << " kStep per step";
    for (const auto& point : c.shaftPoints())
      EXPECT_LT(c.position(point.tissue).x(), 0.02 + 1e-9) << "every shaft point is in the block";
    return c.shaftPoints().size();
  };
  const std::size_t fine = pointsOnceThrough(1);
  EXPECT_GE(fine, 4u);
  for (int stride : {3, 5, 7}) EXPECT_EQ(pointsOnceThrough(stride), fine) << stride << " kStep";
}

TEST_F(NeedleInsertionTest, FrictionGrowsWithTheShaftPoints) {
  auto s = scene({.puncture = 0.2, .cutting = 0.1, .friction = 0.02, .spacing = 0.004}, kY, kZ);
  auto& c = insertion(*s);
  int k = 0;
  double peak = 0;
  for (; k < 60 && !c.punctured(); ++k) {
    drive(*s, k);
    peak = std::max(peak, c.contactForce());
  }
  ASSERT_TRUE(c.punctured());
  std::vector<std::pair<std::size_t, double>> samples;  // (shaft points, axial force)
  double lowest_after = 1e9;
  for (int i = 0; i < 80; ++i, ++k) {
    drive(*s, k);
    if (i < 5) lowest_after = std::min(lowest_after, c.axialForce());
    samples.emplace_back(c.shaftPoints().size(), c.axialForce());
  }
  EXPECT_LT(lowest_after, peak) << "the force drops after the puncture peak";
  ASSERT_GE(samples.back().first, 4u) << "depth " << tip(*s).x();
  // Once every point slides, the axial force is cutting + n * friction.
  const auto [n, force] = samples.back();
  EXPECT_NEAR(force, 0.1 + 0.02 * static_cast<double>(n), 0.02 + 1e-6);
  EXPECT_GT(force, samples[10].second + 0.02);
  std::printf("friction: peak %.4f N, after %.4f N; depth %.2f mm: %zu points, %.4f N\n", peak,
              lowest_after, 1e3 * tip(*s).x(), n, force);
  for (std::size_t i = 0; i < samples.size(); i += 6)
    std::printf("  step %2zu: %zu points, axial %.4f N\n", i, samples[i].first, samples[i].second);
}

TEST_F(NeedleInsertionTest, TheRowsTakeTheirDirectionsFromTheNeedleAtTheStartOfTheStep) {
  // The rows are built after the free motion, in which the needle, without the tissue's forces,
  // springs back towards straight by a share that depends on dt; their directions are those of
  // the needle as the last step left it (what the tissue holds), not of the free motion.
  auto s = scene({.puncture = 0.2, .cutting = 0.1, .friction = 0.02, .spacing = 0.004}, kY, kZ);
  auto& c = insertion(*s);
  int k = 0;
  for (; k < 200 && c.shaftPoints().size() < 2; ++k) drive(*s, k);
  ASSERT_GE(c.shaftPoints().size(), 2u);
  Rigid3State& n = needle(*s);
  const Index tip_node = static_cast<Index>(n.size() - 1);
  const Vec3 start_axis = (n.x()[tip_node].center - n.x()[tip_node - 1].center).normalized();
  c.onBeginStep(s->root().time(), 0.01);
  // A free motion that turned the tip by 0.2 rad.
  const auto saved = n.x();
  n.x()[tip_node].center += 0.2 * kSegment * Vec3::UnitY();
  const Vec3 free_axis = (n.x()[tip_node].center - n.x()[tip_node - 1].center).normalized();
  ConstraintSet set;
  c.buildConstraints(set);
  n.x() = saved;
  const ConstraintJacobian h = set.jacobian(&n);
  // The tip's rows come first; the tip point sits at the tip node (s = 1): each row's entry on
  // the node's translation is its direction.
  ASSERT_EQ(c.lastRows().front().kind, RowKind::kTip);
  const Index tip_rows = c.lastRows().front().rows;
  const Index first_dof = n.derivDim() * tip_node;  // the tip node's translation
  for (Index r = 0; r < tip_rows; ++r) {
    Vec3 dir = Vec3::Zero();
    for (ConstraintJacobian::InnerIterator it(h, r); it; ++it) {
      const Index col = static_cast<Index>(it.col());
      if (col >= first_dof && col < first_dof + 3) dir[col - first_dof] = it.value();
    }
    const bool axial = r + 1 == tip_rows;
    EXPECT_NEAR(std::abs(dir.dot(start_axis)), axial ? 1.0 : 0.0, 1e-12) << "row " << r;
    if (axial) {
      EXPECT_LT(std::abs(dir.dot(free_axis)), 0.99) << "not the free motion's axis";
    }
  }
}

/// max |Δd/Δq − H| over the rows of `kind`, by the derivative harness, one translational DoF at
/// a time over those the rows touch; `largest_violation`: max |d| of those rows, m.
double jacobianError(NeedleInsertionConstraint& c, RowKind kind, int& rows_checked,
                     double& largest_violation) {
  testing::ConstraintCheckOptions options;
  options.each_touched_dof = true;
  options.translations_only = true;  // rotations: no entries, see the header
  options.epsilon = 1e-7;
  const auto report = testing::checkConstraint(c, options);
  EXPECT_TRUE(report.same_rows) << "a perturbation of 1e-7 m changes the rows built";
  std::vector<Index> rows;
  Index first = 0;
  for (const auto& b : c.lastRows()) {
    if (b.kind == kind)
      for (Index i = 0; i < b.rows; ++i) rows.push_back(first + i);
    first += b.rows;
  }
  rows_checked = static_cast<int>(rows.size());
  largest_violation = 0;
  for (Index row : rows)
    largest_violation = std::max(largest_violation, std::abs(report.violations[row]));
  return report.worst(rows);
}

TEST_F(NeedleInsertionTest, Derivatives_NeedleInsertionConstraint) {
  // The row directions are the needle's at the start of the step, held through it: d is linear
  // in the positions and H its exact derivative (finite differences of 1e-7 m leave round-off).
  // (With directions from the current positions H would miss dir'·(X − P), up to
  // 2 |X − P| / (element length) per unit of displacement.)
  constexpr double kRoundOff = 1e-8;
  // Barycentric points, and points spread over the nodes within 8 mm (the rows then act on a
  // patch of nodes with moving-least-squares weights: the same form, more nodes).
  for (double spread : {0.0, 0.008}) {
    SCOPED_TRACE(spread);
    Forces forces;
    forces.spread = spread;
    auto s = scene(forces, kY, kZ);
    auto& c = insertion(*s);
    int k = 0, rows = 0;
    double d = 0;
    for (; k < 60; ++k) {
      drive(*s, k);
      if (c.contactForce() > 0.05) break;
    }
    ASSERT_FALSE(c.punctured());
    ASSERT_TRUE(c.inContact()) << "pressing: the tip holds a material point of the surface";
    const double puncture = jacobianError(c, RowKind::kPuncture, rows, d);
    EXPECT_EQ(rows, 3);
    EXPECT_LT(puncture, kRoundOff) << "the tip and its surface point, directions fixed";
    for (; k < 200 && c.shaftPoints().size() < 3; ++k) drive(*s, k);
    ASSERT_GE(c.shaftPoints().size(), 3u);
    const double tip = jacobianError(c, RowKind::kTip, rows, d);
    EXPECT_GE(rows, 1);
    EXPECT_LT(tip, kRoundOff);
    const double tip_d = d;
    const double shaft = jacobianError(c, RowKind::kShaft, rows, d);
    EXPECT_GE(rows, 9);
    EXPECT_LT(shaft, kRoundOff);
    std::printf(
        "spread %.3f m: FD errors: puncture %.2g, tip %.2g (|d| %.2g m), shaft %.2g (|d| %.2g m)\n",
        spread, puncture, tip, tip_d, shaft, d);
  }
}

TEST_F(NeedleInsertionTest, ResetAndRerunAreBitIdentical) {
  auto s = scene({}, kY, kZ);
  auto run = [&] {
    for (int k = 0; k < 50; ++k) drive(*s, k);
  };
  run();
  ASSERT_TRUE(insertion(*s).punctured());
  ASSERT_FALSE(insertion(*s).shaftPoints().empty());
  const auto needle_x = needle(*s).x();
  const auto tissue_x = tissue(*s).x();
  const Vec3 force = insertion(*s).needleForce();
  const std::size_t points = insertion(*s).shaftPoints().size();
  s->reset();
  EXPECT_FALSE(insertion(*s).punctured());
  EXPECT_TRUE(insertion(*s).shaftPoints().empty());
  run();
  for (std::size_t i = 0; i < needle_x.size(); ++i) EXPECT_EQ(needle(*s).x()[i], needle_x[i]);
  for (std::size_t i = 0; i < tissue_x.size(); ++i) EXPECT_EQ(tissue(*s).x()[i], tissue_x[i]);
  EXPECT_EQ(insertion(*s).needleForce(), force);
  EXPECT_EQ(insertion(*s).shaftPoints().size(), points);
}

}  // namespace
}  // namespace haystack
