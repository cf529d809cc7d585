# Command-line checks of `asvp plan` / `asvp demo` (added by tests/CMakeLists.txt when asvp_cli exists).
# The checkers use only the standard library of Debian's /usr/bin/python3 (any python3 >= 3.7 works).
find_program(ASVP_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ASVP_PYTHON3)
  find_program(ASVP_PYTHON3 python3)
endif()
set(ASVP_CLI $<TARGET_FILE:asvp_cli>)
set(CHECK ${CMAKE_CURRENT_SOURCE_DIR}/check_plan_json.py)
file(GLOB ASVP_EXAMPLES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.json)

add_test(NAME cli.help COMMAND ${ASVP_CLI} --help)
add_test(NAME cli.demo COMMAND ${ASVP_CLI} demo)
# The reference driver through the runner (exit 0 without a collision), and an unknown driver
# refused.
add_test(NAME cli.closed_loop.reference_driver
  COMMAND ${ASVP_CLI} closed-loop --driver idm-mobil --minutes 0.5 --runs 2 --quiet --no-episode-log
          --out ${CMAKE_CURRENT_BINARY_DIR}/reference_driver)
add_test(NAME cli.closed_loop.unknown_driver
  COMMAND ${ASVP_CLI} closed-loop --driver idm --minutes 0.1 --quiet --out ${CMAKE_CURRENT_BINARY_DIR}/unknown_driver)
set_tests_properties(cli.closed_loop.unknown_driver PROPERTIES WILL_FAIL TRUE)
# --param is repeatable and takes one value, so the file may come after it.
add_test(NAME cli.plan.params_before_file
  COMMAND ${ASVP_CLI} plan --param v_max=18 --param objective=jerk_end ${PROJECT_SOURCE_DIR}/examples/01_free_road.json)

foreach(example ${ASVP_EXAMPLES})
  get_filename_component(name ${example} NAME_WE)
  add_test(NAME cli.plan.${name} COMMAND ${ASVP_CLI} plan ${example})
  if(ASVP_PYTHON3)
    add_test(NAME cli.plan_json.${name} COMMAND ${ASVP_PYTHON3} ${CHECK} --asvp ${ASVP_CLI} --input ${example} --repeat)
  endif()
endforeach()

if(ASVP_PYTHON3)
  # Two shipped CommonRoad scenes: the smallest, and one with an on-ramp (skipped without the data).
  foreach(scene USA_US101-1_1_T-1.xml USA_US101-22_1_T-1.xml)
    add_test(NAME cli.plan_commonroad.${scene}
      COMMAND ${ASVP_PYTHON3} ${CHECK} --asvp ${ASVP_CLI} --text --repeat
              --data-dir ${ASVP_SHARED_DATA_DIR}/commonroad-us101 --scene ${scene})
    set_tests_properties(cli.plan_commonroad.${scene} PROPERTIES SKIP_RETURN_CODE 77)
  endforeach()
  add_test(NAME cli.plan_commonroad_vehicle_ego
    COMMAND ${ASVP_PYTHON3} ${CHECK} --asvp ${ASVP_CLI} --data-dir ${ASVP_SHARED_DATA_DIR}/commonroad-us101
            --scene USA_US101-1_1_T-1.xml -- --ego-vehicle 484 --step 10)
  set_tests_properties(cli.plan_commonroad_vehicle_ego PROPERTIES SKIP_RETURN_CODE 77)

  # `asvp open-loop` on two short shipped scenes, one case per maneuver (skipped without the data).
  add_test(NAME cli.open_loop.two_scenes
    COMMAND ${ASVP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_open_loop.py --asvp ${ASVP_CLI}
            --data-dir ${ASVP_SHARED_DATA_DIR}/commonroad-us101 --out ${CMAKE_CURRENT_BINARY_DIR}/open_loop_smoke
            USA_US101-1_1_T-1.xml USA_US101-29_1_T-1.xml)
  set_tests_properties(cli.open_loop.two_scenes PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

  # Unusable input: exit status exactly 2 with the reason on stderr.
  set(FIX ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
  add_test(NAME cli.exit2.malformed_json
    COMMAND ${ASVP_PYTHON3} ${CHECK} --asvp ${ASVP_CLI} --input ${FIX}/malformed.json --expect-exit 2)
  add_test(NAME cli.exit2.unknown_key
    COMMAND ${ASVP_PYTHON3} ${CHECK} --asvp ${ASVP_CLI} --input ${FIX}/unknown_key.json --expect-exit 2)
  add_test(NAME cli.exit2.missing_file
    COMMAND ${ASVP_PYTHON3} ${CHECK} --asvp ${ASVP_CLI} --input ${FIX}/no_such_file.json --expect-exit 2)
  add_test(NAME cli.exit2.unknown_param
    COMMAND ${ASVP_PYTHON3} ${CHECK} --asvp ${ASVP_CLI} --input ${PROJECT_SOURCE_DIR}/examples/01_free_road.json
            --expect-exit 2 -- --param v_maxx=3)
  add_test(NAME cli.exit2.invalid_param_value
    COMMAND ${ASVP_PYTHON3} ${CHECK} --asvp ${ASVP_CLI} --input ${PROJECT_SOURCE_DIR}/examples/01_free_road.json
            --expect-exit 2 -- --param v_max=-5)
endif()

if(ASVP_PYTHON3)
  # `asvp soak` verdicts: watchdog pass / fail (as measured and re-timed), the CSV counts, exit 2.
  add_test(NAME cli.soak
    COMMAND ${ASVP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_soak.py --asvp ${ASVP_CLI}
            --work ${CMAKE_CURRENT_BINARY_DIR}/soak_check)
  set_tests_properties(cli.soak PROPERTIES TIMEOUT 120)

  # `asvp closed-loop --snapshot-at`: each written planner input replays its cycle with `asvp plan`.
  add_test(NAME cli.closed_loop.snapshot_replay
    COMMAND ${ASVP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_snapshot_replay.py --asvp ${ASVP_CLI}
            --work ${CMAKE_CURRENT_BINARY_DIR}/snapshot_replay)
  set_tests_properties(cli.closed_loop.snapshot_replay PROPERTIES TIMEOUT 300)

  # `asvp view` on a short closed-loop episode: exit status, a self-contained page with the log's
  # voxels and candidates, the figures of --figures, exit 2 for unusable input.
  add_test(NAME cli.view
    COMMAND ${ASVP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_view.py --asvp ${ASVP_CLI}
            --work ${CMAKE_CURRENT_BINARY_DIR}/view_check)
  set_tests_properties(cli.view PROPERTIES TIMEOUT 300)
endif()
