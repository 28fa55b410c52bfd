add_executable(haystack
  haystack/main.cc
  haystack/run_command.cc
  haystack/list_command.cc
)
haystack_target_defaults(haystack)
target_include_directories(haystack SYSTEM PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(haystack PRIVATE haystack_components haystack_framework)
