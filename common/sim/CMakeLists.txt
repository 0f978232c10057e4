usv_library(usv_sim usv::sim src/world_simulator.cpp src/target_controller.cpp src/vessel_liveness.cpp
  src/external_reports.cpp)
target_include_directories(usv_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usv_sim PUBLIC usv::scenario usv::collision usv::dynamics usv::hunt usv::record_rows)
