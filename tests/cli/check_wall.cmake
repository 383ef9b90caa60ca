# cmake -DEXE=pbvr-render -DCHECK=pbvr_check_image -DMESH=spx.inp -DDIR=out
#       [-DLAUNCH="mpiexec|-n|4|--oversubscribe"] [-DRANKS=4] [-DEXTRA="--partition|rcb"]
#       -P check_wall.cmake
# Renders a 2x2 wall of 160x90 tiles with 10-pixel mullions (the wall is
# 330x190) and passes when every tile, and the overview's tiles, equal value
# for value the crops at x = c*(160 + 10), y = r*(90 + 10) of the whole wall
# rendered by one process. With LAUNCH (an MPI launcher and its arguments) the
# wall, and the whole image, are rendered under it, and the stats must say
# `ranks` RANKS and list `cells_per_rank` adding up to the mesh's cells.
string(REPLACE "|" ";" launch "${LAUNCH}")
string(REPLACE "|" ";" extra "${EXTRA}")
set(common ${MESH} --frames 3 --backend cpu --threads 1 --quiet)
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${ARGN}\nfailed (${rc}): ${out}${err}")
  endif()
endfunction()
function(same_as_crop part x y)
  execute_process(COMMAND ${CHECK} --crop ${part} ${DIR}/whole.pfm ${x} ${y} RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${part} is not the crop of the whole wall at ${x},${y}")
  endif()
endfunction()

file(MAKE_DIRECTORY ${DIR})
run(${EXE} ${common} --size 330x190 -o ${DIR}/whole.pfm)
run(${launch} ${EXE} ${common} ${extra} --tiles 2x2 --tile-size 160x90 --mullion 10
    -o ${DIR}/tile_%d.pfm --overview ${DIR}/overview.pfm --stats ${DIR}/wall.json)
foreach(t 0 1 2 3)
  math(EXPR x "(${t} % 2) * 170")
  math(EXPR y "(${t} / 2) * 100")
  same_as_crop(${DIR}/tile_${t}.pfm ${x} ${y})
  # The overview holds each tile where the wall shows it.
  execute_process(COMMAND ${CHECK} --crop ${DIR}/tile_${t}.pfm ${DIR}/overview.pfm ${x} ${y}
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the overview does not hold tile ${t} at ${x},${y}")
  endif()
endforeach()
if(NOT LAUNCH)
  return()
endif()
run(${launch} ${EXE} ${common} ${extra} --size 330x190 -o ${DIR}/ranks_whole.pfm)
same_as_crop(${DIR}/ranks_whole.pfm 0 0)
file(READ ${DIR}/wall.json stats)
string(JSON ranks GET "${stats}" ranks)
string(JSON cells GET "${stats}" cells)
string(JSON listed LENGTH "${stats}" cells_per_rank)
if(NOT ranks EQUAL RANKS OR NOT listed EQUAL RANKS)
  message(FATAL_ERROR "the stats say ranks ${ranks} and list ${listed} ranks' cells, not ${RANKS}")
endif()
set(sum 0)
math(EXPR last "${RANKS} - 1")
foreach(r RANGE ${last})
  string(JSON n GET "${stats}" cells_per_rank ${r})
  if(n LESS 1)
    message(FATAL_ERROR "rank ${r} rendered ${n} cells")
  endif()
  math(EXPR sum "${sum} + ${n}")
endforeach()
if(NOT sum EQUAL cells)
  message(FATAL_ERROR "cells_per_rank adds up to ${sum}, the frame had ${cells} cells")
endif()
message(STATUS "ranks ${ranks}, cells ${cells}, cells_per_rank adds up")
