# cmake -DPNG=f.png -DSTATS=f.json -DWIDTH=w -DHEIGHT=h -DBACKEND=cpu -DCELLS=n
#       -DCELLS_SKIPPED=k -DBUDGET=p -P check_stats.cmake
# Checks what `pbvr-render --stats` wrote: a PNG of the asked size, and a JSON
# object with every documented key holding sane values.

# --- the PNG: signature, then the IHDR chunk with width and height ---
if(NOT EXISTS "${PNG}")
  message(FATAL_ERROR "no image at ${PNG}")
endif()
file(READ "${PNG}" header LIMIT 24 HEX)
string(SUBSTRING "${header}" 0 16 signature)
string(SUBSTRING "${header}" 24 8 chunk)
if(NOT signature STREQUAL "89504e470d0a1a0a" OR NOT chunk STREQUAL "49484452")
  message(FATAL_ERROR "${PNG} does not start like a PNG: ${header}")
endif()
string(SUBSTRING "${header}" 32 8 width_hex)
string(SUBSTRING "${header}" 40 8 height_hex)
math(EXPR png_width "0x${width_hex}")
math(EXPR png_height "0x${height_hex}")
if(NOT png_width EQUAL WIDTH OR NOT png_height EQUAL HEIGHT)
  message(FATAL_ERROR "${PNG} is ${png_width}x${png_height}, expected ${WIDTH}x${HEIGHT}")
endif()

# --- the stats ---
if(NOT EXISTS "${STATS}")
  message(FATAL_ERROR "no stats at ${STATS}")
endif()
file(READ "${STATS}" json)
message(STATUS "stats: ${json}")

# Sets `out` to the value at the path of keys after `type`, failing unless it
# exists with JSON type `type`.
function(get_member out type)
  string(JSON actual_type ERROR_VARIABLE error TYPE "${json}" ${ARGN})
  if(error)
    message(FATAL_ERROR "stats: ${error}")
  endif()
  if(NOT actual_type STREQUAL type)
    message(FATAL_ERROR "stats: '${ARGN}' is ${actual_type}, expected ${type}")
  endif()
  string(JSON value GET "${json}" ${ARGN})
  set(${out} "${value}" PARENT_SCOPE)
endfunction()

function(expect condition_text)
  if(NOT (${ARGN}))
    message(FATAL_ERROR "stats: expected ${condition_text}")
  endif()
endfunction()

get_member(backend STRING backend)
get_member(device STRING device)
get_member(cells NUMBER cells)
get_member(cells_skipped NUMBER cells_skipped)
get_member(expected NUMBER expected_candidates)
get_member(generated NUMBER particles_generated)
get_member(culled NUMBER particles_culled)
get_member(reused BOOLEAN budget_reused)
get_member(emitted NUMBER particles_emitted)
get_member(projected NUMBER particles_projected)
get_member(ms OBJECT ms)
get_member(total_ms NUMBER total_ms)

expect("backend ${BACKEND}, got '${backend}'" backend STREQUAL BACKEND)
if(device STREQUAL "")
  message(FATAL_ERROR "stats: expected a device name")
endif()
expect("cells ${CELLS}, got ${cells}" cells EQUAL CELLS)
expect("cells_skipped ${CELLS_SKIPPED}, got ${cells_skipped}" cells_skipped EQUAL CELLS_SKIPPED)
# Paper mode draws p_max candidates weighted by the cells' largest opacities:
# at most p_max in expectation, and far from the expectation means a bug.
string(REGEX REPLACE "\\..*$" "" expected_whole "${expected}")
expect("0 < expected_candidates <= ${BUDGET}, got ${expected}"
       expected_whole GREATER 0 AND NOT expected_whole GREATER BUDGET)
math(EXPR low "${expected_whole} / 2")
math(EXPR high "${expected_whole} * 2 + 10")
expect("particles_generated near ${expected}, got ${generated}"
       generated GREATER low AND generated LESS high)
expect("no culled candidates in a framed view, got ${culled}" culled EQUAL 0)
expect("0 < particles_emitted <= particles_generated, got ${emitted}"
       emitted GREATER 0 AND NOT emitted GREATER generated)
expect("0 < particles_projected <= particles_emitted, got ${projected}"
       projected GREATER 0 AND NOT projected GREATER emitted)
expect("total_ms > 0, got ${total_ms}" total_ms GREATER 0)

string(JSON stage_count LENGTH "${json}" ms)
expect("at least one stage in ms" stage_count GREATER 0)
math(EXPR last_stage "${stage_count} - 1")
foreach(index RANGE ${last_stage})
  string(JSON stage MEMBER "${json}" ms ${index})
  get_member(stage_ms NUMBER ms "${stage}")
  expect("stage '${stage}' >= 0 ms, got ${stage_ms}" NOT stage_ms LESS 0)
endforeach()
