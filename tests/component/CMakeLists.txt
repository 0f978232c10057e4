# Component tests: in-process DDS. Every gtest case runs through deploy/isolated.sh, i.e. in
# its own loopback-only network namespace with a private /dev/shm, so that no traffic leaves
# the host and cases can run in parallel on the same domain id.
set(USV_ISOLATED ${PROJECT_SOURCE_DIR}/deploy/isolated.sh)

function(usv_component_gtest name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_compile_options(${name} PRIVATE ${USV_WARNINGS})
  target_compile_definitions(${name} PRIVATE USV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  # gtest_discover_tests runs the listing and every test through the "emulator".
  set_target_properties(${name} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests
    CROSSCOMPILING_EMULATOR ${USV_ISOLATED})
  gtest_discover_tests(${name}
    TEST_PREFIX "component."
    PROPERTIES LABELS component TIMEOUT 120
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    DISCOVERY_TIMEOUT 60)
endfunction()

usv_component_gtest(dds_component_test SOURCES dds_component_test.cpp LIBS usv::dds)
