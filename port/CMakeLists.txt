# The port interface: the few hooks core may call (assert / trap, optional log) and the
# storage interface for the model image. Backends implement it; one is linked per build.
add_library(beckon_port_interface INTERFACE)
target_include_directories(beckon_port_interface INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)

add_subdirectory(${BECKON_PORT})
