#include "tools/mesh/surface_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "tests/mesh/surface_builders.h"
#include "tests/test_support.h"
#include "tools/mesh/surface_repair.h"

namespace haystack::testing {
namespace {

using tools::mesh::readSurfaceFile;
using tools::mesh::SurfaceFileError;
using tools::mesh::writeSurfaceFile;

/// The message of the SurfaceFileError that reading `path` throws ("" when it does not throw).
std::string readError(const std::string& path) {
  try {
    readSurfaceFile(path, 1e-3);
  } catch (const SurfaceFileError& e) {
    return e.what();
  }
  return "";
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

class SurfaceFileRoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(SurfaceFileRoundTrip, KeepsTrianglesAndPointsInMillimetresAndMetres) {
  const std::string dir = scratchDir(std::string("surface_round_trip_") + GetParam());
  const SurfaceMesh sphere = icosphere(2, 0.05, {0.1, -0.2, 0.3});
  for (double unit : {1e-3, 1.0}) {
    const std::string path = dir + "/sphere" + (unit == 1 ? "_m." : "_mm.") + GetParam();
    writeSurfaceFile(path, sphere, unit);
    const SurfaceMesh back = readSurfaceFile(path, unit);
    // assimp renumbers the points in the order the triangles use them; corners compared instead.
    ASSERT_EQ(back.triangles.size(), sphere.triangles.size());
    EXPECT_EQ(back.points.size(), sphere.points.size());
    double worst = 0;
    for (std::size_t t = 0; t < sphere.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const Vec3& p = sphere.points[sphere.triangles[t][k]];
        const Vec3& q = back.points[back.triangles[t][k]];
        worst = std::max(worst, std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]));
      }
    EXPECT_LT(worst, 1e-7) << "m; unit " << unit;  // single precision of ~0.4 m (or 400 mm)
    EXPECT_NEAR(enclosedVolume(back), enclosedVolume(sphere), 1e-5 * enclosedVolume(sphere));
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, SurfaceFileRoundTrip,
                         ::testing::Values("stl", "obj", "ply", "vtk", "msh"));

TEST(SurfaceFile, ReadsDegenerateFacesAsTheyAreAndSplitsQuads) {
  const std::string path = scratchDir("surface_degenerate") + "/faces.OBJ";
  writeText(path,
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n"
            "f 1 2 3 4\n"  // a quad: two triangles
            "f 1 2 5\n"    // zero area (collinear)
            "f 1 2 2\n");  // a repeated vertex
  const SurfaceMesh s = readSurfaceFile(path, 0.01);
  ASSERT_EQ(s.triangles.size(), 4u);
  // The file's triangles first, then the quads' halves.
  EXPECT_EQ(s.triangles[1][1], s.triangles[1][2]);
  EXPECT_DOUBLE_EQ(s.points[s.triangles[0][2]][0], 0.02);  // cm to m
  EXPECT_EQ(s.triangles[2][0], s.triangles[3][0]);
}

TEST(SurfaceFile, SkinWrittenAsStlInMillimetresIsReadBackClean) {
  // STL keeps three points per triangle; assimp joins them by exact position again, so the skin
  // needs no repair: still open at its two cut planes, and outward.
  const std::string path = scratchDir("surface_skin_stl") + "/skin.STL";
  const SurfaceMesh band = openBand(48, 12, 0.15, 0.3);
  writeSurfaceFile(path, band, 1e-3);
  const SurfaceMesh skin = readSurfaceFile(path, 1e-3);
  EXPECT_EQ(skin.points.size(), band.points.size());
  const auto repaired = tools::mesh::repairSurface(skin, tools::mesh::SurfaceKind::kOpenSkin);
  EXPECT_TRUE(repaired.repairs.empty());
  EXPECT_EQ(repaired.boundary_loops, 2u);
}

TEST(SurfaceFile, MissingGarbageAndVolumeFilesAreErrorsNamingThePath) {
  const std::string dir = scratchDir("surface_errors");
  const std::string missing = dir + "/missing.stl";
  EXPECT_EQ(readError(missing).rfind(missing + ": cannot open the file", 0), 0u)
      << readError(missing);
  for (const char* ext : {"stl", "obj", "ply", "vtk", "vtu", "msh"}) {
    const std::string garbage = dir + "/garbage." + ext;
    writeText(garbage, "\x01\x02 this is not a mesh \xff\n");
    const std::string message = readError(garbage);
    EXPECT_EQ(message.rfind(garbage + ":", 0), 0u) << message;
  }
  const std::string other = dir + "/liver.dae";
  writeText(other, "x");
  EXPECT_EQ(readError(other), other +
                                  ": unknown surface file extension \".dae\"; expected .obj, "
                                  ".stl, .ply, .vtk, .vtu, .vtp or .msh");
  const std::string volume = dir + "/volume.msh";
  writeText(volume,
            "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n"
            "4 0 0 1\n$EndNodes\n$Elements\n1\n1 4 2 1 1 1 2 3 4\n$EndElements\n");
  EXPECT_EQ(readError(volume), volume +
                                   ": the file has no triangles or quads (it holds 1 tetrahedron: "
                                   "a volume mesh, not a surface)");
  EXPECT_THROW(writeSurfaceFile(dir + "/no/such/folder/x.stl", icosphere(0, 1), 1),
               SurfaceFileError);
}

}  // namespace
}  // namespace haystack::testing
