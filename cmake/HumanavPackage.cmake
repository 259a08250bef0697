# find_package(humanav) for downstream projects: the message and DDS libraries
# (humanav::msgs, humanav::dds, humanav::runtime) with their dependencies.
include(CMakePackageConfigHelpers)
install(TARGETS humanav_msgs humanav_dds humanav_runtime EXPORT humanavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT humanavTargets NAMESPACE humanav:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/humanav)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/humanavConfig.cmake.in
  ${CMAKE_BINARY_DIR}/humanavConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/humanav)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/humanavConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/humanavConfig.cmake ${CMAKE_BINARY_DIR}/humanavConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/humanav)
