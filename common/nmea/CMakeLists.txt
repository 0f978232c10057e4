# NMEA 0183 sentences (no DDS): checksum, GGA/RMC/HDT fixes, HSC + PUSVT steering orders,
# and the lines they travel on (pty, serial device, UDP on 127.0.0.1).
usv_library(usv_nmea usv::nmea src/nmea.cpp src/line.cpp)
target_include_directories(usv_nmea PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
