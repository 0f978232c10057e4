usv_library(usv_planner usv::planner
  src/grid.cpp
  src/grid_search.cpp
  src/movingai.cpp
)
target_include_directories(usv_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usv_planner PUBLIC usv::geometry)
