// VTUExporter: what it writes reads back through MeshVTKLoader identically (ascii and base64
// binary), with velocities, and the .pvd collection lists the files with their times.

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "components/io/vtu_exporter.h"
#include "components/loader/mesh_loader.h"
#include "framework/base_mechanical_state.h"
#include "tests/mesh/mesh_checks.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

const std::string kMeshDir = std::string(HAYSTACK_TEST_DATA_DIR) + "/meshes";

class VtuExporterTest : public testing::DiagnosticsTest {
 protected:
  /// The unit cube of tests/data (5 tetrahedra), moved off its integer coordinates so that
  /// round-off would show, with a velocity, and a VTUExporter writing into the scratch folder.
  std::unique_ptr<Scene> cubeScene(const std::string& prefix, bool binary) {
    SceneGraphBuilder xml;
    SceneNodeBuilder& root = xml.root();
    root.add("MeshGmshLoader", "loader")
        .set({{"filename", "cube_v22.msh"},
              {"scale", 0.1234567890123},
              {"translation", Vec3(0.1, -0.2, 1e-7)}});
    root.add("TetrahedronSetTopologyContainer", "topology").set("src", "@loader");
    root.add("MechanicalObject", "dofs")
        .set("position", "@loader.position")
        .set("velocity", std::vector<Vec3>{Vec3(1, 2, 3), Vec3(4, 5, 6), Vec3(7, 8, 9),
                                           Vec3(-1, -2, -3), Vec3(0.1, 0.2, 0.3), Vec3(1e-9, 0, 0),
                                           Vec3(0, 0, 1), Vec3(3.14159, 2.71828, 1.41421)});  // m/s
    root.add("VTUExporter", "vtu").set({{"filename", prefix}, {"binary", binary}});
    return load(xml, kMeshDir + "/scene.scn");
  }

  void expectReadsBackIdentically(bool binary) {
    const std::string dir = testing::scratchDir(binary ? "vtu_binary" : "vtu_ascii");
    auto scene = cubeScene(dir + "/cube", binary);
    auto* exporter = dynamic_cast<components::VTUExporter*>(scene->root().findComponent("vtu"));
    ASSERT_NE(exporter, nullptr);
    const std::string path = exporter->write(0, 0.0);
    ASSERT_EQ(path, dir + "/cube_00000.vtu");
    const std::string text = testing::readFile(path);
    EXPECT_NE(text.find("Name=\"velocity\""), std::string::npos);
    EXPECT_NE(text.find(binary ? "format=\"binary\"" : "format=\"ascii\""), std::string::npos);

    auto reread = loadText(
        "<Node name=\"root\">\n"
        "  <MeshVTKLoader name=\"loader\" filename=\"cube_00000.vtu\"/>\n"
        "</Node>\n",
        dir + "/scene.scn");
    auto* loader = dynamic_cast<components::MeshLoader*>(reread->root().findComponent("loader"));
    ASSERT_NE(loader, nullptr);
    const auto& topology = testing::topologyOf(*scene);
    const std::vector<Vec3>& expected = topology.positions();
    const std::vector<Vec3>& actual = *loader->position();
    ASSERT_EQ(actual.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i)
      EXPECT_LE((actual[i] - expected[i]).norm(), 1e-12) << "point " << i;
    EXPECT_EQ(*loader->edges(), topology.edges());
    EXPECT_EQ(*loader->triangles(), topology.triangles());
    EXPECT_EQ(*loader->tetrahedra(), topology.tetrahedra());
    EXPECT_EQ(topology.tetrahedra().size(), 5u);
    EXPECT_EQ(topology.triangles().size(), 16u);
    EXPECT_EQ(topology.edges().size(), 18u);
  }
};

TEST_F(VtuExporterTest, AsciiReadsBackIdentically) { expectReadsBackIdentically(false); }

TEST_F(VtuExporterTest, BinaryReadsBackIdentically) { expectReadsBackIdentically(true); }

