add_subdirectory(msg)
add_subdirectory(dds)
add_subdirectory(runtime)
add_subdirectory(process)
