# The example deployment split over a real network: the test pattern on the robot, the monitor
# on the laptop, discovering each other by unicast (deploy/cyclonedds/robot_laptop.xml).
# Put your addresses below, then run one launcher per machine:
#   robot$  ./humanav launch deploy/manifests/example_robot_laptop.yaml --host robot
#   laptop$ ./humanav launch deploy/manifests/example_robot_laptop.yaml --host laptop
# Format and profiles: docs/deployment.md.
name: example_robot_laptop
dds:
  config: deploy/cyclonedds/robot_laptop.xml
  domain: 0
hosts:
  robot: {address: 192.168.1.10}    # the robot's Ethernet or Wi-Fi address
  laptop: {address: 192.168.1.20}
components:
  - name: test_pattern
    executable: test_pattern
    host: robot
    params: {width: 640, height: 480, rate_hz: 30}
    restart: on-failure
  - name: stream_monitor
    executable: stream_monitor
    host: laptop
    params: {topic: demo/test_pattern, window_s: 5.0, report_period_s: 1.0}
    restart: on-failure
