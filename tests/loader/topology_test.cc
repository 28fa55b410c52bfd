// Topology containers: what they derive from a loader's mesh (edges, faces, the outward
// boundary), in SOFA's order, their checks, and sharing of derived data between instances.

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "components/topology/mesh_topology.h"
#include "components/topology/tetrahedron_set_topology_container.h"
#include "components/topology/topology_algorithms.h"
#include "components/topology/topology_container.h"
#include "framework/scene.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using components::TopologyContainer;

const std::string kMeshDir = std::string(HAYSTACK_TEST_DATA_DIR) + "/meshes";

TopologyContainer& topologyOf(Scene& scene, const std::string& name = "topology") {
  auto* topology = dynamic_cast<TopologyContainer*>(scene.root().findComponent(name));
  EXPECT_NE(topology, nullptr) << "no topology " << name;
  return *topology;
}

/// A loader of `file` and a topology `container` taking its mesh.
SceneGraphBuilder sceneWith(const std::string& loader, const std::string& file,
                            const std::string& container, const SceneAttributes& attributes = {}) {
  SceneGraphBuilder scene;
  scene.root().add(loader, "loader").set("filename", file);
  scene.root().add(container, "topology").set("src", "@loader").set(attributes);
  return scene;
}

/// Every boundary triangle's normal points away from the centre of the (convex) mesh, and the
/// surface encloses `volume`.
void expectOutward(const TopologyContainer& topology, const Vec3& centre, double volume) {
  const auto& p = topology.positions();
  double enclosed = 0;
  for (const Triangle& t : topology.boundaryTriangles()) {
    const Vec3 normal = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
    const Vec3 middle = (p[t[0]] + p[t[1]] + p[t[2]]) / 3;
    EXPECT_GT(normal.dot(middle - centre), 0) << t[0] << " " << t[1] << " " << t[2];
    enclosed += p[t[0]].dot(p[t[1]].cross(p[t[2]])) / 6;
  }
  EXPECT_NEAR(enclosed, volume, 1e-12);
}

std::set<std::set<Index>> unordered(const std::vector<Edge>& edges) {
  std::set<std::set<Index>> out;
  for (const Edge& e : edges) out.insert({e[0], e[1]});
  return out;
}

class TopologyTest : public testing::DiagnosticsTest {
 protected:
  std::unique_ptr<Scene> load(const std::string& xml) {
    return loadText(xml, kMeshDir + "/scene.xml");
  }
  std::unique_ptr<Scene> load(const SceneGraphBuilder& scene) {
    return DiagnosticsTest::load(scene, kMeshDir + "/scene.xml");
  }
};

TEST_F(TopologyTest, TetrahedronSetDerivesFacesEdgesAndOutwardBoundary) {
  auto scene = load(sceneWith("MeshGmshLoader", "cube_v22.msh", "TetrahedronSetTopologyContainer"));
  TopologyContainer& topology = topologyOf(*scene);
  EXPECT_EQ(topology.numPoints(), 8u);
  EXPECT_EQ(topology.tetrahedra().size(), 5u);
  // Cube of 5 tetrahedra: 12 cube edges + 6 face diagonals; 12 boundary + 4 inner faces.
  EXPECT_EQ(topology.edges().size(), 18u);
  EXPECT_EQ(topology.triangles().size(), 16u);
  EXPECT_EQ(topology.boundaryTriangles().size(), 12u);
  expectOutward(topology, Vec3(0.5, 0.5, 0.5), 1.0);
  // SOFA's order: the first tetrahedron (0 1 3 4) gives the first edges and faces.
  const std::vector<Edge> first_edges(topology.edges().begin(), topology.edges().begin() + 6);
  EXPECT_EQ(first_edges, (std::vector<Edge>{{0, 1}, {0, 3}, {0, 4}, {1, 3}, {1, 4}, {3, 4}}));
  const std::vector<Triangle> first_faces(topology.triangles().begin(),
                                          topology.triangles().begin() + 4);
  EXPECT_EQ(first_faces, (std::vector<Triangle>{{1, 3, 4}, {0, 4, 3}, {0, 1, 4}, {0, 3, 1}}));
}

TEST_F(TopologyTest, MeshTopologyDerivesLikeSofa) {
  auto scene = load(sceneWith("MeshVTKLoader", "cube_binary.vtk", "MeshTopology"));
  TopologyContainer& topology = topologyOf(*scene);
  EXPECT_EQ(topology.edges().size(), 18u);
  EXPECT_EQ(topology.triangles().size(), 16u);
  EXPECT_EQ(topology.boundaryTriangles().size(), 12u);
  expectOutward(topology, Vec3(0.5, 0.5, 0.5), 1.0);
}

