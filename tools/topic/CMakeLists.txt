# owned by the topic work; see tools/CMakeLists.txt
