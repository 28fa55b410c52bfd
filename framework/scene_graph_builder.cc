#include "framework/scene_graph_builder.h"

#include <charconv>
#include <cstdio>
#include <sstream>

#include "framework/error.h"
#include "framework/xml_writer.h"

namespace haystack {

namespace {

constexpr std::size_t kColumns = 100;  // where a component's attributes and comments wrap

/// The exponent as people write it: "1e-8", "7.5e10" (to_chars and printf write "1e-08",
/// "7.5e+10").
std::string tidyExponent(std::string text) {
  const std::size_t e = text.find('e');
  if (e == std::string::npos) return text;
  std::size_t digits = e + 1;
  if (text[digits] == '+') text.erase(digits, 1);
  if (text[digits] == '-') ++digits;
  while (digits + 1 < text.size() && text[digits] == '0') text.erase(digits, 1);
  return text;
}

std::string shortest(double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  return tidyExponent(std::string(text, result.ptr));
}

void setOnce(std::vector<std::pair<std::string, std::string>>& attributes,
             const std::string& attribute, const std::string& value) {
  for (const auto& [name, text] : attributes)
    HAYSTACK_ASSERT(name != attribute, "scene builder: attribute '" + attribute + "' set twice");
  attributes.emplace_back(attribute, value);
}

void checkComment(const std::string& text) {
  HAYSTACK_ASSERT(text.find("--") == std::string::npos,
                  "scene builder: \"--\" in an XML comment: " + text);
}

}  // namespace

SceneValue::SceneValue(double value) : text_(shortest(value)) {}

SceneValue::SceneValue(const Vec3& value) {
  for (int k = 0; k < 3; ++k) append(shortest(value[k]));
}

SceneValue::SceneValue(const std::vector<double>& values) {
  for (double v : values) append(shortest(v));
}

SceneValue::SceneValue(const std::vector<Vec3>& values) {
  for (const Vec3& v : values)
    for (int k = 0; k < 3; ++k) append(shortest(v[k]));
}

SceneValue::SceneValue(const std::vector<Index>& values) {
  for (Index v : values) append(std::to_string(v));
}

SceneValue::SceneValue(const std::vector<int>& values) {
  for (int v : values) append(std::to_string(v));
}

SceneValue SceneValue::number(double value, int digits) {
  HAYSTACK_ASSERT(digits >= 1 && digits <= 17, "scene builder: 1 to 17 significant digits");
  char text[64];
  std::snprintf(text, sizeof text, "%.*g", digits, value);
  SceneValue out;
  out.text_ = tidyExponent(text);
  return out;
}

SceneValue SceneValue::number(const Vec3& value, int digits) {
  SceneValue out;
  for (int k = 0; k < 3; ++k) out.append(number(value[k], digits).text());
  return out;
}

void SceneValue::append(const std::string& word) {
  if (!text_.empty()) text_ += ' ';
  text_ += word;
}

SceneComponentBuilder& SceneComponentBuilder::set(const std::string& attribute,
                                                  const SceneValue& value) {
  setOnce(attributes_, attribute, value.text());
  return *this;
}

SceneComponentBuilder& SceneComponentBuilder::set(const SceneAttributes& attributes) {
  for (const auto& [attribute, value] : attributes) set(attribute, value);
  return *this;
}

SceneNodeBuilder::SceneNodeBuilder(const std::string& name) {
  attributes_.emplace_back("name", name);
}

SceneNodeBuilder& SceneNodeBuilder::set(const std::string& attribute, const SceneValue& value) {
  setOnce(attributes_, attribute, value.text());
  return *this;
}

SceneNodeBuilder& SceneNodeBuilder::set(const SceneAttributes& attributes) {
  for (const auto& [attribute, value] : attributes) set(attribute, value);
  return *this;
}

SceneComponentBuilder& SceneNodeBuilder::add(const std::string& class_name,
                                             const std::string& name) {
  Item item;
  item.component = std::make_unique<SceneComponentBuilder>(class_name);
  if (!name.empty()) item.component->set("name", name);
  items_.push_back(std::move(item));
  return *items_.back().component;
}

SceneNodeBuilder& SceneNodeBuilder::child(const std::string& name) {
  Item item;
  item.node.reset(new SceneNodeBuilder(name));
  items_.push_back(std::move(item));
  return *items_.back().node;
}

SceneNodeBuilder& SceneNodeBuilder::comment(const std::string& text) {
  checkComment(text);
  Item item;
  item.comment = text;
  items_.push_back(std::move(item));
  return *this;
}

/// Writes the text and builds the element tree together, so that the tree's line numbers are
/// those of the text.
class SceneGraphWriter {
 public:
  void comment(const std::string& text, std::size_t indent) {
    // Words wrapped at kColumns, continuation lines under the first word.
    std::istringstream words(text);
    std::string line = std::string(indent, ' ') + "<!--", word;
    const std::size_t hanging = indent + 5;
    bool first = true;
    while (words >> word) {
      if (!first && line.size() + 1 + word.size() > kColumns - 4) {
        emitLine(line);
        line = std::string(hanging - 1, ' ');
      }
      line += ' ' + word;
      first = false;
    }
    emitLine(line + " -->");
  }