TEST_F(TopologyTest, BoundaryIsOutwardForInvertedTetrahedra) {
  // One tetrahedron written with negative orientation.
  auto scene = load(
      "<Node name=\"root\">\n"
      "  <TetrahedronSetTopologyContainer name=\"topology\" position=\"0 0 0 1 0 0 0 1 0 0 0 1\" "
      "tetrahedra=\"0 2 1 3\"/>\n"
      "</Node>\n");
  TopologyContainer& topology = topologyOf(*scene);
  ASSERT_EQ(topology.boundaryTriangles().size(), 4u);
  expectOutward(topology, Vec3(0.25, 0.25, 0.25), 1.0 / 6);
}

TEST_F(TopologyTest, GivenTrianglesAreKeptAndEdgesStillComeFromTetrahedra) {
  auto scene = load(sceneWith("MeshGmshLoader", "cube_v41.msh", "TetrahedronSetTopologyContainer",
                              {{"triangles", std::vector<Index>{0, 1, 4}}}));
  TopologyContainer& topology = topologyOf(*scene);
  EXPECT_EQ(topology.triangles(), (std::vector<Triangle>{{0, 1, 4}}));
  EXPECT_EQ(topology.edges().size(), 18u);
  EXPECT_EQ(topology.boundaryTriangles().size(), 12u);
}

TEST_F(TopologyTest, TriangleSetDerivesEdgesOfTheSurface) {
  auto scene = load(sceneWith("MeshOBJLoader", "cube_surface.obj", "TriangleSetTopologyContainer"));
  TopologyContainer& topology = topologyOf(*scene);
  EXPECT_EQ(topology.triangles().size(), 12u);
  EXPECT_EQ(topology.edges().size(), 18u);  // Euler: V - E + F = 2
  EXPECT_TRUE(topology.boundaryTriangles().empty());
  // SOFA's order and orientation: edge j of triangle t is (t[j+1], t[j+2]).
  const Triangle& t = topology.triangles()[0];
  EXPECT_EQ(topology.edges()[0], (Edge{t[1], t[2]}));
  EXPECT_EQ(topology.edges()[1], (Edge{t[2], t[0]}));
}

TEST_F(TopologyTest, QuadSetDerivesEdgesOfTheQuads) {
  auto scene = load(sceneWith("MeshOBJLoader", "cube_quads.obj", "QuadSetTopologyContainer"));
  TopologyContainer& topology = topologyOf(*scene);
  EXPECT_EQ(topology.quads().size(), 6u);
  EXPECT_EQ(topology.edges().size(), 12u);
  for (const Edge& e : topology.edges()) EXPECT_LT(e[0], e[1]);
}

TEST_F(TopologyTest, MeshTopologyWithSurfaceAndLinesAlias) {
  auto scene = load(
      "<Node name=\"root\">\n"
      "  <MeshTopology name=\"topology\" points=\"0 0 0 1 0 0 2 0 0\" lines=\"0 1 1 2\"/>\n"
      "  <MeshTopology name=\"surface\" triangles=\"0 1 2 0 2 3\" quads=\"2 4 5 3\"/>\n"
      "</Node>\n");
  TopologyContainer& topology = topologyOf(*scene);
  EXPECT_EQ(topology.edges(), (std::vector<Edge>{{0, 1}, {1, 2}}));
  EXPECT_EQ(topology.numPoints(), 3u);
  TopologyContainer& surface = topologyOf(*scene, "surface");
  EXPECT_EQ(surface.numPoints(), 6u) << "no positions: largest index + 1";
  EXPECT_EQ(
      unordered(surface.edges()),
      (std::set<std::set<Index>>{{0, 1}, {1, 2}, {0, 2}, {2, 3}, {0, 3}, {2, 4}, {4, 5}, {3, 5}}));
}

TEST_F(TopologyTest, EdgeSetCountsPoints) {
  auto scene = load(
      "<Node name=\"root\">\n"
      "  <EdgeSetTopologyContainer name=\"topology\" edges=\"0 1 1 2 2 3\"/>\n"
      "  <EdgeSetTopologyContainer name=\"more\" edges=\"0 1\" nbPoints=\"10\"/>\n"
      "</Node>\n");
  EXPECT_EQ(topologyOf(*scene).numPoints(), 4u);
  EXPECT_EQ(topologyOf(*scene, "more").numPoints(), 10u);
}

