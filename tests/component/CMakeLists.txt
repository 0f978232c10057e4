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
# TickClient takes each topic from its owner only (issue 11 item 5).
usv_component_gtest(tick_client_trust_test SOURCES tick_client_trust_test.cpp LIBS usv::node usv::dds)
usv_component_gtest(tick_client_every_tick_test SOURCES tick_client_every_tick_test.cpp LIBS usv::node usv::dds)
# Participant::withdrawReaders against a reader in another process that goes silent.
add_executable(silent_reader silent_reader.cpp)
target_compile_options(silent_reader PRIVATE ${USV_WARNINGS})
target_link_libraries(silent_reader PRIVATE usv::dds)
set_target_properties(silent_reader PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
usv_component_gtest(withdraw_readers_test SOURCES withdraw_readers_test.cpp LIBS usv::dds)
target_compile_definitions(withdraw_readers_test PRIVATE USV_SILENT_READER="$<TARGET_FILE:silent_reader>")
add_dependencies(withdraw_readers_test silent_reader)

# The shipped participant profiles, each in its own isolated run, given as a user gives it.
add_executable(dds_profile_test dds_profile_test.cpp)
target_compile_options(dds_profile_test PRIVATE ${USV_WARNINGS})
target_link_libraries(dds_profile_test PRIVATE usv::dds GTest::gtest)
set_target_properties(dds_profile_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
set(USV_PROFILES ${PROJECT_SOURCE_DIR}/deploy/profiles)
add_test(NAME component.profile.localhost
  COMMAND ${USV_ISOLATED} $<TARGET_FILE:dds_profile_test>
          --dds-profile ${USV_PROFILES}/localhost.xml --domain 3 --expect-loopback-only)
add_test(NAME component.profile.multihost
  COMMAND ${USV_ISOLATED} $<TARGET_FILE:dds_profile_test>
          --dds-profile ${USV_PROFILES}/multihost.xml --domain 4)
add_test(NAME component.profile.discovery_server
  COMMAND ${USV_ISOLATED} ${CMAKE_CURRENT_SOURCE_DIR}/with_discovery_server.sh
          ${USV_PROFILES}/discovery_server.xml
          $<TARGET_FILE:dds_profile_test>
          --dds-profile ${USV_PROFILES}/discovery_server.xml --expect-loopback-only)
# The flags' environment fallbacks, as a process reads them.
add_test(NAME component.profile.environment
  COMMAND ${CMAKE_COMMAND} -E env USV_DDS_PROFILE=${USV_PROFILES}/localhost.xml USV_DDS_DOMAIN=9
          ${USV_ISOLATED} $<TARGET_FILE:dds_profile_test> --expect-loopback-only)
set_tests_properties(component.profile.localhost component.profile.multihost
  component.profile.discovery_server component.profile.environment
  PROPERTIES LABELS component TIMEOUT 120)

# isolated.sh itself (runs on the host; starts no DDS program outside the namespace).
add_test(NAME component.isolated_sh
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/isolated_test.sh ${USV_ISOLATED})
set_tests_properties(component.isolated_sh PROPERTIES LABELS component TIMEOUT 60)

# usv_topic echo against a writer in another process.
add_executable(sample_writer sample_writer.cpp)
target_compile_options(sample_writer PRIVATE ${USV_WARNINGS})
target_link_libraries(sample_writer PRIVATE usv::dds)
set_target_properties(sample_writer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_test(NAME component.usv_topic_echo
  COMMAND ${USV_ISOLATED} ${CMAKE_CURRENT_SOURCE_DIR}/topic_echo_test.sh
          $<TARGET_FILE:usv_topic> $<TARGET_FILE:sample_writer>)
set_tests_properties(component.usv_topic_echo PROPERTIES LABELS component TIMEOUT 120)

# A reader that replaces a killed one receives (localhost_udp.xml, what run.sh restarts with).
add_test(NAME component.profile.replaced_reader
  COMMAND ${USV_ISOLATED} ${CMAKE_CURRENT_SOURCE_DIR}/replaced_reader_test.sh
          $<TARGET_FILE:usv_topic> $<TARGET_FILE:sample_writer> ${USV_PROFILES})
set_tests_properties(component.profile.replaced_reader PROPERTIES LABELS component TIMEOUT 300)

# 22 processes on the localhost profile all discover each other (maxInitialPeersRange).
add_test(NAME component.profile.localhost_22_processes
  COMMAND ${USV_ISOLATED} ${CMAKE_CURRENT_SOURCE_DIR}/many_processes_test.sh
          $<TARGET_FILE:usv_topic> $<TARGET_FILE:sample_writer> ${USV_PROFILES}/localhost.xml)
# RUN_SERIAL: 22 processes starve parallel tests of CPU on a 2-core machine.
set_tests_properties(component.profile.localhost_22_processes PROPERTIES LABELS component TIMEOUT 120 RUN_SERIAL TRUE)

# The world takes an external vessel's state from usv/vessel_report (issue 12): the world's
# own node (world/simulator/world_node.cpp) against an in-process writer playing the boat's bridge.
find_package(nlohmann_json 3 REQUIRED)
usv_component_gtest(vessel_report_test
  SOURCES vessel_report_test.cpp ${PROJECT_SOURCE_DIR}/world/simulator/world_node.cpp ${PROJECT_SOURCE_DIR}/world/simulator/run_record.cpp
  LIBS usv::node usv::sim usv::dds nlohmann_json::nlohmann_json)
target_include_directories(vessel_report_test PRIVATE ${PROJECT_SOURCE_DIR}/world/simulator)
