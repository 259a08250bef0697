# two_host_test.sh: the robot (10.231.0.1) and the laptop (10.231.0.2) in two network
# namespaces joined by a veth pair, one humanav_launch --host per namespace. Samples flow both
# ways: the robot's camera to the laptop's monitor, the laptop's pattern to the robot's monitor.
name: two_hosts_test
dds:
  config: deploy/cyclonedds/robot_laptop.xml
hosts:
  robot: {address: 10.231.0.1}
  laptop: {address: 10.231.0.2}
components:
  # robot -> laptop: VGA images on the best-effort sensor topic
  - name: robot_camera
    executable: test_pattern
    host: robot
    params: {width: 640, height: 480, rate_hz: 10}
  - name: laptop_monitor
    executable: stream_monitor
    host: laptop
    params: {topic: demo/test_pattern, report_period_s: 0.5}
  # laptop -> robot: small images on the reliable topic variant
  - name: laptop_pattern
    executable: test_pattern
    host: laptop
    params: {width: 64, height: 48, rate_hz: 10, reliable: true}
  - name: robot_monitor
    executable: stream_monitor
    host: robot
    params: {topic: demo/test_pattern_reliable, report_period_s: 0.5}