TEST_F(TopologyTest, InstancesShareDerivedData) {
  const SceneDescription description =
      sceneWith("MeshGmshLoader", "cube_v1.msh", "TetrahedronSetTopologyContainer")
          .description(kMeshDir + "/scene.xml");
  SceneOptions options;
  options.resources = std::make_shared<ResourceCache>();
  auto a = instantiateScene(description, testing::testFactory(), options);
  const std::size_t hits = options.resources->hits();
  auto b = instantiateScene(description, testing::testFactory(), options);
  EXPECT_GE(options.resources->hits(), hits + 2) << "the mesh and the derived data";
  EXPECT_EQ(&topologyOf(*a).boundaryTriangles(), &topologyOf(*b).boundaryTriangles());
  EXPECT_EQ(&topologyOf(*a).edges(), &topologyOf(*b).edges());
  EXPECT_EQ(&topologyOf(*a).triangles(), &topologyOf(*b).triangles());
}

TEST_F(TopologyTest, ReinitDerivesAgain) {
  auto scene = load(sceneWith("MeshGmshLoader", "cube_v22.msh", "MeshTopology"));
  scene->reinit();
  TopologyContainer& topology = topologyOf(*scene);
  EXPECT_EQ(topology.edges().size(), 18u);
  EXPECT_EQ(topology.triangles().size(), 16u);
  EXPECT_EQ(topology.boundaryTriangles().size(), 12u);
}

TEST_F(TopologyTest, IndexOutOfRangeIsAnError) {
  EXPECT_EQ(
      loadError("<Node name=\"root\">\n"
                "  <TetrahedronSetTopologyContainer name=\"t\" position=\"0 0 0 1 0 0 0 1 0\" "
                "tetrahedra=\"0 1 2 3\"/>\n"
                "</Node>\n",
                "scene.xml"),
      "scene.xml:2: error: TetrahedronSetTopologyContainer 't': attribute 'tetrahedra': "
      "tetrahedron 0 refers to point 3, but there are 3 points (the size of 'position')\n");
}

TEST_F(TopologyTest, RepeatedPointIsAnError) {
  EXPECT_EQ(loadError("<Node name=\"root\">\n"
                      "  <TriangleSetTopologyContainer name=\"t\" triangles=\"0 1 2 3 3 4\"/>\n"
                      "</Node>\n",
                      "scene.xml"),
            "scene.xml:2: error: TriangleSetTopologyContainer 't': attribute 'triangles': "
            "triangle 1 (3 3 4) repeats point 3\n");
}

TEST_F(TopologyTest, NbPointsMustMatchPositions) {
  EXPECT_EQ(loadError("<Node name=\"root\">\n"
                      "  <EdgeSetTopologyContainer name=\"t\" position=\"0 0 0 1 0 0\" "
                      "nbPoints=\"3\" edges=\"0 1\"/>\n"
                      "</Node>\n",
                      "scene.xml"),
            "scene.xml:2: error: EdgeSetTopologyContainer 't': attribute 'nbPoints': nbPoints is "
            "3, but 'position' has 2 points\n");
}

TEST_F(TopologyTest, FaceOfThreeTetrahedraIsAnError) {
  EXPECT_EQ(loadError("<Node name=\"root\">\n"
                      "  <MeshTopology name=\"t\" tetrahedra=\"0 1 2 3 0 1 2 4 2 1 0 5\"/>\n"
                      "</Node>\n",
                      "scene.xml"),
            "scene.xml:2: error: MeshTopology 't': attribute 'tetrahedra': the face (0 1 2) "
            "belongs to tetrahedra 0, 1 and 2; a face belongs to at most 2\n");
}

