# Plugins: libraries of components and tools on top of components/ (they may use components and
# framework, never the reverse). Each registers its components through one function that the
# program calls when it builds its factory.
add_subdirectory(planning)
add_subdirectory(lcm)
