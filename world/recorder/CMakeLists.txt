# usv_recorder: every topic into the run log (SQLite); usv_record_csv: the log to CSV.
usv_executable(usv_recorder main.cpp message_rows.cpp)
target_link_libraries(usv_recorder PRIVATE usv::record usv::dds usv::node usv::scenario)
usv_executable(usv_record_csv export_csv.cpp)
target_link_libraries(usv_record_csv PRIVATE usv::record usv::cli)
