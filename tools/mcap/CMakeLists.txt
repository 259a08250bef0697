# owned by the mcap work; see tools/CMakeLists.txt
