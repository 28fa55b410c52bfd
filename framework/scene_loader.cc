#include "framework/scene_loader.h"

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <tinyxml2.h>

#include "framework/base_animation_loop.h"
#include "framework/base_mechanical_state.h"
#include "framework/string_distance.h"

namespace haystack {

namespace {

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

bool isNameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == ':' ||
         c == '.';
}

/// tinyxml2 gives the line of an element only: find the line where an attribute is written.
int attributeLine(const std::vector<std::string>& lines, int element_line,
                  const std::string& name) {
  for (int l = element_line;
       l >= 1 && l <= static_cast<int>(lines.size()) && l < element_line + 200; ++l) {
    const std::string& text = lines[l - 1];
    std::size_t pos = 0;
    while ((pos = text.find(name, pos)) != std::string::npos) {
      const bool starts = pos == 0 || !isNameChar(text[pos - 1]);
      std::size_t after = pos + name.size();
      while (after < text.size() && std::isspace(static_cast<unsigned char>(text[after]))) ++after;
      if (starts && after < text.size() && text[after] == '=') return l;
      pos += name.size();
    }
  }
  return element_line;
}

/// tinyxml2's error in words, with its detail (which element or attribute) when it gives one.
std::string describeXmlError(const tinyxml2::XMLDocument& document) {
  std::string what;
  switch (document.ErrorID()) {
    case tinyxml2::XML_ERROR_MISMATCHED_ELEMENT:
      what = "mismatched end tag";
      break;
    case tinyxml2::XML_ERROR_PARSING_ELEMENT:
      what = "cannot read an element";
      break;
    case tinyxml2::XML_ERROR_PARSING_ATTRIBUTE:
      what = "cannot read an attribute (quotes?)";
      break;
    case tinyxml2::XML_ERROR_EMPTY_DOCUMENT:
      what = "the document is empty";
      break;
    case tinyxml2::XML_ERROR_PARSING_COMMENT:
      what = "unterminated comment";
      break;
    case tinyxml2::XML_ERROR_PARSING_TEXT:
      what = "cannot read text";
      break;
    case tinyxml2::XML_ERROR_PARSING_DECLARATION:
      what = "cannot read the declaration";
      break;
    default:
      what = document.ErrorIDToName(document.ErrorID());
  }
  // ErrorStr() is "Error=NAME ErrorID=N (0xN) Line number=L: detail"; keep the detail.
  const std::string full = document.ErrorStr() ? document.ErrorStr() : "";
  const std::size_t colon = full.find(": ");
  if (colon != std::string::npos && colon + 2 < full.size())
    what += " (" + full.substr(colon + 2) + ")";
  return what;
}

/// Whether two attribute values say the same: word by word, numbers by value, booleans as 0/1.
bool sameWords(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::vector<std::string> wa, wb;
  for (std::string w; sa >> w;) wa.push_back(w);
  for (std::string w; sb >> w;) wb.push_back(w);
  if (wa.size() != wb.size()) return false;
  auto normal = [](const std::string& w) -> std::string {
    if (w == "true" || w == "True") return "1";
    if (w == "false" || w == "False") return "0";
    return w;
  };
  for (std::size_t i = 0; i < wa.size(); ++i) {
    const std::string x = normal(wa[i]), y = normal(wb[i]);
    if (x == y) continue;
    char* end_x = nullptr;
    char* end_y = nullptr;
    const double vx = std::strtod(x.c_str(), &end_x), vy = std::strtod(y.c_str(), &end_y);
    if (*end_x != '\0' || *end_y != '\0' || end_x == x.c_str() || vx != vy) return false;
  }
  return true;
}

SceneElement convert(const tinyxml2::XMLElement& xml, const std::vector<std::string>& lines) {
  SceneElement element;
  element.tag = xml.Name();
  element.line = xml.GetLineNum();
  for (const auto* a = xml.FirstAttribute(); a; a = a->Next())
    element.attributes.push_back(
        {a->Name(), a->Value(), attributeLine(lines, element.line, a->Name())});
  for (const auto* child = xml.FirstChildElement(); child; child = child->NextSiblingElement())
    element.children.push_back(convert(*child, lines));
  return element;
}

class Builder {
 public:
  Builder(const SceneDescription& description, const Factory& factory, Scene& scene)
      : description_(description), factory_(factory), scene_(scene) {}

  void build() {
    applyAttributes(scene_.root(), description_.root, nullptr);
    buildChildren(scene_.root(), description_.root);
  }

 private:
  SourceLocation at(int line) const { return {description_.file, line}; }

  void error(int line, const std::string& subject, const std::string& message) {
    scene_.diagnostics().report({Severity::kError, at(line), subject, "", message});
  }

