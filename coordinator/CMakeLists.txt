# usv::scenario_hunt: a scenario's hunt strategy and the planner of its slot costs, shared by
# the coordinator and the in-process tick benchmark (tests/bench/tick_bench.cpp).
usv_library(usv_scenario_hunt usv::scenario_hunt scenario_hunt.cpp)
target_include_directories(usv_scenario_hunt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(usv_scenario_hunt PUBLIC usv::hunt usv::planner usv::node usv::scenario)
usv_executable(usv_coordinator main.cpp)
target_link_libraries(usv_coordinator PRIVATE usv::scenario_hunt usv::node usv::dds usv::scenario)
