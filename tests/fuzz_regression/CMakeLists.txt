# The fuzz targets' corpora replayed as ordinary CTest tests (no clang, no libFuzzer needed):
# one executable per target, the target's LLVMFuzzerTestOneInput (fuzz/fuzz_<target>.cpp)
# linked with replay_main.cpp, fed every file of fuzz/corpus/<target>.
# fuzz_regression.<target> replays the corpus; fuzz_crash.<target> replays the reproducers of
# crashes found by fuzzing (crashes/<target>/), which fail until the bug is fixed.
if(NOT TARGET asvp_data)
  return()
endif()
set(ASVP_FUZZ_REPLAY_TARGETS planner snapshot commonroad ngsim highd citysim i80_pairs params)
foreach(t IN LISTS ASVP_FUZZ_REPLAY_TARGETS)
  add_executable(asvp_fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/../../fuzz/fuzz_${t}.cpp replay_main.cpp)
  target_include_directories(asvp_fuzz_replay_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../fuzz)
  target_link_libraries(asvp_fuzz_replay_${t} PRIVATE asvp_data asvp_warnings)
  add_test(NAME fuzz_regression.${t}
           COMMAND asvp_fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/../../fuzz/corpus/${t})
  set_tests_properties(fuzz_regression.${t} PROPERTIES TIMEOUT 600 LABELS fuzz_regression)
  file(GLOB crash_files ${CMAKE_CURRENT_SOURCE_DIR}/crashes/${t}/*)
  if(crash_files)
    add_test(NAME fuzz_crash.${t} COMMAND asvp_fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/crashes/${t})
    set_tests_properties(fuzz_crash.${t} PROPERTIES TIMEOUT 600 LABELS fuzz_crash)
  endif()
endforeach()
