usv_executable(usv_agent main.cpp planner_path_source.cpp)
target_link_libraries(usv_agent PRIVATE usv::node usv::guidance usv::planner usv::dds usv::scenario)
