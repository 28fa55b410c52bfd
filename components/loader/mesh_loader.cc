#include "components/loader/mesh_loader.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "components/loader/mesh_file.h"
#include "components/topology/topology_algorithms.h"
#include "framework/node.h"

namespace haystack::components {

MeshLoader::MeshLoader() {
  addFieldAlias(&tetrahedra_, "tetras");
  addFieldAlias(&hexahedra_, "hexas");
  // The transform is applied here; a consumer with src="@loader" must not apply it again.
  for (BaseData* input :
       {static_cast<BaseData*>(&translation_), static_cast<BaseData*>(&rotation_),
        static_cast<BaseData*>(&scale3d_), static_cast<BaseData*>(&scale_),
        static_cast<BaseData*>(&flip_normals_), static_cast<BaseData*>(&filename_),
        static_cast<BaseData*>(&transformation_), static_cast<BaseData*>(&triangulate_),
        static_cast<BaseData*>(&create_subelements_),
        static_cast<BaseData*>(&only_attached_points_)})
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
  mesh_.reset();
  if (filename_->empty()) {
    error(filename_, "no mesh file given");
    return;
  }
  const std::string path = findInputFile(filename_, "mesh");
  if (path.empty()) return;
  std::string problem;
  const std::shared_ptr<const MeshData> mesh = readMeshShared(
      node(), path, formatKey() + readVariant(),
      [this](const std::string& p, MeshData& out, std::string& e) { return read(p, out, e); },
      problem);
  if (!mesh) {
    error(filename_, problem);
    return;
  }
  mesh_ = mesh;

  std::vector<Vec3> moved;
  const bool transformed = transformPositions(mesh->positions, moved);
  MeshData edited;
  std::vector<Index> kept;
  if (!editElements(*mesh, edited, kept)) {
    edges_.setShared(shareMember(mesh, mesh->edges));
    triangles_.setShared(shareMember(mesh, mesh->triangles));
    quads_.setShared(shareMember(mesh, mesh->quads));
    tetrahedra_.setShared(shareMember(mesh, mesh->tetrahedra));
    hexahedra_.setShared(shareMember(mesh, mesh->hexahedra));
  } else {
    edges_.setValue(std::move(edited.edges));
    triangles_.setValue(std::move(edited.triangles));
    quads_.setValue(std::move(edited.quads));
    tetrahedra_.setValue(std::move(edited.tetrahedra));
    hexahedra_.setValue(std::move(edited.hexahedra));
  }
  if (!kept.empty()) {
    const std::vector<Vec3>& all = transformed ? moved : mesh->positions;
    std::vector<Vec3> attached;
    attached.reserve(kept.size());
    for (Index old : kept) attached.push_back(all[old]);
    position_.setValue(std::move(attached));
  } else if (transformed) {
    position_.setValue(std::move(moved));
  } else {
    position_.setShared(shareMember(mesh, mesh->positions));
  }
}

std::optional<std::string> MeshLoader::affineMatrix(const std::vector<double>& m) {
  if (m.size() != 16)
    return "expected 16 numbers (a 4x4 matrix, row by row), got " + std::to_string(m.size());
  for (double v : m)
    if (!std::isfinite(v)) return std::string("expected finite numbers");
  if (m[12] != 0 || m[13] != 0 || m[14] != 0 || m[15] != 1)
    return std::string("not an affine transformation: the last row must be 0 0 0 1");
  Mat3 linear;
  linear << m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10];
  if (linear.determinant() == 0) return std::string("a singular matrix: it would flatten the mesh");
  return std::nullopt;
}

bool MeshLoader::transformPositions(const std::vector<Vec3>& positions,
                                    std::vector<Vec3>& moved) const {
  const auto& t = *transformation_;
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  if (t.size() == 16)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) matrix(r, c) = t[static_cast<std::size_t>(4 * r + c)];
  const Vec3 scale = *scale3d_ * *scale_;
  const Vec3 angles = *rotation_ * (std::numbers::pi / 180.0);
  const bool trs_identity = translation_->isZero(0) && angles.isZero(0) && scale == Vec3::Ones();
  Mat3 linear;
  Vec3 offset;
  if (!matrix.isIdentity(0)) {
    if (!trs_identity)
      info("'transformation' is given: 'translation', 'rotation' and 'scale' are not used");
    linear = matrix.topLeftCorner<3, 3>();
    offset = matrix.topRightCorner<3, 1>();
  } else {
    if (trs_identity) return false;
    const Mat3 rotation = (Eigen::AngleAxisd(angles.z(), Vec3::UnitZ()) *
                           Eigen::AngleAxisd(angles.y(), Vec3::UnitY()) *
                           Eigen::AngleAxisd(angles.x(), Vec3::UnitX()))
                              .toRotationMatrix();
    linear = rotation * scale.asDiagonal();
    offset = *translation_;
  }
  moved.resize(positions.size());
  for (std::size_t i = 0; i < moved.size(); ++i) moved[i] = offset + linear * positions[i];
  return true;
}

