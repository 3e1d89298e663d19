# Same decisions on host and target: the example's learning loop
# (port/mps2_an386/example/learning_loop.cc) built for both, run with the same streams and
# seeds for 2 x 10,000 decisions (the paper's learner, then the few-rewards learner), the continuous mode, and
# 2,000 decisions on the statistics descriptor (statistics_loop.cc); the traces must be identical, bit for bit (floats are
# printed from their bits). Host builds make beckon_trace_host; bare-metal builds make
# beckon_trace_target and the comparison test, which runs the host program named by
# BECKON_HOST_TRACE_PROGRAM (by default the host preset's build, which the test brings up to
# date itself when it is configured, and skips, saying how to run it, when it is not).
set(BECKON_EXAMPLE_DIR ${PROJECT_SOURCE_DIR}/port/mps2_an386/example)

if(BECKON_BARE_METAL)
  add_executable(beckon_trace_target trace_main.cc)
  beckon_target_image(beckon_trace_target)
  target_link_libraries(beckon_trace_target PRIVATE beckon_example_loop beckon_warnings)
  target_compile_definitions(beckon_trace_target PRIVATE BECKON_TRACE_ON_BOARD=1)

  set(BECKON_HOST_TRACE_PROGRAM ${PROJECT_SOURCE_DIR}/build/host/tests/trace/beckon_trace_host
    CACHE FILEPATH "host build of tests/trace/trace_main.cc to compare the target against")
  string(JOIN " " qemu ${CMAKE_CROSSCOMPILING_EMULATOR})
  add_test(NAME trace_host_equals_target
    COMMAND ${CMAKE_COMMAND}
      -DHOST=${BECKON_HOST_TRACE_PROGRAM}
      "-DQEMU=${qemu}"
      -DIMAGE=$<TARGET_FILE:beckon_trace_target>
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}
      -DMIN_STEPS=20000
      -DHOST_BUILD=${PROJECT_SOURCE_DIR}/build/host
      -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_traces.cmake)
  set_tests_properties(trace_host_equals_target PROPERTIES TIMEOUT 900 SKIP_REGULAR_EXPRESSION "SKIPPED:" LABELS qemu)
else()
  add_executable(beckon_trace_host trace_main.cc ${BECKON_EXAMPLE_DIR}/learning_loop.cc ${BECKON_EXAMPLE_DIR}/live_loop.cc
    ${BECKON_EXAMPLE_DIR}/statistics_loop.cc)
  target_include_directories(beckon_trace_host PRIVATE ${BECKON_EXAMPLE_DIR})
  target_compile_definitions(beckon_trace_host PRIVATE BECKON_TRACE_ON_BOARD=0)
  target_link_libraries(beckon_trace_host PRIVATE beckon::core beckon::port beckon_warnings beckon_sanitizers)
  # Host side only: the comparison itself needs the target (trace_host_equals_target above).
  add_test(NAME trace_host_side_only
    COMMAND ${CMAKE_COMMAND} -DHOST=$<TARGET_FILE:beckon_trace_host> -P ${CMAKE_CURRENT_SOURCE_DIR}/run_host_side.cmake)
  set_tests_properties(trace_host_side_only PROPERTIES TIMEOUT 600 LABELS unit)
endif()
