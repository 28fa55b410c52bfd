#include "tools/fuzz/fuzz_targets.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include <assimp/postprocess.h>

#include "components/controller/needle_guide_model.h"
#include "components/loader/assimp_reader.h"
#include "components/loader/mesh_file.h"
#include "components/loader/mesh_gmsh_loader.h"
#include "components/loader/mesh_text_cursor.h"
#include "components/loader/mesh_vtk_loader.h"
#include "components/loader/obj_reader.h"
#include "components/loader/vtk_legacy_reader.h"
#include "components/loader/vtk_xml_reader.h"
#include "components/register_components.h"
#include "framework/error.h"
#include "framework/factory.h"
#include "framework/resource_cache.h"
#include "framework/scene.h"
#include "framework/scene_graph_builder.h"
#include "framework/scene_loader.h"
#include "haystack_msgs/needle_state_t.hpp"
#include "haystack_msgs/plan_progress_t.hpp"
#include "haystack_msgs/plan_result_t.hpp"
#include "haystack_msgs/surface_init_t.hpp"
#include "haystack_msgs/surface_update_t.hpp"
#include "plugins/lcm/channel_monitor.h"
#include "plugins/lcm/message_check.h"
#include "plugins/lcm/vtk_series_export.h"

namespace haystack::fuzz {

namespace {

namespace fs = std::filesystem;
using components::MeshData;

// ---------------------------------------------------------------------------------------------
// Folders and files

/// A unit cube of 1 cm: 8 nodes, 5 tetrahedra and its 12 boundary triangles (MSH 2.2). The
/// scene target's stand-in for every mesh the repository's scenes name (liver.msh, skin.msh, ...):
/// a scene then initialises in microseconds instead of reading 25,000 tetrahedra.
constexpr std::string_view kCubeMsh =
    "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
    "$Nodes\n8\n"
    "1 0 0 0\n2 0.01 0 0\n3 0.01 0.01 0\n4 0 0.01 0\n"
    "5 0 0 0.01\n6 0.01 0 0.01\n7 0.01 0.01 0.01\n8 0 0.01 0.01\n"
    "$EndNodes\n"
    "$Elements\n17\n"
    "1 2 2 1 1 1 4 2\n2 2 2 1 1 1 2 5\n3 2 2 1 1 1 5 4\n"
    "4 2 2 1 1 3 2 4\n5 2 2 1 1 3 7 2\n6 2 2 1 1 3 4 7\n"
    "7 2 2 1 1 6 5 2\n8 2 2 1 1 6 2 7\n9 2 2 1 1 6 7 5\n"
    "10 2 2 1 1 8 7 4\n11 2 2 1 1 8 4 5\n12 2 2 1 1 8 5 7\n"
    "13 4 2 2 1 1 2 4 5\n14 4 2 2 1 3 2 7 4\n15 4 2 2 1 6 2 5 7\n"
    "16 4 2 2 1 8 4 7 5\n17 4 2 2 1 2 4 5 7\n"
    "$EndElements\n";

/// The names under which kCubeMsh is offered to scenes.
constexpr const char* kCubeNames[] = {"liver.msh",
                                      "abdominal_wall.msh",
                                      "skin.msh",
                                      "ribs.msh",
                                      "tumour.msh",
                                      "tumor.msh",
                                      "vena_cava.msh",
                                      "portal_vein.msh",
                                      "hepatic_veins.msh",
                                      "liver_surface.msh",
                                      "abdominal_wall_surface.msh",
                                      "cube.msh",
                                      "mesh.msh"};

struct Folders {
  fs::path root;      // $TMPDIR/haystack-fuzz-<pid>
  fs::path fixtures;  // the scene target's scene folder: small meshes, URDF files
  fs::path scratch;   // exporters' output, emptied after each input
};

void writeFile(const fs::path& path, const void* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) throw std::runtime_error("fuzz: cannot write " + path.string());
}

void copyFixtures([[maybe_unused]] const fs::path& to) {
#ifdef HAYSTACK_SOURCE_DIR
  const fs::path source(HAYSTACK_SOURCE_DIR);
  std::error_code ec;
  for (const char* folder : {"tests/data/meshes", "tests/data/malformed/meshes",
                             "tests/data/malformed/urdf", "scenes/needle"}) {
    for (const auto& entry : fs::directory_iterator(source / folder, ec)) {
      if (!entry.is_regular_file(ec)) continue;
      fs::copy_file(entry.path(), to / entry.path().filename(),
                    fs::copy_options::overwrite_existing, ec);
    }
  }
#endif
}

const Folders& folders() {
  static const Folders f = [] {
    Folders made;
    std::error_code ec;
    fs::path tmp = fs::temp_directory_path(ec);
    if (ec) tmp = "/tmp";
    made.root = tmp / ("haystack-fuzz-" + std::to_string(::getpid()));
    made.fixtures = made.root / "fixtures";
    made.scratch = made.root / "scratch";
    fs::create_directories(made.fixtures);
    fs::create_directories(made.scratch);
    copyFixtures(made.fixtures);
    for (const char* name : kCubeNames)
      writeFile(made.fixtures / name, kCubeMsh.data(), kCubeMsh.size());
    return made;
  }();
  static const bool cleanup_registered = [] {
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(folders().root, ec);
    });
    return true;
  }();
  (void)cleanup_registered;
  return f;
}

