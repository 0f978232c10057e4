# Unit tests: libraries only, no DDS, no processes.
usv_gtest(geometry_test LABEL unit SOURCES geometry_test.cpp LIBS usv::geometry)
usv_gtest(obstacle_convert_test LABEL unit SOURCES obstacle_convert_test.cpp LIBS usv::dds)
usv_gtest(dds_options_test LABEL unit SOURCES dds_options_test.cpp LIBS usv::dds)
usv_gtest(dds_json_test LABEL unit SOURCES dds_json_test.cpp LIBS usv::dds)
