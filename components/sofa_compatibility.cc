#include "components/register_components.h"

namespace haystack::components {

namespace {

/// SOFA's attributes of each class that have no effect headless (drawing, statistics, thread
/// counts, outputs nobody reads here) and those accepted only at SOFA's default, from a
/// comparison of each class with SOFA's own list of its Data (docs/sofa-compatibility.md).
void registerSofaAudit(Factory& factory) {
  const std::string drawing = "SOFA's drawing, no effect headless";
  const std::string threads = "SOFA's task scheduler, no effect on the result";
  const std::string outputs = "an output of SOFA's that nothing reads here";
  for (const char* mass : {"UniformMass", "DiagonalMass", "MeshMatrixMass"}) {
    factory.addInertAttributes(
        mass, {"showGravityCenter", "showAxisSizeFactor", "showInitialCenterOfGravity", "showX0"},
        drawing);
    factory.addDefaultOnlyAttributes(mass, {{"rayleighMass", "0"}},
                                     "give Rayleigh damping on the EulerImplicitSolver");
    factory.addDefaultOnlyAttributes(mass, {{"separateGravity", "0"}},
                                     "gravity acts through the mass in the implicit solve here");
  }
  factory.addInertAttributes("MeshMatrixMass", {"printMass", "graph"}, outputs);
  factory.addDefaultOnlyAttributes("MeshMatrixMass", {{"vertexMass", ""}, {"edgeMass", ""}},
                                   "give massDensity or totalMass");
  factory.addInertAttributes("MeshMatrixMass", {"computeMassOnRest"},
                             "the mass is computed on the rest positions here (SOFA's 0 takes the "
                             "initial ones: the same unless rest_position is given apart)");
  for (const char* field :
       {"TetrahedronFEMForceField", "BeamFEMForceField", "ConstantForceField", "SpringForceField",
        "StiffSpringForceField", "MeshSpringForceField", "RestShapeSpringsForceField"})
    factory.addDefaultOnlyAttributes(
        field, {{"rayleighStiffness", "0"}},
        "SOFA's per-force-field Rayleigh coefficient: give rayleighStiffness on the "
        "EulerImplicitSolver");
  factory.addInertAttributes(
      "TetrahedronFEMForceField",
      {"drawHeterogeneousTetra", "showStressColorMap", "showStressAlpha",
       "showVonMisesStressPerNode", "showVonMisesStressPerNodeColorMap",
       "showVonMisesStressPerElement", "showElementGapScale", "computeVonMisesStress",
       "vonMisesPerElement", "vonMisesPerNode", "vonMisesStressColors", "drawing", "drawAsEdges",
       "gatherPt", "gatherBsize", "updateStiffnessMatrix", "updateStiffness"},
      "SOFA's stress display and GPU options; the element stiffness is recomputed whenever it "
      "can change here");
  factory.addDefaultOnlyAttributes("TetrahedronFEMForceField", {{"plasticMaxThreshold", "0"}},
                                   "plasticity is not implemented (0 turns it off)");
  factory.addInertAttributes("TetrahedronFEMForceField", {"plasticYieldThreshold", "plasticCreep"},
                             "plasticity parameters, unused while plasticMaxThreshold is 0");
  for (const char* springs : {"SpringForceField", "StiffSpringForceField", "MeshSpringForceField"})
    factory.addInertAttributes(springs,
                               {"showArrowSize", "drawMode", "drawMinElongationRange",
                                "drawMaxElongationRange", "drawSpringSize"},
                               drawing);
  factory.addDefaultOnlyAttributes("MeshSpringForceField", {{"noCompression", "0"}},
                                   "springs here push and pull");
  factory.addDefaultOnlyAttributes("MeshSpringForceField",
                                   {{"quadsStiffness", "0"},
                                    {"quadsDamping", "0"},
                                    {"cubesStiffness", "0"},
                                    {"cubesDamping", "0"}},
                                   "springs on quads and hexahedra are not made here (lines, "
                                   "triangles and tetrahedra are)");
  factory.addInertAttributes("RestShapeSpringsForceField", {"springColor", "drawSpring"}, drawing);
  factory.addDefaultOnlyAttributes("RestShapeSpringsForceField", {{"recompute_indices", "1"}},
                                   "the indices are read at init");
  factory.addInertAttributes("ConstantForceField", {"showArrowSize", "showColor"}, drawing);
  factory.addDefaultOnlyAttributes("ConstantForceField", {{"indexFromEnd", "0"}},
                                   "indices count from the first node");
  factory.addInertAttributes("FixedProjectiveConstraint", {"showObject", "drawSize"}, drawing);
  factory.addDefaultOnlyAttributes("FixedProjectiveConstraint", {{"endTime", "-1"}, {"group", "0"}},
                                   "the nodes stay fixed for the whole run");
  factory.addInertAttributes("FixedProjectiveConstraint", {"activate_projectVelocity"},
                             "the velocity of a fixed node is zero here, always");
  for (const char* mapping : {"BarycentricMapping", "IdentityMapping", "RigidMapping"})
    factory.addDefaultOnlyAttributes(
        mapping,
        {{"mapForces", "1"}, {"mapConstraints", "1"}, {"mapMasses", "1"}, {"mapMatrices", "0"}},
        "a mapping here carries forces, constraints and masses to its input");
  factory.addDefaultOnlyAttributes(
      "RigidMapping", {{"indexFromEnd", "0"}, {"useX0", "0"}, {"applyRestPosition", "0"}},
      "not implemented");
  factory.addInertAttributes("RigidMapping", {"geometricStiffness"},
                             "the geometric stiffness is left out here (see `describe`)");
  factory.addDefaultOnlyAttributes("BarycentricMapping", {{"applyRestPosition", "0"}},
                                   "not implemented");
  factory.addDefaultOnlyAttributes("IdentityMapping", {{"applyRestPosition", "0"}},
                                   "not implemented");
  for (const char* solver :
       {"CGLinearSolver", "PCGLinearSolver", "SparseLDLSolver", "WarpPreconditioner"})
    factory.addInertAttributes(solver,
                               {"nbThreads", "taskSchedulerType", "parallelInverseProduct",
                                "factorizationInvalidation", "graph", "L_nnz"},
                               threads + "; outputs of SOFA's");
  factory.addInertAttributes("SparseLDLSolver", {"precomputeSymbolicDecomposition"},
                             "the symbolic analysis is kept while the pattern holds, always");
  factory.addInertAttributes("WarpPreconditioner", {"useRotationFinder", "update_step"},
                             "SOFA's deprecated options (the rotations come from the force field "
                             "here)");
  factory.addInertAttributes("EulerImplicitSolver", {"computeFinalAcceleration"}, outputs);
  factory.addDefaultOnlyAttributes("EulerImplicitSolver", {{"impulseBased", "0"}},
                                   "the right-hand side is in forces here");
  factory.addInertAttributes("FreeMotionAnimationLoop",
                             {"nbThreads", "taskSchedulerType", "threadSafeVisitor",
                              "parallelCollisionDetectionAndFreeMotion"},
                             threads);
  factory.addDefaultOnlyAttributes("FreeMotionAnimationLoop",
                                   {{"solveVelocityConstraintFirst", "0"}},
                                   "the constraints are solved on positions only");
  factory.addInertAttributes(
      "GenericConstraintSolver",
      {"multithreading", "computeGraphs", "graphErrors", "graphConstraints", "graphForces",
       "graphViolations", "currentNumConstraints", "currentNumConstraintGroups",
       "currentIterations", "currentError", "constraintForces", "computeConstraintForces",
       "nbThreads", "taskSchedulerType"},
      "SOFA's statistics and threads; the forces are kept by each "
      "constraint here");
  factory.addDefaultOnlyAttributes("GenericConstraintSolver",
                                   {{"allVerified", "0"}, {"reverseAccumulateOrder", "0"}},
                                   "not implemented");
  factory.addInertAttributes("GenericConstraintSolver", {"newtonIterations"},
                             "used by SOFA's NNCG method only");
  factory.addDefaultOnlyAttributes("LinearSolverConstraintCorrection",
                                   {{"wire_optimization", "0"}, {"regularizationTerm", "0"}},
                                   "not implemented");
  factory.addInertAttributes("UncoupledConstraintCorrection", {"verbose"}, "SOFA's matrix dump");
  factory.addDefaultOnlyAttributes(
      "UncoupledConstraintCorrection",
      {{"correctionVelocityFactor", "1"}, {"correctionPositionFactor", "1"}},
      "the correction is the compliance's, unscaled");
  factory.addDefaultOnlyAttributes("BilateralLagrangianConstraint",
                                   {{"group", "0"},
                                    {"endTime", "-1"},
                                    {"activate", "1"},
                                    {"keepOrientationDifference", "0"},
                                    {"load", "1"}},
                                   "not implemented");
  factory.addInertAttributes("BilateralLagrangianConstraint",
                             {"constraintIndex", "numericalTolerance"},
                             "SOFA's bookkeeping; the solver's tolerance applies here");
  factory.addInertAttributes("MeshTopology",
                             {"drawEdges", "drawTriangles", "drawQuads", "drawTetrahedra",
                              "drawHexahedra", "computeAllBuffers", "uv"},
                             drawing + "; the derived arrays are computed at init here");
  for (const char* container : {"EdgeSetTopologyContainer", "TriangleSetTopologyContainer",
                                "QuadSetTopologyContainer", "TetrahedronSetTopologyContainer"})
    factory.addDefaultOnlyAttributes(container, {{"checkConnexity", "0"}}, "not implemented");
  for (const char* loader : {"MeshGmshLoader", "MeshOBJLoader", "MeshSTLLoader", "MeshVTKLoader"})
    factory.addInertAttributes(
        loader,
        {"polylines", "polygons", "highOrderEdgePositions", "highOrderTrianglePositions",
         "highOrderQuadPositions", "highOrderTetrahedronPositions", "highOrderHexahedronPositions",
         "prisms", "pyramids", "normals", "edgesGroups", "trianglesGroups", "quadsGroups",
         "polygonsGroups", "tetrahedraGroups", "hexahedraGroups", "prismsGroups", "pyramidsGroups"},
        outputs);
  factory.addInertAttributes("MeshOBJLoader",
                             {"defaultMaterial", "materials", "faceList", "positionsDefinition",
                              "normalsIndex", "normalsDefinition", "vertPosIdx", "vertNormIdx",
                              "texcoordsIndex", "texcoordsDefinition", "texcoords"},
                             outputs + " (materials, texture coordinates, normals)");
  factory.addInertAttributes("MeshSTLLoader",
                             {"headerSize", "forceBinary", "mergePositionUsingMap"},
                             "the STL reader tells ASCII from binary and merges vertices itself");
  for (const char* roi : {"BoxROI", "SphereROI"})
    factory.addInertAttributes(
        roi,
        {"drawPoints", "drawEdges", "drawTriangles", "drawQuads", "drawTetrahedra", "drawHexahedra",
         "drawSize", "drawBoxes", "drawSphere", "isVisible"},
        drawing);
  factory.addInertAttributes(
      "MechanicalObject",
      {"force", "derivX", "free_position", "free_velocity", "constraint", "mappingJacobian"},
      "SOFA's working vectors, computed before they are read");

  // SOFA's features not implemented here: their attributes load at SOFA's default only.
  const std::string missing = "not implemented here";
  factory.addDefaultOnlyAttributes("MechanicalObject",
                                   {{"reset_position", ""}, {"reset_velocity", ""}},
                                   "a reset returns to the initial state here");
  factory.addDefaultOnlyAttributes(
      "UniformMass", {{"indices", ""}, {"localRange", "-1 -1"}, {"compute_mapping_inertia", "0"}},
      "the mass is on every node of the state here");
  factory.addInertAttributes("UniformMass", {"preserveTotalMass"},
                             "for topological changes, which do not happen here");
  factory.addDefaultOnlyAttributes("MechanicalObject", {{"filename", ""}},
                                   "SOFA's XSP files are not read here (give position)");
  for (const char* mass : {"UniformMass", "DiagonalMass"})
    factory.addDefaultOnlyAttributes(mass, {{"filename", ""}, {"fileMass", ""}},
                                     "SOFA's XSP and rigid mass files are not read here");
  for (const char* springs : {"SpringForceField", "StiffSpringForceField", "MeshSpringForceField"})
    factory.addDefaultOnlyAttributes(springs, {{"elongationOnly", "0"}, {"enabled", "1"}},
                                     "every spring pushes and pulls here");
  for (const char* springs : {"SpringForceField", "StiffSpringForceField"})
    factory.addDefaultOnlyAttributes(springs, {{"fileSprings", ""}, {"filename", ""}},
                                     "SOFA's XSP spring files are not read here");
  factory.addDefaultOnlyAttributes("MeshSpringForceField",
                                   {{"localRange", "4294967295 4294967295"}}, missing);
  factory.addDefaultOnlyAttributes("RestShapeSpringsForceField",
                                   {{"external_points", ""},
                                    {"pivot_points", ""},
                                    {"angularStiffness", ""},
                                    {"activeDirections", "1 1 1"}},
                                   "the springs pull each point to its own rest position here");
  factory.addDefaultOnlyAttributes("TetrahedronFEMForceField",
                                   {{"localStiffnessFactor", ""}, {"initialPoints", ""}},
                                   "give youngModulus per element; the rest shape is the state's");
  factory.addDefaultOnlyAttributes("GenericConstraintSolver",
                                   {{"resolutionMethod", "ProjectedGaussSeidel"}},
                                   "the forces are found by projected Gauss-Seidel here");
  factory.addDefaultOnlyAttributes(
      "WriteState", {{"DOFsX", ""}, {"DOFsV", ""}, {"stopAt", "0"}, {"keperiod", "0"}}, missing);
  factory.addDefaultOnlyAttributes("RigidMapping", {{"initialPoints", ""}, {"filename", ""}},
                                   "the offsets are taken from the output's positions here");
}

}  // namespace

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
  registerSofaAudit(factory);
  factory.addInertAttributes("EulerImplicitSolver", {"computeResidual"},
                             "SOFA's printed residual, no effect on the result");
  factory.addInertAttributes("EulerImplicitSolver", {"threadSafeVisitor"},
                             "SOFA's visitor memory option, no effect on the result");
}

}  // namespace haystack::components
