add_library(haystack_framework STATIC
  base_linear_solver.cc
  component.cc
  constraint_set.cc
  data.cc
  data_owner.cc
  data_traits.cc
  diagnostics.cc
  error.cc
  factory.cc
  link.cc
  mechanical_system.cc
  node.cc
  scene.cc
  scene_graph_builder.cc
  scene_loader.cc
  string_distance.cc
  thread_pool.cc
  xml_writer.cc
)
haystack_target_defaults(haystack_framework)
target_link_libraries(haystack_framework PUBLIC Eigen3::Eigen Threads::Threads PRIVATE tinyxml2::tinyxml2)