  void buildChildren(Node& node, const SceneElement& element) {
    for (const auto& child : element.children) {
      if (child.tag == "Node") {
        std::string name = "node";
        for (const auto& a : child.attributes)
          if (a.name == "name") name = a.value;
        for (const auto& existing : node.children())
          if (existing->name() == name)
            error(child.line, "Node '" + name + "'",
                  "a node named '" + name + "' already exists in " + node.path());
        Node& sub = node.addChild(name);
        sub.setSource(at(child.line));
        applyAttributes(sub, child, nullptr);
        buildChildren(sub, child);
      } else {
        buildComponent(node, child, element);
      }
    }
  }

  std::string contextTemplate(const Node& node) const {
    for (const Node* n = &node; n; n = n->parent())
      if (const auto* state = n->get<BaseMechanicalState>()) return state->templateName();
    return "";
  }

  static std::string attribute(const SceneElement& element, const std::string& name) {
    for (const auto& a : element.attributes)
      if (a.name == name) return a.value;
    return "";
  }

  /// The ignored component (a visual model) that a mapping's output names, or that it maps onto
  /// by default (its node has no MechanicalObject but one); "" if none. Such a mapping only moves
  /// a drawing: it is left out with the visual model.
  std::string visualOutput(const SceneElement& mapping, const SceneElement& parent) const {
    std::string output = attribute(mapping, "output");
    if (output.empty()) output = attribute(mapping, "object2");  // SOFA's older name
    if (!output.empty() && output[0] == '@') output = output.substr(1);
    if (output.rfind("./", 0) == 0) output = output.substr(2);
    // A path to another node is resolved with the links (and fails there when it names a
    // visual model); a name here is a sibling's.
    if (output.find('/') != std::string::npos) return "";
    bool has_state = false;
    std::string visual;
    for (const auto& sibling : parent.children) {
      if (sibling.tag == "MechanicalObject") has_state = true;
      if (sibling.tag == "Node" || !factory_.isIgnored(sibling.tag)) continue;
      const std::string name = attribute(sibling, "name");
      if (!output.empty() && name == output) return sibling.tag + " '" + name + "'";
      if (visual.empty() && sibling.tag.find("Model") != std::string::npos)
        visual = sibling.tag + (name.empty() ? "" : " '" + name + "'");
    }
    return output.empty() && !has_state ? visual : "";
  }

  void buildComponent(Node& node, const SceneElement& element, const SceneElement& parent) {
    std::string reason;
    if (factory_.isIgnored(element.tag, &reason)) {
      if (ignored_reported_.insert(element.tag).second)
        scene_.diagnostics().report({Severity::kInfo, at(element.line), "", "",
                                     "ignoring " + element.tag + " (" + reason + ")"});
      return;
    }
    if (const Factory::Entry* entry = factory_.find(element.tag);
        entry && entry->class_name.size() > 7 &&
        entry->class_name.compare(entry->class_name.size() - 7, 7, "Mapping") == 0) {
      const std::string visual = visualOutput(element, parent);
      if (!visual.empty()) {
        scene_.diagnostics().report({Severity::kInfo, at(element.line), "", "",
                                     "leaving out " + element.tag +
                                         ": it maps onto the visual model " + visual +
                                         ", ignored headless"});
        return;
      }
    }
    std::string template_name, name;
    int template_line = element.line;
    for (const auto& a : element.attributes) {
      if (a.name == "template") {
        template_name = a.value;
        template_line = a.line;
      }
      if (a.name == "name") name = a.value;
    }
    std::string problem;
    auto component = factory_.create(element.tag, template_name, contextTemplate(node), problem);
    if (!component) {
      const bool is_template = problem.rfind("attribute 'template'", 0) == 0;
      error(is_template ? template_line : element.line,
            is_template ? element.tag + (name.empty() ? "" : " '" + name + "'") : "", problem);
      return;
    }
    if (name.empty()) name = defaultName(node, element.tag);
    for (const auto& existing : node.components())
      if (existing->name() == name)
        error(element.line, element.tag + " '" + name + "'",
              "the name '" + name + "' is already used in " + node.path());
    component->setName(name);
    component->setSource(at(element.line));
    Component& added = node.addComponent(std::move(component));
    applyAttributes(added, element, &added);
  }

  std::string defaultName(const Node& node, const std::string& tag) const {
    std::string base = tag;
    if (!base.empty())
      base[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(base[0])));
    std::string name = base;
    for (int k = 2;; ++k) {
      bool used = false;
      for (const auto& c : node.components()) used |= (c->name() == name);
      if (!used) return name;
      name = base + std::to_string(k);
    }
  }

