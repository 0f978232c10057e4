# DDS-free libraries: the algorithms live here; processes are thin shells around them.
add_subdirectory(geometry)
add_subdirectory(scenario)
add_subdirectory(dynamics)
add_subdirectory(collision)
add_subdirectory(planner)
add_subdirectory(hunt)
add_subdirectory(sim)
add_subdirectory(dds)
