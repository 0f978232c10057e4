# Unit tests: libraries only, no DDS, no processes.
usv_gtest(geometry_test LABEL unit SOURCES geometry_test.cpp LIBS usv::geometry)
usv_gtest(collision_test LABEL unit SOURCES collision_test.cpp LIBS usv::collision)
usv_gtest(dynamics_test LABEL unit SOURCES dynamics_test.cpp LIBS usv::dynamics)
usv_gtest(scenario_test LABEL unit SOURCES scenario_test.cpp LIBS usv::scenario)
# docs/scenario.md's hunt rows against the settings tables the loader reads.
usv_gtest(settings_doc_test LABEL unit SOURCES settings_doc_test.cpp LIBS usv::scenario)
target_compile_definitions(settings_doc_test PRIVATE USV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
usv_gtest(hunt_test LABEL unit SOURCES hunt_test.cpp LIBS usv::hunt)
usv_gtest(sim_test LABEL unit SOURCES sim_test.cpp LIBS usv::sim)
usv_gtest(vessel_liveness_test LABEL unit SOURCES vessel_liveness_test.cpp LIBS usv::sim)
usv_gtest(guidance_test LABEL unit SOURCES guidance_test.cpp LIBS usv::guidance)
usv_gtest(orca_test LABEL unit SOURCES orca_test.cpp LIBS usv::guidance)
usv_gtest(obstacle_convert_test LABEL unit SOURCES obstacle_convert_test.cpp LIBS usv::dds)
usv_gtest(dds_options_test LABEL unit SOURCES dds_options_test.cpp LIBS usv::dds)
usv_gtest(participant_binding_test LABEL unit SOURCES participant_binding_test.cpp LIBS usv::dds)
usv_gtest(answer_gate_test LABEL unit SOURCES answer_gate_test.cpp LIBS usv::dds)

# Planner (common/planner).
usv_gtest(grid_search_test LABEL unit SOURCES grid_search_test.cpp LIBS usv::planner)
# Moving AI benchmark maps and scenarios, shipped in the repository (tests/data/movingai).
usv_gtest(movingai_test LABEL unit SOURCES movingai_test.cpp LIBS usv::planner)
target_compile_definitions(movingai_test PRIVATE USV_MOVINGAI_DIR="${PROJECT_SOURCE_DIR}/tests/data/movingai")
usv_gtest(formation_test LABEL unit SOURCES formation_test.cpp LIBS usv::hunt)
usv_gtest(smoother_test LABEL unit SOURCES smoother_test.cpp LIBS usv::planner)
usv_gtest(planner_test LABEL unit SOURCES planner_test.cpp LIBS usv::planner usv::scenario)
usv_gtest(plan_stages_test LABEL unit SOURCES plan_stages_test.cpp LIBS usv::planner)
target_compile_definitions(planner_test PRIVATE USV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
usv_gtest(json_writer_test LABEL unit SOURCES json_writer_test.cpp LIBS usv::json)
usv_gtest(dds_json_test LABEL unit SOURCES dds_json_test.cpp LIBS usv::dds)
usv_gtest(record_test LABEL unit SOURCES record_test.cpp LIBS usv::record)
usv_gtest(topic_fields_test LABEL unit SOURCES topic_fields_test.cpp LIBS usv::dds usv::record)
target_compile_definitions(topic_fields_test PRIVATE USV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
usv_gtest(plot_test LABEL unit SOURCES plot_test.cpp LIBS usv::plot)
usv_gtest(shutdown_test LABEL unit SOURCES shutdown_test.cpp LIBS usv::node)
# Geodetic frame against GeographicLib's CartConvert; measured vessels (issue 12).
usv_gtest(geo_test LABEL unit SOURCES geo_test.cpp LIBS usv::geo)
usv_gtest(measured_vessels_test LABEL unit SOURCES measured_vessels_test.cpp LIBS usv::sim usv::scenario)
# The process layer's per-tick logic without DDS: the coordinator's ScenarioHunt, the agents'
# VesselGuidance, and a lock-step run of both with the world simulator.
usv_gtest(process_layer_test LABEL unit SOURCES process_layer_test.cpp
          LIBS usv::scenario_hunt usv::vessel_guidance usv::sim usv::node usv::scenario)
target_compile_definitions(process_layer_test PRIVATE USV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The repository tracks no generated output (ctest's Testing/ folder).
add_test(NAME unit.repository_hygiene COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/repository_hygiene.sh)
set_tests_properties(unit.repository_hygiene PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
add_test(NAME unit.code_format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/code_format.sh)
set_tests_properties(unit.code_format PROPERTIES LABELS unit SKIP_RETURN_CODE 77)

# result.json of the world (world/simulator/run_record.cpp), built here without the world's DDS node.
usv_gtest(run_record_test LABEL unit SOURCES run_record_test.cpp ${PROJECT_SOURCE_DIR}/world/simulator/run_record.cpp LIBS usv::node)
target_include_directories(run_record_test PRIVATE ${PROJECT_SOURCE_DIR}/world/simulator)
usv_gtest(standby_test LABEL unit SOURCES standby_test.cpp LIBS usv::node)

# NMEA 0183 sentences of the real-boat bridge (common/nmea).
usv_gtest(nmea_test LABEL unit SOURCES nmea_test.cpp LIBS usv::nmea)
