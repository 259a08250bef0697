# owned by the play work; see tools/CMakeLists.txt
