# Browser test of the `asvp view` report: a short closed-loop episode (asvp closed-loop, fixed
# seed) and a plan result are turned into reports, Debian's chromium (headless, no network)
# loads them, the page's self-test (report.html#selftest) plays a few frames through its
# controls and counts what it drew, and check_report.py compares that with counts it computes
# from the logs itself. Screenshots are left in this build directory as test artefacts
# (report_closed_loop.png, report_plan.png).
# Skipped (exit 77) when chromium is not installed: apt-get install chromium.
find_program(ASVP_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ASVP_PYTHON3)
  find_program(ASVP_PYTHON3 python3)
endif()
if(NOT ASVP_PYTHON3 OR NOT TARGET asvp_cli)
  return()
endif()
add_test(NAME browser.report
  COMMAND ${ASVP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_report.py
          --asvp $<TARGET_FILE:asvp_cli>
          --plan-input ${PROJECT_SOURCE_DIR}/examples/02_slow_leader_free_left.json
          --work ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(browser.report PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