TEST_F(TopologyTest, HexahedraFromGmshAndVtkGiveTheirFacesAndEdges) {
  // Two unit cubes side by side: 11 distinct faces (one shared), 20 edges (4 shared); the 10
  // outer faces, seen from outside, enclose the volume 2.
  auto scene = load(sceneWith("MeshGmshLoader", "two_hexahedra_v22.msh", "MeshTopology"));
  TopologyContainer& mesh = topologyOf(*scene);
  const auto& p = mesh.positions();
  EXPECT_EQ(mesh.quads().size(), 11u);
  EXPECT_EQ(mesh.edges().size(), 20u);
  double volume = 0;
  int outer = 0;
  for (const Quad& q : mesh.quads()) {
    if (p[q[0]].x() == 1 && p[q[1]].x() == 1 && p[q[2]].x() == 1 && p[q[3]].x() == 1) continue;
    ++outer;
    volume += p[q[0]].dot(p[q[1]].cross(p[q[2]])) / 6;
    volume += p[q[0]].dot(p[q[2]].cross(p[q[3]])) / 6;
  }
  EXPECT_EQ(outer, 10);
  EXPECT_NEAR(volume, 2.0, 1e-12);
  // A VTK hexahedron and a voxel (VTK's other point order) are the same cube.
  auto hexahedron = load(sceneWith("MeshVTKLoader", "hexahedron.vtk", "MeshTopology"));
  auto voxel = load(sceneWith("MeshVTKLoader", "voxel.vtk", "MeshTopology"));
  auto corners = [](Scene& s) {
    auto& t = topologyOf(s);
    std::set<std::set<std::vector<double>>> out;
    for (const Quad& q : t.quads()) {
      std::set<std::vector<double>> face;
      for (Index v : q)
        face.insert({t.positions()[v].x(), t.positions()[v].y(), t.positions()[v].z()});
      out.insert(face);
    }
    return out;
  };
  EXPECT_EQ(topologyOf(*hexahedron).quads().size(), 6u);
  EXPECT_EQ(corners(*hexahedron), corners(*voxel));
}

TEST_F(TopologyTest, MeshTopologyReadsAFileItself) {
  // SOFA's MeshTopology `filename`: the same mesh as a loader's, and what is derived from it.
  auto direct = load(
      "<Node name=\"root\"><MeshTopology name=\"topology\" "
      "filename=\"cube_v22.msh\"/></Node>");
  auto through = load(sceneWith("MeshGmshLoader", "cube_v22.msh", "MeshTopology"));
  EXPECT_EQ(topologyOf(*direct).positions(), topologyOf(*through).positions());
  EXPECT_EQ(topologyOf(*direct).tetrahedra(), topologyOf(*through).tetrahedra());
  EXPECT_EQ(topologyOf(*direct).triangles(), topologyOf(*through).triangles());
  EXPECT_EQ(topologyOf(*direct).edges(), topologyOf(*through).edges());
  EXPECT_EQ(topologyOf(*direct).tetrahedra().size(), 5u);
  auto surface = load(
      "<Node name=\"root\"><MeshTopology name=\"topology\" "
      "filename=\"cube_quads.obj\"/></Node>");
  EXPECT_EQ(topologyOf(*surface).quads().size(), 6u);
  EXPECT_EQ(topologyOf(*surface).edges().size(), 12u);
}

TEST_F(TopologyTest, MeshTopologyFileErrors) {
  SceneGraphBuilder both;
  both.root()
      .add("MeshTopology", "t")
      .set("filename", kMeshDir + "/cube_v22.msh")
      .set("position", Vec3(0, 0, 0));
  EXPECT_NE(loadError(both, "scene.xml")
                .find("attribute 'filename': give either a mesh file or 'position' (and the other "
                      "arrays), not both"),
            std::string::npos);
  SceneGraphBuilder missing;
  missing.root().add("MeshTopology", "t").set("filename", kMeshDir + "/cube_v22.msh.bak");
  EXPECT_NE(loadError(missing, "scene.xml").find("cannot find the mesh file"), std::string::npos);
  EXPECT_EQ(loadError("<Node name=\"root\">\n  <MeshTopology name=\"t\" position=\"0 0 0  1 0 0  "
                      "1 1 0  0 1 0  0 0 1  1 0 1  1 1 1  0 1 1\" hexas=\"0 1 2 3 4 5 6 9\"/>\n"
                      "</Node>\n",
                      "scene.xml"),
            "scene.xml:2: error: MeshTopology 't': attribute 'hexahedra': hexahedron 0 refers to "
            "point 9, but there are 8 points (the size of 'position')\n");
}

TEST(TopologyAlgorithms, SignedVolumeIsPositiveForSofasOrientation) {
  EXPECT_DOUBLE_EQ(
      components::signedVolume(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)),
      1.0 / 6);
  // Each face of kTetrahedronFaces, seen from the opposite vertex, is clockwise: outward normal.
  const std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int i = 0; i < 4; ++i) {
    const auto& f = components::kTetrahedronFaces[i];
    EXPECT_LT(components::signedVolume(p[f[0]], p[f[1]], p[f[2]], p[i]), 0) << "face " << i;
  }
}

}  // namespace
}  // namespace haystack
