# Camera-based navigation on the simulated Nao (thesis chapter 4): the simulator, the static map,
# 6D Monte Carlo localization, the local OctoMap and its projection, 2D A* and the navigator.
# Send a goal on nav/goal (map frame); the navigator reports on nav/status. The scenario runner
# (test/scenario/nav_scenario.cpp, docs/navigation.md) starts this manifest with its own scene,
# seed, start and initial pose. Format: docs/deployment.md.
name: nav_sim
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
      scene: two_level
      seed: 1
      real_time_factor: 1.0
      render_labels: false
      rates: {top_camera_hz: 0, rgbd_hz: 5}   # navigation uses only the depth camera
  - name: map_server
    executable: map_server
    host: robot
    params:
      scene: two_level          # the world's static objects at 2 cm (or map_file: a .bt)
      resolution: 0.02
  - name: localization
    executable: localization
    host: robot
    params:
      particles: 500            # thesis 4.5
      seed: 1
      initial_pose: [0.6, 2.0, 0.0]   # the scene's start (x, y, yaw); empty: localization/initial_pose
      publish_particles: false
  - name: mapping
    executable: mapping
    host: robot
    params:
      resolution: 0.02          # the static map's
      robot_height: 0.58        # m, the Nao's height (4.4)
  - name: planner2d
    executable: planner2d
    host: robot
    params:
      robot_radius: 0.2         # m, the Nao as a disc (4.4)
  - name: navigator
    executable: navigator
    host: robot
    params:
      max_speed: 0.1            # m/s, the walking engine's limit
