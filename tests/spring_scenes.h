#pragma once

#include <random>
#include <sstream>
#include <string>

namespace haystack::testing {

/// A block of n x n x n nodes 0.1 m apart, joined by springs along the grid edges and the face
/// diagonals, with the nodes of the bottom face (y = 0) fixed, under gravity. Node positions are
/// jittered from a fixed seed so that the system has no symmetry. `solver` is the XML of the
/// linear solver.
inline std::string springBlockScene(int n, const std::string& solver, double dt = 0.01) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  std::ostringstream pos, i1, i2, fixed;
  pos.precision(17);
  auto id = [n](int i, int j, int k) { return (i * n + j) * n + k; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        pos << 0.1 * i + jitter(rng) << ' ' << (j == 0 ? 0.0 : 0.1 * j + jitter(rng)) << ' '
            << 0.1 * k + jitter(rng) << ' ';
        if (j == 0) fixed << id(i, j, k) << ' ';
      }
  auto spring = [&](int a, int b) {
    i1 << a << ' ';
    i2 << b << ' ';
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        if (i + 1 < n) spring(id(i, j, k), id(i + 1, j, k));
        if (j + 1 < n) spring(id(i, j, k), id(i, j + 1, k));
        if (k + 1 < n) spring(id(i, j, k), id(i, j, k + 1));
        if (i + 1 < n && j + 1 < n) spring(id(i, j, k), id(i + 1, j + 1, k));
        if (j + 1 < n && k + 1 < n) spring(id(i, j, k), id(i, j + 1, k + 1));
        if (i + 1 < n && k + 1 < n) spring(id(i, j, k), id(i + 1, j, k + 1));
      }
  std::ostringstream xml;
  xml << "<Node name=\"root\" dt=\"" << dt << "\" gravity=\"0 -9.81 0\">\n"
      << "  <DefaultAnimationLoop/>\n"
      << "  <Node name=\"Block\">\n"
      << "    <EulerImplicitSolver name=\"ode\" rayleighMass=\"0.1\" rayleighStiffness=\"0.01\"/>\n"
      << "    " << solver << "\n"
      << "    <MechanicalObject name=\"dofs\" position=\"" << pos.str() << "\"/>\n"
      << "    <UniformMass name=\"mass\" totalMass=\"" << 0.01 * n * n * n << "\"/>\n"
      << "    <FixedConstraint name=\"fix\" indices=\"" << fixed.str() << "\"/>\n"
      << "    <StiffSpringForceField name=\"springs\" indices1=\"" << i1.str() << "\" indices2=\""
      << i2.str() << "\" stiffness=\"50\" damping=\"0.05\"/>\n"
      << "  </Node>\n"
      << "</Node>\n";
  return xml.str();
}

inline const char* kDirectSolver = "<SparseLDLSolver name=\"solver\"/>";
inline const char* kConvergedCG =
    "<CGLinearSolver name=\"solver\" iterations=\"2000\" tolerance=\"1e-14\" "
    "threshold=\"1e-300\"/>";

}  // namespace haystack::testing
