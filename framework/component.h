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
/// (in scene order, so a loader is ready before those that read it), steps, and reinit() after a
/// field was edited from code. At the end of init() and reinit() the scene saves every
/// component's state (saveState); Scene::reset() restores that snapshot (restoreState): there is
/// no per-component reset.
///
/// What a component holds is one of three kinds (as MuJoCo's mjModel/mjData, Drake's Context):
/// - parameters: the Data fields and what init() derives from them and from the meshes (rest
///   shapes, rest stiffness, masses, bindings). Constant between init()/reinit() calls; never
///   saved.
/// - state: whatever step() changes and a later step reads, or that a caller observes after a
///   step (positions and every deriv vector, element rotations, constraint points and warm
///   starts, counters, numeric factorisations in use, the controller's depth and status, what
///   an exporter has written). saveState() copies all of it and restoreState() brings it back
///   exactly: stepping on from a restored state gives the same bits as stepping on from where
///   it was saved, in this instance or in another instance of the same scene description.
///   Immutable objects (a numeric factor never modified once made) may be shared with the
///   archive instead of copied; the component then copies before it changes one (see
///   SparseLDLSolver).
/// - caches: derived from parameters and state, kept or rebuilt at will, never changing a
///   result: a solver's symbolic analysis for a sparsity pattern, a grid over an obstacle's
///   triangles, the assembly pattern of a matrix, scratch vectors, a step's intermediate
///   results that the next step rebuilds before reading them (the animation loop's last rows,
///   W and λ, which read as before the first step after a restore). Not saved; restoreState()
///   keeps them (or drops those that would no longer be valid), so a restore is cheap and the
///   symbolic analysis survives reset().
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
  /// Copies the state (see above; not the parameters, not the caches) into `out`, so that
  /// restoreState() brings it back later, in this object or in the same component of another
  /// instance of the scene. Stateless components write nothing.
  virtual void saveState(StateArchive& /*out*/) const {}
  /// Takes back a state written by saveState() (of this component or of its counterpart in
  /// another instance), reading in the order it was written; afterwards the component is as it
  /// was when the state was saved, as far as any later step or accessor can tell.
  virtual void restoreState(const StateArchive& /*in*/) {}
  /// Called by the animation loop at the start and at the end of each time step.
  virtual void onBeginStep(double /*time*/, double /*dt*/) {}
  virtual void onEndStep(double /*time*/, double /*dt*/) {}
  /// Called once every component's onEndStep() has run: for observers that must see the whole
  /// step's results whatever their place in the scene (a publisher after the controller's status).
  virtual void onStepCompleted(double /*time*/, double /*dt*/) {}
  /// Called once when the scene is destroyed, before any component is (SOFA's cleanup()): for
  /// work at the end of a run, such as an exporter's last file. Report problems with error().
  virtual void cleanup() {}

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
