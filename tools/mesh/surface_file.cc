#include "tools/mesh/surface_file.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <assimp/postprocess.h>

#include "components/loader/assimp_reader.h"
#include "components/loader/mesh_data.h"
#include "components/loader/mesh_gmsh_loader.h"
#include "components/loader/mesh_vtk_loader.h"

namespace haystack::tools::mesh {

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void checkScale(const std::string& path, double metres_per_unit) {
  if (!(metres_per_unit > 0) || !std::isfinite(metres_per_unit))
    throw SurfaceFileError(path + ": the length unit must be a positive number of metres, got " +
                           std::to_string(metres_per_unit));
}

/// `error` as a message that starts with `path` (the readers' "cannot open" phrases do not).
std::string startingWithPath(const std::string& path, const std::string& error) {
  return error.rfind(path, 0) == 0 ? error : path + ": " + error;
}

SurfaceMesh toSurface(const std::string& path, const components::MeshData& data,
                      double metres_per_unit) {
  if (data.triangles.empty() && data.quads.empty()) {
    std::string message = path + ": the file has no triangles or quads";
    if (!data.tetrahedra.empty())
      message += " (it holds " + std::to_string(data.tetrahedra.size()) +
                 (data.tetrahedra.size() == 1 ? " tetrahedron" : " tetrahedra") +
                 ": a volume mesh, not a surface)";
    throw SurfaceFileError(message);
  }
  SurfaceMesh s;
  s.points.reserve(data.positions.size());
  for (const Vec3& p : data.positions)
    s.points.push_back({p.x() * metres_per_unit, p.y() * metres_per_unit, p.z() * metres_per_unit});
  s.triangles.reserve(data.triangles.size() + 2 * data.quads.size());
  for (const Triangle& t : data.triangles) s.triangles.push_back({t[0], t[1], t[2]});
  for (const Quad& q : data.quads) {
    s.triangles.push_back({q[0], q[1], q[2]});
    s.triangles.push_back({q[0], q[2], q[3]});
  }
  return s;
}

Vec3 scaled(const Vec3& p, double metres_per_unit) {
  return {p[0] / metres_per_unit, p[1] / metres_per_unit, p[2] / metres_per_unit};
}

void writeStl(std::ostream& out, const SurfaceMesh& s, double metres_per_unit) {
  char header[80] = {};
  std::snprintf(header, sizeof header, "haystack surface");
  out.write(header, sizeof header);
  const auto count = static_cast<std::uint32_t>(s.triangles.size());
  out.write(reinterpret_cast<const char*>(&count), 4);  // little-endian hosts only (x86, arm64)
  for (const Tri& t : s.triangles) {
    Vec3 p[3];
    for (int k = 0; k < 3; ++k) p[k] = scaled(s.points[t[k]], metres_per_unit);
    const double u[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    const double v[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    float values[12];
    for (int k = 0; k < 3; ++k) values[k] = length > 0 ? static_cast<float>(n[k] / length) : 0.f;
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) values[3 + 3 * c + k] = static_cast<float>(p[c][k]);
    out.write(reinterpret_cast<const char*>(values), sizeof values);
    const std::uint16_t attributes = 0;
    out.write(reinterpret_cast<const char*>(&attributes), 2);
  }
}

/// "x y z" with 17 significant digits.
std::string coordinates(const Vec3& p) {
  char text[96];
  std::snprintf(text, sizeof text, "%.17g %.17g %.17g", p[0], p[1], p[2]);
  return text;
}

void writeObj(std::ostream& out, const SurfaceMesh& s, double metres_per_unit) {
  for (const Vec3& p : s.points) out << "v " << coordinates(scaled(p, metres_per_unit)) << '\n';
  for (const Tri& t : s.triangles)
    out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
}

void writePly(std::ostream& out, const SurfaceMesh& s, double metres_per_unit) {
  out << "ply\nformat ascii 1.0\nelement vertex " << s.points.size()
      << "\nproperty double x\nproperty double y\nproperty double z\nelement face "
      << s.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Vec3& p : s.points) out << coordinates(scaled(p, metres_per_unit)) << '\n';
  for (const Tri& t : s.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
}

void writeVtk(std::ostream& out, const SurfaceMesh& s, double metres_per_unit) {
  out << "# vtk DataFile Version 4.2\nhaystack surface\nASCII\nDATASET POLYDATA\nPOINTS "
      << s.points.size() << " double\n";
  for (const Vec3& p : s.points) out << coordinates(scaled(p, metres_per_unit)) << '\n';
  out << "POLYGONS " << s.triangles.size() << ' ' << 4 * s.triangles.size() << '\n';
  for (const Tri& t : s.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
}

void writeMsh(std::ostream& out, const SurfaceMesh& s, double metres_per_unit) {
  out << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n" << s.points.size() << '\n';
  for (std::size_t i = 0; i < s.points.size(); ++i)
    out << i + 1 << ' ' << coordinates(scaled(s.points[i], metres_per_unit)) << '\n';
  out << "$EndNodes\n$Elements\n" << s.triangles.size() << '\n';
  for (std::size_t i = 0; i < s.triangles.size(); ++i) {
    const Tri& t = s.triangles[i];
    out << i + 1 << " 2 2 1 1 " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  }
  out << "$EndElements\n";
}

}  // namespace

SurfaceMesh readSurfaceFile(const std::string& path, double metres_per_unit) {
  checkScale(path, metres_per_unit);
  {
    // One message for a missing file whatever the format (assimp words its own).
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw SurfaceFileError(path + ": cannot open the file: " + std::strerror(errno));
  }
  const std::string ext = lowerExtension(path);
  components::MeshData data;
  std::string error;
  bool read = false;
  if (ext == ".obj" || ext == ".stl" || ext == ".ply") {
    // Normals dropped first: per-vertex or per-facet normals would keep vertices apart.
    read = components::readWithAssimp(path, aiProcess_DropNormals | aiProcess_JoinIdenticalVertices,
                                      data, error, components::DegenerateFaces::kKeep);
  } else if (ext == ".vtk" || ext == ".vtu" || ext == ".vtp") {
    read = components::readVtkFile(path, data, error);
  } else if (ext == ".msh") {
    read = components::readGmshFile(path, data, error);
  } else {
    throw SurfaceFileError(path + ": unknown surface file extension \"" + ext +
                           "\"; expected .obj, .stl, .ply, .vtk, .vtu, .vtp or .msh");
  }
  if (!read) throw SurfaceFileError(startingWithPath(path, error));
  return toSurface(path, data, metres_per_unit);
}

void writeSurfaceFile(const std::string& path, const SurfaceMesh& surface, double metres_per_unit) {
  checkScale(path, metres_per_unit);
  const std::string ext = lowerExtension(path);
  void (*writer)(std::ostream&, const SurfaceMesh&, double) = nullptr;
  if (ext == ".stl") writer = writeStl;
  if (ext == ".obj") writer = writeObj;
  if (ext == ".ply") writer = writePly;
  if (ext == ".vtk") writer = writeVtk;
  if (ext == ".msh") writer = writeMsh;
  if (!writer)
    throw SurfaceFileError(path + ": cannot write surface files of extension \"" + ext +
                           "\"; expected .stl, .obj, .ply, .vtk or .msh");
  std::ofstream out(path, std::ios::binary);
  if (!out) throw SurfaceFileError(path + ": cannot create the file: " + std::strerror(errno));
  writer(out, surface, metres_per_unit);
  out.close();
  if (!out) throw SurfaceFileError(path + ": cannot write the file: " + std::strerror(errno));
}

}  // namespace haystack::tools::mesh
