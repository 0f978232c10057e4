# usv::vessel_guidance: the steering of one USV (planner + formation follower), shared by
# the agent and the real-boat bridge (gpsd_bridge.cpp).
usv_library(usv_vessel_guidance usv::vessel_guidance planner_path_source.cpp vessel_guidance.cpp)
target_include_directories(usv_vessel_guidance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(usv_vessel_guidance PUBLIC usv::node usv::guidance usv::planner usv::dds usv::scenario)
usv_executable(usv_agent main.cpp)
target_link_libraries(usv_agent PRIVATE usv::vessel_guidance)

# usv_gpsd_bridge: a real boat in the hunt (docs/bridges.md): its gpsd fix ->
# usv/vessel_report; its assignment, steered with the agents' own guidance -> NMEA orders.
usv_executable(usv_gpsd_bridge gpsd_bridge.cpp)
target_link_libraries(usv_gpsd_bridge PRIVATE usv::vessel_guidance usv::nmea usv::geo PkgConfig::LIBGPS Threads::Threads)
