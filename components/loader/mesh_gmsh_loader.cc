#include "components/loader/mesh_gmsh_loader.h"

#include <algorithm>
#include <limits>
#include <map>
#include <unordered_map>
#include <utility>
#include <vector>

#include "components/loader/mesh_text_cursor.h"

namespace haystack::components {

namespace {

constexpr long long kMaxCount = std::numeric_limits<Index>::max();
constexpr long long kMaxTag = std::numeric_limits<long long>::max();

enum class Kind { kPoint, kLine, kTriangle, kQuad, kTetrahedron, kHexahedron };

struct ElementType {
  int nodes;
  Kind kind;
  const char* name;  // "a tetrahedron", for messages
};

/// The supported Gmsh element types; false for the others.
bool supportedType(long long type, ElementType& out) {
  switch (type) {
    case 1:
      out = {2, Kind::kLine, "a line"};
      return true;
    case 2:
      out = {3, Kind::kTriangle, "a triangle"};
      return true;
    case 3:
      out = {4, Kind::kQuad, "a quadrangle"};
      return true;
    case 4:
      out = {4, Kind::kTetrahedron, "a tetrahedron"};
      return true;
    case 5:
      out = {8, Kind::kHexahedron, "a hexahedron"};
      return true;
    case 15:
      out = {1, Kind::kPoint, "a point"};
      return true;
    default:
      return false;
  }
}

std::string unsupportedTypeMessage(long long type) {
  static const std::map<long long, const char*> kNames = {
      {6, "6-node prism"},
      {7, "5-node pyramid"},
      {8, "3-node second-order line"},
      {9, "6-node second-order triangle"},
      {10, "9-node second-order quadrangle"},
      {11, "10-node second-order tetrahedron"},
      {12, "27-node second-order hexahedron"},
      {13, "18-node second-order prism"},
      {14, "14-node second-order pyramid"},
      {16, "8-node second-order quadrangle"},
      {17, "20-node second-order hexahedron"},
      {18, "15-node second-order prism"},
      {19, "13-node second-order pyramid"},
  };
  std::string text = "element type " + std::to_string(type);
  if (auto it = kNames.find(type); it != kNames.end()) text += std::string(" (") + it->second + ")";
  return text +
         " is not supported; supported: 1 (line), 2 (triangle), 3 (quadrangle), "
         "4 (tetrahedron), 5 (hexahedron), 15 (point, ignored)";
}

class GmshParser {
 public:
  GmshParser(std::string_view text, const std::string& label, MeshData& out)
      : cursor_(text, label), out_(out), text_size_(text.size()) {}

  void parse() {
    if (!cursor_.nextLine(tokens_))
      cursor_.fail("empty file: expected $MeshFormat (MSH 2 or 4.1) or $NOD (MSH 1)");
    if (tokens_[0] == "$MeshFormat") {
      parseFormat();
    } else if (tokens_[0] == "$NOD") {
      version_ = 1;
      parseNodesV1();
    } else {
      cursor_.fail("not a Gmsh mesh file: expected $MeshFormat or $NOD on the first line, got " +
                   quotedToken(tokens_[0]));
    }
    while (cursor_.nextLine(tokens_)) {
      const std::string_view section = tokens_[0];
      if (section.empty() || section[0] != '$')
        cursor_.fail("expected a section such as $Nodes or $Elements, got " + quotedToken(section));
      if (version_ == 1) {
        if (section == "$NOD") {
          parseNodesV1();
        } else if (section == "$ELM") {
          parseElementsV1();
        } else {
          cursor_.fail("unknown section " + quotedToken(section) +
                       " in an MSH 1 file: expected $NOD or $ELM");
        }
      } else if (section == "$Nodes") {
        version_ == 4 ? parseNodesV4() : parseNodesV2();
      } else if (section == "$Elements") {
        version_ == 4 ? parseElementsV4() : parseElementsV2();
      } else if (section == "$Entities" && version_ == 4) {
        parseEntitiesV4();
      } else if (section == "$MeshFormat") {
        cursor_.fail("a second $MeshFormat section");
      } else if (section.substr(0, 4) == "$End") {
        cursor_.fail(quotedToken(section) + " without the section it ends");
      } else {
        skipSection(section);
      }
    }
    if (!have_nodes_)
      cursor_.fail(version_ == 1 ? "no $NOD section: the file has no nodes"
                                 : "no $Nodes section: the file has no nodes");
  }

