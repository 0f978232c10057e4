usv_library(usv_scenario usv::scenario src/scenario.cpp src/yaml_reader.cpp src/geojson.cpp)
find_package(nlohmann_json 3 REQUIRED)
target_include_directories(usv_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${PROJECT_SOURCE_DIR}/common/planner/include ${PROJECT_SOURCE_DIR}/common/guidance/include)
target_link_libraries(usv_scenario PUBLIC usv::geometry usv::dynamics usv::geo usv::hunt usv::settings PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
