# LCM broadcasting (docs/lcm.md): the message types (types/*.lcm, package haystack_msgs), C++
# generated from them at build time, a Java jar of them for lcm-spy when a JDK is present, and the
# library: the LCMPublisher scene component, the planner's broadcaster, the monitor's and the
# replay's decoding. Debian's LCM 1.3.1 ships no CMake config: find header, library and lcm-gen.
find_path(LCM_INCLUDE_DIR lcm/lcm-cpp.hpp REQUIRED)
find_library(LCM_LIBRARY lcm REQUIRED)
find_program(LCM_GEN lcm-gen REQUIRED)

file(GLOB HAYSTACK_LCM_TYPES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/types/*.lcm)
set(HAYSTACK_LCM_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(HAYSTACK_LCM_HEADERS)
foreach(type_file ${HAYSTACK_LCM_TYPES})
  get_filename_component(type_name ${type_file} NAME_WE)
  list(APPEND HAYSTACK_LCM_HEADERS ${HAYSTACK_LCM_GENERATED}/haystack_msgs/${type_name}.hpp)
endforeach()
# One command for all types: a type that nests another is generated from both files.
add_custom_command(
  OUTPUT ${HAYSTACK_LCM_HEADERS}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${HAYSTACK_LCM_GENERATED} --cpp-std c++11
          ${HAYSTACK_LCM_TYPES}
  DEPENDS ${HAYSTACK_LCM_TYPES}
  COMMENT "lcm-gen: C++ types of haystack_msgs"
  VERBATIM)
add_custom_target(haystack_lcm_types_cpp DEPENDS ${HAYSTACK_LCM_HEADERS})

file(GLOB HAYSTACK_LCM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(haystack_lcm STATIC ${HAYSTACK_LCM_SOURCES})
add_dependencies(haystack_lcm haystack_lcm_types_cpp)
haystack_target_defaults(haystack_lcm)
# The generated headers and LCM's as system headers: their warnings are not ours.
target_include_directories(haystack_lcm SYSTEM PUBLIC ${HAYSTACK_LCM_GENERATED} ${LCM_INCLUDE_DIR})
target_link_libraries(haystack_lcm
  PUBLIC haystack_planning haystack_components haystack_framework ${LCM_LIBRARY}
  PRIVATE Threads::Threads)

# The jar for lcm-spy: `lcm-spy --lcm-url=URL` with CLASSPATH holding it (README). Built when a JDK
# and Debian's liblcm-java (lcm.jar) are present.
find_package(Java 1.8 COMPONENTS Development QUIET)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)
if(Java_FOUND AND LCM_JAR)
  set(HAYSTACK_LCM_JAVA ${CMAKE_CURRENT_BINARY_DIR}/java)
  set(HAYSTACK_LCM_JAR ${CMAKE_CURRENT_BINARY_DIR}/haystack_msgs.jar)
  set(java_sources)
  foreach(type_file ${HAYSTACK_LCM_TYPES})
    get_filename_component(type_name ${type_file} NAME_WE)
    list(APPEND java_sources ${HAYSTACK_LCM_JAVA}/src/haystack_msgs/${type_name}.java)
  endforeach()
  add_custom_command(
    OUTPUT ${HAYSTACK_LCM_JAR}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${HAYSTACK_LCM_JAVA}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${HAYSTACK_LCM_JAVA}/src ${HAYSTACK_LCM_JAVA}/classes
    COMMAND ${LCM_GEN} --java --jpath ${HAYSTACK_LCM_JAVA}/src ${HAYSTACK_LCM_TYPES}
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR} -d ${HAYSTACK_LCM_JAVA}/classes
            ${java_sources}
    COMMAND ${Java_JAR_EXECUTABLE} cf ${HAYSTACK_LCM_JAR} -C ${HAYSTACK_LCM_JAVA}/classes .
    DEPENDS ${HAYSTACK_LCM_TYPES}
    COMMENT "lcm-gen and javac: haystack_msgs.jar for lcm-spy"
    VERBATIM)
  add_custom_target(haystack_lcm_jar ALL DEPENDS ${HAYSTACK_LCM_JAR})
  # For the tests (a Java program decoding what the C++ publisher sent).
  set(HAYSTACK_LCM_JAR ${HAYSTACK_LCM_JAR} CACHE INTERNAL "")
else()
  set(HAYSTACK_LCM_JAR "" CACHE INTERNAL "")
  message(STATUS "haystack_msgs.jar (for lcm-spy) not built: needs a JDK and liblcm-java")
endif()

# GCC 12's -fsanitize=vptr breaks LCM 1.3.1's header-only subscriptions: a handler subscribed on
# memq:// is called back with a wrong user pointer (a 15-line program using only LCM shows it;
# without vptr, or without UBSan, it runs). The files that subscribe through lcm-cpp.hpp are
# built without that one check; every other check stays.
set(HAYSTACK_LCM_NO_VPTR "")
if(HAYSTACK_SANITIZE)
  set(HAYSTACK_LCM_NO_VPTR -fno-sanitize=vptr)
  target_compile_options(haystack_lcm PRIVATE ${HAYSTACK_LCM_NO_VPTR})
endif()
set(HAYSTACK_LCM_NO_VPTR "${HAYSTACK_LCM_NO_VPTR}" CACHE INTERNAL "")