namespace {

/// The vertices of an element in increasing order: the same element in any orientation.
template <std::size_t N>
std::array<Index, N> sortedCopy(std::array<Index, N> e) {
  std::sort(e.begin(), e.end());
  return e;
}

/// Appends to `list` the `candidates` not already in it (in any orientation).
template <std::size_t N>
void addMissing(std::vector<std::array<Index, N>>& list,
                const std::vector<std::array<Index, N>>& candidates) {
  std::set<std::array<Index, N>> present;
  for (const auto& e : list) present.insert(sortedCopy(e));
  for (const auto& e : candidates)
    if (present.insert(sortedCopy(e)).second) list.push_back(e);
}

}  // namespace

bool MeshLoader::editElements(const MeshData& mesh, MeshData& edited,
                              std::vector<Index>& kept) const {
  kept.clear();
  if (!*flip_normals_ && !*triangulate_ && !*create_subelements_ && !*only_attached_points_)
    return false;
  edited.edges = mesh.edges;
  edited.triangles = mesh.triangles;
  edited.quads = mesh.quads;
  edited.tetrahedra = mesh.tetrahedra;
  edited.hexahedra = mesh.hexahedra;
  if (*flip_normals_) {
    for (auto& t : edited.triangles) std::reverse(t.begin(), t.end());
    for (auto& q : edited.quads) std::reverse(q.begin(), q.end());
  }
  if (*triangulate_) {
    for (const Quad& q : edited.quads) {
      edited.triangles.push_back({q[0], q[1], q[2]});
      edited.triangles.push_back({q[0], q[2], q[3]});
    }
    edited.quads.clear();
  }
  if (*create_subelements_) {
    addMissing(edited.quads, hexahedronFaces(edited.hexahedra));
    // Faces of a positively oriented tetrahedron, each seen from outside (VTK's numbering).
    std::vector<Triangle> faces;
    for (const Tetrahedron& t : edited.tetrahedra) {
      faces.push_back({t[0], t[2], t[1]});
      faces.push_back({t[0], t[1], t[3]});
      faces.push_back({t[0], t[3], t[2]});
      faces.push_back({t[1], t[2], t[3]});
    }
    addMissing(edited.triangles, faces);
    std::vector<Edge> sides;
    for (const Quad& q : edited.quads)
      for (std::size_t j = 0; j < 4; ++j) sides.push_back({q[(j + 1) % 4], q[(j + 2) % 4]});
    addMissing(edited.edges, sides);
    sides.clear();
    for (const Triangle& t : edited.triangles)
      for (std::size_t j = 0; j < 3; ++j) sides.push_back({t[(j + 1) % 3], t[(j + 2) % 3]});
    addMissing(edited.edges, sides);
  }
  if (*only_attached_points_) {
    std::vector<char> used(mesh.positions.size(), 0);
    auto mark = [&](const auto& list) {
      for (const auto& e : list)
        for (Index v : e) used[v] = 1;
    };
    mark(edited.edges);
    mark(edited.triangles);
    mark(edited.quads);
    mark(edited.tetrahedra);
    mark(edited.hexahedra);
    std::vector<Index> renumbered(mesh.positions.size(), 0);
    for (Index v = 0; v < mesh.positions.size(); ++v)
      if (used[v]) {
        renumbered[v] = kept.size();
        kept.push_back(v);
      }
    if (kept.empty()) {
      error(only_attached_points_, "no element uses any vertex: no point would be left");
    } else if (kept.size() == mesh.positions.size()) {
      kept.clear();  // all attached: nothing to renumber
    } else {
      auto apply = [&](auto& list) {
        for (auto& e : list)
          for (Index& v : e) v = renumbered[v];
      };
      apply(edited.edges);
      apply(edited.triangles);
      apply(edited.quads);
      apply(edited.tetrahedra);
      apply(edited.hexahedra);
    }
  }
  return true;
}

}  // namespace haystack::components
