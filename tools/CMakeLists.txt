# Mesh generation for `haystack mesh`, on Gmsh's C++ API (Debian's libgmsh-dev has no CMake
# config, so find the header and the library directly).
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
add_library(haystack_mesh STATIC
  mesh/gmsh_session.cc
  mesh/mesh_generator.cc
  mesh/mesh_report.cc
  mesh/rib_mesh.cc
  mesh/surface_volume_mesher.cc
  mesh/tet_mesh.cc
  mesh/wall_shell.cc
)
haystack_target_defaults(haystack_mesh)
target_include_directories(haystack_mesh SYSTEM PRIVATE ${GMSH_INCLUDE_DIR})
target_link_libraries(haystack_mesh PUBLIC haystack_surface PRIVATE ${GMSH_LIBRARY} Eigen3::Eigen)

# The XML of needle-insertion scenes (`haystack phantom`, `haystack scene build`).
add_library(haystack_scene_writer STATIC
  scene/insertion_scene.cc
)
haystack_target_defaults(haystack_scene_writer)

# Reading, checking and repairing users' surface meshes (`haystack scene build`), without Gmsh:
# the file readers are the scene loaders' (haystack_components).
add_library(haystack_surface STATIC
  mesh/surface_file.cc
  mesh/surface_mesh.cc
  mesh/surface_repair.cc
)
haystack_target_defaults(haystack_surface)
target_link_libraries(haystack_surface PRIVATE haystack_components assimp::assimp)

# Patient-like anatomies and the paper's datasets (`haystack phantom`).
add_library(haystack_phantom STATIC
  phantom/anatomy.cc
  phantom/phantom_writer.cc
)
haystack_target_defaults(haystack_phantom)
target_link_libraries(haystack_phantom PUBLIC haystack_mesh PRIVATE haystack_scene_writer Eigen3::Eigen)

# `haystack scene build`: scenes from a user's segmented surfaces.
add_library(haystack_scene_builder STATIC
  scene/scene_builder.cc
)
haystack_target_defaults(haystack_scene_builder)
target_link_libraries(haystack_scene_builder PRIVATE haystack_mesh haystack_surface
                      haystack_scene_writer haystack_components Eigen3::Eigen)

# Pictures (PNG) of scenes: a software rasteriser, libpng, and the scene front end; the
# planner's pictures (cost map, trajectories) and the benchmark's charts.
find_package(PNG REQUIRED)
add_library(haystack_render STATIC
  render/bitmap_font.cc
  render/chart.cc
  render/plan_pictures.cc
  render/png_image.cc
  render/scene_picture.cc
  render/surface_renderer.cc
)
haystack_target_defaults(haystack_render)
target_link_libraries(haystack_render PUBLIC haystack_components haystack_framework Eigen3::Eigen
                      PRIVATE PNG::PNG)

add_executable(haystack
  haystack/main.cc
  haystack/run_command.cc
  haystack/list_command.cc
  haystack/mesh_command.cc
  haystack/bench_command.cc
  haystack/bench_insertion.cc
  haystack/phantom_command.cc
  haystack/scene_command.cc
  haystack/picture_command.cc
)
haystack_target_defaults(haystack)
target_include_directories(haystack SYSTEM PRIVATE ${CLI11_INCLUDE_DIR})
# Default data folders of `haystack bench` (overridable on its command line).
target_compile_definitions(haystack PRIVATE HAYSTACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(haystack PRIVATE haystack_planning haystack_render haystack_scene_builder
                      haystack_phantom
                      haystack_mesh haystack_surface
                      haystack_components haystack_framework)
