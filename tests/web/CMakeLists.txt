# Tests of the teaching UIs (issue 6); where their tools are missing they report themselves skipped:
#   teach_web  the page in Debian's chromium, headless, driven by playwright-core (node);
#              needs `chromium`, `nodejs` + `npm`, and `npm ci` in tests/web (without it the
#              three browser tests say SKIPPED at run time: tools/test runs it first);
#              writes ${CMAKE_BINARY_DIR}/artifacts/teach.png
#   teach_web_stream  beckon play into teach --stream, the page spotting (issue 10)
#   teach_web_layout  the page at 360 ... 2560 px: widths, overlaps, buttons, axe-core, contrast (issue 23)
#   teach_web_status  the page's statuses at every moment (issue 23)
#   teach_web_vocabulary  the page with the seven-gesture vocabulary: seven buttons and rows (issue 26)
#   teach_tty  `beckon teach --tty` in a detached tmux session; needs `tmux`.
# The API's error paths are doctest cases in tests/host/teach_test.cc (host_tests).
find_program(BECKON_NODE node)
find_program(BECKON_CHROMIUM chromium)
find_program(BECKON_TMUX tmux)
find_program(BECKON_BASH bash)

# beckon_browser_test(NAME SCRIPT [LABELS L...] [ARGS A...]): `node SCRIPT` against the built
# beckon (and ARGS), labelled browser and teach (and Ls); a line "SKIPPED: " (no playwright-core,
# no data) reports it skipped.
function(beckon_browser_test name script)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "LABELS;ARGS")
  add_test(NAME ${name}
    COMMAND ${BECKON_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/${script}
            --beckon $<TARGET_FILE:beckon> --artifacts ${CMAKE_BINARY_DIR}/artifacts ${arg_ARGS}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set(labels browser teach ${arg_LABELS})
  set_tests_properties(${name} PROPERTIES TIMEOUT 600 LABELS "${labels}"
    ENVIRONMENT "CHROMIUM=${BECKON_CHROMIUM}" SKIP_REGULAR_EXPRESSION "SKIPPED: ")
endfunction()

if(BECKON_NODE AND BECKON_CHROMIUM)
  beckon_browser_test(teach_web teach.test.mjs)
  # Issue 9: all three gestures taught through the page as the `visible` teacher would.
  beckon_browser_test(teach_web_visible teach_visible.test.mjs)
  # One MSRC-12 subject at the page (teach --person p06, pretrained on the other nine): taught
  # in fewer than 100 presses, then 9 in 10 of the next 10 performances of each gesture right.
  # SKIPPED where ../shared/data is missing.
  beckon_browser_test(teach_web_visible_msrc12 teach_visible.test.mjs
    ARGS --data ${PROJECT_SOURCE_DIR}/../shared/data/msrc12 --person p06 --after 10)
  # Issue 10: beckon play -> teach --stream over loopback TCP, spotted and rewarded on the page.
  beckon_browser_test(teach_web_stream teach_stream.test.mjs LABELS live)
  # Issue 23: the page at seven viewports (no overflow, no overlap, whole buttons, axe-core, the
  # goal labels' contrast), and its statuses at every moment.
  beckon_browser_test(teach_web_layout teach_layout.test.mjs)
  beckon_browser_test(teach_web_status teach_status.test.mjs)
  # Issue 26: the seven-gesture vocabulary's buttons and table (SKIPPED where ../shared/data is missing).
  beckon_browser_test(teach_web_vocabulary teach_vocabulary.test.mjs)
else()
  foreach(name IN ITEMS teach_web teach_web_visible teach_web_visible_msrc12 teach_web_stream teach_web_layout teach_web_status
                        teach_web_vocabulary)
    beckon_skipped_test(${name} "needs node and chromium (and npm ci in tests/web)")
    set_tests_properties(${name} PROPERTIES LABELS browser)
  endforeach()
endif()

if(BECKON_TMUX AND BECKON_BASH)
  add_test(NAME teach_tty COMMAND ${BECKON_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tty_test.sh $<TARGET_FILE:beckon>)
  set_tests_properties(teach_tty PROPERTIES TIMEOUT 600 LABELS "slow;teach;tty")
else()
  beckon_skipped_test(teach_tty "needs tmux and bash")
  set_tests_properties(teach_tty PROPERTIES LABELS slow)
endif()
