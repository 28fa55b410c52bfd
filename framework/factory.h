#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "framework/component.h"

namespace haystack {

/// Creates components by class name and template, as the scene loader asks for them.
/// Registration is explicit: each category of components has a function that registers its
/// classes, and the program calls those it wants (see components/register_components.h).
class Factory {
 public:
  using Creator = std::function<std::unique_ptr<Component>()>;

  struct Entry {
    std::string class_name;
    std::string description;
    /// Templates and their creators; the key "" holds an untemplated class.
    std::map<std::string, Creator> creators;
    std::string default_template;
  };

  /// Registers `class_name` for `template_name` ("" for untemplated classes). The first template
  /// registered for a class is its default.
  void add(const std::string& class_name, const std::string& template_name, Creator creator,
           const std::string& description = "");
  template <class T>
  void add(const std::string& class_name, const std::string& template_name = "",
           const std::string& description = "") {
    add(
        class_name, template_name, [] { return std::unique_ptr<Component>(new T()); }, description);
  }
  /// Another name for a registered class (SOFA's older or newer names).
  void addAlias(const std::string& alias, const std::string& class_name);
  /// Another spelling of a template ("Vec3" for "Vec3d").
  void addTemplateAlias(const std::string& alias, const std::string& template_name);
  /// A SOFA class that carries no simulation meaning here (visual, GUI): accepted and ignored.
  void addIgnored(const std::string& class_name, const std::string& reason);

  bool isIgnored(const std::string& class_name, std::string* reason = nullptr) const;
  /// Attributes SOFA's `class_name` accepts that have no effect in a headless simulation
  /// (drawing, GUI, bookkeeping): accepted, reported once as information with `reason`.
  /// `class_name` "" names every component, "Node" the nodes.
  void addInertAttributes(const std::string& class_name, const std::vector<std::string>& names,
                          const std::string& reason);
  /// Whether `attribute` of `class_name` (or of every component) is one; `reason` says why.
  bool isInertAttribute(const std::string& class_name, const std::string& attribute,
                        std::string* reason = nullptr) const;
  /// The inert attributes of `class_name` and of every component (for suggestions).
  std::vector<std::string> inertAttributeNames(const std::string& class_name) const;
  /// Attributes SOFA's `class_name` accepts whose other values are not implemented here:
  /// accepted at SOFA's default (`names` maps each to its default as written, compared word by
  /// word, booleans as 0/1), reported once as information; any other value is an error that
  /// says `reason`.
  void addDefaultOnlyAttributes(const std::string& class_name,
                                const std::map<std::string, std::string>& names,
                                const std::string& reason);
  /// Whether `attribute` of `class_name` (or of every component) is one; sets its default and
  /// the reason.
  bool isDefaultOnlyAttribute(const std::string& class_name, const std::string& attribute,
                              std::string* default_value, std::string* reason) const;
  /// The entry for a class or alias; nullptr when unknown.
  const Entry* find(const std::string& class_name) const;
  /// The canonical spelling of a template, resolving aliases.
  std::string canonicalTemplate(const std::string& template_name) const;
  bool hasTemplate(const std::string& class_name, const std::string& template_name) const;

  /// Creates a component. `template_name` may be empty: then `context_template` (the template of
  /// the node's mechanical state) is used when the class has it, else the default template.
  /// On failure returns nullptr and sets `error` to a complete phrase with a suggestion.
  std::unique_ptr<Component> create(const std::string& class_name, const std::string& template_name,
                                    const std::string& context_template, std::string& error) const;

  /// All class names, aliases and ignored names (for suggestions and `haystack list`).
  std::vector<std::string> knownNames() const;
  const std::map<std::string, Entry>& entries() const { return entries_; }
  const std::map<std::string, std::string>& aliases() const { return aliases_; }

 private:
  std::map<std::string, Entry> entries_;
  std::map<std::string, std::string> aliases_;
  std::map<std::string, std::string> template_aliases_;
  std::map<std::string, std::string> ignored_;
  std::map<std::pair<std::string, std::string>, std::string> inert_attributes_;
  std::map<std::pair<std::string, std::string>, std::pair<std::string, std::string>>
      default_only_attributes_;  // (class, attribute) → (default, reason)
};

}  // namespace haystack
