# Heap-allocation checks of the planning loop. A separate executable because the test replaces
# the global operator new / delete with counting versions, which would affect every test of a
# shared binary. Added from tests/CMakeLists.txt with add_subdirectory(alloc).
add_executable(asvp_alloc_tests test_allocation.cpp)
target_link_libraries(asvp_alloc_tests PRIVATE asvp::asvp GTest::gtest GTest::gtest_main asvp_warnings)
target_include_directories(asvp_alloc_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/core ${PROJECT_SOURCE_DIR}/src)
gtest_discover_tests(asvp_alloc_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