  SceneElement node(const SceneNodeBuilder& node, std::size_t indent) {
    SceneElement element;
    open(element, "Node", node.attributes_, indent);
    if (node.items_.empty()) {
      emitLine(current_ + "/>");
      return element;
    }
    emitLine(current_ + ">");
    for (const auto& item : node.items_) {
      if (item.component) {
        SceneElement child;
        open(child, item.component->class_name_, item.component->attributes_, indent + 2);
        emitLine(current_ + "/>");
        element.children.push_back(std::move(child));
      } else if (item.node) {
        element.children.push_back(this->node(*item.node, indent + 2));
      } else {
        comment(item.comment, indent + 2);
      }
    }
    emitLine(std::string(indent, ' ') + "</Node>");
    return element;
  }

  void emitLine(const std::string& line) {
    text_ += line;
    text_ += '\n';
    ++line_;
    current_.clear();
  }
  const std::string& text() const { return text_; }

 private:
  /// Starts `<tag a="..." ...` in current_, wrapping the attributes under the first one.
  void open(SceneElement& element, const std::string& tag,
            const std::vector<std::pair<std::string, std::string>>& attributes,
            std::size_t indent) {
    element.tag = tag;
    element.line = line_;
    current_ = std::string(indent, ' ') + "<" + tag;
    const std::size_t hanging = current_.size() + 1;
    for (std::size_t i = 0; i < attributes.size(); ++i) {
      const auto& [name, value] = attributes[i];
      const std::string piece = name + "=\"" + xmlEscaped(value) + "\"";
      if (i > 0 && current_.size() + 1 + piece.size() + 2 > kColumns) {
        emitLine(current_);
        current_ = std::string(hanging - 1, ' ');
      }
      current_ += ' ' + piece;
      element.attributes.push_back({name, value, line_});
    }
  }

  std::string text_;
  std::string current_;  // the line being written
  int line_ = 1;         // of current_
};

SceneGraphBuilder::SceneGraphBuilder() : root_(new SceneNodeBuilder("root")) {}

SceneGraphBuilder& SceneGraphBuilder::comment(const std::string& text) {
  checkComment(text);
  comments_.push_back(text);
  return *this;
}

SceneElement SceneGraphBuilder::write(SceneGraphWriter& writer) const {
  writer.emitLine("<?xml version=\"1.0\"?>");
  for (const std::string& c : comments_) writer.comment(c, 0);
  return writer.node(*root_, 0);
}

std::string SceneGraphBuilder::xml() const {
  SceneGraphWriter writer;
  write(writer);
  return writer.text();
}

SceneDescription SceneGraphBuilder::description(const std::string& file_label) const {
  SceneGraphWriter writer;
  SceneDescription out;
  out.file = file_label;
  out.root = write(writer);
  return out;
}

}  // namespace haystack
