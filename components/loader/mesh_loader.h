#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "components/loader/mesh_data.h"
#include "framework/component.h"
#include "framework/data.h"
#include "framework/types.h"

namespace haystack::components {

/// The common part of the mesh file loaders (SOFA's MeshLoader): reads `filename` once per
/// process (shared through the scene's ResourceCache, keyed by the file's absolute path, size and
/// modification time), applies this instance's transform, and publishes the mesh as outputs that
/// topologies and states take with `src="@loader"` or `@loader.position`.
///
/// Transform (SOFA's order): p' = translation + R · (scale3d ∘ p), with
/// R = Rz(rotation.z) · Ry(rotation.y) · Rx(rotation.x) (SOFA's Euler angles, in degrees: about x
/// first, then y, then z, fixed axes). When the transform is the identity and flipNormals is off,
/// the outputs share the cached mesh instead of copying it.
///
/// Units: coordinates are taken as written in the file (no unit conversion); `translation` is in
/// the same unit.
class MeshLoader : public Component {
 public:
  MeshLoader();

  void init() override;

  /// Vertex positions after the transform, (n x 3).
  const Data<std::vector<Vec3>>& position() const { return position_; }
  /// Elements, 0-based indices into position(); triangles and quads flipped if flipNormals.
  const Data<std::vector<Edge>>& edges() const { return edges_; }
  const Data<std::vector<Triangle>>& triangles() const { return triangles_; }
  const Data<std::vector<Quad>>& quads() const { return quads_; }
  const Data<std::vector<Tetrahedron>>& tetrahedra() const { return tetrahedra_; }
  /// The mesh as read from the file, untransformed, with Gmsh's tags (shared between instances);
  /// null before a successful init().
  const std::shared_ptr<const MeshData>& meshData() const { return mesh_; }

 protected:
  /// Parses the file at `path` into `out`. On failure returns false and sets `error` to a complete
  /// phrase naming the file (as `path` spells it) and the line: `liver.msh:17: expected ...`.
  /// Must not depend on this instance's fields: the result is shared between instances.
  virtual bool read(const std::string& path, MeshData& out, std::string& error) const = 0;
  /// The format's name in cache keys ("gmsh", "vtk", ...), so that one file read by loaders of two
  /// formats makes two entries.
  virtual const char* formatKey() const = 0;

  Data<std::string> filename_{this, "filename", "", "",
                              "mesh file to read; a relative name is relative to the scene file's "
                              "folder"};
  Data<Vec3> translation_{this, "translation", Vec3::Zero(), "m",
                          "translation of the vertices, applied last (file's length unit)"};
  Data<Vec3> rotation_{this, "rotation", Vec3::Zero(), "deg",
                       "rotation of the vertices as Euler angles about x, then y, then z (fixed "
                       "axes), applied after the scale"};
  Data<Vec3> scale3d_{this,
                      "scale3d",
                      Vec3::Ones(),
                      "1",
                      "scale factor along each axis, applied first; non-zero",
                      nonZeroScale};
  Data<double> scale_{this,
                      "scale",
                      1.0,
                      "1",
                      "uniform scale factor, multiplied into scale3d (SOFA's 'scale'); non-zero",
                      nonZeroFactor};
  Data<bool> flip_normals_{this, "flipNormals", false, "",
                           "reverse the vertex order of triangles and quads (flips their normals)"};

  Data<std::vector<Vec3>> position_{
      this, "position", {}, "m", "output: vertex positions after the transform (n x 3)"};
  Data<std::vector<Edge>> edges_{
      this, "edges", {}, "", "output: line segments, vertex index pairs (n_e x 2)"};
  Data<std::vector<Triangle>> triangles_{
      this, "triangles", {}, "", "output: triangles, vertex index triples (n_t x 3)"};
  Data<std::vector<Quad>> quads_{
      this, "quads", {}, "", "output: quadrangles, vertex index quadruples (n_q x 4)"};
  Data<std::vector<Tetrahedron>> tetrahedra_{
      this, "tetrahedra", {}, "", "output: tetrahedra, vertex index quadruples (n_tet x 4)"};

 private:
  static std::optional<std::string> nonZeroScale(const Vec3& s);
  static std::optional<std::string> nonZeroFactor(const double& s);

  std::shared_ptr<const MeshData> mesh_;
};

}  // namespace haystack::components
