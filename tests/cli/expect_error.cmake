# cmake -DEXE=pbvr-render -DEXPECT_RC=N -DARGS="a|b|..." [-DTOOL=name] -P expect_error.cmake
# Passes when EXE, run with ARGS, fails as pbvr-render promises: exit status
# EXPECT_RC, nothing on stdout, and exactly one line on stderr that starts
# with "TOOL: error: " (TOOL: pbvr-render unless given).
if(NOT DEFINED TOOL)
  set(TOOL pbvr-render)
endif()
string(REPLACE "|" ";" args "${ARGS}")
execute_process(COMMAND "${EXE}" ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
message(STATUS "exit status ${rc}, stderr: ${err}")
if(NOT rc STREQUAL "${EXPECT_RC}")
  message(FATAL_ERROR "expected exit status ${EXPECT_RC}, got '${rc}'")
endif()
if(NOT err MATCHES "^${TOOL}: error: [^\n]+\n$")
  message(FATAL_ERROR "stderr is not one line starting with '${TOOL}: error: '")
endif()
if(NOT out STREQUAL "")
  message(FATAL_ERROR "stdout is not empty: ${out}")
endif()
