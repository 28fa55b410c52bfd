// VTKExporter as SOFA's: its defaults (edges only, no periodic export unless asked), its file
// names (XML "<filename><k>.vtu", legacy "<base>_<k>.vtk", overwrite), the cells asked for, the
// fields of pointsDataFields / cellsDataFields, exportAtEnd when the scene goes; what it writes
// reads back through MeshVTKLoader.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "components/io/vtk_exporter.h"
#include "components/loader/mesh_loader.h"
#include "framework/base_mechanical_state.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

const std::string kMeshDir = std::string(HAYSTACK_TEST_DATA_DIR) + "/meshes";

bool exists(const std::string& path) { return std::filesystem::exists(path); }

class VtkExporterTest : public testing::DiagnosticsTest {
 protected:
  /// The unit cube (5 tetrahedra) falling under gravity, with a VTKExporter writing to
  /// `filename` with `attributes`.
  std::unique_ptr<Scene> cube(const std::string& filename, const SceneAttributes& attributes = {}) {
    SceneGraphBuilder xml;
    SceneNodeBuilder& root = xml.root();
    root.set("dt", 0.01).set("gravity", Vec3(0, -9.81, 0));
    root.add("EulerImplicitSolver");
    root.add("CGLinearSolver")
        .set({{"iterations", 50}, {"tolerance", 1e-12}, {"threshold", 1e-30}});
    root.add("MeshGmshLoader", "loader").set("filename", kMeshDir + "/cube_v22.msh");
    root.add("MeshTopology", "topo").set("src", "@loader");
    root.add("MechanicalObject", "mecha").set("src", "@loader");
    root.add("UniformMass").set("totalMass", 1.0);
    root.add("VTKExporter", "exporter").set("filename", filename).set(attributes);
    return load(xml, "cube.scn");
  }
  components::MeshLoader& reread(std::unique_ptr<Scene>& holder, const std::string& path) {
    SceneGraphBuilder xml;
    xml.root().add("MeshVTKLoader", "loader").set("filename", path);
    holder = load(xml, "reread.scn");
    return *dynamic_cast<components::MeshLoader*>(holder->root().findComponent("loader"));
  }
};

TEST_F(VtkExporterTest, SofasDefaultsWriteXmlEdgesOnlyWhenAStepCountIsGiven) {
  const std::string dir = testing::scratchDir("vtk_exporter_defaults");
  auto silent = cube(dir + "/none");
  silent->step(4);
  EXPECT_FALSE(exists(dir + "/none0.vtu")) << "SOFA's default: no periodic export";

  auto scene = cube(dir + "/out", {{"exportEveryNumberOfSteps", 2}});
  scene->step(2);
  const auto positions = dynamic_cast<Vec3State*>(scene->root().findComponent("mecha"))->x();
  scene->step(2);
  EXPECT_TRUE(exists(dir + "/out0.vtu")) << "after step 2: the first file is number 0";
  EXPECT_TRUE(exists(dir + "/out1.vtu"));
  EXPECT_FALSE(exists(dir + "/out2.vtu"));
  std::unique_ptr<Scene> holder;
  auto& loader = reread(holder, dir + "/out0.vtu");
  EXPECT_EQ(loader.position().value(), positions) << "17 digits: exact";
  auto* topology = scene->root().findComponent("topo");
  ASSERT_NE(topology, nullptr);
  EXPECT_EQ(loader.edges().value().size(), 18u) << "the cube's 18 edges, nothing else";
  EXPECT_TRUE(loader.triangles()->empty());
  EXPECT_TRUE(loader.tetrahedra()->empty());
}

