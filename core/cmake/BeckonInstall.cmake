# install() rules and the exported CMake package (find_package(beckon)).
#
#   <prefix>/include/beckon/*.h, <prefix>/include/beckon/port/port.h
#   <prefix>/lib/libbeckon_core.a
#   <prefix>/lib/libbeckon_port_host.a, <prefix>/include/beckon/port/host/*.h (host builds)
#   <prefix>/bin/beckon, <prefix>/share/beckon/kinect2-laban/ (host/CMakeLists.txt, with the CLI)
#   <prefix>/lib/cmake/beckon/{beckonConfig,beckonConfigVersion,beckonTargets*}.cmake
#
# The flag sets core links privately (warnings, sanitizers) are exported too, because a
# static library's private link dependencies stay part of its link interface: a core built
# with ASan needs its consumers linked with ASan.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set_target_properties(beckon_core PROPERTIES EXPORT_NAME core)
set_target_properties(beckon_port_interface PROPERTIES EXPORT_NAME port_interface)
set_target_properties(beckon_warnings PROPERTIES EXPORT_NAME warnings)
set_target_properties(beckon_sanitizers PROPERTIES EXPORT_NAME sanitizers)

install(TARGETS beckon_core beckon_port_interface beckon_warnings beckon_sanitizers
  EXPORT beckonTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/include/ ${PROJECT_SOURCE_DIR}/port/include/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")

# The host backend (BECKON_PORT host): the hooks (assert, log to stderr) and DefaultStorage()
# (an emulated flash), so that a host program can use beckon::ModelStore without writing a port.
if(TARGET beckon_port_host)
  set_target_properties(beckon_port_host PROPERTIES EXPORT_NAME port_host)
  install(TARGETS beckon_port_host EXPORT beckonTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/port/host/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    FILES_MATCHING PATTERN "*.h")
endif()

set(BECKON_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/beckon)
install(EXPORT beckonTargets NAMESPACE beckon:: DESTINATION ${BECKON_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/beckonConfig.cmake.in
  ${PROJECT_BINARY_DIR}/beckonConfig.cmake
  INSTALL_DESTINATION ${BECKON_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/beckonConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMinorVersion)  # 0.x: minor versions may break the API
install(FILES ${PROJECT_BINARY_DIR}/beckonConfig.cmake ${PROJECT_BINARY_DIR}/beckonConfigVersion.cmake
  DESTINATION ${BECKON_CMAKE_DIR})
