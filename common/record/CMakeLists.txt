# usv::record: the run log (SQLite, one table per topic), its reader and the CSV export.
# DDS-free: the recorder converts the IDL messages into these rows.
usv_library(usv_record usv::record src/sqlite.cpp src/log.cpp src/log_reader.cpp src/csv_export.cpp src/replay.cpp)
target_include_directories(usv_record PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usv_record PUBLIC usv::fields PRIVATE SQLite::SQLite3)
# usv::record_rows: the rows alone, header-only (rows.hpp, row_fields.hpp, enum_names.hpp),
# the plain twins of the IDL types for libraries that need them but not the log.
add_library(usv_record_rows INTERFACE)
add_library(usv::record_rows ALIAS usv_record_rows)
target_include_directories(usv_record_rows INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usv_record_rows INTERFACE usv::fields)
