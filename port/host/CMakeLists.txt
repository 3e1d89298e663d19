# Host backend: assert hook that reports and aborts (or records, in tests), log to stderr; the
# model-image storage (DefaultStorage: an emulated flash), the emulated flash with fault
# injection for tests.
add_library(beckon_port_host STATIC port_host.cc emulated_flash.cc)
add_library(beckon::port ALIAS beckon_port_host)
target_include_directories(beckon_port_host PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# Static libraries, so the core link creates no cycle. (The model-file store lives in host/:
# beckon/host/model_file.h.)
target_link_libraries(beckon_port_host PUBLIC beckon_port_interface PRIVATE beckon_core beckon_warnings)
