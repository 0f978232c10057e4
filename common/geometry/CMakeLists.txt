usv_library(usv_geometry usv::geometry
  src/vec2.cpp
  src/polygon.cpp
  src/obstacle.cpp
)
target_include_directories(usv_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
