# map_server: the static OctoMap (a .bt/.ot file, or a simulator world's static part) latched on
# map/static_octomap. lib/ is pure C++ (no DDS); node.cpp is the thin wiring.
humanav_library(humanav_map_server SOURCES lib/map_source.cpp DEPS humanav_sim)
humanav_executable(humanav_map_server_node SOURCES node.cpp DEPS humanav_map_server humanav_msg_octomap humanav_runtime)
set_target_properties(humanav_map_server_node PROPERTIES OUTPUT_NAME map_server)
