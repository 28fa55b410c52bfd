#include "components/loader/mesh_loader.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <system_error>

#include "framework/node.h"
#include "framework/resource_cache.h"

namespace haystack::components {

namespace {

template <std::size_t N>
bool checkIndices(const std::vector<std::array<Index, N>>& elements, std::size_t num_vertices,
                  const char* kind, const std::string& path, std::string& error) {
  for (std::size_t i = 0; i < elements.size(); ++i)
    for (Index v : elements[i])
      if (v >= num_vertices) {
        error = path + ": " + kind + " " + std::to_string(i) + " refers to vertex " +
                std::to_string(v) + ", but the mesh has " + std::to_string(num_vertices) +
                " vertices";
        return false;
      }
  return true;
}

/// Checks what every reader must deliver: vertices, and element indices within range.
bool checkMesh(const MeshData& mesh, const std::string& path, std::string& error) {
  if (mesh.positions.empty()) {
    error = path + ": the mesh has no vertices";
    return false;
  }
  const std::size_t n = mesh.positions.size();
  return checkIndices(mesh.edges, n, "edge", path, error) &&
         checkIndices(mesh.triangles, n, "triangle", path, error) &&
         checkIndices(mesh.quads, n, "quad", path, error) &&
         checkIndices(mesh.tetrahedra, n, "tetrahedron", path, error);
}

/// Shares a member of the cached mesh without copying it (aliasing shared_ptr).
template <class T>
std::shared_ptr<const T> share(const std::shared_ptr<const MeshData>& mesh, const T& member) {
  return std::shared_ptr<const T>(mesh, &member);
}

}  // namespace

MeshLoader::MeshLoader() {
  addFieldAlias(&tetrahedra_, "tetras");
  // The transform is applied here; a consumer with src="@loader" must not apply it again.
  for (BaseData* input :
       {static_cast<BaseData*>(&translation_), static_cast<BaseData*>(&rotation_),
        static_cast<BaseData*>(&scale3d_), static_cast<BaseData*>(&scale_),
        static_cast<BaseData*>(&flip_normals_), static_cast<BaseData*>(&filename_)})
    input->excludeFromSourceLinks();
}

std::optional<std::string> MeshLoader::nonZeroScale(const Vec3& s) {
  if (!s.allFinite() || s.x() == 0 || s.y() == 0 || s.z() == 0)
    return std::string("expected three finite non-zero scale factors");
  return std::nullopt;
}

std::optional<std::string> MeshLoader::nonZeroFactor(const double& s) {
  if (!std::isfinite(s) || s == 0) return std::string("expected a finite non-zero scale factor");
  return std::nullopt;
}

void MeshLoader::init() {
  namespace fs = std::filesystem;
  mesh_.reset();
  if (filename_->empty()) {
    error(filename_, "no mesh file given");
    return;
  }
  const std::string path = findInputFile(filename_, "mesh");
  if (path.empty()) return;
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  const auto mtime = fs::last_write_time(path, ec).time_since_epoch().count();
  const std::string absolute = fs::absolute(path, ec).lexically_normal().string();
  const std::string key = std::string("mesh:") + formatKey() + ":" + absolute + ":" +
                          std::to_string(size) + ":" + std::to_string(mtime);

  std::string problem;
  auto make = [&]() -> std::shared_ptr<const MeshData> {
    auto data = std::make_shared<MeshData>();
    if (!read(path, *data, problem) || !checkMesh(*data, path, problem)) return nullptr;
    return data;
  };
  std::shared_ptr<const MeshData> mesh =
      node() ? node()->resources().getOrMake<MeshData>(key, make) : make();
  if (!mesh) {
    error(filename_, problem);
    return;
  }
  mesh_ = mesh;

  const Vec3 scale = *scale3d_ * *scale_;
  const Vec3 angles = *rotation_ * (std::numbers::pi / 180.0);
  const bool identity = translation_->isZero(0) && angles.isZero(0) && scale == Vec3::Ones();
  if (identity) {
    position_.setShared(share(mesh, mesh->positions));
  } else {
    const Mat3 rotation = (Eigen::AngleAxisd(angles.z(), Vec3::UnitZ()) *
                           Eigen::AngleAxisd(angles.y(), Vec3::UnitY()) *
                           Eigen::AngleAxisd(angles.x(), Vec3::UnitX()))
                              .toRotationMatrix();
    std::vector<Vec3> moved(mesh->positions.size());
    for (std::size_t i = 0; i < moved.size(); ++i)
      moved[i] = *translation_ + rotation * scale.cwiseProduct(mesh->positions[i]);
    position_.setValue(std::move(moved));
  }
  edges_.setShared(share(mesh, mesh->edges));
  tetrahedra_.setShared(share(mesh, mesh->tetrahedra));
  if (*flip_normals_) {
    std::vector<Triangle> triangles = mesh->triangles;
    for (auto& t : triangles) std::swap(t[1], t[2]);
    std::vector<Quad> quads = mesh->quads;
    for (auto& q : quads) std::swap(q[1], q[3]);
    triangles_.setValue(std::move(triangles));
    quads_.setValue(std::move(quads));
  } else {
    triangles_.setShared(share(mesh, mesh->triangles));
    quads_.setShared(share(mesh, mesh->quads));
  }
}

}  // namespace haystack::components
