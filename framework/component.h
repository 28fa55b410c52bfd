#pragma once

#include <string>

#include "framework/data.h"
#include "framework/data_owner.h"
#include "framework/diagnostics.h"
#include "framework/link.h"
#include "framework/state_archive.h"

namespace haystack {

class Node;

/// The base of every scene object (SOFA's BaseObject): a named object with Data fields and
/// links, attached to a node.
///
/// Lifecycle: created by the factory, fields set from the scene, links resolved, then init()
/// (in scene order, so a loader is ready before those that read it), steps, reset() back to the
/// state right after init(), and reinit() after a field was edited from code.
/// Parameters are not to be changed outside reinit(); mutable simulation state lives in members
/// that reset() restores.
class Component : public DataOwner {
 public:
  Component();
  ~Component() override;

  const std::string& name() const { return name_; }
  void setName(std::string name) { name_ = std::move(name); }
  /// The class name as registered in the factory, e.g. "TetrahedronFEMForceField".
  const std::string& className() const { return class_name_; }
  /// The template it was created with ("Vec3d", "Rigid3d"), or "" for untemplated classes.
  const std::string& templateName() const { return template_name_; }
  void setClassName(std::string class_name, std::string template_name) {
    class_name_ = std::move(class_name);
    template_name_ = std::move(template_name);
  }

  Node* node() const { return node_; }
  void attachTo(Node* node) { node_ = node; }

  std::string describe() const override;
  std::string path() const override;

  /// Prepares the component from its fields; report problems with error(), do not throw.
  virtual void init() {}
  /// Called after every component's init(), children before parents: for objects that need the
  /// finished graph (a solver gathering the states of its subtree).
  virtual void bwdInit() {}
  /// Applies an edit of its fields made from code. By default, init() again.
  virtual void reinit() { init(); }
  /// Returns the mutable state to what it was right after init().
  virtual void reset() {}
  /// Copies the mutable state (what stepping changes and reset() returns to; not the Data
  /// parameters) into `out`, so that restoreState() brings it back later, in this object or in
  /// the same component of another instance of the scene. Stateless components write nothing.
  virtual void saveState(StateArchive& /*out*/) const {}
  /// Takes back a state written by saveState(), reading in the order it was written.
  virtual void restoreState(const StateArchive& /*in*/) {}
  /// Called by the animation loop at the start and at the end of each time step.
  virtual void onBeginStep(double /*time*/, double /*dt*/) {}
  virtual void onEndStep(double /*time*/, double /*dt*/) {}

  /// Reports a problem with this component (or one of its fields) at its source line.
  void error(const std::string& message) const;
  void error(const BaseData& field, const std::string& message) const;
  void error(const BaseLink& link, const std::string& message) const;
  void warning(const std::string& message) const;
  void info(const std::string& message) const;
  /// The file named by `field` (relative to the scene file's folder or the working directory,
  /// Node::resolveFile), checked to exist and not to be a folder; "" after reporting on `field`
  /// that it does not ("cannot find the <kind> file ..., looked in ..."). kind: "mesh", "URDF".
  std::string findInputFile(const Data<std::string>& field, const std::string& kind) const;
  /// Number of errors reported through this component since it was created.
  int errorCount() const { return error_count_; }

 private:
  void report(Severity severity, const std::string& message) const;

  std::string name_;
  std::string class_name_;

 protected:
  // Attributes every SOFA object has; accepted so scenes load, not used.
  Data<bool> print_log_{this, "printLog", false, "", "SOFA's verbose flag (accepted, not used)"};
  Data<bool> listening_{this, "listening", false, "", "SOFA's event flag (accepted, not used)"};
  Data<std::vector<std::string>> tags_{this, "tags", {}, "", "tags (accepted, not used)"};

 private:
  std::string template_name_;
  Node* node_ = nullptr;
  mutable int error_count_ = 0;
};

}  // namespace haystack
