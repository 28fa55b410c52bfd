#pragma once

#include "components/mapping/vec3_mapping.h"

namespace haystack::components {

/// The output points are the input points (SOFA's IdentityMapping): both states must have the
/// same number of points. J is the identity.
class IdentityMapping : public Vec3Mapping {
 public:
  void apply() override;
  void applyJ() override;
  void applyJT(DerivVec id) override;
  void getJ(Eigen::SparseMatrix<double>& J) const override;

 protected:
  bool bind() override;
};

}  // namespace haystack::components
