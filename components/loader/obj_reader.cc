#include "components/loader/obj_reader.h"

#include <algorithm>
#include <map>
#include <string_view>
#include <utility>

#include "components/loader/mesh_text_cursor.h"

namespace haystack::components {

namespace {

/// One corner of a face: position, texture coordinate and normal indices (0-based; -1 if absent).
struct Corner {
  long position = -1, texture = -1, normal = -1;
};

struct Face {
  std::vector<Corner> corners;
  bool is_line = false;
};

/// Resolves one index of a corner: 1-based, or negative from the end of what was read so far.
long resolveIndex(const MeshTextCursor& cursor, std::string_view token, std::size_t count,
                  const char* what) {
  long long value = 0;
  if (!parseMeshInteger(token, value))
    cursor.fail(std::string("expected an integer for a ") + what + " index, got " +
                quotedToken(token));
  const long long n = static_cast<long long>(count);
  const long long index = value > 0 ? value - 1 : n + value;
  if (value == 0 || index < 0 || index >= n)
    cursor.fail(std::string(what) + " index " + std::string(token) + " is out of range (" +
                std::to_string(count) + " defined so far; indices start at 1, negative ones " +
                "count back from the last)");
  return static_cast<long>(index);
}

Corner parseCorner(const MeshTextCursor& cursor, std::string_view token, std::size_t positions,
                   std::size_t textures, std::size_t normals) {
  Corner corner;
  std::string_view parts[3];
  int count = 0;
  std::size_t start = 0;
  while (count < 3) {
    const std::size_t slash = token.find('/', start);
    parts[count++] = token.substr(start, slash == std::string_view::npos ? slash : slash - start);
    if (slash == std::string_view::npos) break;
    start = slash + 1;
    if (count == 3)
      cursor.fail("expected v, v/vt, v//vn or v/vt/vn for a face corner, got " +
                  quotedToken(token));
  }
  if (parts[0].empty()) cursor.fail("a face corner without a vertex index: " + quotedToken(token));
  corner.position = resolveIndex(cursor, parts[0], positions, "vertex");
  // "v/" and "v/vt/" leave out what their slash announces; "v//vn" is the one empty form.
  if ((count == 2 && parts[1].empty()) || (count == 3 && parts[2].empty()))
    cursor.fail("expected v, v/vt, v//vn or v/vt/vn for a face corner, got " + quotedToken(token));
  if (count > 1 && !parts[1].empty())
    corner.texture = resolveIndex(cursor, parts[1], textures, "texture coordinate");
  if (count > 2 && !parts[2].empty())
    corner.normal = resolveIndex(cursor, parts[2], normals, "normal");
  return corner;
}

Vec3 parseVector(const MeshTextCursor& cursor, const std::vector<std::string_view>& tokens,
                 int needed, const char* what) {
  if (static_cast<int>(tokens.size()) < 1 + needed)
    cursor.fail(std::string("expected ") + std::to_string(needed) + " numbers after '" +
                std::string(tokens[0]) + "' (" + what + ")");
  Vec3 v = Vec3::Zero();
  for (int k = 0; k < needed; ++k) v[k] = cursor.number(tokens[1 + k], what);
  return v;
}

}  // namespace

bool readObjFile(const std::string& path, const ObjReadOptions& options, MeshData& out,
                 std::string& error) {
  std::string content;
  if (!readWholeFile(path, content, error)) return false;
  try {
    MeshTextCursor cursor(content, path);
    std::vector<Vec3> positions;
    std::size_t textures = 0, normals = 0;
    std::vector<Face> faces;
    std::vector<std::string_view> tokens;
    while (cursor.nextLine(tokens)) {
      const std::string_view key = tokens[0];
      if (key[0] == '#') continue;
      if (key == "v") {
        positions.push_back(parseVector(cursor, tokens, 3, "a vertex coordinate"));
      } else if (key == "vt") {
        parseVector(cursor, tokens, 1, "a texture coordinate");
        ++textures;
      } else if (key == "vn") {
        parseVector(cursor, tokens, 3, "a normal");
        ++normals;
      } else if (key == "f" || key == "l") {
        Face face;
        face.is_line = key == "l";
        for (std::size_t i = 1; i < tokens.size() && tokens[i][0] != '#'; ++i)
          face.corners.push_back(
              parseCorner(cursor, tokens[i], positions.size(), textures, normals));
        const std::size_t least = face.is_line ? 2 : 3;
        if (face.corners.size() < least)
          cursor.fail(std::string(face.is_line ? "a line" : "a face") + " needs at least " +
                      std::to_string(least) + " vertices, got " +
                      std::to_string(face.corners.size()));
        if (!face.is_line) {
          std::vector<long> used;
          for (const Corner& c : face.corners) used.push_back(c.position);
          std::sort(used.begin(), used.end());
          if (std::adjacent_find(used.begin(), used.end()) != used.end())
            cursor.fail("the face uses a vertex twice (a degenerate face)");
        }
        faces.push_back(std::move(face));
      }
      // Anything else (o, g, s, usemtl, mtllib, free-form geometry) has no mechanical meaning.
    }
    if (positions.empty()) cursor.fail("the file has no vertices ('v' lines)");

    // The vertex each corner becomes: its position, or with handleSeams one vertex per distinct
    // (texture, normal) pair of that position, numbered by position then pair.
    std::vector<std::map<std::pair<long, long>, Index>> split;
    if (options.handle_seams) {
      split.resize(positions.size());
      for (const Face& f : faces)
        for (const Corner& c : f.corners)
          split[static_cast<std::size_t>(c.position)][{c.texture, c.normal}] = 0;
      for (std::size_t p = 0; p < positions.size(); ++p)
        for (auto& entry : split[p]) {
          entry.second = out.positions.size();
          out.positions.push_back(positions[p]);
        }
    } else {
      out.positions = std::move(positions);
    }
    auto vertex = [&](const Corner& c) -> Index {
      if (!options.handle_seams) return static_cast<Index>(c.position);
      return split[static_cast<std::size_t>(c.position)].at({c.texture, c.normal});
    };
    for (const Face& f : faces) {
      std::vector<Index> v;
      for (const Corner& c : f.corners) v.push_back(vertex(c));
      if (f.is_line) {
        for (std::size_t i = 1; i < v.size(); ++i)
          out.edges.push_back({std::min(v[i - 1], v[i]), std::max(v[i - 1], v[i])});
      } else if (v.size() == 4 && !options.triangulate) {
        out.quads.push_back({v[0], v[1], v[2], v[3]});
      } else {
        for (std::size_t j = 2; j < v.size(); ++j) out.triangles.push_back({v[0], v[j - 1], v[j]});
      }
    }
  } catch (const MeshFileError& e) {
    error = e.what();
    return false;
  }
  return true;
}

}  // namespace haystack::components
