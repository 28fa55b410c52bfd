// `haystack scene build`: the round trip of issue 5 (a phantom patient's surfaces exported in
// millimetres as STL, OBJ, PLY and VTK, rebuilt: the same volumes within 2%, a scene that loads
// and inserts, with its planning problem and the needle guide's URDF next to it, that runs moved
// elsewhere), defects repaired and reported or rejected with the file named, an approach the
// guide cannot reach, and bad arguments.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "components/controller/needle_insertion_controller.h"
#include "framework/scene_loader.h"
#include "tests/mesh/mesh_checks.h"
#include "tests/mesh/surface_builders.h"
#include "tests/mesh/surface_fixtures.h"
#include "tests/scene/insertion_scene_checks.h"
#include "tests/test_support.h"
#include "tools/mesh/surface_file.h"
#include "tools/mesh/surface_mesh.h"

namespace haystack {
namespace {

namespace fs = std::filesystem;
namespace mesh = tools::mesh;
using nlohmann::json;
using testing::runCommand;

const std::string kDatasets = std::string(HAYSTACK_SCENES_DIR) + "/datasets";
const std::string kPatient = kDatasets + "/patient1/";

class SceneBuildTest : public testing::DiagnosticsTest {
 protected:
  static testing::CommandResult build(const std::string& args) {
    return runCommand(testing::haystackBinary() + " scene build " + args);
  }
  /// patient 1's `name`.msh rewritten as `file` in millimetres; returns its path.
  std::string exported(const std::string& msh, const std::string& file) const {
    const mesh::SurfaceMesh s = mesh::readSurfaceFile(msh, 1.0);
    mesh::writeSurfaceFile(dir_ + "/" + file, s, 1e-3);
    return dir_ + "/" + file;
  }
  /// The arguments of a build of patient 1's DS1 from its exported surfaces.
  std::string patientArguments() const {
    return "--skin " + exported(kPatient + "skin.msh", "skin.stl") + " --liver " +
           exported(kPatient + "liver_surface.msh", "liver.obj") + " --vessels " +
           exported(kPatient + "portal_vein.msh", "portal_vein.ply") + "," +
           exported(kPatient + "hepatic_veins.msh", "hepatic_veins.stl") + "," +
           exported(kPatient + "vena_cava.msh", "vena_cava.vtk") + " --bones " +
           exported(kPatient + "ribs.msh", "ribs.obj") + " --tumor " +
           exported(kDatasets + "/DS1/tumour.msh", "tumour.vtk") + " --units mm";
  }
  std::string dir_ = testing::scratchDir("scene_build");
};

double volumeOf(const json& meshes, const std::string& name) {
  return meshes[name]["volume_m3"].get<double>();
}

Vec3 jvec(const json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

TEST_F(SceneBuildTest, RoundTripOfAPhantomPatientKeepsTheVolumes) {
  const json patient = json::parse(testing::readFile(kPatient + "patient.json"));
  const double thickness_mm = patient["wall"]["thickness"].get<double>() * 1e3;
  const std::string out = dir_ + "/built";
  // The whole skin (a 30 x 20 cm patch) makes the wall, as the phantom's.
  const auto r = build(patientArguments() + " --wall-thickness " + std::to_string(thickness_mm) +
                       " --wall-radius 500 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json built = json::parse(testing::readFile(out + "/build.json"));
  const json& original = patient["meshes"];
  for (const std::string name : {"liver", "abdominal_wall"}) {
    SCOPED_TRACE(name);
    EXPECT_NEAR(volumeOf(built["meshes"], name), volumeOf(original, name),
                0.02 * volumeOf(original, name));
  }
  const json ds1 = json::parse(testing::readFile(kDatasets + "/DS1/dataset.json"));
  const double tumour = ds1["tumour"]["volume"];
  EXPECT_NEAR(built["tumour"]["volume"].get<double>(), tumour, 0.02 * tumour);
  EXPECT_NEAR(built["meshes"]["liver"]["tetrahedra"].get<double>(), 15000, 0.2 * 15000);
  EXPECT_NEAR(built["meshes"]["abdominal_wall"]["tetrahedra"].get<double>(), 25000, 0.2 * 25000);
  EXPECT_GE(built["meshes"]["liver"]["min_radius_ratio"].get<double>(), 0.1);
  EXPECT_GE(built["meshes"]["abdominal_wall"]["min_radius_ratio"].get<double>(), 0.1);
  // The phantom's default entry is above the tumour along the skin's normal: the skin point
  // nearest the tumour's centre is the same point.
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(built["needle"]["entry"][k].get<double>(), ds1["needle"]["entry"][k].get<double>(),
                0.003);
  EXPECT_GT(built["fixed_regions"].size(), 0u);

  // The scene loads with what the planner needs, the needle on the approach, and goes in.
  auto scene = loadScene(out + "/scene.scn", testing::testFactory());
  testing::expectPlanningProblem(
      *scene, {"/Ribs/surface"},
      {"/Liver/PortalVein/surface", "/Liver/HepaticVeins/surface", "/Liver/VenaCava/surface"}, {});
  testing::expectNeedleOnApproach(*scene, jvec(built["needle"]["entry"]),
                                  jvec(built["needle"]["direction"]));
  // The skin is the patch the wall was made from (skin.msh).
  auto skin = load(testing::surfaceScene("skin.msh"), out + "/scene.scn");
  EXPECT_EQ(scene->root().get<planning::PlanningProblem>()->geometry().skin.triangles,
            testing::topologyOf(*skin).triangles());
  auto& controller = *scene->root().get<components::NeedleInsertionController>(Search::kDown);
  for (int step = 0; step < 3; ++step) scene->step();
  EXPECT_NEAR(controller.depth(), 3 * 0.01 * 0.04, 1e-9);
  EXPECT_EQ(controller.status(), components::InsertionStatus::kInserting);

  // The guide is next to the scene, the shipped URDF byte for byte; the scene names nothing
  // outside its folder, so moved elsewhere it runs from any working directory.
  EXPECT_EQ(testing::readFile(out + "/needle_guide.urdf"), testing::needleGuideSource());
  const std::string text = testing::readFile(out + "/scene.scn");
  EXPECT_NE(text.find("filename=\"needle_guide.urdf\""), std::string::npos);
  EXPECT_EQ(text.find(HAYSTACK_SCENES_DIR), std::string::npos);
  EXPECT_EQ(text.find("filename=\"/"), std::string::npos);
  EXPECT_EQ(text.find("filename=\".."), std::string::npos);
  const std::string moved = testing::scratchDir("scene_build_moved") + "/patient";
  const std::string cwd = testing::scratchDir("scene_build_cwd");
  fs::copy(out, moved, fs::copy_options::recursive);
  const auto run = runCommand("cd " + cwd + " && " + testing::haystackBinary() + " run " + moved +
                              "/scene.scn --steps 2 -q");
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

/// A CT-like skin around patient 1: an elliptic cylinder along y (the body's long axis), 40 x 30
/// cm, cut at y = ±15 cm (open there), `around` x `along` quads: tens of thousands of triangles;
/// the band of surface_builders.h stretched onto it, normals inward (as a segmentation may give).
mesh::SurfaceMesh ctSkin(int around, int along) {
  mesh::SurfaceMesh s = testing::reversed(testing::openBand(around, along, 1.0, 0.30));
  for (Vec3& p : s.points) p = {0.20 * p[1], -0.15 + p[2], 0.15 * p[0] - 0.15};
  return s;
}

TEST_F(SceneBuildTest, CopesWithACtLikeSkinOpenAtTheCutPlanesWithHolesAndDuplicates) {
  mesh::SurfaceMesh skin = ctSkin(256, 120);  // 61,440 triangles
  ASSERT_GT(skin.triangles.size(), 60000u);
  // Two small holes (segmentation drop-outs) on the back, far from the liver.
  const std::size_t back = std::size_t(60 * 256 + 128) * 2;
  skin.triangles.erase(skin.triangles.begin() + back, skin.triangles.begin() + back + 4);
  skin.triangles.erase(skin.triangles.begin() + back + 2000, skin.triangles.begin() + back + 2002);
  const std::string skin_file = dir_ + "/ct_skin.stl";  // STL: every triangle's own vertices
  mesh::writeSurfaceFile(skin_file, skin, 1e-3);
  // Another organ: a 2 cm ball behind the liver's left end, away from the needle.
  mesh::SurfaceMesh stomach = mesh::icosphere(2);
  for (Vec3& p : stomach.points) p = {0.12 + 0.02 * p[0], 0.02 * p[1], -0.12 + 0.02 * p[2]};
  const std::string stomach_file = dir_ + "/stomach.obj";
  mesh::writeSurfaceFile(stomach_file, stomach, 1e-3);
  const auto r = build(
      "--skin " + skin_file + " --liver " + exported(kPatient + "liver_surface.msh", "liver.obj") +
      " --vessels " + exported(kPatient + "portal_vein.msh", "portal_vein.ply") + "," +
      exported(kPatient + "vena_cava.msh", "vena_cava.vtk") + " --organs " + stomach_file +
      " --tumor " + exported(kDatasets + "/DS1/tumour.msh", "tumour.vtk") +
      " --wall-elements 6000 --liver-elements 4000 --units mm --out " + dir_ + "/ct");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("filled 2 holes"), std::string::npos) << r.output;
  const json built = json::parse(testing::readFile(dir_ + "/ct/build.json"));
  EXPECT_EQ(built["inputs"][0]["role"], "skin");
  EXPECT_FALSE(built["inputs"][0]["repairs"].empty());
  EXPECT_NEAR(built["meshes"]["abdominal_wall"]["tetrahedra"].get<double>(), 6000, 0.2 * 6000);
  // The wall is the skin within 15 cm of the entry, 25 mm thick: about that disc's volume.
  const double wall = volumeOf(built["meshes"], "abdominal_wall");
  EXPECT_LT(wall, 1.2 * 3.1416 * 0.15 * 0.15 * 0.025);
  EXPECT_GT(wall, 0.5 * 3.1416 * 0.15 * 0.15 * 0.025);
  auto scene = loadScene(dir_ + "/ct/scene.scn", testing::testFactory());
  // No bones; the organ is the planner's organ and the controller's obstacle.
  testing::expectPlanningProblem(
      *scene, {}, {"/Liver/PortalVein/surface", "/Liver/VenaCava/surface"}, {"/Stomach/surface"});
  testing::expectNeedleOnApproach(*scene, jvec(built["needle"]["entry"]),
                                  jvec(built["needle"]["direction"]));
  for (int step = 0; step < 2; ++step) scene->step();
}

TEST_F(SceneBuildTest, AnApproachTheNeedleGuideCannotReachIsRejectedBeforeMeshing) {
  // Patient 1 moved 30 cm along x: the entry point is beyond the guide's entry_x (±0.25 m).
  auto shifted = [&](const std::string& msh, const std::string& file) {
    mesh::SurfaceMesh s = mesh::readSurfaceFile(msh, 1.0);
    for (Vec3& p : s.points) p[0] += 0.3;
    mesh::writeSurfaceFile(dir_ + "/" + file, s, 1e-3);
    return dir_ + "/" + file;
  };
  const json ds1 = json::parse(testing::readFile(kDatasets + "/DS1/dataset.json"));
  const Vec3 centre = jvec(ds1["tumour"]["centre"]) * 1e3 + Vec3(300, 0, 0);
  const auto r = build("--skin " + shifted(kPatient + "skin.msh", "skin.stl") + " --liver " +
                       shifted(kPatient + "liver_surface.msh", "liver.obj") + " --tumor-center " +
                       std::to_string(centre.x()) + "," + std::to_string(centre.y()) + "," +
                       std::to_string(centre.z()) + " --tumor-radii 4,4,4 --out " + dir_ + "/far");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("the needle guide cannot reach the default approach"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("joint 'entry_x' = 0.25"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("needle_guide.urdf:"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("meshing"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ + "/far/scene.scn"));
}

TEST_F(SceneBuildTest, ATumourOutsideTheLiverIsRejected) {
  const auto r =
      build("--skin " + exported(kPatient + "skin.msh", "skin.stl") + " --liver " +
            exported(kPatient + "liver_surface.msh", "liver.obj") +
            " --tumor-center 0,0,100 --tumor-radii 10,10,10 --units mm --out " + dir_ + "/outside");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("--tumor-center/--tumor-radii: the tumour is not inside the liver"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir_ + "/outside/scene.scn"));
}

TEST_F(SceneBuildTest, ALiverInTheWrongUnitIsRejected) {
  // Metres read as millimetres: a liver 0.3 mm across.
  const std::string liver = dir_ + "/liver_in_m.obj";
  mesh::writeSurfaceFile(liver, mesh::readSurfaceFile(kPatient + "liver_surface.msh", 1.0), 1.0);
  const auto r = build("--skin " + exported(kPatient + "skin.msh", "skin.stl") + " --liver " +
                       liver + " --tumor-center 0,0,0 --tumor-radii 1,1,1 --out " + dir_ + "/unit");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(liver + ": the liver is 0."), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("are the files in another unit?"), std::string::npos) << r.output;
}

TEST_F(SceneBuildTest, ALiverWithALargeHoleIsRejectedWithItsFileNamed) {
  mesh::SurfaceMesh s = mesh::readSurfaceFile(kPatient + "liver_surface.msh", 1.0);
  // A hole 6 cm across: the triangles within 3 cm of the first one's first vertex taken away.
  const Vec3 c = s.points[s.triangles[0][0]];
  std::vector<mesh::Tri> kept;
  for (const mesh::Tri& t : s.triangles)
    if (std::hypot(s.points[t[0]][0] - c[0], s.points[t[0]][1] - c[1], s.points[t[0]][2] - c[2]) >
        0.03)
      kept.push_back(t);
  ASSERT_LT(kept.size(), s.triangles.size());
  s.triangles = kept;
  const std::string liver = dir_ + "/holed_liver.stl";
  mesh::writeSurfaceFile(liver, s, 1e-3);
  const auto r =
      build("--skin " + exported(kPatient + "skin.msh", "skin.stl") + " --liver " + liver +
            " --tumor-center 0,0,-60 --tumor-radii 5,5,5 --out " + dir_ + "/hole");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(liver + " (liver): "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("is too large to fill"), std::string::npos) << r.output;
}

// A CT skin as segmentations give it, with the three defects that stopped a real patient's
// build: an edge of four triangles (a speck touching the skin along an edge, far from the
// needle), a bump near the entry more tightly curved than the wall is thick, and the CT's field
// of view cropping the skin 8 cm from the entry, inside the wall's 15 cm.
TEST_F(SceneBuildTest, ASkinWithANonManifoldEdgeATightBumpAndACropBuilds) {
  mesh::SurfaceMesh skin = ctSkin(256, 120);
  const json ds1 = json::parse(testing::readFile(kDatasets + "/DS1/dataset.json"));
  const Vec3 entry = jvec(ds1["needle"]["entry"]);
  auto at = [&](std::size_t v) {
    return Vec3(skin.points[v][0], skin.points[v][1], skin.points[v][2]);
  };
  // Outward: away from the cylinder's axis (y at x = 0, z = -0.15), scaled as the ellipse.
  auto outward = [&](const Vec3& p) {
    return Vec3(p.x() / 0.04, 0, (p.z() + 0.15) / 0.0225).normalized();
  };
  // The bump: 1 cm high, 1 cm wide (radius 5 mm at its top), 4 cm from the entry along x.
  std::size_t top = 0;
  const Vec3 wanted = entry + Vec3(0.04, 0, 0);
  for (std::size_t v = 0; v < skin.points.size(); ++v)
    if ((at(v) - wanted).norm() < (at(top) - wanted).norm()) top = v;
  const Vec3 bump = at(top);
  for (Vec3& p : skin.points) {
    const Vec3 q(p[0], p[1], p[2]);
    const Vec3 moved = q + 0.01 * std::exp(-(q - bump).squaredNorm() / 1e-4) * outward(q);
    p = {moved.x(), moved.y(), moved.z()};
  }
  // The crop: the skin beyond y = entry + 8 cm was outside the CT.
  std::vector<mesh::Tri> kept;
  for (const mesh::Tri& t : skin.triangles)
    if (std::min({skin.points[t[0]][1], skin.points[t[1]][1], skin.points[t[2]][1]}) <
        entry.y() + 0.08)
      kept.push_back(t);
  skin.triangles = kept;
  // The speck: a tetrahedron standing 5 mm off the back on one of its edges.
  std::size_t back = 0;
  for (std::size_t f = 0; f < skin.triangles.size(); ++f)
    if (at(skin.triangles[f][0]).z() < at(skin.triangles[back][0]).z()) back = f;
  const std::size_t a = skin.triangles[back][0], b = skin.triangles[back][1];
  const Vec3 mid = 0.5 * (at(a) + at(b)), up = outward(mid);
  const Vec3 across = up.cross(at(b) - at(a)).normalized();
  for (const Vec3& p :
       {Vec3(mid + 0.005 * up + 0.003 * across), Vec3(mid + 0.005 * up - 0.003 * across)})
    skin.points.push_back({p.x(), p.y(), p.z()});
  const std::size_t c = skin.points.size() - 2, d = skin.points.size() - 1;
  std::vector<mesh::Tri> speck = {{a, c, b}, {a, b, d}, {a, d, c}, {b, c, d}};
  if ((at(b) - at(a)).cross(at(c) - at(a)).dot(at(d) - at(a)) < 0)
    for (mesh::Tri& t : speck) std::swap(t[1], t[2]);
  skin.triangles.insert(skin.triangles.end(), speck.begin(), speck.end());
  const std::string skin_file = dir_ + "/defects_skin.obj";
  mesh::writeSurfaceFile(skin_file, skin, 1e-3);

  const auto r = build(
      "--skin " + skin_file + " --liver " + exported(kPatient + "liver_surface.msh", "liver.obj") +
      " --vessels " + exported(kPatient + "portal_vein.msh", "portal_vein.ply") + " --tumor " +
      exported(kDatasets + "/DS1/tumour.msh", "tumour.vtk") +
      " --wall-elements 5000 --liver-elements 3000 --units mm --out " + dir_ + "/defects");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("split 1 non-manifold edge (4 triangles on them) into sheets"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("dropped 1 disconnected fragment of 4 triangles"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("the wall thins under "), std::string::npos) << r.output;
  const json built = json::parse(testing::readFile(dir_ + "/defects/build.json"));
  EXPECT_GT(built["wall"]["thinned_vertices"].get<double>(), 0);
  EXPECT_LT(built["wall"]["min_thickness"].get<double>(), 0.025);
  EXPECT_GE(built["wall"]["min_thickness"].get<double>(), 0.005);
  EXPECT_GE(built["meshes"]["abdominal_wall"]["min_radius_ratio"].get<double>(), 0.05);
  // The wall ends at the crop: no node beyond its last row of triangles (2.5 mm tall).
  auto wall = load(testing::volumeScene("abdominal_wall.msh"), dir_ + "/defects/scene.scn");
  for (const Vec3& p : testing::topologyOf(*wall).positions())
    ASSERT_LT(p.y(), entry.y() + 0.08 + 0.0026);
  auto scene = loadScene(dir_ + "/defects/scene.scn", testing::testFactory());
  for (int step = 0; step < 2; ++step) scene->step();
}

TEST_F(SceneBuildTest, BadArgumentsAreUsageErrors) {
  const std::string skin = exported(kPatient + "skin.msh", "skin.stl");
  const std::string liver = exported(kPatient + "liver_surface.msh", "liver.obj");
  const std::string base = "--skin " + skin + " --liver " + liver + " --out " + dir_ + "/bad ";
  struct Case {
    std::string args, message;
  };
  for (const Case& c : {Case{"--tumor-center 0,0,0 --tumor-radii 1,1,1 --units inch",
                             "--units must be mm, cm or m"},
                        Case{"", "give either --tumor FILE or --tumor-center"},
                        Case{"--tumor-center 0,0 --tumor-radii 1,1,1", "three numbers X,Y,Z"},
                        Case{"--tumor-center 0,0,0 --tumor-radii 1,0,1", "must be > 0"},
                        Case{"--tumor-center 0,0,0 --tumor-radii 1,1,1 --wall-thickness -3",
                             "--wall-thickness must be > 0"}}) {
    SCOPED_TRACE(c.args);
    const auto r = build(base + c.args);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
  }
  const auto missing = build("--skin " + dir_ + "/none.stl --liver " + liver +
                             " --tumor-center 0,0,0 --tumor-radii 1,1,1 --out " + dir_ + "/bad");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("none.stl"), std::string::npos) << missing.output;
}

}  // namespace
}  // namespace haystack
