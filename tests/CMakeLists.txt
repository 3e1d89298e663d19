# Core suites (tests/core) build for the host and for the target; host suites (tests/host)
# only for the host; target-only checks live in tests/target. tests/trace builds the example
# learning loop for both and compares their decisions; tests/consumer is a separate project
# built against the installed package.
if(BECKON_BARE_METAL)
  add_subdirectory(target)
  add_subdirectory(trace)
else()
  find_package(doctest REQUIRED)
  include(doctest)
  add_subdirectory(core)
  add_subdirectory(trace)
  # A separate project builds against the installed package and as a subdirectory.
  foreach(mode IN ITEMS package subdirectory)
    add_test(NAME consumer_${mode}
      COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DBECKON_BUILD_DIR=${PROJECT_BINARY_DIR}
              -DBECKON_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer
              "-DGENERATOR=${CMAKE_GENERATOR}" -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DWITH_CLI=${BECKON_BUILD_HOST}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
    set_tests_properties(consumer_${mode} PROPERTIES TIMEOUT 600)
  endforeach()
  if(BECKON_BUILD_HOST)
    add_subdirectory(host)
  endif()
endif()
