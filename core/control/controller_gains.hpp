#pragma once
// The classical controllers' gains as plain data, one struct per controller, defaults
// tuned for the Crazyflie model of reference §1 (method: README, `rotorlab track`). Gains are
// per unit mass and inertia (accelerations, not forces and torques) so they say how
// fast each loop is meant to be. Each struct lists its fields once in visit(), which is
// what JSON loading and saving walk (controller_gains_json.hpp).
namespace rotorlab {

// Cascade of the Crazyflie's stock controller: position -> velocity setpoint (P, with
// the reference velocity fed forward) -> acceleration (PI) -> tilt -> attitude (P on
// roll, pitch, yaw) -> body rates (PID) -> torque.
struct PidGains {
  double position_xy = 2.8, position_z = 2.8;                    // 1/s
  double velocity_xy = 5.6, velocity_z = 7.8;                    // 1/s
  double velocity_integral_xy = 0.12, velocity_integral_z = 0.69; // 1/s^2
  double integral_limit = 2.0;                                   // m/s^2, anti-windup
  double max_tilt = 1.18;                                        // rad
  double attitude_roll_pitch = 6.0, attitude_yaw = 4.2;          // 1/s
  double rate_roll_pitch = 30.0, rate_yaw = 10.0;                // 1/s
  double rate_integral_roll_pitch = 0.0;                         // 1/s^2
  double rate_derivative_roll_pitch = 1.05;                      // dimensionless (s * 1/s)

  template <class F>
  void visit(F&& f) {
    f("position_xy", position_xy), f("position_z", position_z), f("velocity_xy", velocity_xy),
        f("velocity_z", velocity_z), f("velocity_integral_xy", velocity_integral_xy),
        f("velocity_integral_z", velocity_integral_z), f("integral_limit", integral_limit), f("max_tilt", max_tilt),
        f("attitude_roll_pitch", attitude_roll_pitch), f("attitude_yaw", attitude_yaw),
        f("rate_roll_pitch", rate_roll_pitch), f("rate_yaw", rate_yaw),
        f("rate_integral_roll_pitch", rate_integral_roll_pitch),
        f("rate_derivative_roll_pitch", rate_derivative_roll_pitch);
  }
};

// Mellinger and Kumar's geometric controller on SE(3): PD (+ I) on position with the
// reference acceleration fed forward, the desired body rates from the reference jerk,
// and attitude and rate errors on SO(3). `lee_se3` adds Lee et al.'s gyroscopic
// compensation w x J w.
struct GeometricGains {
  double position_xy = 11.2, position_z = 30.8;                 // 1/s^2
  double velocity_xy = 4.0, velocity_z = 11.0;                  // 1/s
  double position_integral_xy = 0.0, position_integral_z = 0.0; // 1/s^3
  double integral_limit = 2.0;                                  // m/s^2
  double max_tilt = 0.63;                                       // rad
  double attitude_roll_pitch = 100.0, attitude_yaw = 56.5;      // 1/s^2
  double rate_roll_pitch = 20.0, rate_yaw = 13.4;               // 1/s
  bool lee_se3 = false;

  template <class F>
  void visit(F&& f) {
    f("position_xy", position_xy), f("position_z", position_z), f("velocity_xy", velocity_xy),
        f("velocity_z", velocity_z), f("position_integral_xy", position_integral_xy),
        f("position_integral_z", position_integral_z), f("integral_limit", integral_limit), f("max_tilt", max_tilt),
        f("attitude_roll_pitch", attitude_roll_pitch), f("attitude_yaw", attitude_yaw),
        f("rate_roll_pitch", rate_roll_pitch), f("rate_yaw", rate_yaw), f("lee_se3", lee_se3);
  }
};

// Brescianini, Hehn and D'Andrea's nonlinear quadrocopter controller: position as a
// second-order system (time constant, damping), a tilt-prioritised quaternion attitude
// law with its own time constants for tilt and yaw, first-order rate loops, and the
// collective acceleration limited to a range.
struct NonlinearGains {
  double position_time_constant_xy = 0.245, position_damping_xy = 1.76; // s, 1
  double position_time_constant_z = 0.196, position_damping_z = 1.72;   // s, 1
  double tilt_time_constant = 0.25, yaw_time_constant = 0.17;           // s
  double rate_time_constant_roll_pitch = 0.017, rate_time_constant_yaw = 0.097;  // s
  // The top is above the rotors' 22 m/s^2: the search found the mixer's own limit better.
  double collective_min = 1.96, collective_max = 28.0;                  // m/s^2

  template <class F>
  void visit(F&& f) {
    f("position_time_constant_xy", position_time_constant_xy), f("position_damping_xy", position_damping_xy),
        f("position_time_constant_z", position_time_constant_z), f("position_damping_z", position_damping_z),
        f("tilt_time_constant", tilt_time_constant), f("yaw_time_constant", yaw_time_constant),
        f("rate_time_constant_roll_pitch", rate_time_constant_roll_pitch),
        f("rate_time_constant_yaw", rate_time_constant_yaw), f("collective_min", collective_min),
        f("collective_max", collective_max);
  }
};

// Smeur, de Croon and Chu's incremental nonlinear dynamic inversion for the attitude:
// the torque increment that turns the measured (filtered) angular acceleration into the
// commanded one, added to the torque of the (modelled, equally filtered) rotor speeds.
// Position and attitude loops in front of it as in the geometric controller.
struct IndiGains {
  double position_xy = 15.7, position_z = 15.7;           // 1/s^2
  double velocity_xy = 4.0, velocity_z = 5.6;             // 1/s
  double max_tilt = 1.26;                                 // rad
  double attitude_roll_pitch = 5.6, attitude_yaw = 4.1;   // 1/s: rate setpoint per rad of error
  double rate_roll_pitch = 28.0, rate_yaw = 19.6;         // 1/s: angular acceleration per rad/s
  double filter_cutoff_hz = 43.0;                         // second-order low-pass on gyro and rotor model

  template <class F>
  void visit(F&& f) {
    f("position_xy", position_xy), f("position_z", position_z), f("velocity_xy", velocity_xy),
        f("velocity_z", velocity_z), f("max_tilt", max_tilt), f("attitude_roll_pitch", attitude_roll_pitch),
        f("attitude_yaw", attitude_yaw), f("rate_roll_pitch", rate_roll_pitch), f("rate_yaw", rate_yaw),
        f("filter_cutoff_hz", filter_cutoff_hz);
  }
};

}  // namespace rotorlab