/// The input as the file `name` (e.g. "input.msh") of this process's folder.
std::string writeInput(const char* name, const std::uint8_t* data, std::size_t size) {
  const fs::path path = folders().root / name;
  writeFile(path, data, size);
  return path.string();
}

/// Empties the scratch folder (what exporters wrote for the last input).
void clearScratch() {
  const fs::path& scratch = folders().scratch;
  std::error_code ec;
  if (fs::is_empty(scratch, ec)) return;
  for (const auto& entry : fs::directory_iterator(scratch, ec)) fs::remove_all(entry.path(), ec);
}

// ---------------------------------------------------------------------------------------------
// Scenes

const Factory& factory() {
  static const Factory* made = [] {
    auto* f = new Factory();
    components::registerAllComponents(*f);
    return f;
  }();
  return *made;
}

bool isExporter(const std::string& tag) {
  return tag == "WriteState" || tag == "VTKExporter" || tag == "VTUExporter";
}

/// Keeps a fuzzed scene's files where they can do no harm: every `filename` becomes its last
/// path component in the fixtures folder (read) or, for the exporters, in the scratch folder
/// (written); a link (`@...`) is kept for readers and replaced for exporters.
void confineFiles(SceneElement& element, const Folders& f) {
  for (auto& attribute : element.attributes) {
    if (attribute.name != "filename" || attribute.value.empty()) continue;
    const bool exporter = isExporter(element.tag);
    if (attribute.value.front() == '@' && !exporter) continue;
    std::string base = attribute.value.substr(attribute.value.find_last_of("/\\") + 1);
    if (base.empty() || base == "." || base == ".." || base.front() == '@') base = "_";
    attribute.value = ((exporter ? f.scratch : f.fixtures) / base).string();
  }
  for (auto& child : element.children) confineFiles(child, f);
}

/// Steps an initialised scene: 2 steps, back to its initial state, 1 step.
void stepScene(Scene& scene) {
  try {
    scene.step(2);
    scene.reset();
    scene.step(1);
  } catch (const std::runtime_error&) {
    // SimulationError: refused, as it should be
  }
}

/// Instantiates, initialises and steps `description`; false when it is refused.
bool runDescription(const SceneDescription& description) {
  try {
    SceneOptions options;
    options.resources = std::make_shared<ResourceCache>();
    std::unique_ptr<Scene> scene = instantiateScene(description, factory(), options);
    stepScene(*scene);
  } catch (const std::runtime_error&) {
    clearScratch();
    return false;
  }
  clearScratch();
  return true;
}

/// A scene written here (the mesh and URDF targets' second stage).
void runScene(const SceneGraphBuilder& scene) {
  runDescription(scene.description((folders().fixtures / "fuzz.scn").string()));
}

