# Simulator tests (label sim): scene files, rendering, sensors, map export.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
humanav_test(test_sim_scene_loader SOURCES scene_loader_test.cpp DEPS humanav_sim LABELS sim)
humanav_test(test_sim_scene_octomap SOURCES scene_octomap_test.cpp DEPS humanav_sim LABELS sim)
humanav_test(test_sim_render SOURCES render_test.cpp DEPS humanav_sim LABELS sim)
humanav_test(test_sim_render_markers SOURCES render_marker_test.cpp DEPS humanav_sim opencv_calib3d opencv_imgproc LABELS sim TIMEOUT 300)
humanav_test(test_sim_render_sensors SOURCES render_sensors_test.cpp DEPS humanav_sim LABELS sim)
humanav_test(test_sim_render_snapshot SOURCES render_snapshot_test.cpp DEPS humanav_sim_snapshot LABELS sim TIMEOUT 300)


# Walking engine and body physics (docs/walking.md): commands, gait, collisions and falls, FK
# odometry (thesis B.1) and its drift against thesis 5.5.2. The drift experiment is the library
# humanav_walking_drift of the walking_drift benchmark (test/bench/walking).
humanav_test(test_sim_walking SOURCES walking_test.cpp DEPS humanav_sim LABELS sim)
humanav_test(test_sim_collision SOURCES collision_test.cpp DEPS humanav_sim LABELS sim)
humanav_test(test_sim_odometry SOURCES odometry_test.cpp DEPS humanav_sim LABELS sim)
# About a second optimised; several minutes in a Debug build.
humanav_test(test_sim_walking_drift SOURCES walking_drift_test.cpp DEPS humanav_walking_drift LABELS sim TIMEOUT 600)
