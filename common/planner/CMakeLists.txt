usv_library(usv_planner usv::planner
  src/grid.cpp
  src/grid_search.cpp
  src/movingai.cpp
  src/clearance.cpp
  src/path.cpp
  src/simplify.cpp
  src/smoother.cpp
  src/bspline.cpp
  src/planner.cpp
  src/shared_grid.cpp
  src/svg.cpp
  src/visibility_graph.cpp
)
target_include_directories(usv_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usv_planner PUBLIC usv::geometry usv::settings PRIVATE usv::collision usv::plot)

usv_executable(usv_plan tools/usv_plan.cpp)
target_link_libraries(usv_plan PRIVATE usv::planner usv::scenario usv::cli usv::json)
