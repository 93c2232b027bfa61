#pragma once
// The airframe as plain data (the "model" of a model/data split): every physical
// constant of the simulator and nothing else. Behaviour lives in quadrotor_dynamics.hpp;
// JSON loading and validation in quadrotor_model_json.hpp.
#include <Eigen/Core>
#include <array>
#include <string>

namespace rotorlab {

constexpr int kRotors = 4;

struct RotorGeometry {
  Eigen::Vector3d position;          // body frame, m
  Eigen::Vector3d thrust_direction;  // body frame, unit
  Eigen::Vector3d torque_direction;  // body frame, sign of the rotor's yaw reaction torque
};

struct QuadrotorModel {
  std::string name;                   // letters, digits, '_', '-', '.' (it names the firmware header's airframe)
  std::string source;                 // where the numbers come from, free text (optional in JSON)
  double mass;                        // kg
  Eigen::Matrix3d inertia;            // kg m^2, body frame
  Eigen::Vector3d gravity;            // m/s^2, world frame (z up)
  std::array<RotorGeometry, kRotors> rotors;
  std::array<double, 3> thrust_curve; // f = K0 + K1 w + K2 w^2, f in N, w in RPM
  double torque_constant;             // yaw torque = torque_constant * f, m
  double rpm_min, rpm_max;            // rotor speed range, RPM
  double motor_time_constant;         // first-order rotor lag, s
  double dt;                          // integration step (= control period), s

  // Rotor speed that an action in [-1, 1] commands (reference §1).
  double rpm_setpoint(double action) const {
    return rpm_min + (action + 1.0) / 2.0 * (rpm_max - rpm_min);
  }
  // Inverse of rpm_setpoint: the action that commands a given speed.
  double action_for_rpm(double rpm) const { return (rpm - rpm_min) / (rpm_max - rpm_min) * 2.0 - 1.0; }
  // Thrust of one rotor at speed w.
  double thrust(double rpm) const {
    return thrust_curve[0] + thrust_curve[1] * rpm + thrust_curve[2] * rpm * rpm;
  }
};

// The paper's Crazyflie 2.x (reference §1): the preset models/crazyflie.json.
QuadrotorModel crazyflie_model();

// Per-rotor speed at which total thrust along the body z axis equals the weight.
double hover_rpm(const QuadrotorModel& model);
// The action that commands hover_rpm (the paper's ~0.334 for its Crazyflie).
double hover_action(const QuadrotorModel& model);

}  // namespace rotorlab
