# Heap-allocation checks of the planning loop. A separate executable because the test replaces
# the global operator new / delete with counting versions, which would affect every test of a
# shared binary. Added from tests/CMakeLists.txt with add_subdirectory(alloc).
add_executable(asvp_alloc_tests test_allocation.cpp)
target_link_libraries(asvp_alloc_tests PRIVATE asvp::asvp GTest::gtest GTest::gtest_main asvp_warnings
  ${CMAKE_DL_LIBS})
target_include_directories(asvp_alloc_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/core ${PROJECT_SOURCE_DIR}/src
  ${PROJECT_SOURCE_DIR}/bench)
# The counter tells the allocations of src/qp from the rest by the functions on the call stack,
# read from the executable's symbol table: the test must not be stripped.
# The steady state is measured on the inputs of a closed-loop run (bench/corpus.hpp).
if(TARGET asvp_eval)
  target_link_libraries(asvp_alloc_tests PRIVATE asvp_eval)
  target_compile_definitions(asvp_alloc_tests PRIVATE ASVP_ALLOC_CLOSED_LOOP=1)
endif()
gtest_discover_tests(asvp_alloc_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
