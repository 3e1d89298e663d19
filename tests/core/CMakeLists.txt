# Core doctest suites on the host. The same sources are built for the target by
# tests/target (run under QEMU).
file(GLOB BECKON_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(core_tests ${BECKON_CORE_TEST_SOURCES})
beckon_unity_groups(core_tests ${CMAKE_CURRENT_SOURCE_DIR} ${BECKON_CORE_TEST_GROUPS})
target_link_libraries(core_tests PRIVATE beckon_doctest_main beckon::core beckon::port doctest::doctest beckon_warnings beckon_sanitizers)
target_compile_definitions(core_tests PRIVATE BECKON_TEST_HOST=1)
doctest_discover_tests(core_tests)
beckon_doctest_labels(core_tests)  # unit (or slow)
# alloc_guard_test.cc counts the C allocation functions too: every object of core_tests
# calls them through its __wrap_ versions.
target_link_options(core_tests PRIVATE
  -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=aligned_alloc,--wrap=posix_memalign)

# A firmware-like build with no feature beyond the paper (its own core library): configs and
# images that need a feature are refused with kUnsupportedFeature (paper_build/).
beckon_core_variant(beckon_core_paper_build)
add_executable(core_paper_build_tests ${CMAKE_CURRENT_SOURCE_DIR}/paper_build/feature_refusal_test.cc)
target_link_libraries(core_paper_build_tests PRIVATE beckon_doctest_main beckon_core_paper_build beckon::port doctest::doctest beckon_warnings
  beckon_sanitizers)
doctest_discover_tests(core_paper_build_tests)
beckon_doctest_labels(core_paper_build_tests)
