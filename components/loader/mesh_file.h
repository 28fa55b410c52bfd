#pragma once

#include <functional>
#include <memory>
#include <string>

#include "components/loader/mesh_data.h"

namespace haystack {
class Node;
}

namespace haystack::components {

/// Parses a mesh file into a MeshData; false with a phrase naming the file and line.
using MeshReader = std::function<bool(const std::string& path, MeshData& out, std::string& error)>;

/// Reads `path` once per process and shares the result between the scene's instances (through
/// `node`'s ResourceCache, keyed by `variant`, the file's absolute path, size and modification
/// time; read each time without a node), checking what every reader must deliver: vertices,
/// element indices in range. Null on failure, with `error` set.
std::shared_ptr<const MeshData> readMeshShared(Node* node, const std::string& path,
                                               const std::string& variant, const MeshReader& reader,
                                               std::string& error);

/// A member of a shared mesh, shared without a copy (an aliasing pointer that keeps the mesh).
template <class T>
std::shared_ptr<const T> shareMember(const std::shared_ptr<const MeshData>& mesh, const T& member) {
  return std::shared_ptr<const T>(mesh, &member);
}

/// The reader of a mesh file by its extension (.obj, .msh, .vtk/.vtu/.vtp, .stl), as the
/// loaders read them; null for another extension, with `supported` listing the known ones.
MeshReader meshReaderFor(const std::string& path, std::string& supported);

}  // namespace haystack::components
