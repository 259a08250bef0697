# humanav_msgs: the C types idlc generates from idl/*.idl, their descriptors, the
# TypeSupport traits and the topic table generated from idl/topics.yaml.
set(IDL_DIR ${CMAKE_SOURCE_DIR}/idl)
file(GLOB IDL_FILES CONFIGURE_DEPENDS ${IDL_DIR}/*.idl)
set(OUT ${HUMANAV_GENERATED_DIR}/humanav/msg)

set(idl_sources)
set(idl_headers)
foreach(idl ${IDL_FILES})
  get_filename_component(stem ${idl} NAME_WE)
  add_custom_command(
    OUTPUT ${OUT}/${stem}.c ${OUT}/${stem}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${OUT}
    COMMAND idlc -x final -I ${IDL_DIR} -o ${OUT} ${idl}
    DEPENDS ${IDL_FILES}
    COMMENT "idlc ${stem}.idl"
    VERBATIM)
  list(APPEND idl_sources ${OUT}/${stem}.c)
  list(APPEND idl_headers ${OUT}/${stem}.h)
endforeach()

set(gen_sources ${OUT}/types.cpp ${HUMANAV_GENERATED_DIR}/humanav/topics.cpp)
add_custom_command(
  OUTPUT ${gen_sources} ${OUT}/types.hpp ${HUMANAV_GENERATED_DIR}/humanav/topics.hpp
  COMMAND humanav_idlgen ${HUMANAV_GENERATED_DIR} ${IDL_DIR}/topics.yaml ${IDL_FILES}
  DEPENDS humanav_idlgen ${IDL_DIR}/topics.yaml ${IDL_FILES}
  COMMENT "idlgen: types and topics"
  VERBATIM)

humanav_library(humanav_msgs
  SOURCES ${idl_sources} ${idl_headers} ${gen_sources} src/type_support.cpp src/cdr_header.cpp
  DEPS CycloneDDS::ddsc)
target_include_directories(humanav_msgs PUBLIC $<BUILD_INTERFACE:${HUMANAV_GENERATED_DIR}>)
# idlc's C uses compound literals that -Wextra dislikes in C++-style builds; it is generated.
set_source_files_properties(${idl_sources} PROPERTIES COMPILE_OPTIONS "-w")

install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${HUMANAV_GENERATED_DIR}/humanav DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h" PATTERN "*.hpp")
install(FILES ${IDL_FILES} ${IDL_DIR}/topics.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/humanav/idl)

# Conversions IDL <-> Eigen / OpenCV (one place for them; PCL and OctoMap ones join when used).
find_package(OpenCV REQUIRED COMPONENTS core)
humanav_library(humanav_msg_conv SOURCES src/eigen.cpp src/opencv.cpp src/cloud.cpp src/joints.cpp src/plan.cpp
  DEPS humanav_msgs humanav_geometry ${OpenCV_LIBS})
target_include_directories(humanav_msg_conv PUBLIC ${OpenCV_INCLUDE_DIRS})

# PCL and OctoMap conversions: separate libraries so that only their users pull them in.
find_package(PCL 1.12 REQUIRED COMPONENTS common)
humanav_library(humanav_msg_pcl SOURCES src/pcl.cpp DEPS humanav_msgs ${PCL_LIBRARIES})
target_include_directories(humanav_msg_pcl PUBLIC ${PCL_INCLUDE_DIRS})
find_package(octomap REQUIRED)
humanav_library(humanav_msg_octomap SOURCES src/octomap.cpp DEPS humanav_msgs ${OCTOMAP_LIBRARIES})
target_include_directories(humanav_msg_octomap PUBLIC ${OCTOMAP_INCLUDE_DIRS})

# Robot-level conversions (calibration, feet and footstep actions).
humanav_library(humanav_msg_robot SOURCES src/calibration.cpp src/footstep.cpp DEPS humanav_msg_conv humanav_robot)

# Projected 2D maps (OccupancyGrid <-> grid::Grid2D).
humanav_library(humanav_msg_grid SOURCES src/grid.cpp DEPS humanav_msgs humanav_grid)

# Heightmaps (Heightmap <-> grid::HeightGrid, thesis 5.2).
humanav_library(humanav_msg_heightmap SOURCES src/heightmap.cpp DEPS humanav_msgs humanav_grid)
