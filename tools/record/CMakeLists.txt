# owned by the record work; see tools/CMakeLists.txt
