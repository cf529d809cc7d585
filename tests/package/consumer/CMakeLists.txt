# A user's project: only the installed package, nothing from the source tree.
cmake_minimum_required(VERSION 3.25)
project(asvp_consumer CXX)
find_package(asvp REQUIRED)
add_executable(asvp_consumer main.cpp)
target_link_libraries(asvp_consumer PRIVATE asvp::asvp)
target_compile_features(asvp_consumer PRIVATE cxx_std_20)
