#include <humanav/sim/joint_sensors.hpp>

#include <humanav/geometry/se3.hpp>

#include <cmath>

namespace humanav::sim {

JointEncoders::JointEncoders(const robot::RobotModel& model, robot::JointVector<double> true_offsets, EncoderModel m,
                             uint64_t seed)
    : model_(model), offsets_(std::move(true_offsets)), m_(m), rng_(seed) {}

robot::JointVector<double> JointEncoders::read(const robot::JointVector<double>& true_positions) {
  std::normal_distribution<double> noise(0.0, m_.noise_sigma);
  robot::JointVector<double> q = true_positions - offsets_;
  for (int i = 0; i < q.size(); ++i) q[i] = std::round((q[i] + noise(rng_)) / m_.resolution) * m_.resolution;
  // The mimic pair is one servo with one encoder.
  model_.apply_mimic(q);
  return q;
}

robot::JointVector<double> JointEncoders::true_from_commanded(const robot::JointVector<double>& commanded) const {
  return commanded + offsets_;
}

Imu::Imu(ImuModel m, uint64_t seed) : m_(m), rng_(seed) {}

ImuReading Imu::read(const Eigen::Matrix3d& world_from_torso, const Eigen::Vector3d& angular_velocity_world) {
  std::normal_distribution<double> angle(0.0, m_.angle_noise_sigma), gyro(0.0, m_.gyro_noise_sigma),
      accel(0.0, m_.accel_noise_sigma);
  auto rpy = geometry::rpy_from_rotation(world_from_torso);
  ImuReading r;
  r.roll = rpy[0] + angle(rng_);
  r.pitch = rpy[1] + angle(rng_);
  r.angular_velocity = world_from_torso.transpose() * angular_velocity_world + Eigen::Vector3d(gyro(rng_), gyro(rng_), gyro(rng_));
  r.angular_velocity.z() = 0.0;  // two-axis gyro
  r.linear_acceleration = world_from_torso.transpose() * Eigen::Vector3d(0, 0, 9.81) +
                          Eigen::Vector3d(accel(rng_), accel(rng_), accel(rng_));
  return r;
}

}  // namespace humanav::sim
