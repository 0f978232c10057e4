# usv::record: the run log (SQLite, one table per topic), its reader and the CSV export.
# DDS-free: the recorder converts the IDL messages into these rows.
usv_library(usv_record usv::record src/sqlite.cpp src/log.cpp src/log_reader.cpp src/csv_export.cpp src/replay.cpp)
target_include_directories(usv_record PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usv_record PRIVATE SQLite::SQLite3)