/// Meshes larger than this are not loaded into a scene (its time would be the FEM's).
constexpr std::size_t kMaxSceneMeshElements = 20000;

bool smallEnough(const MeshData& mesh) {
  const std::size_t elements = mesh.edges.size() + mesh.triangles.size() + mesh.quads.size() +
                               mesh.tetrahedra.size() + mesh.hexahedra.size();
  return mesh.positions.size() <= kMaxSceneMeshElements && elements <= kMaxSceneMeshElements;
}

/// A body made of the mesh at `path`, read by `loader` with its post-processing on, with a mass
/// and, for a volume, corotational tetrahedral FEM, else springs along its edges; stepped.
void runMeshScene(const std::string& loader, const std::string& path, const MeshData& mesh,
                  const SceneAttributes& loader_attributes = {}) {
  if (!smallEnough(mesh)) return;
  SceneGraphBuilder scene;
  scene.root().set("dt", 0.01).set("gravity", Vec3(0, -9.81, 0));
  SceneNodeBuilder& body = scene.root().child("body");
  body.add("EulerImplicitSolver").set({{"rayleighMass", 0.1}, {"rayleighStiffness", 0.1}});
  body.add("CGLinearSolver").set({{"iterations", 25}, {"tolerance", 1e-9}, {"threshold", 1e-12}});
  body.add(loader, "loader")
      .set({{"filename", path}, {"createSubelements", true}, {"onlyAttachedPoints", true}})
      .set(loader_attributes);
  body.add("MeshTopology", "topology").set("src", "@loader");
  body.add("MechanicalObject", "dofs");
  body.add("UniformMass").set("totalMass", 1.0);
  body.add("FixedConstraint").set("indices", 0);
  if (!mesh.tetrahedra.empty())
    body.add("TetrahedronFEMForceField")
        .set({{"youngModulus", 1000.0}, {"poissonRatio", 0.3}, {"method", "large"}});
  else
    body.add("MeshSpringForceField").set({{"stiffness", 10.0}, {"damping", 0.1}});
  runScene(scene);
}

/// readMeshShared: the reader, then the checks every reader's mesh gets (vertices, indices).
bool readChecked(const std::string& path, const components::MeshReader& reader, MeshData& out) {
  std::string error;
  auto mesh = components::readMeshShared(nullptr, path, "", reader, error);
  if (!mesh) return false;
  out = *mesh;
  return true;
}

/// readVtkLegacy/readVtkXml on the text, then through the file reader and a scene.
int fuzzVtk(void (*read)(std::string_view, const std::string&, MeshData&), const char* name,
            const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  MeshData direct;
  try {
    read(text, name, direct);
  } catch (const components::MeshFileError&) {
    return 0;
  }
  const std::string path = writeInput(name, data, size);
  MeshData mesh;
  if (readChecked(path, components::readVtkFile, mesh)) runMeshScene("MeshVTKLoader", path, mesh);
  return 0;
}

// ---------------------------------------------------------------------------------------------
// LCM

/// Decodes a message of type `Message`; aborts when the layout check passed and lcm-gen's
/// decoder still refused it (the check and the generated code disagree about the type).
template <class Message>
void decodeChecked(lcmio::MessageType type, const std::uint8_t* data, std::size_t size) {
  std::string problem;
  const bool checked = lcmio::checkMessage(type, data, size).empty();
  auto message = lcmio::decodeMessage<Message>(type, data, size, problem);
  if (checked && !message)
    abortWithMessage(__FILE__, __LINE__, "decodeMessage",
                     std::string(lcmio::messageTypeName(type)) +
                         ": checkMessage accepted it, lcm-gen's decoder refused it");
}

template <class Message>
std::vector<std::uint8_t> encoded(const Message& m) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

