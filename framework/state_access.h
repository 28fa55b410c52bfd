#pragma once

#include <string>
#include <vector>

#include "framework/base_mechanical_state.h"
#include "framework/component.h"
#include "framework/link.h"
#include "framework/node.h"

namespace haystack {

/// The mechanical state a component acts on: its `mstate` link when given, else the first
/// state of the component's node, else of the nearest ancestor that has one (SOFA's context
/// look-up). Reports an error and returns nullptr when there is none or it has the wrong type.
template <class DataTypes>
MechanicalState<DataTypes>* findState(const Component& component,
                                      Link<MechanicalState<DataTypes>>& link) {
  if (link) return link.get();
  for (Node* n = component.node(); n; n = n->parent()) {
    if (auto* any = n->get<BaseMechanicalState>()) {
      auto* typed = dynamic_cast<MechanicalState<DataTypes>*>(any);
      if (!typed) {
        component.error("the mechanical state " + any->path() + " is " + any->templateName() +
                        ", expected " + DataTypes::kName);
        return nullptr;
      }
      link.set(typed);
      return typed;
    }
  }
  component.error(std::string("no MechanicalObject (") + DataTypes::kName +
                  ") in this node or above");
  return nullptr;
}

/// The topology a component reads: its `topology` link when given, else the first topology of
/// its node or of the nearest ancestor that has one. Sets the link; nullptr when there is none.
template <class Topology>
Topology* findTopology(const Component& component, Link<Topology>& link) {
  if (link) return link.get();
  for (Node* n = component.node(); n; n = n->parent())
    if (auto* t = n->get<Topology>()) {
      link.set(t);
      return t;
    }
  return nullptr;
}

/// Whether every entry of `indices` (the value of `field`) names a node of `state`; reports the
/// first that does not, against the field.
inline bool indicesInRange(const Component& component, const BaseData& field,
                           const std::vector<Index>& indices, const BaseMechanicalState& state) {
  for (const Index i : indices)
    if (i >= state.size()) {
      component.error(field, "index " + std::to_string(i) + " is out of range: " + state.path() +
                                 " has " + std::to_string(state.size()) + " nodes");
      return false;
    }
  return true;
}

}  // namespace haystack
