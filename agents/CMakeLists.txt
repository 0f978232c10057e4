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
target_link_libraries(usv_gpsd_bridge PRIVATE usv::vessel_guidance usv::nmea usv::geo usv::json PkgConfig::LIBGPS Threads::Threads)

# usv_bridge_probe: the reference bridge (docs/topics.md, "Plugging a bridge in"): plays one
# vessel in lock-step on usv::node::TickClient the way a bridge to a real boat would, and can
# send chosen bad commands (tests/system/bridge_commands.sh). Where a bridge author starts.
usv_executable(usv_bridge_probe bridge_probe.cpp)
target_link_libraries(usv_bridge_probe PRIVATE usv::node usv::dds usv::scenario usv::json)
