add_subdirectory(mcap)      # MCAP writer/reader library
add_subdirectory(record)    # humanav_record
add_subdirectory(play)      # humanav_play
add_subdirectory(launch)    # humanav_launch
add_subdirectory(topic)     # humanav_topic list|echo|hz
