# Glue shared by the DDS processes: stop wake-ups, IDL <-> domain conversion, and the
# tick-synchronised view of the world over DDS.
usv_library(usv_node usv::node src/dds_main.cpp src/shutdown.cpp src/convert.cpp src/tick_client.cpp src/json.cpp src/standby.cpp)
target_include_directories(usv_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usv_node PUBLIC usv::cli usv::json usv::dds usv::sim usv::hunt usv::dynamics usv::scenario)
