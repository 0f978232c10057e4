# usv_plot: the paper's figures of a run folder (trajectory map, distance over time).
usv_executable(usv_plot main.cpp run_data.cpp)
target_link_libraries(usv_plot PRIVATE usv::plot usv::record usv::scenario usv::cli)
