find_package(GTest REQUIRED)
include(GoogleTest)

# The UI logic without a window.
add_executable(pbvr_gui_tests test_histogram.cpp test_orbit_control.cpp test_tf_editor.cpp)
target_link_libraries(pbvr_gui_tests PRIVATE pbvr_gui_logic GTest::gtest GTest::gtest_main)
target_compile_options(pbvr_gui_tests PRIVATE -Wall -Wextra -Wpedantic)
gtest_discover_tests(pbvr_gui_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gui)

# pbvr-view's bad input: one line on stderr, exit 1 (run time) or 2 (usage);
# none of these needs a display.
set(_view_expect ${PROJECT_SOURCE_DIR}/tests/cli/expect_error.cmake)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/corrupt_settings.json "{\"format\": \"pbvr-view-settings\"")
function(pbvr_view_error_test name expected_rc)
  string(REPLACE ";" "|" _args "${ARGN}")
  add_test(NAME gui.error.${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:pbvr-view> -DEXPECT_RC=${expected_rc}
                   -DTOOL=pbvr-view "-DARGS=${_args}" -P ${_view_expect})
  set_tests_properties(gui.error.${name} PROPERTIES LABELS gui)
endfunction()
pbvr_view_error_test(missing_mesh 1 ${CMAKE_CURRENT_BINARY_DIR}/no_such_mesh.inp)
pbvr_view_error_test(corrupt_settings 1 ${PBVR_TEST_DATA_DIR}/spx.inp
                     --settings ${CMAKE_CURRENT_BINARY_DIR}/corrupt_settings.json)
pbvr_view_error_test(unknown_flag 2 ${PBVR_TEST_DATA_DIR}/spx.inp --bogus)
pbvr_view_error_test(unknown_tf 2 ${PBVR_TEST_DATA_DIR}/spx.inp --tf nosuchpreset)
# No X display: the window cannot open, and the viewer says so.
add_test(NAME gui.error.no_display
         COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY
                 ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:pbvr-view> -DEXPECT_RC=1 -DTOOL=pbvr-view
                 "-DARGS=${PBVR_TEST_DATA_DIR}/spx.inp" -P ${_view_expect})
set_tests_properties(gui.error.no_display PROPERTIES LABELS gui)

# The viewer in a real window under Xvfb (tests/gui/window_test.sh), when
# Xvfb, xdotool and python3 are installed (scripts/install-deps.sh).
find_program(PBVR_XVFB Xvfb)
find_program(PBVR_XDOTOOL xdotool)
find_package(Python3 COMPONENTS Interpreter)
if(PBVR_XVFB AND PBVR_XDOTOOL AND Python3_Interpreter_FOUND)
  add_test(NAME gui.window
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/gui/window_test.sh $<TARGET_FILE:pbvr-view>
                   ${PBVR_TEST_DATA_DIR}/spx.inp ${CMAKE_CURRENT_BINARY_DIR}/window
                   $<TARGET_FILE:pbvr-render>)
  # Software OpenGL and a CPU renderer on the same cores: alone, not beside other tests.
  set_tests_properties(gui.window PROPERTIES LABELS gui TIMEOUT 120 RUN_SERIAL TRUE)
else()
  message(STATUS "pbvr: gui.window needs Xvfb, xdotool and python3; not added")
endif()
