// `haystack mesh`: small meshes of each shape (about 2,000 tetrahedra, fast), checked by loading
// them back with MeshGmshLoader; reproducibility; clear errors for bad arguments.

#include <gtest/gtest.h>

#include <cmath>
#include <future>
#include <numbers>
#include <string>
#include <vector>

#include "tests/mesh/mesh_checks.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using testing::expectGoodMesh;
using testing::runCommand;
using testing::topologyOf;

class MeshCommandTest : public testing::DiagnosticsTest {
 protected:
  /// Runs `haystack mesh ARGS --out DIR/NAME.msh --surface DIR/NAME_surface.msh`.
  testing::CommandResult mesh(const std::string& args, const std::string& name) {
    return runCommand(testing::haystackBinary() + " mesh " + args + " --out " + dir_ + "/" + name +
                      ".msh --surface " + dir_ + "/" + name + "_surface.msh");
  }
  /// Loads DIR/NAME.msh and its surface, and runs the common checks.
  void expectGood(const std::string& name, std::size_t target, Vec3 min, Vec3 max, double tol) {
    auto volume = load(testing::volumeScene(name + ".msh"), dir_ + "/scene.scn");
    auto surface = load(testing::surfaceScene(name + "_surface.msh"), dir_ + "/scene.scn");
    const auto& topology = topologyOf(*volume);
    expectGoodMesh(topology, target, &topologyOf(*surface));
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (const Vec3& p : topology.positions()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(lo[k], min[k], tol) << "axis " << k;
      EXPECT_NEAR(hi[k], max[k], tol) << "axis " << k;
    }
  }
  std::string dir_ = testing::scratchDir("mesh_command");
};

TEST_F(MeshCommandTest, BoxHasTheRequestedCountExactExtentAndVolume) {
  const auto result = mesh("box --size 0.1,0.02,0.01 --elements 2000", "box");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("inverted     0"), std::string::npos) << result.output;
  expectGood("box", 2000, Vec3(0, 0, 0), Vec3(0.1, 0.02, 0.01), 1e-12);
  auto scene = load(testing::volumeScene("box.msh"), dir_ + "/scene.scn");
  const auto& t = topologyOf(*scene);
  EXPECT_NEAR(testing::tetQuality(t.positions(), t.tetrahedra()).volume, 2e-5, 1e-15);
}

TEST_F(MeshCommandTest, OrganIsAboutTwentyByFifteenByTenCentimetres) {
  const auto result = mesh("organ --elements 2000", "organ");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  // The warped ellipsoid: 20 cm long, 15 wide, about 10.5 thick, lifted by 1 cm in the middle.
  expectGood("organ", 2000, Vec3(-0.10, -0.075, -0.043), Vec3(0.10, 0.075, 0.061), 0.006);
}

TEST_F(MeshCommandTest, SlabIsACurvedShellWithItsSkinApexAtTheOrigin) {
  const auto result = mesh("slab --elements 2000", "slab");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  // 30 cm long; chord of a 20 cm arc of radius 16 cm: 2 * 0.16 * sin(0.625) = 18.7 cm; sagitta
  // 0.16 * (1 - cos(0.625)) = 3.0 cm plus the 2.5 cm thickness seen at the edges.
  expectGood("slab", 2000, Vec3(-0.15, -0.0936, -0.0505), Vec3(0.15, 0.0936, 0.0), 0.002);
}

