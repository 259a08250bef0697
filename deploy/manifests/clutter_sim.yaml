# Navigation in clutter on the simulated Nao (thesis chapter 5): the simulator, depth odometry
# (GICP drift correction), the Kalman heightmap, the ARA* footstep planner and the navigator in its
# footstep mode (stops every second step, two head views, replanning). No prior map: goals are in
# the heightmap's frame `odom` (the robot's start stance sole is its origin). The robot is taken as
# calibrated (chapter 2; here the simulator's robot is exact, exact_robot) - on a real Nao run the
# calibration component first. The scenario runner (test/scenario/nav_scenario.cpp,
# docs/navigation_in_clutter.md) starts this manifest with its own scene, seed and start.
name: clutter_sim
dds:
  config: deploy/cyclonedds/loopback.xml
  domain: 0
hosts:
  robot: {address: 127.0.0.1}
components:
  - name: sim
    executable: sim
    host: robot
    params:
      scene: clutter_course
      seed: 1
      exact_robot: true
      real_time_factor: 1.0
      render_labels: false
      rates: {top_camera_hz: 0, rgbd_hz: 5}   # only the depth camera is used
  - name: depth_odometry
    executable: depth_odometry
    host: robot
  - name: heightmap
    executable: heightmap
    host: robot
    params:
      resolution: 0.004           # m (thesis 5.5.1: 4 mm; the bar is 4 cm wide)
      limit: [-0.5, -1.1, 5.5, 1.1]  # m in odom: the course (0.75 MB per m^2)
  - name: footstep_planner
    executable: footstep_planner
    host: robot
    params:
      pose_source: depth_odometry
      on_invalid_plan: report     # the navigator asks again from where its feet are
      time_limit: 5.0             # s per plan (thesis Table 5.1: 5 s and 10 s)
      body_aware_heuristic: true  # the passage: without it the search fills the way in facing forward (5 s timeouts)
  - name: navigator
    executable: navigator
    host: robot
    params:
      control: footsteps
      frame: odom
      footsteps: {max_special_deviation: 0.006}   # m: the bar leaves ~1 cm either side of the step-over
