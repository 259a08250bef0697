#pragma once
// Proprioceptive sensors of the simulated Nao: joint encoders and the torso IMU.

#include <humanav/robot/robot_model.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <random>

namespace humanav::sim {

struct EncoderModel {
  double resolution = 0.1 * M_PI / 180;   // magnetic rotary encoders, ~0.1 deg (Appendix B)
  double noise_sigma = 0.03 * M_PI / 180;
};

/// Encoder readings q_hat = q_true - q_off (thesis 2.3), with noise and quantisation.
class JointEncoders {
 public:
  JointEncoders(const robot::RobotModel& model, robot::JointVector<double> true_offsets, EncoderModel m, uint64_t seed);
  robot::JointVector<double> read(const robot::JointVector<double>& true_positions);
  /// The angle to command so that the true joint reaches `true_target` (what a servo does:
  /// it servoes its encoder reading, so a commanded q_hat becomes q_hat + q_off).
  robot::JointVector<double> true_from_commanded(const robot::JointVector<double>& commanded) const;

 private:
  const robot::RobotModel& model_;
  robot::JointVector<double> offsets_;
  EncoderModel m_;
  std::mt19937_64 rng_;
};

struct ImuModel {
  double angle_noise_sigma = 0.15 * M_PI / 180;   // filtered roll / pitch
  double gyro_noise_sigma = 0.01;                  // rad/s
  double accel_noise_sigma = 0.05;                 // m/s^2
};

struct ImuReading {
  double roll = 0, pitch = 0;
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();
};

/// Roll and pitch of the torso relative to gravity (no yaw: two-axis gyro, Appendix B).
class Imu {
 public:
  Imu(ImuModel m, uint64_t seed);
  /// world_from_torso now and its angular velocity (world frame, rad/s).
  ImuReading read(const Eigen::Matrix3d& world_from_torso, const Eigen::Vector3d& angular_velocity_world);

 private:
  ImuModel m_;
  std::mt19937_64 rng_;
};

}  // namespace humanav::sim
