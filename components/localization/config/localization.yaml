# Parameters of the localization component (thesis 4.2; docs/localization.md). Every key is
# optional: these are the defaults in code (components/localization/lib/params.cpp).
# Run: build/bin/localization --params components/localization/config/localization.yaml
particles: 500                 # M (thesis 4.5)
seed: 1                        # the filter's random numbers
resampling: every_update       # thesis 4.2; or effective_sample_size (below ess_ratio * M)
ess_ratio: 0.5
initial_pose: []               # [x, y, yaw] (z, roll, pitch measured) or [x, y, z, roll, pitch, yaw]; empty: localization/initial_pose
initial_sigma: [0.05, 0.05, 0.01, 0.01, 0.01, 0.05]   # m, rad: spread of the initial particles (parameter initial pose)
measured_height_and_attitude: true   # initial z from floor level + FK height (4.8), roll/pitch from the IMU (4.9, 4.10)
global_init:
  enabled: false               # particles over the free floor instead of an initial pose
  region: []                   # [x_min, y_min, x_max, y_max]; empty: the whole map
  particles: 5000
  headroom: 0.35               # m free above a floor level to stand there
  clearance: 0.08              # m from the torso to the nearest occupied voxel
min_update_interval_s: 0.0     # skip clouds sooner than this after the last update
publish_particles: true        # localization/particles
log_period_s: 5.0              # sim seconds between status lines (0: none)
motion:                        # sigma of eps_u (4.5), x y z roll pitch yaw in the torso frame
  per_m: [0.10, 0.10, 0.02, 0.02, 0.02, 0.10]        # per m of odometry translation
  per_rad: [0.02, 0.02, 0.005, 0.02, 0.02, 0.15]     # per rad of odometry rotation
  min: [0.002, 0.002, 0.002, 0.002, 0.002, 0.003]    # per update, also at rest
observation:
  z_max: 5.0                   # m (4.12), the Xtion's range
  hit_weight: 0.8              # w (4.12)
  sigma_r_per_m2: 0.01         # k_r: sigma_r = k_r d^2 (4.12)
  sigma_r_min: 0.03            # m: map voxels (2 cm), calibration, particle spread
  cutoff_fraction: 0.01        # the Gaussian term is dropped below 1 % of the uniform one
  sigma_z: 0.02                # m (4.8)
  sigma_roll: 0.035            # rad (4.9)
  sigma_pitch: 0.035           # rad (4.10)
  floor_min_depth: 0.1         # m: the floor level is at least this far below the torso
  no_floor_distance: 0.5       # m: height error charged where no floor is below
  ray_weight: 1.0              # exponent on p(r | m, x) (1: the thesis' product 4.11)
sampling:
  rays: 100                    # per cloud (thesis 4.5)
  ground_fraction: 0.5         # half from the ground plane (thesis 4.2)
  min_range: 0.5               # m
  max_range: 5.0               # m, farther readings are ignored (4.2)
  pixel_stride: 4              # candidates every 4th pixel and row (80 x 60 of 320 x 240)
  ground:                      # height pre-filter + RANSAC (common/pointcloud find_ground_plane)
    height_window: 0.08        # m around the floor level below the mean pose
    distance_threshold: 0.02   # m, inlier distance
    max_tilt_deg: 10.0         # normal within this of +z
    max_iterations: 100
    min_inliers: 30
buffer:
  span_s: 5.0                  # odometry, joint and IMU history
  tolerance_s: 0.05            # a query this far past the newest sample uses it
