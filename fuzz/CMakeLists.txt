# Robustness tools (ASVP_BUILD_FUZZERS=ON): the libFuzzer targets and the soak driver.
#
#   CC=clang CXX=clang++ cmake -S . -B build/fuzz -G Ninja -DASVP_BUILD_FUZZERS=ON -DASVP_SANITIZE=ON
#   scripts/fuzz.sh 300                # every target for 300 s
#   scripts/soak.sh                    # >= 10 simulated hours of closed loop
#
# libFuzzer needs clang (Debian: clang, libclang-rt-14-dev). With another compiler only the
# soak driver is built; the corpora are still replayed by tests/fuzz_regression.
set(ASVP_FUZZ_TARGETS planner snapshot commonroad ngsim highd citysim i80_pairs params)

if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  # Coverage instrumentation of the code under test (the libraries) and of the targets.
  foreach(lib asvp asvp_data)
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
  foreach(t IN LISTS ASVP_FUZZ_TARGETS)
    add_executable(asvp_fuzz_${t} fuzz_${t}.cpp)
    target_link_libraries(asvp_fuzz_${t} PRIVATE asvp_data asvp_warnings)
    target_compile_options(asvp_fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(asvp_fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endforeach()
  add_custom_target(asvp_fuzzers)
  foreach(t IN LISTS ASVP_FUZZ_TARGETS)
    add_dependencies(asvp_fuzzers asvp_fuzz_${t})
  endforeach()
else()
  message(STATUS "asvp fuzz: libFuzzer targets need clang (CC=clang CXX=clang++); "
                 "building only the soak driver")
endif()

# The soak driver: long closed-loop runs with RSS sampling, a cycle-time watchdog and
# perception faults (scripts/soak.sh).
if(TARGET asvp_eval)
  add_executable(asvp_soak soak.cpp)
  target_link_libraries(asvp_soak PRIVATE asvp_eval asvp_warnings)
endif()
