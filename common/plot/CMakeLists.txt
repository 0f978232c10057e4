# usv::plot (target usv_plotting, as usv_plot is the tool): the shared drawing code (SVG writer, map figure, line chart, PNG through
# rsvg-convert). Used by usv_plot and by the planner's usv_plan --svg.
usv_library(usv_plotting usv::plot src/svg.cpp src/figures.cpp)
target_include_directories(usv_plotting PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usv_plotting PUBLIC usv::geometry)
