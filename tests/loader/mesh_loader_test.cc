// Mesh loaders: the same cube through every format, the transform, sharing between instances, and
// the exact message for each malformed mesh under tests/data/malformed/meshes/.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "components/loader/mesh_loader.h"
#include "components/loader/mesh_obj_loader.h"
#include "framework/base_topology.h"
#include "framework/scene.h"
#include "tests/test_support.h"
#include "tools/mesh/tet_mesh.h"

namespace haystack {
namespace {

using components::MeshLoader;

const std::string kMeshDir = std::string(HAYSTACK_TEST_DATA_DIR) + "/meshes";
const std::string kMalformedDir = std::string(HAYSTACK_TEST_DATA_DIR) + "/malformed/meshes";

// The unit cube of tests/data/meshes/cube_*: 8 corners, 5 positively oriented tetrahedra.
const std::vector<Vec3> kCubePositions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                          {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
const std::vector<Tetrahedron> kCubeTetrahedra = {
    {0, 1, 3, 4}, {2, 1, 6, 3}, {5, 1, 4, 6}, {7, 3, 6, 4}, {1, 3, 4, 6}};
// Its boundary, outward (what cube_surface.* hold).
const std::vector<Triangle> kCubeBoundary = {{0, 1, 4}, {0, 3, 1}, {0, 4, 3}, {1, 2, 6},
                                             {1, 3, 2}, {1, 5, 4}, {1, 6, 5}, {2, 3, 6},
                                             {3, 4, 7}, {3, 7, 6}, {4, 5, 6}, {4, 6, 7}};

/// A scene with one loader reading `file` (relative to `dir`, where the scene is said to be).
SceneGraphBuilder loaderScene(const std::string& loader, const std::string& file,
                              const SceneAttributes& attributes = {}) {
  SceneGraphBuilder scene;
  scene.root().add(loader, "loader").set("filename", file).set(attributes);
  return scene;
}

MeshLoader& loaderOf(Scene& scene, const std::string& name = "loader") {
  auto* loader = dynamic_cast<MeshLoader*>(scene.root().findComponent(name));
  EXPECT_NE(loader, nullptr) << "no loader " << name;
  return *loader;
}

/// A triangle as the positions of its corners, rotated to start at the smallest (orientation kept):
/// compares surfaces whose vertices are numbered differently.
using PositionTriangle = std::array<Vec3, 3>;
std::vector<PositionTriangle> geometric(const std::vector<Vec3>& positions,
                                        const std::vector<Triangle>& triangles) {
  const tools::mesh::LexicographicLess less;
  std::vector<PositionTriangle> out;
  for (const auto& t : triangles) {
    PositionTriangle p{positions[t[0]], positions[t[1]], positions[t[2]]};
    while (less(p[1], p[0]) || less(p[2], p[0])) p = {p[1], p[2], p[0]};
    out.push_back(p);
  }
  std::sort(out.begin(), out.end(), [&less](const PositionTriangle& a, const PositionTriangle& b) {
    return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), less);
  });
  return out;
}

/// A test name made of the case's file name.
template <class Case>
std::string caseName(const ::testing::TestParamInfo<Case>& param) {
  std::string name = param.param.file;
  std::replace_if(
      name.begin(), name.end(), [](char c) { return !std::isalnum(c); }, '_');
  return name;
}

class MeshLoaderTest : public testing::DiagnosticsTest {
 protected:
  std::unique_ptr<Scene> load(const std::string& loader, const std::string& file,
                              const SceneAttributes& attributes = {}) {
    return DiagnosticsTest::load(loaderScene(loader, file, attributes), kMeshDir + "/scene.xml");
  }
};

struct VolumeCase {
  const char* loader;
  const char* file;
};

class VolumeFormatTest : public MeshLoaderTest, public ::testing::WithParamInterface<VolumeCase> {};

TEST_P(VolumeFormatTest, LoadsTheCube) {
  auto scene = load(GetParam().loader, GetParam().file);
  MeshLoader& loader = loaderOf(*scene);
  ASSERT_EQ(loader.position()->size(), kCubePositions.size());
  for (std::size_t i = 0; i < kCubePositions.size(); ++i)
    EXPECT_EQ(loader.position().value()[i], kCubePositions[i]) << "vertex " << i;
  EXPECT_EQ(loader.tetrahedra().value(), kCubeTetrahedra);
  EXPECT_TRUE(loader.triangles()->empty());
  EXPECT_TRUE(loader.quads()->empty());
  EXPECT_TRUE(loader.edges()->empty());
}

INSTANTIATE_TEST_SUITE_P(Formats, VolumeFormatTest,
                         ::testing::Values(VolumeCase{"MeshGmshLoader", "cube_v22.msh"},
                                           VolumeCase{"MeshGmshLoader", "cube_v41.msh"},
                                           VolumeCase{"MeshGmshLoader", "cube_v1.msh"},
                                           VolumeCase{"MeshVTKLoader", "cube_ascii.vtk"},
                                           VolumeCase{"MeshVTKLoader", "cube_binary.vtk"},
                                           VolumeCase{"MeshVTKLoader", "cube_v51.vtk"},
                                           VolumeCase{"MeshVTKLoader", "cube.vtu"},
                                           VolumeCase{"MeshVTKLoader", "cube_base64.vtu"}),
                         caseName<VolumeCase>);

class SurfaceFormatTest : public MeshLoaderTest,
                          public ::testing::WithParamInterface<VolumeCase> {};

TEST_P(SurfaceFormatTest, LoadsTheCubeBoundary) {
  auto scene = load(GetParam().loader, GetParam().file);
  MeshLoader& loader = loaderOf(*scene);
  EXPECT_EQ(loader.position()->size(), 8u);
  EXPECT_TRUE(loader.tetrahedra()->empty());
  EXPECT_EQ(geometric(loader.position().value(), loader.triangles().value()),
            geometric(kCubePositions, kCubeBoundary));
}

INSTANTIATE_TEST_SUITE_P(Formats, SurfaceFormatTest,
                         ::testing::Values(VolumeCase{"MeshOBJLoader", "cube_surface.obj"},
                                           VolumeCase{"MeshSTLLoader", "cube_ascii.stl"},
                                           VolumeCase{"MeshSTLLoader", "cube_binary.stl"},
                                           VolumeCase{"MeshVTKLoader", "cube_surface.vtk"},
                                           VolumeCase{"MeshVTKLoader", "cube_surface.vtp"}),
                         caseName<VolumeCase>);

TEST_F(MeshLoaderTest, VtkSurfaceKeepsIndicesAndPolylines) {
  auto scene = load("MeshVTKLoader", "cube_surface.vtk");
  MeshLoader& loader = loaderOf(*scene);
  EXPECT_EQ(loader.position().value(), kCubePositions);
  EXPECT_EQ(loader.triangles().value(), kCubeBoundary);
  // LINES 1 4 / 3 0 1 2: one poly-line of three points, two segments.
  EXPECT_EQ(loader.edges().value(), (std::vector<Edge>{{0, 1}, {1, 2}}));
}

TEST_F(MeshLoaderTest, VtuPiecesAreConcatenated) {
  auto scene = load("MeshVTKLoader", "cube_two_pieces.vtu");
  MeshLoader& loader = loaderOf(*scene);
  ASSERT_EQ(loader.position()->size(), 16u);
  EXPECT_EQ(loader.position().value()[8 + 6], kCubePositions[6]);
  ASSERT_EQ(loader.tetrahedra()->size(), 5u);
  EXPECT_EQ(loader.tetrahedra().value()[2], kCubeTetrahedra[2]);
  const Tetrahedron& t = kCubeTetrahedra[3];
  EXPECT_EQ(loader.tetrahedra().value()[3], (Tetrahedron{t[0] + 8, t[1] + 8, t[2] + 8, t[3] + 8}));
}

TEST_F(MeshLoaderTest, ObjKeepsTheFilesVertexOrder) {
  // As SOFA's reader: indices written against the file mean the same vertices here.
  auto scene = load("MeshOBJLoader", "cube_surface.obj");
  MeshLoader& loader = loaderOf(*scene);
  EXPECT_EQ(loader.position().value(), kCubePositions);
  EXPECT_EQ(loader.triangles().value(), kCubeBoundary);
}

TEST_F(MeshLoaderTest, ObjReadsEveryCornerFormUnusedVerticesAndPolyLines) {
  // v/vt/vn corners, negative indices, a trailing comment, groups and materials skipped; the
  // unused vertex 1 is kept (SOFA keeps it); `l 1 3 4` is two segments.
  auto scene = load("MeshOBJLoader", "seams.obj");
  MeshLoader& loader = loaderOf(*scene);
  EXPECT_EQ(loader.position().value(),
            (std::vector<Vec3>{{0, 0, 0}, {5, 5, 5}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}));
  EXPECT_EQ(loader.triangles().value(), (std::vector<Triangle>{{0, 2, 3}, {0, 3, 4}}));
  EXPECT_EQ(loader.edges().value(), (std::vector<Edge>{{0, 2}, {2, 3}}));
  EXPECT_TRUE(loader.quads()->empty());
}

TEST_F(MeshLoaderTest, ObjHandleSeamsMakesAVertexPerTextureCoordinateAndNormal) {
  // Per position, one vertex per (vt, vn) pair it is used with, in the pairs' order; the line's
  // corners have no vt/vn (a pair of their own); the unused vertex is dropped.
  auto scene = load("MeshOBJLoader", "seams.obj", {{"handleSeams", 1}});
  MeshLoader& loader = loaderOf(*scene);
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(1, 1, 0), d(0, 1, 0);
  EXPECT_EQ(loader.position().value(), (std::vector<Vec3>{a, a, b, b, c, c, c, d}));
  EXPECT_EQ(loader.triangles().value(), (std::vector<Triangle>{{1, 3, 5}, {1, 6, 7}}));
  EXPECT_EQ(loader.edges().value(), (std::vector<Edge>{{0, 2}, {2, 4}}));
}

TEST_F(MeshLoaderTest, ObjPolygonsAreFansAndAFileOfPointsLoads) {
  auto scene = load("MeshOBJLoader", "pentagon.obj");
  EXPECT_EQ(loaderOf(*scene).triangles().value(),
            (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}}));
  auto points = load("MeshOBJLoader", "points_only.obj");
  EXPECT_EQ(loaderOf(*points).position()->size(), 3u);
  EXPECT_TRUE(loaderOf(*points).triangles()->empty());
}

