# The example deployment: a camera-sized test pattern on the robot, a monitor of its rate and
# latency on the laptop. As written it runs on one machine over loopback (./humanav demo);
# deploy/manifests/example_robot_laptop.yaml is the same split over a real network.
# Format: docs/deployment.md.
name: example
dds:
  config: deploy/cyclonedds/loopback.xml
  domain: 0
hosts:
  robot: {address: 127.0.0.1}
  laptop: {address: 127.0.0.1}
components:
  - name: test_pattern
    executable: test_pattern
    host: robot
    params:
      width: 640          # the Nao's top camera at VGA
      height: 480
      rate_hz: 30
    restart: on-failure
  - name: stream_monitor
    executable: stream_monitor
    host: laptop
    params:
      topic: demo/test_pattern
      window_s: 5.0
      report_period_s: 1.0
    restart: on-failure
