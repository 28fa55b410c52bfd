// The anatomies of `haystack phantom` (tools/phantom/anatomy.h), checked without meshing: the
// tumours' sizes against Table 1, their situations (vessels, skin), the vessels inside the
// liver, and that a seed gives the same anatomy every time.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "tools/phantom/anatomy.h"

namespace haystack {
namespace {

namespace phantom = tools::phantom;

// Written out here, not the library's mesh::enclosedVolume(): tumourSurface() is scaled by that
// one.
double volumeByDivergence(const tools::mesh::SurfaceMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) {
    const Vec3 &a = m.points[t[0]], &b = m.points[t[1]], &c = m.points[t[2]];
    v += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
          a[2] * (b[0] * c[1] - b[1] * c[0])) /
         6;
  }
  return v;
}

double diameter(const tools::mesh::SurfaceMesh& m) {
  double d = 0;
  for (const Vec3& p : m.points)
    for (const Vec3& q : m.points)
      d = std::max(d, std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]));
  return d;
}

class AnatomyTest : public ::testing::TestWithParam<int> {};

TEST_P(AnatomyTest, TumoursMatchTableOneInSizeAndSituation) {
  const int patient = GetParam();
  const phantom::Anatomy a = phantom::makeAnatomy(1, patient);
  for (const phantom::Tumour& t : a.tumours) {
    SCOPED_TRACE("DS" + std::to_string(t.dataset));
    EXPECT_EQ(t.dataset, 3 * (patient - 1) + (&t - a.tumours.data()) + 1);
    const auto surface = phantom::tumourSurface(t);
    EXPECT_EQ(surface.triangles.size(), 1280u);
    // Closed and outward (positive volume), within 10% of Table 1.
    const double volume = volumeByDivergence(surface);
    EXPECT_NEAR(volume, t.spec.volume, 0.10 * t.spec.volume);
    EXPECT_NEAR(diameter(surface), t.spec.diameter, 0.10 * t.spec.diameter);
    // The situations, measured independently on the written surface's points.
    double vessel = 1e9, skin = 1e9;
    for (const Vec3& p : surface.points) {
      vessel = std::min(vessel, phantom::vesselDistance(a.vessels, p, nullptr));
      skin = std::min(skin, phantom::skinDistance(a.wall, p));
      EXPECT_LT(a.liver.implicit(p), 1.0) << "tumour outside the liver";
    }
    EXPECT_DOUBLE_EQ(vessel, t.vessel_distance);
    EXPECT_DOUBLE_EQ(skin, t.skin_distance);
    EXPECT_GT(vessel, 0) << "the tumour overlaps a vessel";
    if (t.spec.close_to_vessels)
      EXPECT_LE(vessel, phantom::kCloseToVessel);
    else
      EXPECT_GT(vessel, phantom::kFarFromVessel);
    if (t.spec.close_to_skin)
      EXPECT_LE(skin, phantom::kCloseToSkin);
    else
      EXPECT_GT(skin, phantom::kFarFromSkin);
    // The default approach: on the skin, towards the centre, clear of the ribs.
    EXPECT_NEAR(phantom::skinDistance(a.wall, t.entry), 0, 1e-12);
    EXPECT_NEAR(std::hypot(t.direction[0], t.direction[1], t.direction[2]), 1, 1e-12);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(t.entry[k] + t.depth * t.direction[k], t.centre[k], 1e-12);
    EXPECT_GT(t.rib_clearance, 0.003);
  }
}

TEST_P(AnatomyTest, VesselsLieInsideTheLiverAndTheLiverBelowTheWall) {
  const phantom::Anatomy a = phantom::makeAnatomy(1, GetParam());
  ASSERT_EQ(a.vessels.size(), 3u);
  for (const auto& tree : a.vessels) {
    const auto surface = phantom::vesselSurface(tree);
    EXPECT_GT(volumeByDivergence(surface), 0) << tree.name;
    for (const Vec3& p : surface.points) EXPECT_LT(a.liver.implicit(p), 1.0) << tree.name;
  }
  // The liver's top stays below the wall's inner surface (skin distance > thickness).
  for (const auto& tree : a.vessels)
    for (const auto& branch : tree.branches)
      for (const Vec3& p : branch.centreline)
        EXPECT_GT(phantom::skinDistance(a.wall, p), a.wall.thickness);
  // Five small anchors, each centred in or on the liver (the ligaments' on its surface): the
  // vessels' entries fixed, the two ligaments by springs.
  ASSERT_EQ(a.fixed.size(), 5u);
  int sprung = 0;
  for (const auto& r : a.fixed) {
    EXPECT_LE(a.liver.implicit(r.centre), 1.0 + 1e-6) << r.name;
    EXPECT_GT(r.radius, 0.005) << r.name;
    EXPECT_LE(r.radius, 0.02) << r.name;
    EXPECT_GE(r.stiffness, 0.0) << r.name;
    sprung += r.stiffness > 0;
    EXPECT_EQ(r.stiffness > 0, r.name.find("ligament") != std::string::npos) << r.name;
  }
  EXPECT_EQ(sprung, 2);
}

INSTANTIATE_TEST_SUITE_P(Patients, AnatomyTest, ::testing::Values(1, 2, 3, 4));

TEST(AnatomySeedTest, SameSeedSameAnatomyOtherSeedOtherAnatomy) {
  const phantom::Anatomy a = phantom::makeAnatomy(5, 2), b = phantom::makeAnatomy(5, 2);
  const phantom::Anatomy c = phantom::makeAnatomy(6, 2);
  EXPECT_EQ(a.wall.outer_radius, b.wall.outer_radius);
  for (int m = 0; m < 3; ++m) {
    EXPECT_EQ(a.tumours[m].centre, b.tumours[m].centre);
    EXPECT_EQ(a.tumours[m].axes, b.tumours[m].axes);
  }
  EXPECT_NE(a.wall.outer_radius, c.wall.outer_radius);
  EXPECT_NE(a.tumours[0].centre, c.tumours[0].centre);
  // Patients of one seed differ too.
  EXPECT_NE(a.liver.shape.semi_axes, phantom::makeAnatomy(5, 3).liver.shape.semi_axes);
}

TEST(AnatomySeedTest, BadPatientNumbersAreRejected) {
  EXPECT_THROW(phantom::makeAnatomy(1, 0), phantom::AnatomyError);
  EXPECT_THROW(phantom::makeAnatomy(1, 5), phantom::AnatomyError);
  EXPECT_THROW(phantom::tableOne(13), phantom::AnatomyError);
}

}  // namespace
}  // namespace haystack
