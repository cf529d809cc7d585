# The installed package: install this build into a scratch prefix, then configure, build and
# run a separate project that finds it with find_package(asvp) and plans one cycle.
set(ASVP_PACKAGE_PREFIX ${CMAKE_CURRENT_BINARY_DIR}/prefix)
add_test(NAME package.install
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${ASVP_PACKAGE_PREFIX})
set_tests_properties(package.install PROPERTIES FIXTURES_SETUP asvp_installed)
add_test(NAME package.find_package_consumer
  COMMAND ${CMAKE_CTEST_COMMAND}
    --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CURRENT_BINARY_DIR}/consumer
    --build-generator ${CMAKE_GENERATOR}
    --build-options -DCMAKE_PREFIX_PATH=${ASVP_PACKAGE_PREFIX} -DCMAKE_BUILD_TYPE=Release
    --test-command asvp_consumer)
set_tests_properties(package.find_package_consumer PROPERTIES FIXTURES_REQUIRED asvp_installed
  TIMEOUT 600)
