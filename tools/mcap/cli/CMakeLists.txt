humanav_library(humanav_mcap_cli SOURCES src/text.cpp src/progress_line.cpp DEPS humanav_runtime Threads::Threads)
