# Unit tests: libraries only, no DDS, no processes.
usv_gtest(geometry_test LABEL unit SOURCES geometry_test.cpp LIBS usv::geometry)
usv_gtest(collision_test LABEL unit SOURCES collision_test.cpp LIBS usv::collision)
usv_gtest(dynamics_test LABEL unit SOURCES dynamics_test.cpp LIBS usv::dynamics)
usv_gtest(scenario_test LABEL unit SOURCES scenario_test.cpp LIBS usv::scenario)
usv_gtest(hunt_test LABEL unit SOURCES hunt_test.cpp LIBS usv::hunt)
usv_gtest(sim_test LABEL unit SOURCES sim_test.cpp LIBS usv::sim)
usv_gtest(guidance_test LABEL unit SOURCES guidance_test.cpp LIBS usv::guidance)
usv_gtest(obstacle_convert_test LABEL unit SOURCES obstacle_convert_test.cpp LIBS usv::dds)
usv_gtest(dds_options_test LABEL unit SOURCES dds_options_test.cpp LIBS usv::dds)

# Planner (common/planner).
usv_gtest(grid_search_test LABEL unit SOURCES grid_search_test.cpp LIBS usv::planner)
set(USV_MOVINGAI_DIR "${PROJECT_SOURCE_DIR}/../shared/benchdata/movingai" CACHE PATH "Moving AI benchmark maps and scenarios")
usv_gtest(movingai_test LABEL unit SOURCES movingai_test.cpp LIBS usv::planner)
target_compile_definitions(movingai_test PRIVATE USV_MOVINGAI_DIR="${USV_MOVINGAI_DIR}")
usv_gtest(formation_test LABEL unit SOURCES formation_test.cpp LIBS usv::hunt)
usv_gtest(record_test LABEL unit SOURCES record_test.cpp LIBS usv::record)
