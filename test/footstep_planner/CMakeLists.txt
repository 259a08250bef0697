# Footstep planner (thesis 5.3-5.4): IHMs, checks, ARA*, heuristics, bad input.
# The IHMs are animated once (~20 s) and cached (bench-results/cache/ihm_v3.bin).
humanav_test(test_footstep_planner SOURCES test_footstep_planner.cpp
  DEPS humanav_footstep_ihm LABELS unit TIMEOUT 240)
humanav_test(test_footstep_start_pose SOURCES test_start_pose.cpp
  DEPS humanav_footstep_ihm LABELS unit TIMEOUT 120)
