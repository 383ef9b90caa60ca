# A renderer's share too small for any frame (ctest rfa.cli.budget_skips):
# frames are left out, the PNGs stay numbered in order, and the history keeps
# a point at every frame step, rendered or not.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${RFA} --out ${OUT} --tets 5000 --duration 30 --every 1 --size 160x120
                        --gpu-budget 0.01
                RESULT_VARIABLE status ERROR_VARIABLE errors)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "pbvr-rfa exited ${status}: ${errors}")
endif()
file(READ ${OUT}/summary.json summary)
string(JSON frames GET "${summary}" frames)
string(JSON skipped GET "${summary}" frames_skipped)
math(EXPR total "${frames} + ${skipped}")
if(skipped LESS 1 OR frames LESS 1 OR NOT total EQUAL 30)
  message(FATAL_ERROR "30 frame steps: ${frames} frames and ${skipped} skipped")
endif()
math(EXPR last "${frames} - 1")
string(LENGTH "${last}" digits)
math(EXPR pad "4 - ${digits}")
string(REPEAT "0" ${pad} zeros)
if(NOT EXISTS ${OUT}/death_${zeros}${last}.png)
  message(FATAL_ERROR "no death_${zeros}${last}.png for frame ${last}")
endif()
file(STRINGS ${OUT}/history.csv lines)
list(LENGTH lines rows)
if(NOT rows EQUAL 31)
  message(FATAL_ERROR "history.csv has ${rows} lines, not a header and 30 points")
endif()