haystack_msgs::plan_candidate_t seedCandidate(int points) {
  haystack_msgs::plan_candidate_t m{};
  m.index = 3;
  m.phase = "tracking";
  m.iteration = 2;
  for (int i = 0; i < 3; ++i) {
    m.entry[i] = 0.01 * i;
    m.direction[i] = i == 2 ? -1.0 : 0.0;
    m.tip[i] = 0.02 * i;
    m.target_centre_after[i] = 0.03 * i;
  }
  m.depth = 0.08;
  m.azimuth = 0.5;
  m.tilt = 0.2;
  m.f = 0.3;
  m.outcome = "reached target";
  m.reason = "";
  m.distance_to_centre = 0.002;
  m.steps = 120;
  m.simulation_seconds = 2.5;
  m.num_needle_points = points;
  for (int i = 0; i < points; ++i) m.needle.push_back({0.0, 0.0, -0.01 * i});
  return m;
}

}  // namespace

// -----------------------------------------------------------------------------------------------
// The targets

int fuzzSceneLoader(const std::uint8_t* data, std::size_t size) {
  const Folders& f = folders();
  SceneDescription description;
  try {
    description = parseSceneText(std::string(reinterpret_cast<const char*>(data), size),
                                 (f.fixtures / "fuzz.scn").string());
  } catch (const std::runtime_error&) {
    return 0;  // InputError: not a scene
  }
  confineFiles(description.root, f);
  runDescription(description);
  return 0;
}

int fuzzGmsh(const std::uint8_t* data, std::size_t size) {
  const std::string path = writeInput("input.msh", data, size);
  MeshData mesh;
  if (readChecked(path, components::readGmshFile, mesh)) runMeshScene("MeshGmshLoader", path, mesh);
  return 0;
}

int fuzzVtkLegacy(const std::uint8_t* data, std::size_t size) {
  return fuzzVtk(components::readVtkLegacy, "input.vtk", data, size);
}

int fuzzVtkXml(const std::uint8_t* data, std::size_t size) {
  return fuzzVtk(components::readVtkXml, "input.vtu", data, size);
}

int fuzzObj(const std::uint8_t* data, std::size_t size) {
  const std::string path = writeInput("input.obj", data, size);
  MeshData seams;
  readChecked(
      path,
      [](const std::string& p, MeshData& out, std::string& error) {
        return components::readObjFile(p, {/*handle_seams=*/true, /*triangulate=*/true}, out,
                                       error);
      },
      seams);
  MeshData mesh;
  std::string supported;
  if (readChecked(path, components::meshReaderFor(path, supported), mesh)) {
    runMeshScene("MeshOBJLoader", path, mesh);
    runMeshScene("MeshOBJLoader", path, mesh, {{"handleSeams", true}, {"triangulate", true}});
  }
  return 0;
}

/// The file through assimp with the post-processing the surface readers ask for.
bool readThroughAssimp(const std::string& path, components::DegenerateFaces degenerate,
                       MeshData& mesh) {
  return readChecked(
      path,
      [degenerate](const std::string& p, MeshData& out, std::string& error) {
        return components::readWithAssimp(
            p, aiProcess_DropNormals | aiProcess_JoinIdenticalVertices, out, error, degenerate);
      },
      mesh);
}

int fuzzObjAssimp(const std::uint8_t* data, std::size_t size) {
  const std::string path = writeInput("input_assimp.obj", data, size);
  MeshData mesh;
  readThroughAssimp(path, components::DegenerateFaces::kKeep, mesh);
  return 0;
}

int fuzzStl(const std::uint8_t* data, std::size_t size) {
  const std::string path = writeInput("input.stl", data, size);
  MeshData kept;
  readThroughAssimp(path, components::DegenerateFaces::kKeep, kept);
  MeshData mesh;
  std::string supported;
  if (readChecked(path, components::meshReaderFor(path, supported), mesh))
    runMeshScene("MeshSTLLoader", path, mesh);
  return 0;
}

int fuzzPly(const std::uint8_t* data, std::size_t size) {
  const std::string path = writeInput("input.ply", data, size);
  for (auto degenerate :
       {components::DegenerateFaces::kKeep, components::DegenerateFaces::kReject}) {
    MeshData mesh;
    readThroughAssimp(path, degenerate, mesh);
  }
  return 0;
}

