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
}

}  // namespace haystack::components
