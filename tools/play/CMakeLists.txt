# humanav_player: the player as a library (tested in test/mcap); humanav_play: its command line.
humanav_library(humanav_player
  SOURCES src/player.cpp
  DEPS humanav_mcap humanav_mcap_cli humanav_dds spdlog::spdlog Threads::Threads)
humanav_executable(humanav_play SOURCES main.cpp DEPS humanav_player humanav_runtime CLI11::CLI11)
