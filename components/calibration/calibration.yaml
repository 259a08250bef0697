# Parameters of the calibration node (build/bin/calibration --params components/calibration/calibration.yaml);
# every key can also be set with --set key=value. The values here are the defaults.
robot_model: nao                 # the shipped URDF, or a URDF file
camera: {link: CameraTop, optical_link: CameraTop_optical,
         width: 640, height: 480, fx: 544.0, fy: 544.0, cx: 320.0, cy: 240.0, kappa: 0.0,
         intrinsics_file: ''}    # start from `humanav calibrate-camera` output instead of the nominal values
initial_calibration: ''          # or start from a previous calibration YAML
markers: {end_effectors: [l_hand, r_hand, l_foot, r_foot],
          links: [l_hand_marker, r_hand_marker, l_foot_marker, r_foot_marker]}
pool: {postures_per_end_effector: 750, image_margin_px: 40.0, sight_radius_m: 0.02, max_view_angle_deg: 60.0, seed: 1}
selection: {index: D, postures: 25, restarts: 10, reoptimize: true, seed: 1, shortlist: 0}
solve: {loss: huber, huber_scale_px: 1.0, adapt_huber_scale: true, max_iterations: 100, end_effectors: []}
noise: {weighted: true, detector_sigma_px: 0.05, encoder_sigma_deg: 0.0289}   # per-observation covariance; false: (2.6)
motion: {max_speed_rad_s: 1.0, min_duration_s: 0.5, via_neutral: true}
settle: {window_s: 0.3, tolerance_deg: 0.3, average_joint_readings: true,
         ack_timeout_s: 2.0, motion_margin_s: 3.0, timeout_s: 3.0, image_timeout_s: 2.0}
silence_timeout_s: 10.0
detector: {board_columns: 4, board_rows: 3, min_contrast: 40.0, max_prediction_error_px: 150.0}
output: calibration.yaml         # the calibration YAML written at the end ('' : none)
exit_when_done: false            # true: exit after publishing (1 when refused); false: keep serving robot/calibration
