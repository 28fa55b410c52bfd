# Mesh generation for `haystack mesh`, on Gmsh's C++ API (Debian's libgmsh-dev has no CMake
# config, so find the header and the library directly).
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
add_library(haystack_mesh STATIC
  mesh/gmsh_session.cc
  mesh/mesh_generator.cc
  mesh/rib_mesh.cc
  mesh/surface_volume_mesher.cc
  mesh/tet_mesh.cc
  mesh/wall_shell.cc
)
haystack_target_defaults(haystack_mesh)
target_include_directories(haystack_mesh SYSTEM PRIVATE ${GMSH_INCLUDE_DIR})
target_link_libraries(haystack_mesh PRIVATE ${GMSH_LIBRARY} Eigen3::Eigen)

# Patient-like anatomies and the paper's datasets (`haystack phantom`).
add_library(haystack_phantom STATIC
  phantom/anatomy.cc
  phantom/phantom_writer.cc
)
haystack_target_defaults(haystack_phantom)
target_link_libraries(haystack_phantom PUBLIC haystack_mesh PRIVATE Eigen3::Eigen)

add_executable(haystack
  haystack/main.cc
  haystack/run_command.cc
  haystack/list_command.cc
  haystack/mesh_command.cc
  haystack/bench_command.cc
  haystack/bench_insertion.cc
  haystack/phantom_command.cc
)
haystack_target_defaults(haystack)
target_include_directories(haystack SYSTEM PRIVATE ${CLI11_INCLUDE_DIR})
# Default data folders of `haystack bench` (overridable on its command line).
target_compile_definitions(haystack PRIVATE HAYSTACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(haystack PRIVATE haystack_phantom haystack_mesh haystack_components haystack_framework)