TEST_F(MeshLoaderTest, TriangulateSplitsQuadsOfEveryFormat) {
  auto obj = load("MeshOBJLoader", "cube_quads.obj", {{"triangulate", 1}});
  MeshLoader& loader = loaderOf(*obj);
  EXPECT_TRUE(loader.quads()->empty());
  ASSERT_EQ(loader.triangles()->size(), 12u);
  double volume = 0;
  const auto& p = loader.position().value();
  for (const Triangle& t : loader.triangles().value())
    volume += p[t[0]].dot(p[t[1]].cross(p[t[2]])) / 6;
  EXPECT_NEAR(volume, 1.0, 1e-12) << "still outward";
  // A Gmsh quad: its two triangles come after the file's triangles.
  auto gmsh = load("MeshGmshLoader", "strip_mixed_v22.msh", {{"triangulate", 1}});
  EXPECT_EQ(loaderOf(*gmsh).triangles().value(),
            (std::vector<Triangle>{{1, 2, 5}, {1, 5, 4}, {0, 1, 4}, {0, 4, 3}}));
  EXPECT_TRUE(loaderOf(*gmsh).quads()->empty());
}

TEST_F(MeshLoaderTest, CreateSubelementsAddsTheMissingFacesAndEdges) {
  // Five tetrahedra of the cube: 16 distinct faces (the middle one shares its 4), 18 edges (12
  // of the cube, 6 diagonals); none twice in any orientation.
  auto scene = load("MeshGmshLoader", "cube_v22.msh", {{"createSubelements", 1}});
  MeshLoader& loader = loaderOf(*scene);
  const auto& triangles = loader.triangles().value();
  const auto& edges = loader.edges().value();
  EXPECT_EQ(triangles.size(), 16u);
  EXPECT_EQ(edges.size(), 18u);
  std::set<std::array<Index, 3>> faces;
  for (Triangle t : triangles) {
    std::sort(t.begin(), t.end());
    faces.insert(t);
  }
  EXPECT_EQ(faces.size(), triangles.size());
  std::set<std::array<Index, 2>> sides;
  for (Edge e : edges) sides.insert({std::min(e[0], e[1]), std::max(e[0], e[1])});
  EXPECT_EQ(sides.size(), edges.size());
  // The faces of the boundary are outward, as the tetrahedra are positive.
  const auto& p = loader.position().value();
  double volume = 0;
  for (const Triangle& t : triangles)
    if (std::any_of(kCubeBoundary.begin(), kCubeBoundary.end(), [&](const Triangle& b) {
          return std::is_permutation(b.begin(), b.end(), t.begin());
        }))
      volume += p[t[0]].dot(p[t[1]].cross(p[t[2]])) / 6;
  EXPECT_NEAR(volume, 1.0, 1e-12);
}

