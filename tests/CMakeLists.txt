# One GoogleTest binary for all suites; each test file is found by the glob, so adding a test is
# adding its file. Tests that run the `haystack` executable find it through HAYSTACK_BINARY.
file(GLOB_RECURSE HAYSTACK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(haystack_tests ${HAYSTACK_TEST_SOURCES})
haystack_target_defaults(haystack_tests)
if(HAYSTACK_LCM_NO_VPTR)
  # Subscribers through lcm-cpp.hpp (see plugins/lcm/CMakeLists.txt).
  set_source_files_properties(lcm/lcm_messages_test.cc lcm/lcm_publisher_test.cc
                              tools/lcm_cross_process_test.cc
                              PROPERTIES COMPILE_OPTIONS ${HAYSTACK_LCM_NO_VPTR})
endif()
target_link_libraries(haystack_tests PRIVATE haystack_lcm haystack_planning haystack_render haystack_phantom haystack_surface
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

# The Java types for lcm-spy decode our messages (built only where a JDK and liblcm-java are).
if(HAYSTACK_LCM_JAR)
  add_test(NAME LcmJava.TypesDecodeWhatTheRunPublishes
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/lcm/java_decode_test.sh $<TARGET_FILE:haystack> ${LCM_JAR}
            ${HAYSTACK_LCM_JAR} ${PROJECT_SOURCE_DIR}/scenes/insertion/needle_wall_liver.scn
            ${CMAKE_CURRENT_BINARY_DIR}/java_decode)
  set_tests_properties(LcmJava.TypesDecodeWhatTheRunPublishes PROPERTIES TIMEOUT 300)
endif()
