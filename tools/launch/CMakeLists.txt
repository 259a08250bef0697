# owned by the launch work; see tools/CMakeLists.txt
