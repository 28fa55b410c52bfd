# The needle trajectory planner (docs/planning.md): the PlanningProblem scene component, the
# static planner (insertion zone, cost map, Nelder-Mead), the deformable planners (Haystack, EX,
# DH) and the simulator that evaluates their candidates on scene instances. Sources are globbed
# so that adding a part is adding its files.
# NLopt's C API (Debian's libnlopt-dev): its Nelder-Mead for the static phase and DH. Debian ships
# two CMake configs under one package name (C and C++), so find the header and library directly.
find_path(NLOPT_INCLUDE_DIR nlopt.h REQUIRED)
find_library(NLOPT_LIBRARY nlopt REQUIRED)
file(GLOB HAYSTACK_PLANNING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(haystack_planning STATIC ${HAYSTACK_PLANNING_SOURCES})
haystack_target_defaults(haystack_planning)
target_link_libraries(haystack_planning
  PUBLIC haystack_components haystack_framework
  PRIVATE ${NLOPT_LIBRARY} Threads::Threads)
target_include_directories(haystack_planning SYSTEM PRIVATE ${NLOPT_INCLUDE_DIR})
