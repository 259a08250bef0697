# humanav_recorder: the recorder as a library (tested in test/mcap); humanav_record: its command line.
humanav_library(humanav_recorder
  SOURCES src/recorder.cpp src/topic_selection.cpp
  DEPS humanav_mcap humanav_mcap_cli humanav_dds Threads::Threads)
humanav_executable(humanav_record SOURCES main.cpp DEPS humanav_recorder humanav_runtime CLI11::CLI11)
