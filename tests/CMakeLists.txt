include(GoogleTest)

# usv_gtest(NAME LABEL unit|component SOURCES ... LIBS ...)
# Registers each gtest case with ctest, labelled so tiers can be run apart (ctest -L unit).
function(usv_gtest name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_compile_options(${name} PRIVATE ${USV_WARNINGS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name}
    TEST_PREFIX "${T_LABEL}."
    PROPERTIES LABELS ${T_LABEL}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    DISCOVERY_TIMEOUT 60)
endfunction()

set(USV_SOURCE_DIR ${PROJECT_SOURCE_DIR})
add_subdirectory(unit)
add_subdirectory(component)
add_subdirectory(tools)
add_subdirectory(system)
add_subdirectory(bench)
