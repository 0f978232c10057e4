usv_library(usv_scenario usv::scenario src/scenario.cpp src/yaml_reader.cpp)
target_include_directories(usv_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${PROJECT_SOURCE_DIR}/common/planner/include)
target_link_libraries(usv_scenario PUBLIC usv::geometry usv::dynamics PRIVATE usv::hunt yaml-cpp)
