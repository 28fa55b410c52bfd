# One GoogleTest binary for all suites; each test file is found by the glob, so adding a test is
# adding its file. Tests that run the `haystack` executable find it through HAYSTACK_BINARY.
file(GLOB_RECURSE HAYSTACK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(haystack_tests ${HAYSTACK_TEST_SOURCES})
haystack_target_defaults(haystack_tests)
target_link_libraries(haystack_tests PRIVATE haystack_planning haystack_render haystack_phantom haystack_surface
                      haystack_components haystack_framework
                      GTest::gtest GTest::gtest_main Threads::Threads)
target_compile_definitions(haystack_tests PRIVATE
  HAYSTACK_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  HAYSTACK_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
  HAYSTACK_BINARY="$<TARGET_FILE:haystack>")
add_dependencies(haystack_tests haystack)
gtest_discover_tests(haystack_tests
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 600)
