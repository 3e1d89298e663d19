# cmake -DHOST=<host program> -DQEMU="<emulator command>" -DIMAGE=<target image>
#       -DWORK=<dir> -DMIN_STEPS=<n> -P compare_traces.cmake
# Runs the trace program on the host and the trace image under QEMU and requires identical
# output: every decision (reference node, branch, action bits, reward, node count) and the
# final state digest.
# The host program comes from the host preset's build: if that build is configured, bring the
# program up to date first (a stale one would differ for the wrong reason); if it is not, skip
# with the way to run the comparison (ctest reads "SKIPPED:" through SKIP_REGULAR_EXPRESSION).
if(HOST_BUILD AND EXISTS "${HOST_BUILD}/CMakeCache.txt")
  string(FIND "${HOST}" "${HOST_BUILD}/" in_host_build)
  if(in_host_build EQUAL 0)
    execute_process(COMMAND ${CMAKE_COMMAND} --build ${HOST_BUILD} --target beckon_trace_host
                    RESULT_VARIABLE build_rc OUTPUT_QUIET)
    if(NOT build_rc EQUAL 0)
      message(FATAL_ERROR "building beckon_trace_host in ${HOST_BUILD} failed (exit ${build_rc})")
    endif()
  endif()
endif()
if(NOT EXISTS "${HOST}")
  message(STATUS "SKIPPED: the host trace program ${HOST} does not exist, so there is nothing to "
    "compare the target against. Configure the host preset once (cmake --preset host), then this "
    "test builds it itself; or point the cache variable BECKON_HOST_TRACE_PROGRAM at a "
    "beckon_trace_host binary.")
  return()
endif()
separate_arguments(qemu UNIX_COMMAND "${QEMU}")
set(host_out ${WORK}/trace_host.txt)
set(target_out ${WORK}/trace_target.txt)

execute_process(COMMAND ${HOST} OUTPUT_FILE ${host_out} RESULT_VARIABLE host_rc)
execute_process(COMMAND ${qemu} ${IMAGE} OUTPUT_FILE ${target_out} RESULT_VARIABLE target_rc)
if(NOT host_rc EQUAL 0 OR NOT target_rc EQUAL 0)
  message(FATAL_ERROR "trace programs failed: host exit ${host_rc}, target exit ${target_rc}")
endif()

file(STRINGS ${target_out} steps REGEX "^step=")
list(LENGTH steps step_count)
if(step_count LESS MIN_STEPS)
  message(FATAL_ERROR "the target trace has ${step_count} decisions, expected at least ${MIN_STEPS}")
endif()

execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${host_out} ${target_out} RESULT_VARIABLE differs)
if(differs)
  find_program(DIFF diff)
  if(DIFF)
    execute_process(COMMAND ${DIFF} ${host_out} ${target_out} OUTPUT_VARIABLE delta)
    string(SUBSTRING "${delta}" 0 2000 delta)
  endif()
  message(FATAL_ERROR "host and target traces differ (${host_out} vs ${target_out}). "
    "Both programs must be built from the same sources: rebuild the host preset and this one.\n${delta}")
endif()
file(STRINGS ${target_out} spots REGEX "^spot ")
list(LENGTH spots spot_count)
if(spot_count EQUAL 0)
  message(FATAL_ERROR "the target trace has no spotting decisions (continuous mode)")
endif()
file(STRINGS ${target_out} statistics REGEX "^statistics step=")
list(LENGTH statistics statistics_count)
if(statistics_count EQUAL 0)
  message(FATAL_ERROR "the target trace has no decisions on the statistics descriptor")
endif()
file(STRINGS ${target_out} summary REGEX "^(summary|live: tags|statistics summary)")
message(STATUS "host and target traces are identical: ${step_count} decisions, ${spot_count} spots, "
  "${statistics_count} decisions on the statistics descriptor\n  ${summary}")
