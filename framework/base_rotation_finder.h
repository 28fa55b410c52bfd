#pragma once

#include <vector>

#include "framework/base_mechanical_state.h"
#include "framework/types.h"

namespace haystack {

/// A component that knows how the nodes of a state are rotated from their rest configuration
/// (SOFA's rotation finder), e.g. a corotational force field. Preconditioners use it to turn a
/// factorisation made in one configuration into a good approximation in a rotated one.
class BaseRotationFinder {
 public:
  virtual ~BaseRotationFinder() = default;
  /// The state whose nodes the rotations belong to.
  virtual const BaseMechanicalState* rotatedState() const = 0;
  /// One rotation per node of rotatedState() (rest to current, as of the last force
  /// evaluation); identity for nodes the component does not rotate.
  virtual void nodeRotations(std::vector<Mat3>& out) const = 0;
};

}  // namespace haystack
