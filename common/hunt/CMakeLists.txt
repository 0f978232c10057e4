usv_library(usv_hunt usv::hunt src/assignment.cpp src/capture.cpp src/approach.cpp src/coordinator.cpp src/prediction.cpp src/formation.cpp src/paper_coordinator.cpp src/hunt_settings.cpp)
target_include_directories(usv_hunt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usv_hunt PUBLIC usv::geometry usv::settings)
