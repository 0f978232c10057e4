usv_library(usv_dynamics usv::dynamics src/vessel_model.cpp src/current_field.cpp)
target_include_directories(usv_dynamics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usv_dynamics PUBLIC usv::geometry usv::settings)
