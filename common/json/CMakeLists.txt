# usv::json: the one JSON writer (result files, usv_topic lines, the viewer's feed). DDS-free.
usv_library(usv_json usv::json src/writer.cpp)
target_include_directories(usv_json PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
