# cmake -DGENERATOR=.. -DDATA=.. -DOUT=.. -DCOMMITTED=.. -P check_gesture_table.cmake
execute_process(COMMAND bash ${GENERATOR} ${DATA} ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${GENERATOR} failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT} ${COMMITTED} RESULT_VARIABLE differs)
if(differs)
  message(FATAL_ERROR "${COMMITTED} is stale: rerun ${GENERATOR}")
endif()
