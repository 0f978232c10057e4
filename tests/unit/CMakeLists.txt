# Unit tests: libraries only, no DDS, no processes.
usv_gtest(geometry_test LABEL unit SOURCES geometry_test.cpp LIBS usv::geometry)
