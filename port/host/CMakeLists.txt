# Host backend: assert hook that reports and aborts (or records, in tests), log to stderr.
add_library(beckon_port_host STATIC port_host.cc)
add_library(beckon::port ALIAS beckon_port_host)
target_link_libraries(beckon_port_host PUBLIC beckon_port_interface PRIVATE beckon_warnings)
