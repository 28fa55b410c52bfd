#pragma once

// The fuzzed functions (tools/fuzz/README.md): one per target, each taking the bytes of one input
// and returning 0 once the input has been read, accepted or refused. A refusal is an exception
// derived from std::runtime_error (haystack::InputError, SceneError, SimulationError,
// MeshFileError) or a reader's `false` with a message, caught here; anything else (a crash, a
// sanitizer report, a hang, std::logic_error, an abort) is a finding. Plain functions, without
// libFuzzer: the <target>_fuzzer.cc files call them from LLVMFuzzerTestOneInput, and the test
// suite runs the regression inputs of tests/data/fuzz/<target>/ through them.
//
// File readers get the input as a temporary file with the right extension, one per process and
// per target, reused (in $TMPDIR/haystack-fuzz-<pid>, removed at exit).

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace haystack::fuzz {

/// The scene loader: parseSceneText, then the scene instantiated with every component of
/// components/ (registerAllComponents), initialised, stepped 2 steps, reset, stepped once more.
/// Mesh and URDF file names are confined to a folder of small fixtures (tests/data/meshes, the
/// needle guide's URDF, a cube under the names the repository's scenes use), exporters' outputs
/// to a scratch folder emptied after each input.
int fuzzSceneLoader(const std::uint8_t* data, std::size_t size);
/// Gmsh .msh (readGmshFile), then, if it reads, a scene loading it with MeshGmshLoader.
int fuzzGmsh(const std::uint8_t* data, std::size_t size);
/// Legacy VTK (readVtkLegacy), then a scene loading it with MeshVTKLoader.
int fuzzVtkLegacy(const std::uint8_t* data, std::size_t size);
/// VTK XML .vtu/.vtp (readVtkXml), then a scene loading it with MeshVTKLoader.
int fuzzVtkXml(const std::uint8_t* data, std::size_t size);
/// Wavefront OBJ: readObjFile (plain, and with handleSeams and triangulate), then scenes loading
/// it with MeshOBJLoader (plain, and with handleSeams and triangulate).
int fuzzObj(const std::uint8_t* data, std::size_t size);
/// Wavefront OBJ through assimp (readWithAssimp), as `haystack scene build` reads .obj. Apart
/// from fuzzObj because assimp's OBJ importer is slow under ASan (a 16 MB stream buffer per file).
int fuzzObjAssimp(const std::uint8_t* data, std::size_t size);
/// STL through assimp (readWithAssimp, both ways of treating degenerate faces), then a scene
/// loading it with MeshSTLLoader.
int fuzzStl(const std::uint8_t* data, std::size_t size);
/// PLY through assimp (readWithAssimp, as `haystack scene build` reads .ply).
int fuzzPly(const std::uint8_t* data, std::size_t size);
/// A URDF needle guide: readNeedleGuideModel (link "needle"), the cylinder's pose for joint
/// values within the limits, then a scene placing a needle with URDFNeedleGuide from it.
int fuzzUrdf(const std::uint8_t* data, std::size_t size);
/// One LCM message: messageType, checkMessage against every type, decodeMessage of its type,
/// then `haystack monitor`'s ChannelMonitor (and its view) and `haystack replay`'s
/// VtkSeriesExport (into the scratch folder) on it.
int fuzzLcm(const std::uint8_t* data, std::size_t size);

using TargetFunction = int (*)(const std::uint8_t* data, std::size_t size);
struct Target {
  const char* name;  // the folder of tests/data/fuzz, the `<name>_fuzzer` executable
  TargetFunction function;
};
/// Every target above.
const std::vector<Target>& targets();

/// Valid messages of every haystack_msgs type, encoded (the lcm target's seeds): (name, bytes).
std::vector<std::pair<std::string, std::vector<std::uint8_t>>> lcmSeedMessages();

}  // namespace haystack::fuzz
