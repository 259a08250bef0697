# Monte Carlo localization in the static OctoMap from the depth camera, FK odometry and the IMU
# (thesis 4.2; docs/localization.md). lib/ is pure C++ (no DDS); node.cpp is the thin wiring.
find_package(octomap REQUIRED)
humanav_library(humanav_localization
  SOURCES lib/ray_cast_map.cpp lib/particle_filter.cpp lib/observation_model.cpp lib/ray_sampler.cpp lib/localizer.cpp
  DEPS humanav_robot humanav_pointcloud ${OCTOMAP_LIBRARIES})
target_include_directories(humanav_localization PUBLIC ${OCTOMAP_INCLUDE_DIRS})

# The component's parameters (config/localization.yaml) -> LocalizerOptions.
humanav_library(humanav_localization_params SOURCES lib/params.cpp DEPS humanav_localization humanav_runtime)

humanav_executable(humanav_localization_node SOURCES node.cpp
  DEPS humanav_localization_params humanav_msg_conv humanav_msg_octomap humanav_msg_robot)
set_target_properties(humanav_localization_node PROPERTIES OUTPUT_NAME localization)