  void applyAttributes(DataOwner& owner, const SceneElement& element, Component* component) {
    for (const auto& a : element.attributes) {
      if (a.name == "template" && component) continue;
      if (a.name == "name") continue;
      if (a.name == "src") {
        owner.setSourceLink(a.value);
        continue;
      }
      if (BaseData* data = owner.findField(a.name)) {
        if (!a.value.empty() && a.value[0] == '@') {
          data->setPendingLink(a.value);
          continue;
        }
        std::string problem;
        if (!data->read(a.value, problem))
          error(a.line, owner.describe(), "attribute '" + a.name + "': " + problem);
        continue;
      }
      if (BaseLink* link = owner.findLink(a.name)) {
        link->setPathText(a.value);
        continue;
      }
      const std::string owner_class = component ? component->className() : "Node";
      std::string reason;
      if (factory_.isInertAttribute(owner_class, a.name, &reason)) {
        if (ignored_reported_.insert(owner_class + "." + a.name).second)
          scene_.diagnostics().report(
              {Severity::kInfo, at(a.line), owner.describe(), "",
               "attribute '" + a.name + "' accepted and ignored (" + reason + ")"});
        continue;
      }
      std::string default_value;
      if (factory_.isDefaultOnlyAttribute(owner_class, a.name, &default_value, &reason)) {
        if (!sameWords(a.value, default_value)) {
          error(a.line, owner.describe(),
                "attribute '" + a.name + "': SOFA's " + a.name + "=\"" + a.value +
                    "\" is not implemented here, only its default \"" + default_value + "\" (" +
                    reason + ")");
        } else if (ignored_reported_.insert(owner_class + "." + a.name).second) {
          scene_.diagnostics().report(
              {Severity::kInfo, at(a.line), owner.describe(), "",
               "attribute '" + a.name + "' accepted at SOFA's default (" + reason + ")"});
        }
        continue;
      }
      std::vector<std::string> names = owner.attributeNames();
      for (auto& inert : factory_.inertAttributeNames(owner_class))
        names.push_back(std::move(inert));
      names.push_back("name");
      if (component) names.push_back("template");
      names.push_back("src");
      error(a.line, owner.describe(),
            "unknown attribute '" + a.name + "'" + didYouMean(a.name, names));
    }
  }

  const SceneDescription& description_;
  const Factory& factory_;
  Scene& scene_;
  std::set<std::string> ignored_reported_;
};

}  // namespace

SceneDescription parseSceneText(const std::string& xml, const std::string& file_label) {
  tinyxml2::XMLDocument document;
  if (document.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw InputError(file_label + ":" + std::to_string(document.ErrorLineNum()) +
                     ": error: malformed XML: " + describeXmlError(document));
  }
  const tinyxml2::XMLElement* root = document.RootElement();
  if (!root) throw InputError(file_label + ":1: error: no root element: expected <Node ...>");
  if (std::string(root->Name()) != "Node") {
    throw InputError(file_label + ":" + std::to_string(root->GetLineNum()) +
                     ": error: the root element is <" + root->Name() + ">, expected <Node>");
  }
  // XML allows one root; tinyxml2 takes the first and would drop the rest unseen.
  if (const tinyxml2::XMLElement* second = root->NextSiblingElement()) {
    throw InputError(file_label + ":" + std::to_string(second->GetLineNum()) +
                     ": error: a second root element <" + second->Name() +
                     ">: a scene has one root <Node> (the first is at line " +
                     std::to_string(root->GetLineNum()) + ")");
  }
  SceneDescription description;
  description.file = file_label;
  description.root = convert(*root, splitLines(xml));
  return description;
}

SceneDescription parseSceneFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": error: cannot open the scene file");
  // Bounded before reading: the text, tinyxml2's copy and the element tree each hold the file.
  std::error_code size_error;
  const auto bytes = std::filesystem::file_size(path, size_error);
  if (!size_error && bytes > kMaxSceneFileBytes)
    throw InputError(path + ": error: the scene file has " + std::to_string(bytes) +
                     " bytes, more than the " + std::to_string(kMaxSceneFileBytes >> 20) +
                     " MiB a scene may have (put large data in mesh files)");
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) throw InputError(path + ": error: cannot read the scene file");
  return parseSceneText(content.str(), path);
}

std::unique_ptr<Scene> instantiateScene(const SceneDescription& description, const Factory& factory,
                                        const SceneOptions& options) {
  auto scene = std::make_unique<Scene>(options.resources, description.file, options.pool);
  scene->root().setSource({description.file, description.root.line});
  Builder builder(description, factory, *scene);
  builder.build();
  if (scene->diagnostics().errorCount() > 0) throw SceneError(scene->diagnostics().formatErrors());
  if (!scene->root().get<BaseAnimationLoop>() && factory.find("DefaultAnimationLoop")) {
    std::string problem;
    auto loop = factory.create("DefaultAnimationLoop", "", "", problem);
    loop->setName("defaultAnimationLoop");
    scene->root().addComponent(std::move(loop));
  }
  if (options.init) scene->init();
  return scene;
}

std::unique_ptr<Scene> loadScene(const std::string& path, const Factory& factory,
                                 const SceneOptions& options) {
  return instantiateScene(parseSceneFile(path), factory, options);
}

}  // namespace haystack
