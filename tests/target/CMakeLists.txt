# Target-only checks, run by `ctest --preset <target preset>` under QEMU
# (CMAKE_CROSSCOMPILING_EMULATOR from the toolchain file).

# --- the core doctest suites (tests/core/*_test.cc), the same sources as on the host ----------
# doctest allocates (its String, the test registry, iostream), so this one image links the
# heap and stdio (beckon_target_image HOSTED) and not the heap guard. The guard applies to
# firmware and the size images.
#
# Its header comes from a private copy: doctest::doctest's include folder is /usr/include,
# which would put the host's C library headers ahead of newlib's.
find_file(BECKON_DOCTEST_HEADER doctest.h PATHS /usr/include/doctest NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH REQUIRED)
configure_file(${BECKON_DOCTEST_HEADER} ${CMAKE_CURRENT_BINARY_DIR}/doctest_include/doctest/doctest.h COPYONLY)

file(GLOB BECKON_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/core/*_test.cc)
add_executable(core_tests_target target_main.cc ${BECKON_CORE_TEST_SOURCES})
beckon_unity_groups(core_tests_target ${PROJECT_SOURCE_DIR}/tests/core ${BECKON_CORE_TEST_GROUPS})
beckon_target_image(core_tests_target HOSTED)
target_include_directories(core_tests_target SYSTEM PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/doctest_include)
target_include_directories(core_tests_target PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
target_compile_definitions(core_tests_target PRIVATE
  BECKON_TEST_HOST=0
  DOCTEST_CONFIG_NO_MULTITHREADING
  DOCTEST_CONFIG_NO_POSIX_SIGNALS
  DOCTEST_CONFIG_NO_EXCEPTIONS_BUT_WITH_ALL_ASSERTS)
# newlib-nano prints floats only with _printf_float linked (doctest prints failed float CHECKs).
target_link_options(core_tests_target PRIVATE -Wl,-u,_printf_float)
target_link_libraries(core_tests_target PRIVATE beckon::core beckon_warnings)
add_test(NAME core_tests_target COMMAND core_tests_target)
set_tests_properties(core_tests_target PROPERTIES TIMEOUT 600 LABELS qemu)

# --- the heap guard fires ----------------------------------------------------------------------
# Two images that must not link (EXCLUDE_FROM_ALL); each test builds one and expects the
# guard's message.
foreach(kind IN ITEMS malloc new)
  add_executable(heap_guard_${kind} EXCLUDE_FROM_ALL heap_guard_${kind}.cc)
  beckon_target_image(heap_guard_${kind})
  target_link_libraries(heap_guard_${kind} PRIVATE beckon_warnings)
endforeach()
add_test(NAME heap_guard_rejects_malloc
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DTARGET=heap_guard_malloc
          "-DEXPECT=beckon heap guard: malloc is linked" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_link_failure.cmake)
add_test(NAME heap_guard_rejects_operator_new
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DTARGET=heap_guard_new
          "-DEXPECT=beckon heap guard: operator new is linked" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_link_failure.cmake)
# Both run ninja in this build tree: never at the same time.
set_tests_properties(heap_guard_rejects_malloc heap_guard_rejects_operator_new PROPERTIES
  RESOURCE_LOCK beckon_build_tree TIMEOUT 300 LABELS qemu)
