# NMEA 0183 sentences (no DDS): checksum, GGA/RMC/HDT fixes, HSC + PUSVT steering orders.
usv_library(usv_nmea usv::nmea src/nmea.cpp)
target_include_directories(usv_nmea PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
