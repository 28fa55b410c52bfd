# One GoogleTest binary for all suites; each test file is found by the glob, so adding a test is
# adding its file. Tests that run the `haystack` executable find it through HAYSTACK_BINARY.
file(GLOB_RECURSE HAYSTACK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
# The fuzzers' regression inputs have a binary of their own (below).
list(FILTER HAYSTACK_TEST_SOURCES EXCLUDE REGEX "/tools/fuzz_regression_test\\.cc$")
add_executable(haystack_tests ${HAYSTACK_TEST_SOURCES})
haystack_target_defaults(haystack_tests)
if(HAYSTACK_LCM_NO_VPTR)
  # Subscribers through lcm-cpp.hpp (see plugins/lcm/CMakeLists.txt).
  set_source_files_properties(lcm/lcm_messages_test.cc lcm/lcm_publisher_test.cc
                              tools/lcm_cross_process_test.cc
                              PROPERTIES COMPILE_OPTIONS ${HAYSTACK_LCM_NO_VPTR})
endif()
target_link_libraries(haystack_tests PRIVATE haystack_lcm haystack_planning haystack_render haystack_phantom haystack_surface
                      haystack_components haystack_framework haystack_cholmod
                      tinyxml2::tinyxml2 GTest::gtest GTest::gtest_main Threads::Threads)
target_compile_definitions(haystack_tests PRIVATE
  HAYSTACK_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  HAYSTACK_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
  HAYSTACK_BINARY="$<TARGET_FILE:haystack>")
add_dependencies(haystack_tests haystack)
gtest_discover_tests(haystack_tests
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 600)

# The fuzzers' findings (tools/fuzz): every input of tests/data/fuzz/<target>/ through the
# target's function, in a binary of its own that builds without the program and the other
# suites (`cmake --build --preset release --target fuzz_regression_test`).
add_executable(fuzz_regression_test tools/fuzz_regression_test.cc
                                    ${PROJECT_SOURCE_DIR}/tools/fuzz/fuzz_targets.cc)
haystack_target_defaults(fuzz_regression_test)
target_compile_definitions(fuzz_regression_test PRIVATE
  HAYSTACK_FUZZ_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/fuzz"
  HAYSTACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fuzz_regression_test PRIVATE haystack_lcm haystack_components
                      haystack_framework assimp::assimp GTest::gtest GTest::gtest_main)
gtest_discover_tests(fuzz_regression_test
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
