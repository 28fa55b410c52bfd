#include "components/mapping/identity_mapping.h"

#include <string>

namespace haystack::components {

namespace {

std::string points(Index n) { return std::to_string(n) + (n == 1 ? " point" : " points"); }

}  // namespace

bool IdentityMapping::bind() {
  if (in()->size() != out()->size()) {
    error("the output " + out()->path() + " has " + points(out()->size()) + " and the input " +
          in()->path() + " has " + points(in()->size()) +
          ": an IdentityMapping needs the same number");
    return false;
  }
  return true;
}

void IdentityMapping::apply() {
  out()->x() = in()->x();
  out()->vec(DerivVec::kVelocity) = in()->vec(DerivVec::kVelocity);
}

void IdentityMapping::applyJ() { out()->vec(DerivVec::kDx) = in()->vec(DerivVec::kDx); }

void IdentityMapping::applyJT(DerivVec id) { in()->deriv(id) += out()->deriv(id); }

void IdentityMapping::getJ(Eigen::SparseMatrix<double>& J) const {
  J.resize(out()->numDofs(), in()->numDofs());
  J.setIdentity();
}

}  // namespace haystack::components
