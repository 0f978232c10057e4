usv_library(usv_guidance usv::guidance src/formation_follower.cpp src/apf_follower.cpp src/orca.cpp src/current_compensation.cpp)
target_include_directories(usv_guidance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usv_guidance PUBLIC usv::collision usv::dynamics usv::settings)
