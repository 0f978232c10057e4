usv_library(usv_collision usv::collision src/collision_world.cpp)
target_include_directories(usv_collision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usv_collision PUBLIC usv::geometry PRIVATE fcl Eigen3::Eigen)
