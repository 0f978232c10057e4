# What every binary's main() uses, without DDS: the strict command line, the exit-code policy
# (runProcess) and the SIGINT/SIGTERM stop flag. Tools that read only files (viewer, plot,
# CSV export, usv_plan) link this, not Fast DDS.
usv_library(usv_cli usv::cli src/command_line.cpp src/process.cpp src/stop_signal.cpp)
target_include_directories(usv_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usv_cli PUBLIC usv::scenario)
