#pragma once

// Writing XML: the escapes of attribute values and a streaming writer of elements, for the files
// Haystack writes (VTK's .vtu and .pvd); scenes are written by SceneGraphBuilder, on the same
// escapes.

#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace haystack {

/// `text` with &, <, > and " escaped, for an attribute value or character data.
std::string xmlEscaped(const std::string& text);

/// Attributes in the order written: (name, value as text).
using XmlAttributes = std::vector<std::pair<std::string, std::string>>;

/// Writes an XML document to a stream as it goes (a file of millions of numbers is not held in
/// memory): the declaration, then elements indented two spaces a level, attribute values
/// escaped. Character data (numbers, base64) is written by the caller after indentation().
///
///   XmlWriter xml(out);
///   xml.open("VTKFile", {{"type", "Collection"}});
///   xml.element("DataSet", {{"file", "a.vtu"}});
///   xml.close();
class XmlWriter {
 public:
  /// Writes the declaration.
  explicit XmlWriter(std::ostream& out);
  XmlWriter(const XmlWriter&) = delete;
  XmlWriter& operator=(const XmlWriter&) = delete;

  /// `<!-- text -->` on its own line; a "--" in `text` (not allowed in a comment) is written
  /// "- -".
  void comment(const std::string& text);
  /// `<tag a="...">`: the following elements are its children, until close().
  void open(const std::string& tag, const XmlAttributes& attributes = {});
  /// `<tag a="..."/>`.
  void element(const std::string& tag, const XmlAttributes& attributes = {});
  /// `</tag>` of the element opened last.
  void close();
  /// Starts a line of character data inside the element opened last: writes its indentation
  /// and returns the stream; the caller ends the line with '\n'.
  std::ostream& text();

 private:
  void start(const std::string& tag, const XmlAttributes& attributes);
  std::ostream& out_;
  std::vector<std::string> open_;  // the tags not closed yet, outermost first
};

}  // namespace haystack