 private:
  void parseFormat() {
    if (!cursor_.nextLine(tokens_)) cursor_.fail("unexpected end of file in $MeshFormat");
    if (tokens_.size() < 3)
      cursor_.fail("expected \"version file-type data-size\" in $MeshFormat, got " +
                   std::to_string(tokens_.size()) + " values");
    const std::string_view version = tokens_[0];
    double number = 0;
    bool finite = true;
    if (!parseMeshNumber(version, number, finite) || !finite)
      cursor_.fail("expected an MSH version number in $MeshFormat, got " + quotedToken(version));
    if (number >= 2 && number < 3) {
      version_ = 2;
    } else if (version == "4.1") {
      version_ = 4;
    } else if (number >= 4 && number < 4.1) {
      cursor_.fail("MSH format version " + std::string(version) +
                   " is not supported; save the mesh as MSH 4.1 or 2.2");
    } else {
      cursor_.fail("unsupported MSH format version " + std::string(version) +
                   " (supported: 1, 2.x and 4.1, ASCII)");
    }
    if (tokens_[1] == "1")
      cursor_.fail(
          "binary MSH files are not supported; save the mesh as ASCII (Gmsh option "
          "Mesh.Binary = 0)");
    if (tokens_[1] != "0")
      cursor_.fail("expected file-type 0 (ASCII) in $MeshFormat, got " + quotedToken(tokens_[1]));
    expectEnd("$MeshFormat", "$EndMeshFormat");
  }

  void expectEnd(std::string_view section, std::string_view end) {
    if (!cursor_.nextLine(tokens_))
      cursor_.fail("unexpected end of file in " + std::string(section) + ": missing " +
                   std::string(end));
    if (tokens_[0] != end)
      cursor_.fail("expected " + std::string(end) + ", got " + quotedToken(tokens_[0]));
  }

  void skipSection(std::string_view section) {
    const std::string name(section.substr(1));
    const std::string end = "$End" + name;
    const int start = cursor_.line();
    while (cursor_.nextLine(tokens_))
      if (tokens_[0] == end) return;
    cursor_.fail("unexpected end of file: section $" + name + " (line " + std::to_string(start) +
                 ") has no " + end);
  }

  /// Reads the next line inside `section`; fails at the end of the file or at a '$' line, both of
  /// which mean that the section holds fewer entries than it declared.
  void entryLine(std::string_view section, const std::string& expected, long long read) {
    if (!cursor_.nextLine(tokens_))
      cursor_.fail("unexpected end of file in " + std::string(section) + ": expected " + expected +
                   ", read " + std::to_string(read));
    if (tokens_[0][0] == '$')
      cursor_.fail(std::string(section) + " declares " + expected + ", but " +
                   quotedToken(tokens_[0]) + " comes after " + std::to_string(read));
  }

  long long countLine(std::string_view section, const char* what) {
    if (!cursor_.nextLine(tokens_))
      cursor_.fail("unexpected end of file in " + std::string(section) + ", expected " + what);
    if (tokens_.size() != 1)
      cursor_.fail("expected " + std::string(what) + " alone on the line after " +
                   std::string(section) + ", got " + std::to_string(tokens_.size()) + " values");
    return cursor_.integerIn(tokens_[0], 0, kMaxCount, what);
  }

  void reserveNodes(long long count) {
    const auto n = static_cast<std::size_t>(std::min<long long>(count, text_size_ / 8));
    out_.positions.reserve(out_.positions.size() + n);
    node_index_.reserve(node_index_.size() + n);
  }

  void addNode(std::string_view tag_token, std::string_view x, std::string_view y,
               std::string_view z) {
    const long long tag = cursor_.integerIn(tag_token, 1, kMaxTag, "a node tag");
    const std::string_view tokens[3] = {x, y, z};
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      bool finite = true;
      if (!parseMeshNumber(tokens[k], p[k], finite) || !finite)  // the message only on failure
        cursor_.number(tokens[k], std::string("the ") + "xyz"[k] + " coordinate of node " +
                                      std::to_string(tag));
    }
    const auto index = static_cast<Index>(out_.positions.size());
    if (!node_index_.emplace(tag, index).second)
      cursor_.fail("node " + std::to_string(tag) + " is defined twice");
    out_.positions.push_back(p);
    have_nodes_ = true;
  }