// The ribs: closed outward tubes inside the slab's thickness on its +y side; the defaults give
// the shipped scenes/meshes/ribs.msh byte for byte.
TEST_F(MeshCommandTest, RibsAreClosedTubesInsideTheWallAndTheShippedFileIsTheDefault) {
  const auto result =
      runCommand(testing::haystackBinary() + " mesh ribs --out " + dir_ + "/ribs.msh");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("triangles    2784, closed"), std::string::npos) << result.output;
  EXPECT_EQ(testing::readFile(dir_ + "/ribs.msh"),
            testing::readFile(std::string(HAYSTACK_SCENES_DIR) + "/meshes/ribs.msh"));
  auto scene = load(testing::surfaceScene("ribs.msh"), dir_ + "/scene.scn");
  const auto& t = topologyOf(*scene);
  EXPECT_EQ(t.triangles().size(), 3u * (2 * 16 * 28 + 2 * 16)) << "3 ribs, 16 around, 29 sections";
  EXPECT_EQ(testing::openEdges(t.triangles()), 0u);
  // Three tubes of radius 5 mm and 28 cm, of 16-sided section (area 8 r² sin(π/8)).
  const double section = 8 * 0.005 * 0.005 * std::sin(std::numbers::pi / 8);
  EXPECT_NEAR(testing::enclosedVolume(t.positions(), t.triangles()), 3 * section * 0.28,
              0.01 * 3 * section * 0.28);
  // Inside the wall: between its inner (13.5 cm) and outer (16 cm) radii from its axis
  // (y, z) = (0, -16 cm), within its ±0.625 rad arc, on the +y side, and 3 cm clear of the
  // scene's entry point (2.1, 1.7) mm near x = 0.
  for (const Vec3& p : t.positions()) {
    const double r = std::hypot(p.y(), p.z() + 0.16), angle = std::atan2(p.y(), p.z() + 0.16);
    EXPECT_GT(r, 0.135);
    EXPECT_LT(r, 0.16);
    EXPECT_LT(std::abs(angle), 0.625);
    EXPECT_GT(p.y(), 0.0);
    EXPECT_LE(std::abs(p.x()), 0.15);
    if (std::abs(p.x()) < 0.02) {
      EXPECT_GT(p.y() - 0.0017, 0.03);
    }
  }
}

TEST_F(MeshCommandTest, SameRequestGivesTheSameFile) {
  ASSERT_EQ(mesh("organ --elements 500", "a").exit_code, 0);
  ASSERT_EQ(mesh("organ --elements 500", "b").exit_code, 0);
  EXPECT_EQ(testing::readFile(dir_ + "/a.msh"), testing::readFile(dir_ + "/b.msh"));
}

TEST_F(MeshCommandTest, BadArgumentsFailWithAClearMessage) {
  const std::string bin = testing::haystackBinary();
  struct Case {
    std::string args;
    std::string message;
  };
  const Case cases[] = {
      {"mesh", "haystack mesh: error: expected a shape: box, organ, slab or ribs"},
      {"mesh sphere --elements 10 --out x.msh",
       "haystack mesh: error: expected a shape: box, organ, slab or ribs, got \"sphere\""},
      {"mesh organ --elements 10 --out x.msh --smooth", "unexpected argument \"--smooth\""},
      {"mesh box --elements 100 --out x.msh", "--size is required"},
      {"mesh box --size 0.1,0.1 --elements 100 --out x.msh", "--size"},
      {"mesh box --size 0.1,0,0.1 --elements 100 --out x.msh", "every length must be > 0 m"},
      {"mesh organ --elements 0 --out x.msh", "--elements must be a count in [1, 50000000], got 0"},
      {"mesh organ --elements many --out x.msh", "--elements"},
      {"mesh slab --elements 100", "--out is required"},
      {"mesh ribs", "--out is required"},
      {"mesh ribs --out x.msh --radius 0.02",
       "haystack mesh ribs: error: --radius must be in (0, 0.0125) m, to stay inside the "
       "wall's thickness"},
      {"mesh ribs --out x.msh --count 5", "the ribs leave the wall through its side"},
      {"mesh ribs --out x.msh --spacing 0.005", "--spacing must exceed the ribs' diameter"},
  };
  // In parallel: each run loads Gmsh's libraries (~0.4 s).
  std::vector<std::future<testing::CommandResult>> runs;
  for (const Case& c : cases)
    runs.push_back(
        std::async(std::launch::async, [&bin, &c] { return runCommand(bin + " " + c.args); }));
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Case& c = cases[i];
    const auto result = runs[i].get();
    EXPECT_NE(result.exit_code, 0) << c.args;
    EXPECT_NE(result.output.find(c.message), std::string::npos)
        << c.args << "\n  expected: " << c.message << "\n  got: " << result.output;
  }
  const auto unwritable =
      runCommand(bin + " mesh organ --elements 200 --out " + dir_ + "/no/such/folder/x.msh");
  EXPECT_EQ(unwritable.exit_code, 1);
  EXPECT_NE(
      unwritable.output.find("error: --out: cannot write \"" + dir_ + "/no/such/folder/x.msh\""),
      std::string::npos)
      << unwritable.output;
}

}  // namespace
}  // namespace haystack
