# Core suites (tests/core) build for the host and for the target; host suites (tests/host)
# only for the host; target-only checks live in tests/target. tests/trace builds the example
# learning loop for both and compares their decisions; tests/consumer is a separate project
# built against the installed package.

# beckon_unity_groups(<target> <folder> "<a b c>" "<d e>" ...): the target's <folder>/<name>_test.cc
# files compiled one unit per group (doctest and the headers parsed once per unit, not per file:
# about half the build time). Files whose file-local helpers share a name (two Person(), two
# kTake) go in different groups; a file in no group is compiled on its own.
function(beckon_unity_groups target folder)
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  foreach(group IN LISTS ARGN)
    string(REPLACE " " ";" names "${group}")
    list(GET names 0 first)
    foreach(name IN LISTS names)
      set_source_files_properties(${folder}/${name}_test.cc TARGET_DIRECTORY ${target} PROPERTIES UNITY_GROUP ${first})
    endforeach()
  endforeach()
endfunction()
# The core suites' groups, on the host (tests/core) and on the targets (tests/target).
set(BECKON_CORE_TEST_GROUPS "bad_input descriptor engine few_rewards gng learner spotter"
                            "model_image learning model_store models statistics options vocabulary growth")

if(BECKON_BARE_METAL)
  add_subdirectory(target)
  add_subdirectory(trace)
else()
  find_package(doctest REQUIRED)
  include(doctest)
  # Labels of a doctest binary's ctest tests, from its test cases after each link:
  # `unit`, or `slow` for those in the doctest suite "slow" (tests/doctest_labels.cmake).
  # Call after doctest_discover_tests(target): ctest reads this file after doctest's.
  function(beckon_doctest_labels target)
    set(labels ${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake)
    add_custom_command(TARGET ${target} POST_BUILD
      COMMAND ${CMAKE_COMMAND} -DEXECUTABLE=$<TARGET_FILE:${target}> -DOUT=${labels}
              -P ${PROJECT_SOURCE_DIR}/tests/doctest_labels.cmake
      BYPRODUCTS ${labels} VERBATIM)
    set(include ${CMAKE_CURRENT_BINARY_DIR}/${target}_labels_include.cmake)
    file(WRITE ${include} "if(EXISTS \"${labels}\")\n  include(\"${labels}\")\nendif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${include})
  endfunction()
  # One doctest runner (its implementation, about 10 s of compiling) for the host's three
  # test programs, compiled once instead of once each.
  add_library(beckon_doctest_main OBJECT core/host_main.cc)
  target_link_libraries(beckon_doctest_main PRIVATE doctest::doctest beckon_warnings beckon_sanitizers)
  add_subdirectory(core)
  add_subdirectory(trace)
  # A separate project builds against the installed package and as a subdirectory.
  foreach(mode IN ITEMS package subdirectory)
    add_test(NAME consumer_${mode}
      COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DBECKON_BUILD_DIR=${PROJECT_BINARY_DIR}
              -DBECKON_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer
              "-DGENERATOR=${CMAKE_GENERATOR}" -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DWITH_CLI=${BECKON_BUILD_HOST}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
    set_tests_properties(consumer_${mode} PROPERTIES TIMEOUT 600 LABELS package)
  endforeach()
  if(BECKON_BUILD_HOST)
    add_subdirectory(host)
  endif()
endif()
