usv_executable(usv_coordinator main.cpp)
target_link_libraries(usv_coordinator PRIVATE usv::node usv::hunt usv::planner usv::dds usv::scenario)
