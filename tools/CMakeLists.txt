# tools (recorder, player, topic, launch) are added as they land
