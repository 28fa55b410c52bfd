#pragma once

#include <array>
#include <sstream>
#include <string>
#include <vector>

#include "framework/types.h"
#include "tools/mesh/structured_box.h"

namespace haystack::testing {

/// The structured box of tools/mesh (tests build their scenes on it).
using BoxMesh = tools::BoxMesh;

/// A cantilever on `mesh`, clamped at x = 0 and sagging under gravity from rest: node "body"
/// with an EulerImplicitSolver (Rayleigh 1 /s and 0.01 s), the given linear solvers, a
/// MeshMatrixMass (1000 kg/m³) and a TetrahedronFEMForceField (E = 30 kPa, ν = 0.45), dt 0.02 s.
/// `mass_attributes` and `fem_attributes` are added to those two elements.
inline std::string saggingBeamScene(const BoxMesh& mesh, const std::string& solvers,
                                    const std::string& mass_attributes = "",
                                    const std::string& fem_attributes = "") {
  std::ostringstream xml;
  xml << "<Node name=\"root\" dt=\"0.02\" gravity=\"0 -9.81 0\"><Node name=\"body\">"
      << "<EulerImplicitSolver rayleighMass=\"1\" rayleighStiffness=\"0.01\"/>" << solvers
      << "<MeshTopology position=\"" << mesh.positionsText() << "\" tetrahedra=\""
      << mesh.tetrahedraText() << "\"/><MechanicalObject name=\"dofs\"/>"
      << "<MeshMatrixMass massDensity=\"1000\" " << mass_attributes
      << "/><FixedConstraint indices=\"" << mesh.faceText(0)
      << "\"/><TetrahedronFEMForceField youngModulus=\"30000\" poissonRatio=\"0.45\" "
      << fem_attributes << "/></Node></Node>";
  return xml.str();
}

}  // namespace haystack::testing