TEST_F(MeshLoaderTest, OnlyAttachedPointsDropsAndRenumbers) {
  auto scene = load("MeshOBJLoader", "seams.obj", {{"onlyAttachedPoints", 1}});
  MeshLoader& loader = loaderOf(*scene);
  EXPECT_EQ(loader.position().value(),
            (std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}));
  EXPECT_EQ(loader.triangles().value(), (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(loader.edges().value(), (std::vector<Edge>{{0, 1}, {1, 2}}));
}

TEST_F(MeshLoaderTest, TransformationMatrixReplacesTranslationRotationAndScale) {
  // A quarter turn about z and a translation, as SOFA's 4x4 `transformation` (row by row).
  const std::vector<double> matrix = {0, -1, 0, 1, 1, 0, 0, 2, 0, 0, 1, 3, 0, 0, 0, 1};
  auto scene = load("MeshGmshLoader", "cube_v22.msh", {{"transformation", matrix}});
  const auto& p = loaderOf(*scene).position().value();
  EXPECT_EQ(p[1], Vec3(1, 3, 3));  // (1, 0, 0)
  EXPECT_EQ(p[3], Vec3(0, 2, 3));  // (0, 1, 0)
  auto both = load("MeshGmshLoader", "cube_v22.msh",
                   {{"transformation", matrix}, {"translation", Vec3(5, 5, 5)}});
  EXPECT_EQ(loaderOf(*both).position().value(), p) << "the matrix wins";
  int infos = 0;
  for (const auto& d : seen())
    if (d.message.find("'transformation' is given") != std::string::npos) ++infos;
  EXPECT_EQ(infos, 1);
  EXPECT_NE(loadError(loaderScene("MeshGmshLoader", "cube_v22.msh",
                                  {{"transformation", std::vector<double>{1, 0, 0, 0, 0, 1, 0, 0, 0,
                                                                          0, 1, 0, 1, 0, 0, 1}}}),
                      kMeshDir + "/scene.xml")
                .find("not an affine transformation: the last row must be 0 0 0 1"),
            std::string::npos);
}

TEST_F(MeshLoaderTest, ObjKeepsQuads) {
  auto scene = load("MeshOBJLoader", "cube_quads.obj");
  MeshLoader& loader = loaderOf(*scene);
  EXPECT_EQ(loader.position()->size(), 8u);
  EXPECT_TRUE(loader.triangles()->empty());
  ASSERT_EQ(loader.quads()->size(), 6u);
  // Outward: the volume enclosed by the quads (each split in two) is +1.
  double volume = 0;
  const auto& p = loader.position().value();
  for (const Quad& q : loader.quads().value()) {
    volume += p[q[0]].dot(p[q[1]].cross(p[q[2]])) / 6;
    volume += p[q[0]].dot(p[q[2]].cross(p[q[3]])) / 6;
  }
  EXPECT_NEAR(volume, 1.0, 1e-12);
}

TEST_F(MeshLoaderTest, GmshMixedElementsAndTags) {
  auto scene = load("MeshGmshLoader", "strip_mixed_v22.msh");
  MeshLoader& loader = loaderOf(*scene);
  EXPECT_EQ(loader.position()->size(), 6u);
  EXPECT_EQ(loader.edges().value(), (std::vector<Edge>{{0, 1}, {1, 2}}));
  EXPECT_EQ(loader.quads().value(), (std::vector<Quad>{{0, 1, 4, 3}}));
  EXPECT_EQ(loader.triangles().value(), (std::vector<Triangle>{{1, 2, 5}, {1, 5, 4}}));
  EXPECT_TRUE(loader.tetrahedra()->empty());
  const auto& mesh = *loader.meshData();
  EXPECT_EQ(mesh.edge_tags.physical, (std::vector<int>{5, 5}));
  EXPECT_EQ(mesh.edge_tags.elementary, (std::vector<int>{1, 1}));
  EXPECT_EQ(mesh.quad_tags.physical, (std::vector<int>{6}));
  EXPECT_EQ(mesh.triangle_tags.physical, (std::vector<int>{7, 7}));
  EXPECT_EQ(mesh.triangle_tags.elementary, (std::vector<int>{2, 2}));
}

TEST_F(MeshLoaderTest, GmshPhysicalTagsOfVersion4ComeFromEntities) {
  auto scene = load("MeshGmshLoader", "cube_v41.msh");
  const auto& tags = loaderOf(*scene).meshData()->tetrahedron_tags;
  EXPECT_EQ(tags.physical, std::vector<int>(5, 7));
  EXPECT_EQ(tags.elementary, std::vector<int>(5, 1));
}

TEST_F(MeshLoaderTest, TransformIsScaleThenRotationXYZThenTranslation) {
  auto scene = load("MeshGmshLoader", "cube_v22.msh",
                    {{"scale3d", Vec3(2, 3, 4)},
                     {"rotation", Vec3(90, 0, 90)},  // degrees
                     {"translation", Vec3(10, 20, 30)}});
  const auto& p = loaderOf(*scene).position().value();
  // (1,0,0) → scale (2,0,0) → Rx(90°) (2,0,0) → Rz(90°) (0,2,0) → + t
  EXPECT_LT((p[1] - Vec3(10, 22, 30)).norm(), 1e-12);
  // (0,0,1) → (0,0,4) → Rx(90°) (0,-4,0) → Rz(90°) (4,0,0) → + t
  EXPECT_LT((p[4] - Vec3(14, 20, 30)).norm(), 1e-12);
  // (0,1,0) → (0,3,0) → Rx(90°) (0,0,3) → Rz(90°) (0,0,3) → + t
  EXPECT_LT((p[3] - Vec3(10, 20, 33)).norm(), 1e-12);
  EXPECT_EQ(loaderOf(*scene).tetrahedra().value(), kCubeTetrahedra);
}

TEST_F(MeshLoaderTest, UniformScaleMultipliesScale3d) {
  auto scene = load("MeshGmshLoader", "cube_v22.msh", {{"scale", 0.5}, {"scale3d", Vec3(1, 2, 1)}});
  EXPECT_EQ(loaderOf(*scene).position().value()[6], Vec3(0.5, 1, 0.5));
}

TEST_F(MeshLoaderTest, FlipNormalsReversesTrianglesAndQuads) {
  auto scene = loadText(
      "<Node name=\"root\">\n"
      "  <MeshOBJLoader name=\"loader\" filename=\"cube_quads.obj\" flipNormals=\"1\"/>\n"
      "  <MeshOBJLoader name=\"plain\" filename=\"cube_quads.obj\"/>\n"
      "  <MeshVTKLoader name=\"surface\" filename=\"cube_surface.vtk\" flipNormals=\"1\"/>\n"
      "</Node>\n",
      kMeshDir + "/scene.xml");
  const auto& flipped = loaderOf(*scene).quads().value();
  const auto& plain = loaderOf(*scene, "plain").quads().value();
  ASSERT_EQ(flipped.size(), plain.size());
  for (std::size_t i = 0; i < plain.size(); ++i)
    EXPECT_EQ(flipped[i], (Quad{plain[i][3], plain[i][2], plain[i][1], plain[i][0]}));
  const auto& triangles = loaderOf(*scene, "surface").triangles().value();
  ASSERT_EQ(triangles.size(), kCubeBoundary.size());
  for (std::size_t i = 0; i < triangles.size(); ++i)
    EXPECT_EQ(triangles[i],
              (Triangle{kCubeBoundary[i][2], kCubeBoundary[i][1], kCubeBoundary[i][0]}));
}

TEST_F(MeshLoaderTest, InstancesShareTheParsedMesh) {
  const SceneDescription description = parseSceneText(
      "<Node name=\"root\">\n"
      "  <MeshGmshLoader name=\"loader\" filename=\"cube_v41.msh\"/>\n"
      "  <MeshGmshLoader name=\"moved\" filename=\"cube_v41.msh\" translation=\"0 0 1\"/>\n"
      "</Node>\n",
      kMeshDir + "/scene.xml");
  SceneOptions options;
  options.resources = std::make_shared<ResourceCache>();
  auto a = instantiateScene(description, testing::testFactory(), options);
  auto b = instantiateScene(description, testing::testFactory(), options);
  EXPECT_GT(options.resources->hits(), 0u);
  MeshLoader& la = loaderOf(*a);
  MeshLoader& lb = loaderOf(*b);
  EXPECT_EQ(la.meshData(), lb.meshData()) << "parsed once";
  EXPECT_EQ(la.position().shared(), lb.position().shared()) << "no transform: shared positions";
  EXPECT_EQ(la.tetrahedra().shared(), lb.tetrahedra().shared());
  // The second loader of the same file: same parsed mesh, its own moved positions.
  MeshLoader& moved = loaderOf(*a, "moved");
  EXPECT_EQ(moved.meshData(), la.meshData());
  EXPECT_NE(moved.position().shared(), la.position().shared());
  EXPECT_EQ(moved.tetrahedra().shared(), la.tetrahedra().shared());
  EXPECT_EQ(moved.position().value()[0], Vec3(0, 0, 1));
  EXPECT_EQ(la.position().value()[0], Vec3(0, 0, 0)) << "the cached mesh is not modified";
}

TEST_F(MeshLoaderTest, SofaAliases) {
  auto scene = loadText(
      "<Node name=\"root\">\n"
      "  <MeshGmshLoader name=\"loader\" filename=\"cube_v22.msh\"/>\n"
      "  <MeshTopology name=\"topology\" tetras=\"@loader.tetras\"/>\n"
      "  <MeshObjLoader name=\"surface\" filename=\"cube_surface.obj\"/>\n"
      "</Node>\n",
      kMeshDir + "/scene.xml");
  auto* topology = dynamic_cast<BaseTopology*>(scene->root().findComponent("topology"));
  ASSERT_NE(topology, nullptr);
  EXPECT_EQ(topology->tetrahedra(), kCubeTetrahedra);
  EXPECT_NE(dynamic_cast<components::MeshOBJLoader*>(scene->root().findComponent("surface")),
            nullptr);
}

// --- malformed meshes -------------------------------------------------------------------------

struct MalformedCase {
  const char* loader;
  const char* file;
  const char* message;  // after "<path of the mesh file>"
};

class MalformedMeshTest : public MeshLoaderTest,
                          public ::testing::WithParamInterface<MalformedCase> {};

TEST_P(MalformedMeshTest, FailsWithItsMessage) {
  const MalformedCase& c = GetParam();
  const std::string label = kMalformedDir + "/scene.xml";
  const std::string expected = label + ":3: error: " + c.loader +
                               " 'loader': attribute 'filename': " + kMalformedDir + "/" + c.file +
                               c.message + "\n";
  EXPECT_EQ(loadError(loaderScene(c.loader, c.file), label), expected);
}

INSTANTIATE_TEST_SUITE_P(
    Meshes, MalformedMeshTest,
    ::testing::Values(
        MalformedCase{"MeshGmshLoader", "version_3.msh",
                      ":2: unsupported MSH format version 3.0 (supported: 1, 2.x and 4.1, ASCII)"},
        MalformedCase{"MeshGmshLoader", "binary.msh",
                      ":2: binary MSH files are not supported; save the mesh as ASCII (Gmsh "
                      "option Mesh.Binary = 0)"},
        MalformedCase{"MeshGmshLoader", "truncated_nodes.msh",
                      ":10: unexpected end of file in $Nodes: expected 8 nodes, read 5"},
        MalformedCase{"MeshGmshLoader", "tet_three_nodes.msh",
                      ":16: expected 4 node indices for a tetrahedron, got 3"},
        MalformedCase{"MeshGmshLoader", "unknown_node.msh",
                      ":13: element 3 refers to node 42, which is not in $Nodes"},
        MalformedCase{"MeshGmshLoader", "bad_number.msh",
                      ":8: expected a number for the y coordinate of node 3, got \"0.5a\""},
        MalformedCase{"MeshGmshLoader", "nan_coordinate.msh",
                      ":9: the z coordinate of node 4 is not a finite number: \"nan\""},
        MalformedCase{"MeshGmshLoader", "second_order.msh",
                      ":19: element type 11 (10-node second-order tetrahedron) is not supported; "
                      "supported: 1 (line), 2 (triangle), 3 (quadrangle), 4 (tetrahedron), 5 "
                      "(hexahedron), 15 (point, ignored)"},
        MalformedCase{"MeshGmshLoader", "v41_node_count.msh",
                      ":5: $Nodes declares 5 nodes, but its blocks hold 4"},
        MalformedCase{"MeshGmshLoader", "duplicate_node.msh", ":8: node 2 is defined twice"},
        MalformedCase{"MeshGmshLoader", "v1_missing_end.msh", ":7: expected $ENDNOD, got \"$ELM\""},
        MalformedCase{"MeshGmshLoader", "element_count.msh",
                      ":14: $Elements declares 2 elements, but \"$EndElements\" comes after 1"},
        MalformedCase{"MeshGmshLoader", "not_gmsh.msh",
                      ":1: not a Gmsh mesh file: expected $MeshFormat or $NOD on the first line, "
                      "got \"solid\""},
        // Counts that would exhaust memory if believed: nothing is allocated for them.
        MalformedCase{"MeshGmshLoader", "claims_1e12_nodes.msh",
                      ":5: expected an integer in [0, 4294967295] for the number of nodes, got "
                      "\"1000000000000\""},
        MalformedCase{"MeshGmshLoader", "claims_4e9_nodes.msh",
                      ":7: $Nodes declares 4000000000 nodes, but \"$EndNodes\" comes after 1"},
        MalformedCase{"MeshVTKLoader", "claims_1e12_points.vtk",
                      ":5: expected an integer in [0, 4294967295] for the number of points, got "
                      "\"1000000000000\""},
        MalformedCase{"MeshVTKLoader", "bad_index.vtk",
                      ":13: cell 1 refers to point 9, but there are 5 points"},
        MalformedCase{"MeshVTKLoader", "wedge.vtk",
                      ":11: cell 0 has cell type 13 (wedge), which is not supported; "
                      "supported: 1 (vertex, ignored), 2 (poly-vertex, ignored), 3 (line), 4 "
                      "(poly-line), 5 (triangle), 6 (triangle strip), 7 (polygon of 3 or 4 "
                      "points), 8 (pixel), 9 (quad), 10 (tetrahedron), 11 (voxel), 12 "
                      "(hexahedron)"},
        MalformedCase{"MeshVTKLoader", "structured_points.vtk",
                      ":4: DATASET STRUCTURED_POINTS is not supported; expected "
                      "UNSTRUCTURED_GRID or POLYDATA"},
        MalformedCase{"MeshVTKLoader", "cell_types_count.vtk",
                      ":14: CELL_TYPES lists 1 type, but CELLS has 2 cells"},
        MalformedCase{"MeshVTKLoader", "truncated_binary.vtk",
                      ":5: unexpected end of file in POINTS: expected 96 bytes of binary data, "
                      "80 left"},
        MalformedCase{"MeshVTKLoader", "not_vtk.vtk",
                      ":1: not a VTK file: expected \"# vtk DataFile Version x.x\" (legacy .vtk) "
                      "or an XML <VTKFile> (.vtu, .vtp)"},
        MalformedCase{"MeshVTKLoader", "compressed.vtu",
                      ":2: compressed data (vtkZLibDataCompressor) is not supported; write the "
                      "file without compression"},
        MalformedCase{"MeshVTKLoader", "appended.vtu",
                      ":6: DataArray 'Points' uses format=\"appended\", which is not supported; "
                      "write the file with ascii or inline binary data"},
        MalformedCase{"MeshVTKLoader", "malformed_xml.vtu",
                      ":5: malformed XML: XML_ERROR_MISMATCHED_ELEMENT"},
        MalformedCase{"MeshVTKLoader", "vtu_bad_value.vtu",
                      ":8: expected a number for a value in the DataArray in <Points>, got \"x\""},
        MalformedCase{"MeshOBJLoader", "obj_index_zero.obj",
                      ":4: vertex index 0 is out of range (3 defined so far; indices start at 1, "
                      "negative ones count back from the last)"},
        MalformedCase{"MeshOBJLoader", "obj_index_range.obj",
                      ":5: vertex index 4 is out of range (3 defined so far; indices start at 1, "
                      "negative ones count back from the last)"},
        MalformedCase{"MeshOBJLoader", "obj_texture_range.obj",
                      ":4: texture coordinate index 1 is out of range (0 defined so far; indices "
                      "start at 1, negative ones count back from the last)"},
        MalformedCase{"MeshOBJLoader", "obj_repeated_vertex.obj",
                      ":4: the face uses a vertex twice (a degenerate face)"},
        MalformedCase{"MeshOBJLoader", "obj_empty_normal.obj",
                      ":5: expected v, v/vt, v//vn or v/vt/vn for a face corner, got \"2//\""},
        MalformedCase{"MeshOBJLoader", "obj_bad_number.obj",
                      ":2: expected a number for a vertex coordinate, got \"x\""},
        MalformedCase{"MeshSTLLoader", "degenerate.stl",
                      ": face 1 is degenerate: its vertices 1 and 2 are at the same "
                      "position"},
        MalformedCase{"MeshSTLLoader", "empty.stl",
                      ": the file has no triangles, quads or line segments"}),
    caseName<MalformedCase>);

/// Sets $SOFA_DATA_PATH for a test and puts it back after.
class ScopedDataPath {
 public:
  explicit ScopedDataPath(const char* value) {
    if (const char* old = std::getenv("SOFA_DATA_PATH")) old_ = old;
    if (value)
      setenv("SOFA_DATA_PATH", value, 1);
    else
      unsetenv("SOFA_DATA_PATH");
  }
  ~ScopedDataPath() {
    if (old_)
      setenv("SOFA_DATA_PATH", old_->c_str(), 1);
    else
      unsetenv("SOFA_DATA_PATH");
  }

 private:
  std::optional<std::string> old_;
};

TEST_F(MeshLoaderTest, MissingFileNamesWhereItLooked) {
  ScopedDataPath none(nullptr);
  const std::string label = kMalformedDir + "/scene.xml";
  const std::string cwd = std::filesystem::current_path().string();
  EXPECT_EQ(loadError(loaderScene("MeshGmshLoader", "missing.msh"), label),
            label +
                ":3: error: MeshGmshLoader 'loader': attribute 'filename': cannot find the mesh "
                "file \"missing.msh\" (looked in " +
                kMalformedDir + " and in the working directory " + cwd +
                "; no SOFA_DATA_PATH or --data-path)\n");
  ScopedDataPath two("/nonexistent/share:/also/not/here");
  EXPECT_NE(loadError(loaderScene("MeshGmshLoader", "mesh/missing.msh"), label)
                .find("and in SOFA's data path /nonexistent/share /also/not/here)"),
            std::string::npos);
}

TEST_F(MeshLoaderTest, RelativeNamesResolveThroughSofasDataPath) {
  // SOFA's scenes name meshes relative to its share/ folder ("mesh/cube.obj"): found through
  // $SOFA_DATA_PATH after the scene's folder and the working directory, in the path's order.
  const std::string share = testing::scratchDir("sofa_share");
  std::filesystem::create_directories(share + "/mesh");
  std::filesystem::copy_file(kMeshDir + "/cube_surface.obj", share + "/mesh/cube.obj");
  const std::string path = std::string("/nonexistent/first:") + share;
  ScopedDataPath data_path(path.c_str());
  auto scene =
      DiagnosticsTest::load(loaderScene("MeshOBJLoader", "mesh/cube.obj"), "/elsewhere/scene.xml");
  auto* loader = scene->root().findComponent("loader");
  ASSERT_NE(loader, nullptr);
  EXPECT_EQ(loader->findField("position")->print().empty(), false);
}

TEST_F(MeshLoaderTest, NoFileNameIsAnError) {
  EXPECT_EQ(
      loadError("<Node name=\"root\">\n  <MeshVTKLoader name=\"loader\"/>\n</Node>\n", "scene.xml"),
      "scene.xml:2: error: MeshVTKLoader 'loader': attribute 'filename': no mesh file "
      "given\n");
}

TEST_F(MeshLoaderTest, ZeroScaleIsAnError) {
  EXPECT_EQ(loadError(loaderScene("MeshGmshLoader", "cube_v22.msh", {{"scale3d", Vec3(1, 0, 1)}}),
                      kMeshDir + "/scene.xml"),
            kMeshDir +
                "/scene.xml:3: error: MeshGmshLoader 'loader': attribute 'scale3d': expected "
                "three finite non-zero scale factors, got \"1 0 1\"\n");
}

}  // namespace
}  // namespace haystack
