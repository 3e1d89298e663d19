# The host harness (STL and exceptions allowed) and the `beckon` CLI.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(Threads REQUIRED)
# Debian's cpp-httplib is a compiled library; its pkg-config file carries the defines (TLS,
# zlib, brotli) the library was built with, which the header's declarations must match.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# The rooms, in the order the data flows (README, "Layout"):
#   formats/      reading recordings, live frames and model files; writing them
#   datasets/     recordings -> labelled windows -> descriptors (ideal data, MSRC-12, splits)
#   robot/        the turtlesim-compatible simulator
#   experiments/  the paper's experiments, their plots and progress lines
#   live/         spotting gestures in a live stream and answering them
#   people/       the simulated people (perfect, noisy, visible) who teach in simulations
#   teach/        a teaching session, its state on disk, the tty; teach/web/ the page and its server
# Each room holds its headers beside its sources; includes name the room ("robot/turtlesim.h").
set(BECKON_HOST_ROOMS formats datasets robot experiments live people teach teach/web)
set(BECKON_HOST_SOURCES)
foreach(room IN LISTS BECKON_HOST_ROOMS)
  file(GLOB room_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/*.cc)
  list(APPEND BECKON_HOST_SOURCES ${room_sources})
endforeach()
add_library(beckon_host STATIC ${BECKON_HOST_SOURCES})
add_library(beckon::host ALIAS beckon_host)
# Compiled a room or so at a time (nlohmann-json, httplib and Eigen parsed once per batch, not per
# file): the build's cost is in the headers. Sources keep their file-local names distinct.
set_target_properties(beckon_host PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
# The server's Impl holds a type of its file's anonymous namespace: fine in its own unit only.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/teach/web/teach_server.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(beckon_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(beckon_host
  PUBLIC beckon::core beckon::port nlohmann_json::nlohmann_json PkgConfig::CAIRO PkgConfig::HTTPLIB Threads::Threads
  PRIVATE beckon_warnings beckon_sanitizers)

# The teaching page (host/teach/web/*) compiled into beckon_host as byte arrays: beckon teach
# serves it itself, with no files beside the binary and no network.
set(BECKON_WEB_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/teach/web/index.html
  ${CMAKE_CURRENT_SOURCE_DIR}/teach/web/teach.css
  ${CMAKE_CURRENT_SOURCE_DIR}/teach/web/teach.js)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cc
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/web_assets.cc "-DFILES=${BECKON_WEB_FILES}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/teach/web/embed.cmake
  DEPENDS ${BECKON_WEB_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/teach/web/embed.cmake
  COMMENT "Embedding the teaching page"
  VERBATIM)
target_sources(beckon_host PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cc)

file(GLOB BECKON_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(beckon ${BECKON_CLI_SOURCES})
target_link_libraries(beckon PRIVATE beckon_host CLI11::CLI11 beckon_warnings beckon_sanitizers)
set_target_properties(beckon PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
  # One translation unit per two commands: every file includes CLI11 (header only), whose
  # parsing and instantiation dominate the build; compiled as one it costs a fraction.
  UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
# Where the binary finds its data (host::FindDataDir): <bin>/BECKON_DATA_RELATIVE in an install
# (../share/beckon, wherever the prefix is copied), then $BECKON_DATA_DIR, then this source tree.
include(GNUInstallDirs)
file(RELATIVE_PATH BECKON_DATA_RELATIVE ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/beckon)
target_compile_definitions(beckon_host PRIVATE BECKON_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  BECKON_DATA_RELATIVE="${BECKON_DATA_RELATIVE}")
target_compile_definitions(beckon PRIVATE BECKON_VERSION="${PROJECT_VERSION}")

# cmake --install: the CLI in bin/, its data in share/beckon/ (the bundled takes with their
# licence). The teaching page is compiled into the binary.
install(TARGETS beckon RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/beckon)