TEST_F(VtuExporterTest, VelocityIsWrittenWithAllDigits) {
  const std::string dir = testing::scratchDir("vtu_velocity");
  auto scene = cubeScene(dir + "/cube", false);
  auto* exporter = dynamic_cast<components::VTUExporter*>(scene->root().findComponent("vtu"));
  ASSERT_NE(exporter, nullptr);
  ASSERT_FALSE(exporter->write(0, 0.0).empty());
  // The ascii values parse back to the state's velocities exactly.
  const std::string text = testing::readFile(dir + "/cube_00000.vtu");
  const std::size_t begin = text.find('>', text.find("Name=\"velocity\"")) + 1;
  std::istringstream in(text.substr(begin, text.find("</DataArray>", begin) - begin));
  std::vector<double> written;
  for (double v; in >> v;) written.push_back(v);
  auto* dofs = dynamic_cast<BaseMechanicalState*>(scene->root().findComponent("dofs"));
  ASSERT_NE(dofs, nullptr);
  const auto v = dofs->deriv(DerivVec::kVelocity);
  ASSERT_EQ(written.size(), static_cast<std::size_t>(v.size()));
  for (std::size_t i = 0; i < written.size(); ++i) EXPECT_EQ(written[i], v[i]) << i;
  EXPECT_EQ(written[21], 3.14159);
}

TEST_F(VtuExporterTest, PvdListsEveryFileWithItsTime) {
  const std::string dir = testing::scratchDir("vtu_pvd");
  auto scene = cubeScene(dir + "/cube", true);
  auto* exporter = dynamic_cast<components::VTUExporter*>(scene->root().findComponent("vtu"));
  ASSERT_NE(exporter, nullptr);
  ASSERT_FALSE(exporter->write(0, 0.0).empty());
  ASSERT_FALSE(exporter->write(1, 0.01).empty());
  ASSERT_FALSE(exporter->write(2, 0.02).empty());
  const std::string pvd = testing::readFile(dir + "/cube.pvd");
  EXPECT_NE(pvd.find("<VTKFile type=\"Collection\""), std::string::npos);
  EXPECT_NE(pvd.find("<DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"cube_00000.vtu\"/>"),
            std::string::npos)
      << pvd;
  EXPECT_NE(pvd.find("timestep=\"0.01\" group=\"\" part=\"0\" file=\"cube_00001.vtu\""),
            std::string::npos)
      << pvd;
  EXPECT_NE(pvd.find("timestep=\"0.02\" group=\"\" part=\"0\" file=\"cube_00002.vtu\""),
            std::string::npos)
      << pvd;
  EXPECT_TRUE(std::filesystem::exists(dir + "/cube_00002.vtu"));
}

TEST_F(VtuExporterTest, StepsWriteASeriesEveryKSteps) {
  const std::string dir = testing::scratchDir("vtu_steps");
  SceneGraphBuilder xml;
  SceneNodeBuilder& root = xml.root();
  root.set("dt", 0.01).set("gravity", Vec3(0, -9.81, 0));
  root.add("DefaultAnimationLoop");
  root.add("EulerImplicitSolver");
  root.add("CGLinearSolver").set({{"iterations", 20}, {"tolerance", 1e-12}, {"threshold", 1e-20}});
  root.add("MechanicalObject", "dofs")
      .set("position", std::vector<Vec3>{Vec3(0, 0, 0), Vec3(1, 0, 0)});
  root.add("UniformMass").set("vertexMass", 0.1);
  root.add("VTUExporter", "vtu")
      .set({{"filename", dir + "/points"}, {"exportEveryNumberOfSteps", 2}});
  auto scene = load(xml);
  scene->step(4);
  for (const char* file : {"points_00000.vtu", "points_00001.vtu", "points_00002.vtu"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + file)) << file;
  EXPECT_FALSE(std::filesystem::exists(dir + "/points_00003.vtu"));
  const std::string pvd = testing::readFile(dir + "/points.pvd");
  EXPECT_NE(pvd.find("timestep=\"0.02\" group=\"\" part=\"0\" file=\"points_00001.vtu\""),
            std::string::npos)
      << pvd;
  EXPECT_NE(pvd.find("timestep=\"0.04\" group=\"\" part=\"0\" file=\"points_00002.vtu\""),
            std::string::npos)
      << pvd;
  // Points only: one vertex cell each, read back as no cells.
  const std::string text = testing::readFile(dir + "/points_00002.vtu");
  EXPECT_NE(text.find("NumberOfPoints=\"2\" NumberOfCells=\"2\""), std::string::npos) << text;
  // After a reset the series starts again.
  scene->reset();
  scene->step(2);
  const std::string again = testing::readFile(dir + "/points.pvd");
  EXPECT_NE(again.find("points_00001.vtu"), std::string::npos);
  EXPECT_EQ(again.find("points_00002.vtu"), std::string::npos) << again;
}

}  // namespace
}  // namespace haystack
