# heightmap (thesis 5.2): Kalman cells, growth within the limit, message conversion, builder.
humanav_test(test_heightmap SOURCES test_heightmap.cpp DEPS humanav_heightmap humanav_msg_heightmap LABELS unit)