int fuzzUrdf(const std::uint8_t* data, std::size_t size) {
  const std::string path = writeInput("input.urdf", data, size);
  components::NeedleGuideModel model;
  std::string error;
  if (components::readNeedleGuideModel(path, "needle", model, error) !=
      components::GuideReadStatus::kOk)
    return 0;
  // Joint values within the limits: the middle of a finite range, else 0 clamped into it.
  std::vector<double> q;
  std::vector<std::string> names;
  for (const components::GuideJoint* joint : model.movableJoints()) {
    double v = 0;
    if (std::isfinite(joint->lower) && std::isfinite(joint->upper))
      v = 0.5 * joint->lower + 0.5 * joint->upper;
    else
      v = std::clamp(0.0, joint->lower, joint->upper);
    q.push_back(v);
    names.push_back(joint->name);
  }
  (void)model.cylinderPose(q);
  SceneGraphBuilder scene;
  scene.root().set("dt", 0.01).set("gravity", Vec3(0, 0, 0));
  SceneNodeBuilder& needle = scene.root().child("Needle");
  SceneComponentBuilder& guide =
      needle.add("URDFNeedleGuide", "guide").set("filename", path).set("nbFrames", 5);
  // The joints' names come from the file: a name with a space in it would read as two, so
  // such a file is stepped with its joints at zero.
  const bool one_word_names = std::none_of(names.begin(), names.end(), [](const std::string& n) {
    return n.empty() || n.find_first_of(" \t\n\r") != std::string::npos;
  });
  if (one_word_names && !q.empty()) {
    std::string joint_names;
    for (const std::string& n : names) joint_names += (joint_names.empty() ? "" : " ") + n;
    guide.set("jointNames", joint_names).set("jointValues", q);
  }
  needle.add("MechanicalObject", "frames")
      .set("template", "Rigid3d")
      .set("position", "@guide.position");
  runScene(scene);
  return 0;
}

int fuzzLcm(const std::uint8_t* data, std::size_t size) {
  using lcmio::MessageType;
  const MessageType type = lcmio::messageType(data, size);
  for (MessageType t :
       {MessageType::kUnknown, MessageType::kNeedleState, MessageType::kSurfaceInit,
        MessageType::kSurfaceUpdate, MessageType::kPlanProgress, MessageType::kPlanResult})
    (void)lcmio::checkMessage(t, data, size);
  switch (type) {
    case MessageType::kNeedleState:
      decodeChecked<haystack_msgs::needle_state_t>(type, data, size);
      break;
    case MessageType::kSurfaceInit:
      decodeChecked<haystack_msgs::surface_init_t>(type, data, size);
      break;
    case MessageType::kSurfaceUpdate:
      decodeChecked<haystack_msgs::surface_update_t>(type, data, size);
      break;
    case MessageType::kPlanProgress:
      decodeChecked<haystack_msgs::plan_progress_t>(type, data, size);
      break;
    case MessageType::kPlanResult:
      decodeChecked<haystack_msgs::plan_result_t>(type, data, size);
      break;
    case MessageType::kUnknown:
      break;
  }
  // `haystack monitor`: on our prefix and on another channel, then its view.
  lcmio::ChannelMonitor monitor;
  monitor.receive("HAYSTACK_FUZZ", data, size, 0.0);
  monitor.receive("OTHER", data, size, 0.5);
  (void)monitor.view(1.0);
  // `haystack replay --vtk`: the message, then the series.
  try {
    lcmio::VtkSeriesExport exporter((folders().scratch / "replay").string());
    exporter.add("HAYSTACK_FUZZ", data, size);
    exporter.finish();
  } catch (const std::runtime_error&) {
    // a file that cannot be written
  }
  clearScratch();
  return 0;
}

