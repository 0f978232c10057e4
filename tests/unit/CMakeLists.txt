# Unit tests: libraries only, no DDS, no processes.
usv_gtest(geometry_test LABEL unit SOURCES geometry_test.cpp LIBS usv::geometry)
usv_gtest(collision_test LABEL unit SOURCES collision_test.cpp LIBS usv::collision)
usv_gtest(dynamics_test LABEL unit SOURCES dynamics_test.cpp LIBS usv::dynamics)
usv_gtest(scenario_test LABEL unit SOURCES scenario_test.cpp LIBS usv::scenario)

# Planner (common/planner).
usv_gtest(grid_search_test LABEL unit SOURCES grid_search_test.cpp LIBS usv::planner)
set(USV_MOVINGAI_DIR "${PROJECT_SOURCE_DIR}/../shared/benchdata/movingai" CACHE PATH "Moving AI benchmark maps and scenarios")
usv_gtest(movingai_test LABEL unit SOURCES movingai_test.cpp LIBS usv::planner)
target_compile_definitions(movingai_test PRIVATE USV_MOVINGAI_DIR="${USV_MOVINGAI_DIR}")
usv_gtest(smoother_test LABEL unit SOURCES smoother_test.cpp LIBS usv::planner)
usv_gtest(planner_test LABEL unit SOURCES planner_test.cpp LIBS usv::planner usv::scenario)
target_compile_definitions(planner_test PRIVATE USV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
