#pragma once

#include "framework/base_mapping.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// The common part of the Vec3d → Vec3d mappings: the `input` and `output` links with SOFA's
/// defaults (input: the MechanicalObject of the parent node, SOFA's "@../"; output: the
/// MechanicalObject of this node), and `useRestPosition`.
///
/// init() finds and checks the two states; bwdInit() calls bind(), once every state of the graph
/// is initialised (so the output may come before or after the mapping in its node), then apply().
class Vec3Mapping : public BaseMapping {
 public:
  Vec3Mapping();
  void init() override;
  void bwdInit() override;

  BaseMechanicalState* input() const override { return input_.get(); }
  BaseMechanicalState* output() const override { return output_.get(); }

 protected:
  /// Computes what the mapping needs from the states; reports errors and returns false.
  virtual bool bind() = 0;
  bool bound() const { return bound_; }

  using State = MechanicalState<Vec3Types>;
  State* in() const { return input_.get(); }
  State* out() const { return output_.get(); }

  Data<bool> use_rest_position_;

 private:
  Link<State> input_;
  Link<State> output_;
  bool bound_ = false;
};

}  // namespace haystack::components
