#pragma once

#include "framework/scene_graph_builder.h"
#include "tests/test_support.h"
#include "tools/mesh/structured_box.h"

namespace haystack::testing {

/// The structured box of tools/mesh (tests build their scenes on it).
using BoxMesh = tools::BoxMesh;

/// A cantilever on `mesh`, clamped at x = 0 and sagging under gravity from rest: node "body"
/// with an EulerImplicitSolver (Rayleigh 1 /s and 0.01 s), the linear solvers put in by
/// `solvers`, a MeshMatrixMass (1000 kg/m³) and a TetrahedronFEMForceField (E = 30 kPa,
/// ν = 0.45), time step `dt` (s). `mass` and `fem` are set on those two components after their
/// own attributes; `loads` (if any) is put into the node last.
inline SceneGraphBuilder saggingBeamScene(const BoxMesh& mesh, const NodeContent& solvers,
                                          const SceneAttributes& mass = {},
                                          const SceneAttributes& fem = {}, double dt = 0.02,
                                          const NodeContent& loads = nullptr) {
  SceneGraphBuilder scene;
  scene.root().set("dt", dt).set("gravity", Vec3(0, -9.81, 0));
  SceneNodeBuilder& body = scene.root().child("body");
  body.add("EulerImplicitSolver").set("rayleighMass", 1.0).set("rayleighStiffness", 0.01);
  solvers(body);
  body.add("MeshTopology").set("position", mesh.points).set("tetrahedra", mesh.tetrahedra);
  body.add("MechanicalObject", "dofs");
  body.add("MeshMatrixMass").set("massDensity", 1000.0).set(mass);
  body.add("FixedConstraint").set("indices", mesh.face(0));
  body.add("TetrahedronFEMForceField")
      .set("youngModulus", 30000.0)
      .set("poissonRatio", 0.45)
      .set(fem);
  if (loads) loads(body);
  return scene;
}

/// A node content of one component with its attributes: solvers for the scenes above.
inline NodeContent component(const std::string& class_name,
                             const SceneAttributes& attributes = {}) {
  return [class_name, attributes](SceneNodeBuilder& node) { node.add(class_name).set(attributes); };
}

}  // namespace haystack::testing
