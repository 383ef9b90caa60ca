# A voltage far beyond the model's range: the run stops with one message,
# exit status 1, and keeps what it wrote (ctest rfa.cli.failed_run).
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${RFA} --out ${OUT} --tets 5000 --duration 60 --every 1 --size 64x48
                        --voltage 400
                RESULT_VARIABLE status ERROR_VARIABLE errors)
if(NOT status EQUAL 1)
  message(FATAL_ERROR "expected exit status 1, got ${status}: ${errors}")
endif()
if(NOT errors MATCHES "pbvr-rfa: error: .*non-physical temperature")
  message(FATAL_ERROR "no clear message: ${errors}")
endif()
file(READ ${OUT}/summary.json summary)
string(JSON status GET "${summary}" status)
if(NOT status STREQUAL "failed" OR NOT EXISTS ${OUT}/history.csv)
  message(FATAL_ERROR "what was written is not kept: status ${status}")
endif()