const std::vector<Target>& targets() {
  static const std::vector<Target> all = {
      {"scene_loader", fuzzSceneLoader},
      {"gmsh", fuzzGmsh},
      {"vtk_legacy", fuzzVtkLegacy},
      {"vtk_xml", fuzzVtkXml},
      {"obj", fuzzObj},
      {"obj_assimp", fuzzObjAssimp},
      {"stl", fuzzStl},
      {"ply", fuzzPly},
      {"urdf", fuzzUrdf},
      {"lcm", fuzzLcm},
  };
  return all;
}

std::vector<std::pair<std::string, std::vector<std::uint8_t>>> lcmSeedMessages() {
  using namespace haystack_msgs;
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> out;
  for (int n : {0, 1, 3}) {
    needle_state_t m{};
    m.utime = 1'700'000'000'000'000;
    m.step = 12;
    m.time = 0.12;
    m.scene = "scenes/datasets/DS1/DS1.scn";
    m.num_frames = n;
    for (int i = 0; i < n; ++i) {
      m.position.push_back({0.0, 0.0, -0.01 * i});
      m.orientation.push_back({1.0, 0.0, 0.0, 0.0});
    }
    m.tip[2] = -0.01 * n;
    m.tip_direction[2] = n > 1 ? -1.0 : 0.0;
    m.depth = 0.01;
    m.max_depth = 0.08;
    m.status = needle_state_t::STATUS_INSERTING;
    m.status_name = "inserting";
    m.has_target = n > 0;
    m.tip_to_target = n > 0 ? 0.05 : -1.0;
    m.num_tissues = n > 0 ? 1 : 0;
    if (n > 0) {
      needle_tissue_t t{};
      t.name = "/liverInsertion";
      t.tissue = "/Liver/dofs";
      t.punctured = 1;
      t.shaft_points = 2;
      t.axial_force = 0.5;
      t.needle_force[2] = -0.5;
      m.tissues.push_back(t);
    }
    m.solver_iterations = 10;
    m.solver_error = 1e-9;
    m.solver_converged = 1;
    out.emplace_back("needle_state_" + std::to_string(n), encoded(m));
  }
  for (int n : {0, 4}) {
    surface_init_t m{};
    m.utime = 5;
    m.name = "/Liver/dofs";
    m.kind = surface_init_t::KIND_TISSUE;
    m.num_vertices = n;
    for (int i = 0; i < n; ++i) m.position.push_back({0.01 * i, 0.02 * (i % 2), 0.0});
    m.num_triangles = n > 2 ? n - 2 : 0;
    for (int i = 0; i < m.num_triangles; ++i) m.triangles.push_back({i, i + 1, i + 2});
    out.emplace_back("surface_init_" + std::to_string(n), encoded(m));

    surface_update_t u{};
    u.utime = 6;
    u.step = 1;
    u.time = 0.01;
    u.name = "/Liver/dofs";
    u.num_vertices = n;
    u.num_values = 3 * n;
    for (int i = 0; i < 3 * n; ++i) u.position.push_back(0.001f * static_cast<float>(i));
    out.emplace_back("surface_update_" + std::to_string(n), encoded(u));
  }
  for (bool candidate : {false, true}) {
    plan_progress_t m{};
    m.utime = 8;
    m.scene = "DS1.scn";
    m.dataset = "DS1";
    m.method = "hst";
    m.phase = "tracking";
    m.iteration = 2;
    m.simulations = 3;
    m.budget = 100;
    m.elapsed = 12.5;
    m.best_f = 0.3;
    m.has_candidate = candidate ? 1 : 0;
    m.candidate = seedCandidate(candidate ? 3 : 0);
    out.emplace_back(std::string("plan_progress_") + (candidate ? "candidate" : "empty"),
                     encoded(m));
  }
  plan_result_t r{};
  r.utime = 9;
  r.scene = "DS1.scn";
  r.dataset = "DS1";
  r.method = "hst";
  r.static_plan = seedCandidate(2);
  r.best = seedCandidate(4);
  r.simulations = 9;
  r.seconds = 40;
  r.stop_reason = "converged";
  out.emplace_back("plan_result", encoded(r));
  return out;
}

}  // namespace haystack::fuzz