  /// Adds an element of `type` whose node tags are `nodes`; line and messages from the cursor.
  void addElement(long long tag, long long type, const std::string_view* nodes, std::size_t count,
                  int physical, int elementary) {
    ElementType info{};
    if (!supportedType(type, info)) cursor_.fail(unsupportedTypeMessage(type));
    if (count != static_cast<std::size_t>(info.nodes))
      cursor_.fail("expected " + std::to_string(info.nodes) + " node " +
                   (info.nodes == 1 ? "index" : "indices") + " for " + info.name + ", got " +
                   std::to_string(count));
    std::array<Index, 8> v{};
    for (std::size_t k = 0; k < count; ++k) {
      long long node = 0;
      if (!parseMeshInteger(nodes[k], node))
        cursor_.integer(nodes[k], "a node tag of element " + std::to_string(tag));
      auto it = node_index_.find(node);
      if (it == node_index_.end())
        cursor_.fail("element " + std::to_string(tag) + " refers to node " + std::to_string(node) +
                     ", which is not in " + (version_ == 1 ? "$NOD" : "$Nodes"));
      v[k] = it->second;
    }
    auto add = [&](auto& list, MeshData::Tags& tags, auto element) {
      for (std::size_t k = 0; k < element.size(); ++k) element[k] = v[k];
      list.push_back(element);
      tags.physical.push_back(physical);
      tags.elementary.push_back(elementary);
    };
    switch (info.kind) {
      case Kind::kPoint:
        break;  // points carry no connectivity for us
      case Kind::kLine:
        add(out_.edges, out_.edge_tags, Edge{});
        break;
      case Kind::kTriangle:
        add(out_.triangles, out_.triangle_tags, Triangle{});
        break;
      case Kind::kQuad:
        add(out_.quads, out_.quad_tags, Quad{});
        break;
      case Kind::kTetrahedron:
        add(out_.tetrahedra, out_.tetrahedron_tags, Tetrahedron{});
        break;
      case Kind::kHexahedron:
        add(out_.hexahedra, out_.hexahedron_tags, Hexahedron{});
        break;
    }
  }

  int tagValue(std::string_view token, const char* what) {
    return static_cast<int>(cursor_.integerIn(token, std::numeric_limits<int>::min(),
                                              std::numeric_limits<int>::max(), what));
  }

  // MSH 1: $NOD / n / "tag x y z" lines / $ENDNOD
  void parseNodesV1() {
    const long long count = countLine("$NOD", "the number of nodes");
    reserveNodes(count);
    const std::string expected = std::to_string(count) + " nodes";
    for (long long i = 0; i < count; ++i) {
      entryLine("$NOD", expected, i);
      if (tokens_.size() != 4)
        cursor_.fail("expected \"tag x y z\" for a node, got " + std::to_string(tokens_.size()) +
                     " values");
      addNode(tokens_[0], tokens_[1], tokens_[2], tokens_[3]);
    }
    expectEnd("$NOD", "$ENDNOD");
  }

  // MSH 1: $ELM / n / "tag type physical elementary node-count nodes..." lines / $ENDELM
  void parseElementsV1() {
    const long long count = countLine("$ELM", "the number of elements");
    const std::string expected = std::to_string(count) + " elements";
    for (long long i = 0; i < count; ++i) {
      entryLine("$ELM", expected, i);
      if (tokens_.size() < 5)
        cursor_.fail(
            "expected \"tag type physical elementary node-count nodes...\" for an element, got " +
            std::to_string(tokens_.size()) + " values");
      const long long tag = cursor_.integerIn(tokens_[0], 1, kMaxTag, "an element tag");
      const long long type = cursor_.integer(tokens_[1], "an element type");
      const int physical = tagValue(tokens_[2], "a physical tag");
      const int elementary = tagValue(tokens_[3], "an elementary tag");
      const long long nodes = cursor_.integerIn(tokens_[4], 0, kMaxCount, "a node count");
      if (static_cast<long long>(tokens_.size()) - 5 != nodes)
        cursor_.fail("element " + std::to_string(tag) + " declares " + std::to_string(nodes) +
                     " nodes but lists " + std::to_string(tokens_.size() - 5));
      addElement(tag, type, tokens_.data() + 5, tokens_.size() - 5, physical, elementary);
    }
    expectEnd("$ELM", "$ENDELM");
  }

  // MSH 2: $Nodes / n / "tag x y z" lines / $EndNodes
  void parseNodesV2() {
    const long long count = countLine("$Nodes", "the number of nodes");
    reserveNodes(count);
    const std::string expected = std::to_string(count) + " nodes";
    for (long long i = 0; i < count; ++i) {
      entryLine("$Nodes", expected, i);
      if (tokens_.size() != 4)
        cursor_.fail("expected \"tag x y z\" for a node, got " + std::to_string(tokens_.size()) +
                     " values");
      addNode(tokens_[0], tokens_[1], tokens_[2], tokens_[3]);
    }
    expectEnd("$Nodes", "$EndNodes");
  }

