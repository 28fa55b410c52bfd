#include "components/register_components.h"

namespace haystack::components {

void registerSofaCompatibility(Factory& factory) {
  // Drawing, cameras, lights and GUI helpers: no effect on a headless simulation.
  for (const char* name : {"OglModel",
                           "VisualModel",
                           "VisualStyle",
                           "VisualGrid",
                           "OglSceneFrame",
                           "OglLabel",
                           "OglColorMap",
                           "OglShader",
                           "OglTexture",
                           "LightManager",
                           "DirectionalLight",
                           "PositionalLight",
                           "SpotLight",
                           "InteractiveCamera",
                           "Camera",
                           "RecordedCamera",
                           "BackgroundSetting",
                           "ClipPlane",
                           "LineAxis",
                           "Gravity3DGizmo",
                           "ViewerSetting",
                           "VisualManagerPass",
                           "VisualManagerSecondaryPass",
                           "AttachBodyButtonSetting",
                           "FixPickedParticleButtonSetting",
                           "MouseButtonSetting",
                           "SofaDefaultPathSetting",
                           "StatsSetting",
                           "DataDisplay",
                           "TrailRenderer",
                           "CylinderVisualModel",
                           "VisualTransform",
                           "OglViewport"}) {
    factory.addIgnored(name, "visual or GUI component, no effect headless");
  }
  // Plugin loading and scene bookkeeping: everything here is built in.
  for (const char* name : {"RequiredPlugin", "AddPluginRepository", "SofaPluginManager",
                           "InfoComponent", "DefaultVisualManagerLoop"}) {
    factory.addIgnored(name, "plugin or scene bookkeeping, everything here is built in");
  }
  // Topology helpers without state of their own: the containers answer these queries here.
  for (const char* name :
       {"TetrahedronSetGeometryAlgorithms", "TetrahedronSetTopologyModifier",
        "TriangleSetGeometryAlgorithms", "TriangleSetTopologyModifier", "EdgeSetGeometryAlgorithms",
        "EdgeSetTopologyModifier", "PointSetGeometryAlgorithms", "PointSetTopologyModifier",
        "QuadSetGeometryAlgorithms", "QuadSetTopologyModifier", "HexahedronSetGeometryAlgorithms",
        "HexahedronSetTopologyModifier", "TetrahedronSetTopologyAlgorithms",
        "TriangleSetTopologyAlgorithms", "EdgeSetTopologyAlgorithms",
        "PointSetTopologyAlgorithms"}) {
    factory.addIgnored(name, "topology helper without state of its own");
  }

  // SOFA's attributes that have no effect headless: accepted, reported once as information. A
  // misspelt one is still an unknown attribute, with the closest name.
  // Every object's (sofa::core::objectmodel::Base).
  factory.addInertAttributes("", {"bbox", "componentState"},
                             "SOFA's display bounding box and component state");
  // Nodes': drawing flags of SOFA's older scenes, the sleep manager's switch.
  factory.addInertAttributes(
      "Node",
      {"showBoundingTree", "showVisualModels", "showBehaviorModels", "showCollisionModels",
       "showBoundingCollisionModels", "showMappings", "showMechanicalMappings", "showForceFields",
       "showInteractionForceFields", "showWireFrame", "showNormals", "showProcessorColor",
       "showVisual", "showAll", "multiThreadSimulation"},
      "SOFA's drawing flags, no effect headless");
  factory.addInertAttributes("Node", {"canChangeSleepingState"},
                             "there is no sleep manager here: a node sleeps only when told");
  for (const char* state : {"MechanicalObject"})
    factory.addInertAttributes(state,
                               {"showObject", "showObjectScale", "showIndices", "showIndicesScale",
                                "showVectors", "showVectorsScale", "drawMode", "showColor"},
                               "SOFA's drawing of the degrees of freedom");
  factory.addInertAttributes("MechanicalObject", {"reserve"},
                             "SOFA's memory reservation, no effect on the result");
  factory.addInertAttributes("DefaultAnimationLoop", {"computeBoundingBox"},
                             "SOFA's display bounding box");
  factory.addInertAttributes("DefaultAnimationLoop", {"parallelODESolving"},
                             "the solvers run one after the other here, with the same result");
  factory.addInertAttributes("FreeMotionAnimationLoop", {"computeBoundingBox"},
                             "SOFA's display bounding box");
  factory.addInertAttributes("MeshOBJLoader", {"loadMaterial", "computeMaterialFaces"},
                             "SOFA's materials, for drawing only");
  factory.addInertAttributes("EulerImplicitSolver", {"computeResidual"},
                             "SOFA's printed residual, no effect on the result");
  factory.addInertAttributes("EulerImplicitSolver", {"threadSafeVisitor"},
                             "SOFA's visitor memory option, no effect on the result");
}

}  // namespace haystack::components
