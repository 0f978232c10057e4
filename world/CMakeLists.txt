usv_executable(usv_world main.cpp world_node.cpp run_record.cpp)
target_link_libraries(usv_world PRIVATE usv::node usv::sim usv::dds)
