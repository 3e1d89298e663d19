# cmake "-DQEMU=<emulator command>" -DIMAGE=<bench image> -DOUT=<file> -P run_bench.cmake
# The ctest bench_instructions_per_gesture: runs the bench firmware under QEMU -icount shift=0
# and prints what it printed. When the bench passes its output is kept in OUT, from which
# tools/size_report takes the instruction counts instead of running the bench again (it runs
# the bench itself when OUT is missing or older than the image).
separate_arguments(qemu UNIX_COMMAND "${QEMU}")
file(REMOVE "${OUT}" "${OUT}.part")
execute_process(COMMAND ${qemu} -icount shift=0 -kernel ${IMAGE}
  OUTPUT_FILE "${OUT}.part" ERROR_VARIABLE err RESULT_VARIABLE rc)
execute_process(COMMAND ${CMAKE_COMMAND} -E cat "${OUT}.part")
if(NOT err STREQUAL "")
  message("${err}")
endif()
if(NOT rc EQUAL 0)
  file(REMOVE "${OUT}.part")
  message(FATAL_ERROR "the bench failed (exit ${rc})")
endif()
file(RENAME "${OUT}.part" "${OUT}")
