# Programs the system tests drive, built into build/bin with the processes.
# (usv_bridge_probe, the reference bridge the system tests also drive, is in agents/.)
# usv_forge: a stranger writing forged states, run status, map, commands and assignments
# once (tests/system/forged_writes.sh).
usv_executable(usv_forge forge.cpp)
target_link_libraries(usv_forge PRIVATE usv::node usv::dds usv::scenario usv::json)
# usv_cyclone_bridge, usv_cyclone_reader: the same topics from Cyclone DDS, in C
# (tests/system/cyclone_bridge.sh, docs/cyclone.md).
if(CycloneDDS_FOUND)
  add_subdirectory(cyclone)
else()
  message(STATUS "CycloneDDS not found: no usv_cyclone_bridge / usv_cyclone_reader (deploy/setup.sh installs it)")
endif()
# usv_boat_box: plays one real boat (NMEA orders in, GGA/RMC/HDT out into a pty read by a
# real gpsd), for the tests of usv_gpsd_bridge (tests/system/gpsd_*.sh, docs/bridges.md).
usv_executable(usv_boat_box boat_box.cpp)
target_link_libraries(usv_boat_box PRIVATE usv::cli usv::nmea usv::geo usv::dynamics usv::scenario usv::json)
