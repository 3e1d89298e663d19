# Host backend: assert hook that reports and aborts (or records, in tests), log to stderr; the
# model-image storage (DefaultStorage: an emulated flash), the emulated flash with fault
# injection for tests, and FileModelStore (atomic file replace).
add_library(beckon_port_host STATIC port_host.cc emulated_flash.cc file_model_store.cc)
add_library(beckon::port ALIAS beckon_port_host)
target_include_directories(beckon_port_host PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# file_model_store.h is templated over the engine, so its source sees the core's headers and
# the core's Eigen settings (they change layouts); static libraries, so no link cycle arises.
target_link_libraries(beckon_port_host PUBLIC beckon_port_interface PRIVATE beckon_core beckon_warnings)
