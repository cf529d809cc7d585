# The libFuzzer targets (ASVP_BUILD_FUZZERS=ON; see docs/robustness.md).
#
#   CC=clang CXX=clang++ cmake -S . -B build/fuzz -G Ninja -DASVP_BUILD_FUZZERS=ON -DASVP_SANITIZE=ON
#   scripts/fuzz.sh 300                # every target for 300 s
#
# libFuzzer needs clang (Debian: clang, libclang-rt-14-dev). With another compiler nothing is
# built here; the corpora are still replayed by tests/fuzz_regression. The soak test is the
# `asvp soak` subcommand (apps/asvp/soak.cpp, scripts/soak.sh).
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
                 "no fuzz targets built (tests/fuzz_regression still replays the corpora)")
endif()
