# Fuzz targets (issue 21). Each fuzz_TARGET.cpp is an LLVMFuzzerTestOneInput;
# in every build it also links with replay.cpp into replay_TARGET, which the
# test fuzz.replay.TARGET runs over corpus/TARGET (seeds, and every input a
# fuzzing run found: kept as regression tests). With PBVR_BUILD_FUZZERS
# (clang; scripts/fuzz.sh) fuzz_TARGET links with libFuzzer instead.

# pbvr_fuzz_target(NAME SOURCE LIBRARIES...): replay_NAME and its test, and
# fuzz_NAME with PBVR_BUILD_FUZZERS.
function(pbvr_fuzz_target name source)
  add_executable(replay_${name} ${source} replay.cpp)
  target_link_libraries(replay_${name} PRIVATE ${ARGN})
  add_test(NAME fuzz.replay.${name} COMMAND replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(_targets replay_${name})
  if(PBVR_BUILD_FUZZERS)
    add_executable(fuzz_${name} ${source})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
    list(APPEND _targets fuzz_${name})
  endif()
  set(_pbvr_last_fuzz_targets ${_targets} PARENT_SCOPE)
endfunction()

foreach(_target avs_ucd pbvm transfer_function pfm insitu_c_api)
  pbvr_fuzz_target(${_target} fuzz_${_target}.cpp pbvr)
endforeach()

# VTK's readers behind the adapter's wrapper (built with the adapter).
if(PBVR_WITH_VTK)
  foreach(_reader legacy:.vtk xml:.vtu)
    string(REPLACE ":" ";" _parts ${_reader})
    list(GET _parts 0 _kind)
    list(GET _parts 1 _suffix)
    pbvr_fuzz_target(vtk_${_kind} fuzz_vtk.cpp pbvr pbvr_vtk)
    foreach(_t IN LISTS _pbvr_last_fuzz_targets)
      target_compile_definitions(${_t} PRIVATE PBVR_FUZZ_SUFFIX="${_suffix}")
    endforeach()
  endforeach()
endif()
