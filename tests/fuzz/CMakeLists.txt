# Fuzz targets (issue 21). Each fuzz_TARGET.cpp is an LLVMFuzzerTestOneInput;
# in every build it also links with replay.cpp into replay_TARGET, which the
# test fuzz.replay.TARGET runs over corpus/TARGET (seeds, and every input a
# fuzzing run found: kept as regression tests). With PBVR_BUILD_FUZZERS
# (clang; scripts/fuzz.sh) fuzz_TARGET links with libFuzzer instead.
set(_pbvr_fuzz_targets avs_ucd pbvm transfer_function pfm insitu_c_api)
foreach(_target IN LISTS _pbvr_fuzz_targets)
  add_executable(replay_${_target} fuzz_${_target}.cpp replay.cpp)
  target_link_libraries(replay_${_target} PRIVATE pbvr)
  add_test(NAME fuzz.replay.${_target}
           COMMAND replay_${_target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${_target})
  if(PBVR_BUILD_FUZZERS)
    add_executable(fuzz_${_target} fuzz_${_target}.cpp)
    target_compile_options(fuzz_${_target} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${_target} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${_target} PRIVATE pbvr)
  endif()
endforeach()
