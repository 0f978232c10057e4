# The world process (usv_world: the 3-DOF simulation, the lock-step gate, collisions and
# result.json) and usv_scenario (checks and summarises a scenario file).
usv_executable(usv_world main.cpp world_node.cpp run_record.cpp)
target_link_libraries(usv_world PRIVATE usv::node usv::sim usv::dds)
usv_executable(usv_scenario_tool usv_scenario.cpp)
set_target_properties(usv_scenario_tool PROPERTIES OUTPUT_NAME usv_scenario)
target_link_libraries(usv_scenario_tool PRIVATE usv::cli usv::scenario)
