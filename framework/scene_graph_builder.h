#pragma once

#include <array>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "framework/scene_loader.h"
#include "framework/types.h"

namespace haystack {

class SceneGraphWriter;  // scene_graph_builder.cc

/// The text of one attribute value, formatted from its C++ type as the scene loader reads it:
/// numbers in the shortest form that reads back to the same double (or with a given number of
/// significant digits), booleans as SOFA writes them ("true", "false"), vectors and lists
/// separated by spaces, text as it is.
class SceneValue {
 public:
  SceneValue(const char* text) : text_(text) {}  // NOLINT: implicit on purpose
  SceneValue(std::string text) : text_(std::move(text)) {}
  SceneValue(double value);
  SceneValue(bool value) : text_(value ? "true" : "false") {}
  template <class T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  SceneValue(T value) : text_(std::to_string(value)) {}
  SceneValue(const Vec3& value);
  SceneValue(const std::vector<double>& values);
  SceneValue(const std::vector<Vec3>& values);
  SceneValue(const std::vector<Index>& values);
  SceneValue(const std::vector<int>& values);
  template <std::size_t N>
  SceneValue(const std::vector<std::array<Index, N>>& cells) {
    for (const auto& cell : cells)
      for (Index i : cell) append(std::to_string(i));
  }

  /// `value` with `digits` significant digits (printf's %.<digits>g), 1 ≤ digits ≤ 17: for
  /// files whose numbers are rounded on purpose.
  static SceneValue number(double value, int digits);
  /// The same for each coordinate.
  static SceneValue number(const Vec3& value, int digits);

  const std::string& text() const { return text_; }

 private:
  SceneValue() = default;
  void append(const std::string& word);
  std::string text_;
};

/// Attributes as data, in the order to write them: `{{"iterations", 25}, {"tolerance", 1e-9}}`.
using SceneAttributes = std::vector<std::pair<std::string, SceneValue>>;

/// One component of a node being built: its class and its attributes, in the order set.
class SceneComponentBuilder {
 public:
  explicit SceneComponentBuilder(std::string class_name) : class_name_(std::move(class_name)) {}
  /// Sets an attribute; each at most once (aborts otherwise: a builder's own mistake).
  SceneComponentBuilder& set(const std::string& attribute, const SceneValue& value);
  /// Sets each of `attributes` in turn.
  SceneComponentBuilder& set(const SceneAttributes& attributes);

 private:
  friend class SceneGraphWriter;
  std::string class_name_;
  std::vector<std::pair<std::string, std::string>> attributes_;
};

/// One node being built: its attributes, then its components, comments and child nodes in the
/// order added (the order in which the scene loader creates and initialises them).
class SceneNodeBuilder {
 public:
  /// Sets an attribute of the node (dt, gravity...); each at most once. The name is set by the
  /// parent's child().
  SceneNodeBuilder& set(const std::string& attribute, const SceneValue& value);
  SceneNodeBuilder& set(const SceneAttributes& attributes);
  /// Adds a component of `class_name`, named `name` unless it is empty.
  SceneComponentBuilder& add(const std::string& class_name, const std::string& name = "");
  /// Adds a child node named `name`.
  SceneNodeBuilder& child(const std::string& name);
  /// Adds an XML comment (written in xml(), not in description()); no "--" in it.
  SceneNodeBuilder& comment(const std::string& text);

 private:
  friend class SceneGraphBuilder;
  friend class SceneGraphWriter;
  explicit SceneNodeBuilder(const std::string& name);
  struct Item {
    std::unique_ptr<SceneComponentBuilder> component;
    std::unique_ptr<SceneNodeBuilder> node;
    std::string comment;
  };
  std::vector<std::pair<std::string, std::string>> attributes_;
  std::vector<Item> items_;
};

/// A scene built in code (nodes, components, attributes with their types), instead of XML text
/// put together from strings: it writes the XML (SOFA's syntax, for a file) and gives the
/// element tree that instantiateScene builds directly, the two the same scene.
///
///   SceneGraphBuilder scene;
///   scene.root().set("dt", 0.01).set("gravity", Vec3(0, 0, -9.81));
///   SceneNodeBuilder& body = scene.root().child("body");
///   body.add("EulerImplicitSolver").set("rayleighMass", 0.1);
///   body.add("MechanicalObject", "dofs").set("position", points);
///   auto instance = instantiateScene(scene.description("body.scn"), factory);
class SceneGraphBuilder {
 public:
  /// A scene whose root node is named "root".
  SceneGraphBuilder();
  SceneNodeBuilder& root() { return *root_; }
  /// A comment at the top of the file (no "--" in it).
  SceneGraphBuilder& comment(const std::string& text);

  /// The XML text: a declaration, the comments, a node's content indented two spaces deeper
  /// than it, a component's attributes wrapped under its first one beyond 100 columns,
  /// values escaped for XML.
  std::string xml() const;
  /// The element tree of xml() (same elements, attributes and line numbers), for
  /// instantiateScene; `file_label` names the scene in messages.
  SceneDescription description(const std::string& file_label) const;

 private:
  /// Writes the whole scene into `writer`; returns the root's element.
  SceneElement write(SceneGraphWriter& writer) const;

  std::unique_ptr<SceneNodeBuilder> root_;
  std::vector<std::string> comments_;
};

}  // namespace haystack
