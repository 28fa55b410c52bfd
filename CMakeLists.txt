cmake_minimum_required(VERSION 3.21)
project(Haystack VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HAYSTACK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HAYSTACK_BUILD_TESTS "Build the test suites" ON)
# libFuzzer targets (tools/fuzz, clang only): the framework and the components instrumented, the
# program, the planner and the tests left out (CMake preset `fuzz`, tools/fuzz/run.sh).
option(HAYSTACK_FUZZ "Build the libFuzzer targets of tools/fuzz (clang)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Warnings are errors on every target of the project.
set(HAYSTACK_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Werror)
# GCC 12 reports false -Wrestrict (and -Warray-bounds/-Wstringop-overflow) positives inside
# libstdc++'s std::string at -O2 and above (GCC bug 105329, 105651); they are not in our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND HAYSTACK_WARNINGS -Wno-restrict)
endif()
if(HAYSTACK_SANITIZE)
  # Under the sanitizers GCC 12 reports false -Wmaybe-uninitialized inside libstdc++ (<regex>,
  # <optional>); the release and debug builds keep the warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    list(APPEND HAYSTACK_WARNINGS -Wno-maybe-uninitialized)
  endif()
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

# tinyxml2 ships a CMake config on Debian 12.
find_package(tinyxml2 REQUIRED)

# SuiteSparse's CHOLMOD: Debian 12 ships no CMake config, so find header and libraries directly.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(haystack_cholmod INTERFACE)
target_include_directories(haystack_cholmod SYSTEM INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(haystack_cholmod INTERFACE ${CHOLMOD_LIBRARY} ${SUITESPARSE_CONFIG_LIBRARY})

find_package(assimp REQUIRED)
# urdfdom ships a CMake config (urdfdom::urdfdom_model); its parser reports through
# console_bridge, whose output handler the URDF reader captures.
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
find_package(CLI11 QUIET)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)

function(haystack_target_defaults target)
  target_compile_options(${target} PRIVATE ${HAYSTACK_WARNINGS})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()

add_subdirectory(framework)
add_subdirectory(components)
if(HAYSTACK_FUZZ)
  add_subdirectory(tools/fuzz)
else()
  add_subdirectory(plugins)
  add_subdirectory(tools)
endif()

if(HAYSTACK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
