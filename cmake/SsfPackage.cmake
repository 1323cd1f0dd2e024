# Exported CMake package: find_package(ssf) + target_link_libraries(app ssf::estimator).
include(CMakePackageConfigHelpers)
set(SSF_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ssf)
install(EXPORT ssfTargets NAMESPACE ssf:: DESTINATION ${SSF_CMAKE_DIR})
configure_package_config_file(cmake/ssfConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ssfConfig.cmake INSTALL_DESTINATION ${SSF_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ssfConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/ssfConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/ssfConfigVersion.cmake
  cmake/SsfCeresBlasFix.cmake
  DESTINATION ${SSF_CMAKE_DIR})
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ssf/config)
