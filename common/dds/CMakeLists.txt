# usv::dds: participant factory, topic registry, the typed Publisher/Subscriber templates
# and the obstacle message conversion. QoS lives in deploy/profiles/*.xml.
usv_library(usv_dds usv::dds
  src/options.cpp
  src/participant.cpp
  src/endpoint_qos.cpp
  src/publisher.cpp
  src/subscriber.cpp
  src/obstacle_convert.cpp
  src/json.cpp
  src/vessel_filter.cpp
)
target_include_directories(usv_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usv_dds PUBLIC usv::topics usv::json usv::record_rows usv::geometry usv::geo fastrtps fastcdr Threads::Threads)
target_compile_definitions(usv_dds PRIVATE
  USV_DEFAULT_DDS_PROFILE="${PROJECT_SOURCE_DIR}/deploy/profiles/localhost.xml")

# usv_topic: prints the samples of any topic as JSON lines (build/bin/usv_topic --help).
usv_executable(usv_topic tools/usv_topic.cpp)
target_link_libraries(usv_topic PRIVATE usv::dds usv::cli usv::json)
