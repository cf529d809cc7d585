# Benchmarks (ASVP_BUILD_BENCHMARKS=ON). The corpus (corpus.hpp) needs the simulator, the
# closed-loop runner and the CommonRoad reader.
if(NOT (TARGET asvp_eval AND TARGET asvp_data))
  message(STATUS "asvp benchmarks: asvp_eval / asvp_data not available, skipped")
  return()
endif()
find_package(benchmark REQUIRED)

get_filename_component(ASVP_BENCH_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

# Google Benchmark: per stage and whole cycles over the corpus, the scaling sweeps.
add_executable(asvp_benchmarks planner_bench.cpp)
target_link_libraries(asvp_benchmarks PRIVATE asvp_eval asvp_data asvp::asvp benchmark::benchmark
  asvp_warnings)
target_include_directories(asvp_benchmarks PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(asvp_benchmarks PRIVATE
  ASVP_SHARED_DATA_DIR="${ASVP_BENCH_SHARED_DATA_DIR}")

# The corpus planned in a loop, for callgrind / heaptrack (scripts/profile.sh) and digests.
add_executable(asvp_profile_cycle profile_cycle.cpp)
target_link_libraries(asvp_profile_cycle PRIVATE asvp_eval asvp_data asvp::asvp asvp_warnings)
target_include_directories(asvp_profile_cycle PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(asvp_profile_cycle PRIVATE
  ASVP_SHARED_DATA_DIR="${ASVP_BENCH_SHARED_DATA_DIR}")
