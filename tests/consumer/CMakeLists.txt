# A separate firmware-like project that uses beckon the two supported ways:
#   -DBECKON_CONSUMER_MODE=package       find_package(beckon) from an install (CMAKE_PREFIX_PATH)
#   -DBECKON_CONSUMER_MODE=subdirectory  add_subdirectory(<beckon source>) (-DBECKON_SOURCE_DIR)
# Built and run by tests/consumer/run_consumer.cmake (ctest, host preset).
cmake_minimum_required(VERSION 3.25)
project(beckon_consumer LANGUAGES CXX)

set(BECKON_CONSUMER_MODE package CACHE STRING "package | subdirectory")
if(BECKON_CONSUMER_MODE STREQUAL "package")
  find_package(beckon 0.1 REQUIRED)
else()
  add_subdirectory(${BECKON_SOURCE_DIR} beckon)
endif()

# The firmware loop with its own port (port.cc: the two hooks).
add_executable(consumer main.cc port.cc)
target_link_libraries(consumer PRIVATE beckon::core)
# A host program with the packaged host backend (hooks and DefaultStorage) and the model store.
add_executable(consumer_store store_main.cc)
target_link_libraries(consumer_store PRIVATE beckon::core beckon::port_host)
