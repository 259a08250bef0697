add_subdirectory(msg)
add_subdirectory(dds)
add_subdirectory(runtime)
