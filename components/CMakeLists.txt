# One folder per executable: the algorithm as a library (lib/ or src/) and a thin node.cpp.
add_subdirectory(test_pattern)
add_subdirectory(stream_monitor)
add_subdirectory(sim)
add_subdirectory(calibration)
