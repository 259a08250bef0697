# The one place that names every topic of humanav: its IDL type, QoS profile and producer.
# C++ gets these from the generated header <humanav/topics.hpp> (humanav::topics::<name with / as _>);
# tools (record, play, topic) read the same table. Profiles (common/dds/src/qos.cpp):
#   sensor   best effort, volatile, keep last 1        high-rate streams where only the latest matters
#   command  reliable, volatile, keep last 16          commands, plans, estimates: every sample counts
#   latched  reliable, transient local, keep last 1    maps, calibration, health: late joiners get the last
# Topics under sim/ are ground truth: only evaluation tools and tests may subscribe to them.
topics:
  # --- sensors (robot driver or simulator) ---
  - {name: camera/top/image,            type: humanav::msg::Image,             qos: sensor,  producer: sim}
  - {name: camera/bottom/image,         type: humanav::msg::Image,             qos: sensor,  producer: sim}
  - {name: rgbd/image,                  type: humanav::msg::Image,             qos: sensor,  producer: sim}
  - {name: rgbd/depth,                  type: humanav::msg::Image,             qos: sensor,  producer: sim}
  - {name: rgbd/points,                 type: humanav::msg::PointCloud,        qos: sensor,  producer: sim}
  - {name: joints/state,                type: humanav::msg::JointState,        qos: sensor,  producer: sim}
  - {name: imu,                         type: humanav::msg::Imu,               qos: sensor,  producer: sim}
  - {name: odometry,                    type: humanav::msg::Odometry,          qos: sensor,  producer: sim}
  - {name: audio,                       type: humanav::msg::AudioChunk,        qos: sensor,  producer: sim}
  - {name: clock,                       type: humanav::msg::Clock,             qos: sensor,  producer: sim}
  # --- motion control (consumed by the robot driver or simulator) ---
  - {name: control/joint_trajectory,    type: humanav::msg::JointTrajectory,   qos: command, producer: calibration}
  - {name: control/footsteps,           type: humanav::msg::FootstepCommand,   qos: command, producer: navigator}
  - {name: control/walk,                type: humanav::msg::WalkCommand,       qos: command, producer: navigator}
  - {name: control/walk_status,         type: humanav::msg::WalkStatus,        qos: command, producer: sim}
  # --- calibration (chapter 2) ---
  - {name: robot/calibration,           type: humanav::msg::Calibration,       qos: latched, producer: calibration}
  - {name: calibration/status,          type: humanav::msg::CalibrationStatus, qos: command, producer: calibration}
  # --- traversability (chapter 3) ---
  - {name: traversability/image,        type: humanav::msg::Image,             qos: sensor,  producer: traversability}
  - {name: traversability/grid,         type: humanav::msg::OccupancyGrid,     qos: latched, producer: traversability}
  # --- maps (chapters 4-5) ---
  - {name: map/static_octomap,          type: humanav::msg::OctoMap,           qos: latched, producer: map_server}
  - {name: map/local_octomap,           type: humanav::msg::OctoMap,           qos: latched, producer: mapping}
  - {name: map/grid,                    type: humanav::msg::OccupancyGrid,     qos: latched, producer: mapping}
  - {name: map/heightmap,               type: humanav::msg::Heightmap,         qos: latched, producer: heightmap}
  # --- state estimation ---
  - {name: localization/pose,           type: humanav::msg::PoseEstimate,      qos: command, producer: localization}
  - {name: localization/particles,      type: humanav::msg::ParticleCloud,     qos: sensor,  producer: localization}
  - {name: localization/initial_pose,   type: humanav::msg::PoseEstimate,      qos: command, producer: user}
  - {name: depth_odometry/pose,         type: humanav::msg::Odometry,          qos: command, producer: depth_odometry}
  # --- planning and navigation ---
  - {name: nav/goal,                    type: humanav::msg::Goal,              qos: command, producer: user}
  - {name: nav/status,                  type: humanav::msg::NavigationStatus,  qos: command, producer: navigator}
  - {name: plan/path,                   type: humanav::msg::Path2D,            qos: command, producer: planner2d}
  - {name: plan/footsteps,              type: humanav::msg::FootstepPlan,      qos: command, producer: footstep_planner}
  - {name: plan/footstep_goal,          type: humanav::msg::Goal,              qos: command, producer: navigator}
  # --- system ---
  - {name: system/health,               type: humanav::msg::Health,            qos: latched, producer: every component}
  - {name: diagnostics/stream_stats,    type: humanav::msg::StreamStats,       qos: command, producer: stream_monitor}
  - {name: demo/test_pattern,           type: humanav::msg::Image,             qos: sensor,  producer: test_pattern}
  - {name: demo/test_pattern_reliable,  type: humanav::msg::Image,             qos: command, producer: test_pattern}
  # --- ground truth (evaluation only) ---
  - {name: sim/ground_truth,            type: humanav::msg::GroundTruth,       qos: sensor,  producer: sim}
  - {name: sim/true_calibration,        type: humanav::msg::Calibration,       qos: latched, producer: sim}
  - {name: sim/camera/top/labels,       type: humanav::msg::Image,             qos: sensor,  producer: sim}
  - {name: sim/rgbd/labels,             type: humanav::msg::Image,             qos: sensor,  producer: sim}
