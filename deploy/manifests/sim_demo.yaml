# The simulated Nao in the two_level world (./humanav demo records every topic meanwhile).
# Format: docs/deployment.md; simulator parameters: docs/simulator.md.
name: sim_demo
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
      rates: {top_camera_hz: 10, rgbd_hz: 5}   # the recording stays small; the sim renders 30 Hz + 15 Hz by default
    restart: on-failure
