# Bridges that put real boats into a hunt (docs/bridges.md).
# usv_gpsd_bridge: one boat's gpsd fix -> usv/vessel_report; its assignment -> NMEA orders.
usv_executable(usv_gpsd_bridge gpsd_bridge.cpp)
target_link_libraries(usv_gpsd_bridge PRIVATE usv::vessel_guidance usv::nmea usv::geo PkgConfig::LIBGPS Threads::Threads)
