# usv::geo: the tie between the scenario's local frame (x east, y north, m) and WGS84,
# with GeographicLib's LocalCartesian (Debian libgeographiclib-dev). DDS-free, so that the
# world, the scenario loader and bridges convert the same way.
find_library(USV_GEOGRAPHICLIB_LIBRARY GeographicLib REQUIRED)
find_path(USV_GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/LocalCartesian.hpp REQUIRED)

usv_library(usv_geo usv::geo
  src/local_frame.cpp
)
target_include_directories(usv_geo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(usv_geo SYSTEM PRIVATE ${USV_GEOGRAPHICLIB_INCLUDE_DIR})
target_link_libraries(usv_geo PUBLIC usv::geometry PRIVATE ${USV_GEOGRAPHICLIB_LIBRARY})
