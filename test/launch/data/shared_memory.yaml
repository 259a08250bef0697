# test_shared_memory: one camera on shared memory, RouDi started by the launcher.
name: shared_memory_test
dds:
  config: deploy/cyclonedds/shm.xml
hosts:
  robot: {address: 127.0.0.1}
shared_memory:
  start_roudi: true
  roudi_config: deploy/iceoryx/roudi.toml
components:
  - name: camera
    executable: test_pattern
    host: robot
    params: {width: 640, height: 480, rate_hz: 30}