  // MSH 2: $Elements / n / "tag type tag-count tags... nodes..." lines / $EndElements
  void parseElementsV2() {
    const long long count = countLine("$Elements", "the number of elements");
    const std::string expected = std::to_string(count) + " elements";
    for (long long i = 0; i < count; ++i) {
      entryLine("$Elements", expected, i);
      if (tokens_.size() < 3)
        cursor_.fail("expected \"tag type tag-count tags... nodes...\" for an element, got " +
                     std::to_string(tokens_.size()) + " values");
      const long long tag = cursor_.integerIn(tokens_[0], 1, kMaxTag, "an element tag");
      const long long type = cursor_.integer(tokens_[1], "an element type");
      const long long tags = cursor_.integerIn(tokens_[2], 0, kMaxCount, "a tag count");
      if (static_cast<long long>(tokens_.size()) - 3 < tags)
        cursor_.fail("element " + std::to_string(tag) + " declares " + std::to_string(tags) +
                     " tags but the line has only " + std::to_string(tokens_.size() - 3) +
                     " values after them");
      const int physical = tags > 0 ? tagValue(tokens_[3], "a physical tag") : 0;
      const int elementary = tags > 1 ? tagValue(tokens_[4], "an elementary tag") : 0;
      const std::size_t first = 3 + static_cast<std::size_t>(tags);
      addElement(tag, type, tokens_.data() + first, tokens_.size() - first, physical, elementary);
    }
    expectEnd("$Elements", "$EndElements");
  }

  // MSH 4.1 $Entities: only the first physical tag of each entity is kept.
  void parseEntitiesV4() {
    if (!cursor_.nextLine(tokens_)) cursor_.fail("unexpected end of file in $Entities");
    if (tokens_.size() != 4)
      cursor_.fail("expected \"numPoints numCurves numSurfaces numVolumes\" after $Entities, got " +
                   std::to_string(tokens_.size()) + " values");
    long long counts[4];
    for (int d = 0; d < 4; ++d)
      counts[d] = cursor_.integerIn(tokens_[d], 0, kMaxCount, "a number of entities");
    for (int dim = 0; dim < 4; ++dim) {
      const std::string expected =
          std::to_string(counts[dim]) + " entities of dimension " + std::to_string(dim);
      for (long long i = 0; i < counts[dim]; ++i) {
        entryLine("$Entities", expected, i);
        // points: tag x y z n-physical ...; others: tag min(3) max(3) n-physical ...
        const std::size_t at = dim == 0 ? 4 : 7;
        if (tokens_.size() <= at)
          cursor_.fail("expected at least " + std::to_string(at + 1) +
                       " values for an entity of dimension " + std::to_string(dim) + ", got " +
                       std::to_string(tokens_.size()));
        const int tag = tagValue(tokens_[0], "an entity tag");
        const long long physicals =
            cursor_.integerIn(tokens_[at], 0, kMaxCount, "a number of physical tags");
        if (static_cast<long long>(tokens_.size() - at - 1) < physicals)
          cursor_.fail("entity " + std::to_string(tag) + " declares " + std::to_string(physicals) +
                       " physical tags but lists fewer");
        entity_physical_[{dim, tag}] =
            physicals > 0 ? tagValue(tokens_[at + 1], "a physical tag") : 0;
      }
    }
    expectEnd("$Entities", "$EndEntities");
  }