TEST_F(VtkExporterTest, FileNamesAsSofaWritesThem) {
  const std::string dir = testing::scratchDir("vtk_exporter_names");
  auto vtu = cube(dir + "/a.vtu", {{"exportAtBegin", true}, {"exportEveryNumberOfSteps", 1}});
  vtu->step(1);
  EXPECT_TRUE(exists(dir + "/a0.vtu"));
  EXPECT_TRUE(exists(dir + "/a1.vtu"));
  auto overwrite = cube(dir + "/b", {{"overwrite", true}, {"exportEveryNumberOfSteps", 1}});
  overwrite->step(3);
  EXPECT_TRUE(exists(dir + "/b.vtu"));
  EXPECT_FALSE(exists(dir + "/b0.vtu"));
  auto legacy =
      cube(dir + "/c.vtk",
           {{"XMLformat", false}, {"exportAtBegin", true}, {"exportEveryNumberOfSteps", 2}});
  legacy->step(2);
  EXPECT_TRUE(exists(dir + "/c_0.vtk"));
  EXPECT_TRUE(exists(dir + "/c_1.vtk"));
  auto bare = cube(dir + "/d", {{"XMLformat", false}, {"exportAtBegin", true}});
  bare->step(1);
  EXPECT_TRUE(exists(dir + "/d_0.vtk")) << "on purpose: .vtk, where SOFA writes .vtu";
}

TEST_F(VtkExporterTest, CellsAndDataFieldsAskedFor) {
  const std::string dir = testing::scratchDir("vtk_exporter_fields");
  for (const bool xml : {true, false}) {
    const std::string name = dir + (xml ? "/x" : "/l.vtk");
    auto scene = cube(name, {{"XMLformat", xml},
                             {"edges", false},
                             {"tetras", true},
                             {"exportAtBegin", true},
                             {"pointsDataFields", "mecha.velocity speed=@mecha.velocity"},
                             {"cellsDataFields", "topo.tetrahedra"}});
    scene->step(1);
    const std::string path = xml ? dir + "/x0.vtu" : dir + "/l_0.vtk";
    const std::string text = testing::readFile(path);
    ASSERT_FALSE(text.empty()) << path;
    EXPECT_NE(text.find("speed"), std::string::npos) << "a field under its own name";
    EXPECT_NE(text.find("tetrahedra"), std::string::npos) << "cell data";
    if (xml) {
      EXPECT_NE(text.find("<CellData>"), std::string::npos);
      EXPECT_NE(text.find("Name=\"tetrahedra\" NumberOfComponents=\"4\""), std::string::npos);
    } else {
      EXPECT_NE(text.find("CELL_DATA 5\nSCALARS tetrahedra double 4"), std::string::npos);
      EXPECT_NE(text.find("VECTORS speed double"), std::string::npos);
    }
    std::unique_ptr<Scene> holder;
    auto& loader = reread(holder, path);
    EXPECT_EQ(loader.tetrahedra()->size(), 5u);
    EXPECT_TRUE(loader.edges()->empty());
  }
}

TEST_F(VtkExporterTest, ExportAtEndWritesWhenTheSceneGoes) {
  const std::string dir = testing::scratchDir("vtk_exporter_end");
  {
    auto scene = cube(dir + "/end", {{"exportAtEnd", true}});
    scene->step(3);
    EXPECT_FALSE(exists(dir + "/end0.vtu"));
  }
  EXPECT_TRUE(exists(dir + "/end0.vtu"));
}

TEST_F(VtkExporterTest, MisnamedDataFieldsAreErrors) {
  EXPECT_NE(loadError("<Node name=\"root\"><MechanicalObject name=\"m\" position=\"0 0 0\"/>"
                      "<VTKExporter filename=\"x\" pointsDataFields=\"nothing.position\"/></Node>")
                .find("attribute 'pointsDataFields': no component \"nothing\""),
            std::string::npos);
  EXPECT_NE(loadError("<Node name=\"root\"><MechanicalObject name=\"m\" position=\"0 0 0\"/>"
                      "<VTKExporter filename=\"x\" pointsDataFields=\"m.speed\"/></Node>")
                .find("MechanicalObject 'm' has no field 'speed'"),
            std::string::npos);
  EXPECT_NE(loadError("<Node name=\"root\"><MechanicalObject name=\"m\" position=\"0 0 0\"/>"
                      "<VTKExporter filename=\"x\" cellsDataFields=\"m\"/></Node>")
                .find("expected \"object.field\" or \"name=object.field\""),
            std::string::npos);
}

}  // namespace
}  // namespace haystack
