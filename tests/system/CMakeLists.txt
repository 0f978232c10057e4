# System tests: the real processes, launched through deploy/run.sh the way a user does,
# each inside its own loopback-only network namespace (deploy/isolated.sh).
set(USV_ISOLATED ${PROJECT_SOURCE_DIR}/deploy/isolated.sh)

# Scratch folders live in the build tree, where nothing else cleans up behind a test.
set(USV_SYSTEM_TMP ${CMAKE_BINARY_DIR}/test-tmp)
file(MAKE_DIRECTORY ${USV_SYSTEM_TMP})

function(usv_system_test name timeout_s)
  add_test(NAME system.${name} COMMAND ${USV_ISOLATED} bash ${CMAKE_CURRENT_SOURCE_DIR}/${name}.sh)
  set_tests_properties(system.${name} PROPERTIES LABELS system TIMEOUT ${timeout_s}
                       ENVIRONMENT "BUILD_DIR=${CMAKE_BINARY_DIR};TMPDIR=${USV_SYSTEM_TMP}")
endfunction()

usv_system_test(help 120)
usv_system_test(malformed_scenario 120)
usv_system_test(scenario_bounds 300)
usv_system_test(default_scenario 900)
usv_system_test(lockstep_reproducible 900)
usv_system_test(agent_killed 900)
usv_system_test(twelve_vessels 900)
usv_system_test(hunt_straight 900)
usv_system_test(hunt_escape 900)
usv_system_test(hunt_agent_killed 900)
usv_system_test(recorder_replay 900)
usv_system_test(viewer_browser 600)
usv_system_test(plot_figures 600)
usv_system_test(experiment_runner 900)
usv_system_test(bridge_commands 300)
usv_system_test(multihost 300)
usv_system_test(multihost_discovery_server 300)
usv_system_test(stray_command 600)
usv_system_test(lockstep_under_load 900)
usv_system_test(multihost_loss10 900)
usv_system_test(multihost_loss30 900)
# Faults and run.sh's exit codes (issue 9): each on a short scenario variant.
usv_system_test(world_killed 300)
usv_system_test(coordinator_killed 420)
usv_system_test(recorder_killed 300)
usv_system_test(exit_codes 300)
usv_system_test(out_in_use 300)
usv_system_test(experiment_resume 600)
usv_system_test(experiment_invalid 120)
usv_system_test(experiment_collisions 120)
usv_system_test(run_verdict 60)
usv_system_test(multihost_realtime_loss10 600)
usv_system_test(forged_writes 600)
# Islands from a GeoJSON chart (issue 12 item 2).
usv_system_test(geojson_scenario 900)
