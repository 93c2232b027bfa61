#include "core/control/indi_controller.hpp"

#include <cmath>

#include "core/control/attitude_target.hpp"

namespace rotorlab {

IndiController::IndiController(const QuadrotorModel& model, const IndiGains& gains)
    : gains_(gains),
      mixer_(model),
      inertia_(model.inertia),
      gravity_(model.gravity),
      mass_(model.mass),
      dt_(model.dt),
      rotor_response_(1 - std::exp(-model.dt / model.motor_time_constant)),
      initial_rpm_(model.rpm_setpoint(0.0)),
      gyro_filter_(gains.filter_cutoff_hz, model.dt),
      torque_filter_(gains.filter_cutoff_hz, model.dt) {
  reset();
}

void IndiController::reset() {
  rotor_model_.setConstant(initial_rpm_);
  command_ = rotor_model_;
  previous_rate_.setZero();
  first_ = true;
}

void IndiController::act(const float* observation, const TrajectoryPoint& reference, float action[4]) {
  const MeasuredState s = measured_state(observation);
  const IndiGains& g = gains_;
  const Eigen::Vector3d kp(g.position_xy, g.position_xy, g.position_z), kv(g.velocity_xy, g.velocity_xy, g.velocity_z);
  const Eigen::Vector3d acceleration = reference.acceleration - kp.cwiseProduct(s.position - reference.position) -
                                       kv.cwiseProduct(s.velocity - reference.velocity);
  const AttitudeTarget target = attitude_for_acceleration(acceleration, gravity_, g.max_tilt);

  const Eigen::Vector3d attitude_error = rotation_error(target.rotation, s.rotation);
  const Eigen::Vector3d rate_setpoint(-g.attitude_roll_pitch * attitude_error.x(),
                                      -g.attitude_roll_pitch * attitude_error.y(), -g.attitude_yaw * attitude_error.z());
  const Eigen::Vector3d rate_gain(g.rate_roll_pitch, g.rate_roll_pitch, g.rate_yaw);
  const Eigen::Vector3d commanded = rate_gain.cwiseProduct(rate_setpoint - s.angular_velocity);

  // The rotors move towards the last command over this step (the model's own lag).
  rotor_model_ += rotor_response_ * (command_ - rotor_model_);
  const Eigen::Vector3d modelled_torque = mixer_.wrench(rotor_model_).tail<3>();
  if (first_) {
    gyro_filter_.reset(s.angular_velocity);
    torque_filter_.reset(modelled_torque);
    previous_rate_ = s.angular_velocity;
    first_ = false;
  }
  const Eigen::Vector3d rate = gyro_filter_.update(s.angular_velocity);
  const Eigen::Vector3d measured = (rate - previous_rate_) / dt_;
  previous_rate_ = rate;
  const Eigen::Vector3d torque = torque_filter_.update(modelled_torque) + inertia_ * (commanded - measured);

  const double thrust = mass_ * target.specific_force.dot(s.rotation.col(2));
  command_ = mixer_.rpm(thrust, torque);
  mixer_.actions(command_, action);
}

}  // namespace rotorlab
