# cmake -DMODE=package|subdirectory -DBECKON_BUILD_DIR=<configured beckon build>
#       -DBECKON_SOURCE_DIR=<beckon source> -DWORK=<scratch dir> -DGENERATOR=<generator>
#       -DBUILD_TYPE=<config> [-DWITH_CLI=ON] -P run_consumer.cmake
# package: installs BECKON_BUILD_DIR into WORK/prefix, then configures, builds and runs
# tests/consumer with find_package(beckon): `consumer` (beckon::core and its own port) and
# `consumer_store` (beckon::core and beckon::port_host: a model saved and loaded through the
# store). With WITH_CLI it then moves the prefix elsewhere and runs the installed `beckon`:
# `--version` must name the data beside the binary (not the source tree compiled into it),
# `demo --runs 2` must work from there, then BECKON_DATA_DIR is tried.
# subdirectory: the same programs with add_subdirectory.
set(consumer_build ${WORK}/${MODE}-build)
file(REMOVE_RECURSE ${consumer_build})
file(MAKE_DIRECTORY ${WORK})  # the commands run in it (either mode may run first, or alone)
set(configure_args -S ${BECKON_SOURCE_DIR}/tests/consumer -B ${consumer_build} -G ${GENERATOR}
  -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DBECKON_CONSUMER_MODE=${MODE})
if(MODE STREQUAL "package")
  set(prefix ${WORK}/prefix)
  file(REMOVE_RECURSE ${prefix})
  execute_process(COMMAND ${CMAKE_COMMAND} --install ${BECKON_BUILD_DIR} --prefix ${prefix} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cmake --install ${BECKON_BUILD_DIR} failed")
  endif()
  list(APPEND configure_args -DCMAKE_PREFIX_PATH=${prefix})
else()
  list(APPEND configure_args -DBECKON_SOURCE_DIR=${BECKON_SOURCE_DIR})
endif()

# run(<name> <expected exit status> <output variable> COMMAND ...): fails the test on another status.
function(run name expected out_var)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out WORKING_DIRECTORY ${WORK})
  if(NOT rc STREQUAL "${expected}")
    message(FATAL_ERROR "consumer (${MODE}) ${name}: exit status ${rc}, expected ${expected}:\n${out}")
  endif()
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()
# expect(<name> <text> <output>): fails the test unless the output contains the text.
function(expect name text output)
  string(FIND "${output}" "${text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "consumer (${MODE}) ${name}: the output does not say \"${text}\":\n${output}")
  endif()
endfunction()

run(configure 0 out ${CMAKE_COMMAND} ${configure_args})
run(build 0 out ${CMAKE_COMMAND} --build ${consumer_build})
run(consumer 0 out ${consumer_build}/consumer)
expect(consumer "GNG nodes after 6 decisions" "${out}")
message(STATUS "consumer (${MODE}): ${out}")
run(consumer_store 0 out ${consumer_build}/consumer_store)
expect(consumer_store "saved and loaded through the store" "${out}")
message(STATUS "consumer (${MODE}): ${out}")

if(NOT MODE STREQUAL "package" OR NOT WITH_CLI)
  return()
endif()

# The installed CLI, with the prefix moved away from where it was installed and no
# BECKON_DATA_DIR: only <bin>/../share/beckon can give it the data (the source tree compiled
# in would say so in --version).
set(moved ${WORK}/moved/beckon-prefix)
file(REMOVE_RECURSE ${WORK}/moved ${WORK}/demo-out ${WORK}/data-elsewhere)
file(MAKE_DIRECTORY ${WORK}/moved)
file(RENAME ${prefix} ${moved})
set(no_env ${CMAKE_COMMAND} -E env --unset=BECKON_DATA_DIR)
run("beckon --version" 0 out ${no_env} ${moved}/bin/beckon --version)
expect("beckon --version" "data: ${moved}/share/beckon (beside the binary)" "${out}")
run("beckon demo --runs 2" 0 out ${no_env} ${moved}/bin/beckon demo --runs 2 --out ${WORK}/demo-out)
expect("beckon demo --runs 2" "Average cumulative error, 2 runs x 250 epochs" "${out}")
expect("beckon demo --runs 2" "2 runs x 6 learners" "${out}")
foreach(file IN ITEMS summary.json curves.csv learning_curves.png)
  if(NOT EXISTS ${WORK}/demo-out/${file})
    message(FATAL_ERROR "consumer (${MODE}): the installed beckon demo wrote no ${file}")
  endif()
endforeach()
message(STATUS "consumer (${MODE}): the installed beckon demo --runs 2 ran from ${moved}")

# Without share/beckon beside it: BECKON_DATA_DIR, used as given.
file(RENAME ${moved}/share/beckon ${WORK}/data-elsewhere)
set(with_env ${CMAKE_COMMAND} -E env BECKON_DATA_DIR=${WORK}/data-elsewhere)
run("BECKON_DATA_DIR beckon --version" 0 out ${with_env} ${moved}/bin/beckon --version)
expect("BECKON_DATA_DIR beckon --version" "data: ${WORK}/data-elsewhere (BECKON_DATA_DIR)" "${out}")
run("BECKON_DATA_DIR beckon demo" 0 out ${with_env} ${moved}/bin/beckon demo --runs 1 --epochs 2 --out ${WORK}/demo-out)
expect("BECKON_DATA_DIR beckon demo" "1 runs x 6 learners" "${out}")
set(wrong_env ${CMAKE_COMMAND} -E env BECKON_DATA_DIR=${WORK}/nowhere)
run("BECKON_DATA_DIR=nowhere beckon demo" 1 out ${wrong_env} ${moved}/bin/beckon demo --runs 1 --epochs 2 --out ${WORK}/demo-out)
expect("BECKON_DATA_DIR=nowhere beckon demo" "${WORK}/nowhere/kinect2-laban: no such folder" "${out}")
expect("BECKON_DATA_DIR=nowhere beckon demo" "comes from BECKON_DATA_DIR" "${out}")
# Neither: the source tree compiled in is the last resort, and --version says so.
run("beckon --version (no data)" 0 out ${no_env} ${moved}/bin/beckon --version)
expect("beckon --version (no data)" "(the source tree)" "${out}")
message(STATUS "consumer (${MODE}): the data found beside the binary, through BECKON_DATA_DIR, and refused from a wrong one")
