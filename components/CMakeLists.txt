# One library for all components; each category is a folder of component file pairs plus its
# register_<category>.cc. Sources are globbed so that adding a component is adding its files.
file(GLOB_RECURSE HAYSTACK_COMPONENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(haystack_components STATIC ${HAYSTACK_COMPONENT_SOURCES})
haystack_target_defaults(haystack_components)
target_link_libraries(haystack_components
  PUBLIC haystack_framework
  PRIVATE haystack_cholmod assimp::assimp tinyxml2::tinyxml2 urdfdom::urdfdom_model
          console_bridge::console_bridge Threads::Threads)
