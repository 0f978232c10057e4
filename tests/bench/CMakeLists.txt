# Benchmarks: built by CMake, not registered with ctest.

# OMPL is a benchmark-only dependency, and optional: without it the benchmark still
# builds and skips the OMPL baselines.
find_package(ompl QUIET)

usv_executable(planner_bench planner_bench.cpp)
target_link_libraries(planner_bench PRIVATE usv::planner usv::scenario usv::cli usv::json)
target_compile_definitions(planner_bench PRIVATE USV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Memory of the planner on a generated 5 km chart: peak RSS of usv_plan, PSS of N
# concurrent planning processes sharing one grid file (issue 10, item 5).
usv_executable(planner_memory_bench planner_memory_bench.cpp)
target_link_libraries(planner_memory_bench PRIVATE usv::planner usv::scenario usv::json)
if(OMPL_FOUND)
  target_sources(planner_bench PRIVATE ompl_baseline.cpp dubins.cpp)
  target_compile_definitions(planner_bench PRIVATE USV_HAVE_OMPL)
  target_include_directories(planner_bench SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  # Debian's omplConfig.cmake lists boost -dev libraries (filesystem, serialization) and
  # ODE that need not be installed; libompl.so already links what it needs at run time,
  # so only OMPL itself is linked here.
  set(USV_OMPL_LIBS "")
  foreach(lib ${OMPL_LIBRARIES})
    if(lib MATCHES "ompl")
      list(APPEND USV_OMPL_LIBS ${lib})
    endif()
  endforeach()
  target_link_libraries(planner_bench PRIVATE ${USV_OMPL_LIBS})
  message(STATUS "planner_bench: OMPL ${OMPL_VERSION} found, OMPL baselines enabled")
else()
  message(STATUS "planner_bench: OMPL not found, OMPL baselines disabled")
endif()

# The run benchmarks (swarm_bench, load_bench) are scripts driving deploy/run.sh; their
# helpers (the N-vessel scenario maker, the run-folder parsers) are checked as a unit test.
# python3 (with PyYAML) is already needed by deploy/experiment.py.
add_test(NAME unit.bench_tools
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_tools.py --build-dir ${CMAKE_BINARY_DIR})
set_tests_properties(unit.bench_tools PROPERTIES LABELS unit TIMEOUT 120)

# What a lock-step tick costs in computation alone, in one process without DDS (issue 10,
# item 4): the world's step, the coordinator's update, every agent's follower.
usv_executable(tick_bench tick_bench.cpp)
target_link_libraries(tick_bench PRIVATE usv::scenario_hunt usv::vessel_guidance usv::sim usv::cli usv::json)

# The floor of a lock-step tick: the chain world -> coordinator -> agents -> world over the
# project's DDS layer with no computation, answered from the main thread or the listener.
usv_executable(hop_bench hop_bench.cpp)
target_link_libraries(hop_bench PRIVATE usv::dds usv::node usv::cli usv::json)
target_compile_definitions(hop_bench PRIVATE USV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
