#include "components/mapping/vec3_mapping.h"

#include <string>

#include "framework/node.h"

namespace haystack::components {

namespace {

/// The first mechanical state of `node`, as a Vec3d state; reports on `mapping` otherwise.
MechanicalState<Vec3Types>* vec3StateOf(const Component& mapping, const Node& node,
                                        const char* which) {
  auto* any = node.get<BaseMechanicalState>();
  if (!any) return nullptr;
  auto* typed = dynamic_cast<MechanicalState<Vec3Types>*>(any);
  if (!typed)
    mapping.error(std::string("the ") + which + " " + any->path() + " is " + any->templateName() +
                  ", expected Vec3d");
  return typed;
}

}  // namespace

Vec3Mapping::Vec3Mapping()
    : use_rest_position_(this, "useRestPosition", false, "",
                         "bind the output's rest positions instead of its initial positions"),
      input_(this, "input", "Vec3d MechanicalObject",
             "the state mapped from (default: the MechanicalObject of the parent node)"),
      output_(this, "output", "Vec3d MechanicalObject",
              "the state mapped to (default: the MechanicalObject of this node)") {}

void Vec3Mapping::init() {
  bound_ = false;
  if (!input_) {
    if (!node()->parent()) {
      error("no input: this node has no parent; give input=\"@path\"");
      return;
    }
    if (auto* s = vec3StateOf(*this, *node()->parent(), "input")) {
      input_.set(s);
    } else if (errorCount() == 0) {
      error("no input: no MechanicalObject in the parent node " + node()->parent()->path() +
            "; give input=\"@path\"");
    }
  }
  if (!output_) {
    if (auto* s = vec3StateOf(*this, *node(), "output")) {
      output_.set(s);
    } else if (errorCount() == 0) {
      error("no output: no MechanicalObject in this node; give output=\"@path\"");
    }
  }
  if (!input_ || !output_) return;
  if (input_.get() == output_.get())
    error("attribute 'output': the output is the input (" + input_->path() + ")");
}

void Vec3Mapping::bwdInit() {
  if (!input_ || !output_ || input_.get() == output_.get()) return;
  // Bound once per init(): binding again at a later bwdInit (a targeted reinit of other
  // components) would embed the output's mapped positions instead of its initial ones, and each
  // re-initialisation would move the embedding by a rounding error.
  if (!bound_) bound_ = bind();
  if (bound_) apply();
}

}  // namespace haystack::components
