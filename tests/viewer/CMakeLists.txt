# The browser replay (label `viewer`): nsq compare --view on the Fig. 5 scenario writes the page
# (default path, out/ of the working folder), then the file is checked and the page driven in
# headless chromium. Only where the page is built (node and npm) and chromium is installed.
if(NOT TARGET nsq_viewer)
  message(STATUS "nsq: viewer tests left out (the replay page is not built)")
  return()
endif()
find_program(NSQ_CHROMIUM NAMES chromium chromium-browser)

set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(replay ${work}/out/fig5_approach_link4/replay.html)
add_test(NAME viewer.make_replay
         COMMAND ${CMAKE_COMMAND} -E chdir ${work}
                 $<TARGET_FILE:nsq> compare ${PROJECT_SOURCE_DIR}/scenarios/paper/fig5_approach_link4.yaml --view)
add_test(NAME viewer.clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${work})
add_test(NAME viewer.prepare COMMAND ${CMAKE_COMMAND} -E make_directory ${work})
set_tests_properties(viewer.clean PROPERTIES FIXTURES_SETUP viewer_clean LABELS viewer)
set_tests_properties(viewer.prepare PROPERTIES FIXTURES_SETUP viewer_work FIXTURES_REQUIRED viewer_clean
                     LABELS viewer)
set_tests_properties(viewer.make_replay PROPERTIES FIXTURES_SETUP viewer_replay
                     FIXTURES_REQUIRED viewer_work LABELS viewer)

add_test(NAME viewer.replay_file
         COMMAND ${NSQ_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/replay_file_test.mjs ${replay})
set_tests_properties(viewer.replay_file PROPERTIES FIXTURES_REQUIRED viewer_replay LABELS viewer)

if(NSQ_CHROMIUM)
  add_test(NAME viewer.browser
           COMMAND ${NSQ_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.mjs ${NSQ_VIEWER_MODULES}
                   ${NSQ_CHROMIUM} ${replay} ${work}/screenshots)
  set_tests_properties(viewer.browser PROPERTIES FIXTURES_REQUIRED viewer_replay LABELS viewer
                       TIMEOUT 120)
else()
  message(STATUS "nsq: viewer.browser left out: chromium not found")
endif()