  // MSH 4.1 $Nodes: header, then blocks "dim entity parametric n", n tag lines, n coordinate lines.
  void parseNodesV4() {
    if (!cursor_.nextLine(tokens_)) cursor_.fail("unexpected end of file in $Nodes");
    const int header_line = cursor_.line();
    if (tokens_.size() != 4)
      cursor_.fail(
          "expected \"numEntityBlocks numNodes minNodeTag maxNodeTag\" after $Nodes, got " +
          std::to_string(tokens_.size()) + " values");
    const long long blocks = cursor_.integerIn(tokens_[0], 0, kMaxCount, "the number of blocks");
    const long long count = cursor_.integerIn(tokens_[1], 0, kMaxCount, "the number of nodes");
    reserveNodes(count);
    long long total = 0;
    std::vector<std::string> tags;
    for (long long b = 0; b < blocks; ++b) {
      entryLine("$Nodes", std::to_string(blocks) + " entity blocks", b);
      if (tokens_.size() != 4)
        cursor_.fail(
            "expected \"entityDim entityTag parametric numNodesInBlock\" for a node block, got " +
            std::to_string(tokens_.size()) + " values");
      const long long dim = cursor_.integerIn(tokens_[0], 0, 3, "an entity dimension");
      const long long parametric = cursor_.integerIn(tokens_[2], 0, 1, "the parametric flag");
      const long long n = cursor_.integerIn(tokens_[3], 0, kMaxCount, "a number of nodes");
      const std::string expected = std::to_string(n) + " nodes in the block";
      tags.clear();
      for (long long i = 0; i < n; ++i) {
        entryLine("$Nodes", expected, i);
        if (tokens_.size() != 1)
          cursor_.fail("expected one node tag per line, got " + std::to_string(tokens_.size()) +
                       " values");
        tags.emplace_back(tokens_[0]);
      }
      const std::size_t values = 3 + (parametric ? static_cast<std::size_t>(dim) : 0);
      for (long long i = 0; i < n; ++i) {
        entryLine("$Nodes", std::to_string(n) + " node coordinates in the block", i);
        if (tokens_.size() != values)
          cursor_.fail("expected " + std::to_string(values) + " coordinates for node " + tags[i] +
                       ", got " + std::to_string(tokens_.size()));
        addNode(tags[i], tokens_[0], tokens_[1], tokens_[2]);
      }
      total += n;
    }
    if (total != count)
      cursor_.failAt(header_line, "$Nodes declares " + std::to_string(count) +
                                      " nodes, but its blocks hold " + std::to_string(total));
    expectEnd("$Nodes", "$EndNodes");
  }

  // MSH 4.1 $Elements: header, then blocks "dim entity type n" and n lines "tag nodes...".
  void parseElementsV4() {
    if (!cursor_.nextLine(tokens_)) cursor_.fail("unexpected end of file in $Elements");
    const int header_line = cursor_.line();
    if (tokens_.size() != 4)
      cursor_.fail(
          "expected \"numEntityBlocks numElements minElementTag maxElementTag\" after "
          "$Elements, got " +
          std::to_string(tokens_.size()) + " values");
    const long long blocks = cursor_.integerIn(tokens_[0], 0, kMaxCount, "the number of blocks");
    const long long count = cursor_.integerIn(tokens_[1], 0, kMaxCount, "the number of elements");
    long long total = 0;
    for (long long b = 0; b < blocks; ++b) {
      entryLine("$Elements", std::to_string(blocks) + " entity blocks", b);
      if (tokens_.size() != 4)
        cursor_.fail(
            "expected \"entityDim entityTag elementType numElementsInBlock\" for an element "
            "block, got " +
            std::to_string(tokens_.size()) + " values");
      const int dim = static_cast<int>(cursor_.integerIn(tokens_[0], 0, 3, "an entity dimension"));
      const int entity = tagValue(tokens_[1], "an entity tag");
      const long long type = cursor_.integer(tokens_[2], "an element type");
      const long long n = cursor_.integerIn(tokens_[3], 0, kMaxCount, "a number of elements");
      ElementType info{};
      if (!supportedType(type, info)) cursor_.fail(unsupportedTypeMessage(type));
      auto it = entity_physical_.find({dim, entity});
      const int physical = it == entity_physical_.end() ? 0 : it->second;
      const std::string expected = std::to_string(n) + " elements in the block";
      for (long long i = 0; i < n; ++i) {
        entryLine("$Elements", expected, i);
        const long long tag = cursor_.integerIn(tokens_[0], 1, kMaxTag, "an element tag");
        addElement(tag, type, tokens_.data() + 1, tokens_.size() - 1, physical, entity);
      }
      total += n;
    }
    if (total != count)
      cursor_.failAt(header_line, "$Elements declares " + std::to_string(count) +
                                      " elements, but its blocks hold " + std::to_string(total));
    expectEnd("$Elements", "$EndElements");
  }

  MeshTextCursor cursor_;
  MeshData& out_;
  long long text_size_;
  int version_ = 0;
  bool have_nodes_ = false;
  std::vector<std::string_view> tokens_;
  std::unordered_map<long long, Index> node_index_;
  std::map<std::pair<int, int>, int> entity_physical_;
};

}  // namespace

bool MeshGmshLoader::read(const std::string& path, MeshData& out, std::string& error) const {
  return readGmshFile(path, out, error);
}

bool readGmshFile(const std::string& path, MeshData& out, std::string& error) {
  std::string content;
  if (!readWholeFile(path, content, error)) return false;
  try {
    GmshParser(content, path, out).parse();
  } catch (const MeshFileError& e) {
    error = e.what();
    return false;
  }
  return true;
}

}  // namespace haystack::components
