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
/// first, then y, then z, fixed axes); or, when `transformation` (a 4x4 affine matrix, row by
/// row) is not the identity, p' = T p instead (SOFA's rule; giving both is reported).
///
/// Then, per instance and in SOFA's order (but for flipNormals then triangulate: SOFA flips the
/// triangulated quads a second time, here they keep the flipped orientation): flipNormals reverses
/// each triangle's and quad's vertex order; triangulate splits each quad (0 1 2, 0 2 3);
/// createSubelements adds the missing boundary elements (the faces of hexahedra as quads, of
/// tetrahedra as triangles, the sides of quads and triangles as edges; an element already present
/// in either orientation is not added again); onlyAttachedPoints drops the vertices no element uses
/// and renumbers the rest in their order. When none of these applies, the outputs share the cached
/// mesh instead of copying it.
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
  const Data<std::vector<Hexahedron>>& hexahedra() const { return hexahedra_; }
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
  /// What of this instance's fields read() depends on, for the cache key ("" if nothing).
  virtual std::string readVariant() const { return ""; }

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
  Data<std::vector<double>> transformation_{
      this,
      "transformation",
      {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1},
      "",
      "4x4 affine matrix, row by row (translation in the file's length unit); when not the "
      "identity it replaces translation, rotation and scale",
      affineMatrix};
  Data<bool> triangulate_{this, "triangulate", false, "",
                          "split every quad into two triangles (0 1 2, 0 2 3)"};
  Data<bool> create_subelements_{
      this, "createSubelements", false, "",
      "add the missing boundary elements: hexahedra's faces as quads, tetrahedra's as triangles, "
      "quads' and triangles' sides as edges"};
  Data<bool> only_attached_points_{
      this, "onlyAttachedPoints", false, "",
      "drop the vertices that no element uses (the others are renumbered in their order)"};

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
  Data<std::vector<Hexahedron>> hexahedra_{
      this,
      "hexahedra",
      {},
      "",
      "output: hexahedra, vertex index octuples (n_hex x 8, VTK's order); alias 'hexas'"};

 private:
  static std::optional<std::string> nonZeroScale(const Vec3& s);
  static std::optional<std::string> nonZeroFactor(const double& s);
  static std::optional<std::string> affineMatrix(const std::vector<double>& m);
  /// Positions after the transform; false (and `moved` untouched) when it is the identity.
  bool transformPositions(const std::vector<Vec3>& positions, std::vector<Vec3>& moved) const;
  /// The elements after flipNormals, triangulate, createSubelements and onlyAttachedPoints, and
  /// with onlyAttachedPoints the old index of each vertex kept (`kept`, empty when all are);
  /// false when none applies (the cached mesh's are used as they are).
  bool editElements(const MeshData& mesh, MeshData& edited, std::vector<Index>& kept) const;

  std::shared_ptr<const MeshData> mesh_;
};

}  // namespace haystack::components
