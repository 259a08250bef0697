# The generator runs on the build machine, before anything that includes its output.
add_executable(humanav_idlgen idlgen.cpp)
target_link_libraries(humanav_idlgen PRIVATE yaml-cpp)
set_target_properties(humanav_idlgen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/codegen)
