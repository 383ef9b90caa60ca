# pbvr-rfa's tests: the command line as a user runs it (CPU), and the GPU
# solver against the CPU one (CUDA builds; skipped without a GPU).
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(rfa_app_tests test_gpu_agreement.cpp test_png_writer.cpp
                             ${PROJECT_SOURCE_DIR}/examples/rfa_sim/sim/tests/support/structured_box.cpp)
target_include_directories(rfa_app_tests PRIVATE ${PROJECT_SOURCE_DIR}/examples/rfa_sim/sim/tests)
target_link_libraries(rfa_app_tests PRIVATE rfa_app GTest::gtest GTest::gtest_main)
if(PBVR_WITH_CUDA)
  set_target_properties(rfa_app_tests PROPERTIES BUILD_RPATH "\$ORIGIN;${CUDAToolkit_LIBRARY_DIR}")
endif()
gtest_discover_tests(rfa_app_tests DISCOVERY_TIMEOUT 60)

# A short treatment: exit 0, every output written, summary.json's keys.
set(_out ${CMAKE_CURRENT_BINARY_DIR}/short_run)
add_test(NAME rfa.cli.short_run
         COMMAND ${CMAKE_COMMAND} -DRFA=$<TARGET_FILE:pbvr-rfa> -DOUT=${_out}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_short_run.cmake)
# A GPU budget below any frame's cost: frames left out, counted, in order.
add_test(NAME rfa.cli.budget_skips
         COMMAND ${CMAKE_COMMAND} -DRFA=$<TARGET_FILE:pbvr-rfa> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/budget_skips
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_budget_skips.cmake)
# A bad command line: exit 2 and one line naming the problem.
add_test(NAME rfa.cli.bad_option COMMAND pbvr-rfa --out x --every 0)
set_tests_properties(rfa.cli.bad_option PROPERTIES
  PASS_REGULAR_EXPRESSION "pbvr-rfa: error: bad value '0' for --every: expected an integer in 1..1000000")
add_test(NAME rfa.cli.missing_out COMMAND pbvr-rfa --duration 10)
set_tests_properties(rfa.cli.missing_out PROPERTIES
  PASS_REGULAR_EXPRESSION "pbvr-rfa: error: --out DIR is required")
# A failed solve (a voltage the model cannot take): exit 1, one message, and
# what was written so far kept, summary.json saying "failed".
add_test(NAME rfa.cli.failed_run
         COMMAND ${CMAKE_COMMAND} -DRFA=$<TARGET_FILE:pbvr-rfa> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/failed_run
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_failed_run.cmake)

# pbvr-rfa --gui in a real window (Xvfb + xdotool, as gui/'s window test).
if(PBVR_WITH_GUI)
  find_program(XVFB_EXECUTABLE Xvfb)
  find_program(XDOTOOL_EXECUTABLE xdotool)
  if(XVFB_EXECUTABLE AND XDOTOOL_EXECUTABLE)
    add_test(NAME rfa.gui.window
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gui_run.sh $<TARGET_FILE:pbvr-rfa>
                     ${CMAKE_CURRENT_BINARY_DIR}/gui_run)
    set_tests_properties(rfa.gui.window PROPERTIES LABELS gui TIMEOUT 120 RUN_SERIAL TRUE)
  endif()
endif()
