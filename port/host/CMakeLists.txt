# Host backend: assert hook that reports and aborts (or records, in tests), log to stderr; the
# model-image storage (DefaultStorage: an emulated flash), the emulated flash with fault
# injection for tests.
add_library(beckon_port_host STATIC port_host.cc emulated_flash.cc)
add_library(beckon::port ALIAS beckon_port_host)
add_library(beckon::port_host ALIAS beckon_port_host)  # the installed package's name for it
target_include_directories(beckon_port_host PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# The backend needs nothing of the core (the model-file store lives in host/:
# host/formats/model_file.h). It must not link it: the core calls the hooks (port::Log from
# the model store), so a link line lists the core first and the backend after it.
target_link_libraries(beckon_port_host PUBLIC beckon_port_interface PRIVATE beckon_warnings)
