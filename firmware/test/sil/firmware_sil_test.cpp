// Software in the loop (issue 5, item 2): the portable Crazyflie controller (firmware/src, the
// code that flies) with a policy header freshly trained by `rotorlab train`, closing the loop
// through the core simulator. The simulator's state is handed to the controller as the
// Crazyflie's estimator and gyro report it, the controller's motor commands go back to the
// simulated rotors the way the Crazyflie's motors sit, and the flight must neither crash nor
// drift. It proves the trainer's and the firmware's conventions (frames, units, rotor order,
// action history, motor command) agree.
//
// Set-up (see the software-in-the-loop section of firmware/README.md):
//   - the controller runs as in the firmware: rotorlab_controller_step at 1 kHz, the policy at
//     500 Hz, a trigger packet every 50 ms (the README's 20 Hz script), now_us = tick * 1000;
//   - the simulator is the trainer's RK4 with rotor lag (rk4_step), stepped once per 1 kHz
//     tick with the command of that tick: a copy of the model with dt = 1 ms, so the 500 Hz
//     commands are held exactly as long as the firmware holds them;
//   - the hand-over happens in the air: the stock controller's motors are at the hover
//     command and the rotors at hover speed, so the warm-up is skipped (the simulator has no
//     ground to warm up on) and the history starts filled with the hover action;
//   - estimator readings carry the training's observation noise and the flight the
//     training's disturbance magnitudes (a fixed one-sigma force and torque per axis) when
//     the run's MDP has them, as the trained policy's MDP does by default.
// Each flight is also flown in the trainer's own Environment (the policy at 100 Hz on the
// Environment's observation, no firmware code) and the two must agree: a 300k-step policy
// holds a steady offset of 0.1-0.4 m, so the absolute bounds only catch gross drift, while the
// agreement (measured within 0.01 m) is what shows the conventions match.
// firmware_sil.matches_environment runs the controller at the training's 100 Hz and checks
// that its observation equals the Environment's, entry by entry, along whole episodes.
// ROTORLAB_SIL_TRACE=DIR writes each firmware flight to DIR/<name>.csv (every 10 ms).
extern "C" {
#include "rotorlab_controller.h"
#include "rotorlab_motor_map.h"
#include "rotorlab_policy_binding.h"
}

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/mdp/environment.hpp"
#include "core/mdp/initial_state.hpp"
#include "core/mdp/position_integral.hpp"
#include "core/rl/training_config.hpp"
#include "core/sim/quadrotor_dynamics.hpp"
#include "core/sim/quadrotor_model.hpp"
#include "core/util/random.hpp"

#ifndef ROTORLAB_SIL_RUN_DIR
#error "ROTORLAB_SIL_RUN_DIR must name the training run directory (policy.h, config.json)"
#endif

namespace {

using rotorlab::Disturbance;
using rotorlab::QuadrotorModel;
using rotorlab::QuadrotorState;
using rotorlab::TrainingConfig;

constexpr double kPi = 3.14159265358979323846;

// ---- bounds (measured values and margins in firmware/README.md) -------------------------
// A crash: any axis of the position error beyond the training's box (0.6 m), a non-finite
// state, the controller leaving POLICY mode (fault, stock) or all motors off.
constexpr float kBoxM = 0.6f;
// Drift, hover: mean distance to the target over the last 10 s of the 20 s flight. A 300k-step
// policy holds a steady offset (the paper's real flights at 300k steps: 0.26 m mean in x-y);
// measured here 0.12 m (seed 1, rotorlab's recipe; the paper's configuration: 0.17 m, and
// 0.22 / 0.33 / 0.39 m for seeds 2 / 3 / 4).
constexpr double kHoverMeanErrorBoundM = 0.45;
// Drift, figure eight (T = 15 s, scale 1 m): RMSE of the 3-D distance to the moving reference
// over the cycle; measured 0.13 m (seed 1, the recipe; the paper's configuration: 0.18 m,
// and 0.21 / 0.33 / 0.37 m for seeds 2 / 3 / 4).
constexpr double kFigureEightRmseBoundM = 0.45;
// The firmware's flight vs the same flight in the trainer's Environment (policy at 100 Hz on
// the Environment's observation, no firmware code): the difference of the error statistic
// above. Measured at most 0.003 m (hover) and 0.008 m (figure eight) over seeds 1-4. This is
// the test that the conventions agree; the absolute bounds above only catch gross drift.
constexpr double kAgreementBoundM = 0.03;
// Observation of the firmware vs the Environment's for the same state (float rounding of
// unit conversions and the quaternion normalisation; the history differs by the PWM
// quantisation of the hand-over fill, at most 1 / 65535).
constexpr float kObservationTolerance = 1e-4f;

// The Crazyflie's motors as they sit on the airframe, from the stock force/torque mixer
// (power_distribution_quadrotor.c): M1 front-right, M2 back-right, M3 back-left, M4 front-left,
// with M1 and M3 giving -z yaw torque. Those are the model's rotors r0..r3 in order. Written
// here rather than taken from the firmware's table so that a wrong table cannot agree with
// itself.
constexpr std::array<int, 4> kRotorOfMotor = {0, 1, 2, 3};

TrainingConfig run_config() {
  const std::filesystem::path path = std::filesystem::path(ROTORLAB_SIL_RUN_DIR) / "config.json";
  // A header exported without its run directory flies the default configuration (the recipe).
  return std::filesystem::exists(path) ? rotorlab::load_training_config_file(path.string()) : TrainingConfig{};
}

uint16_t hover_pwm(const QuadrotorModel& model) {
  return rotorlab_action_to_pwm(rotorlab_built_airframe(), static_cast<float>(model.action_for_rpm(rotorlab::hover_rpm(model))));
}

// What the Crazyflie's Kalman estimator and gyro report for a simulator state, in the units
// and frames of stateEstimate and sensorData: position m and velocity m/s in the world frame,
// attitude quaternion body to world (the glue copies its w, x, y, z fields), gyro in deg/s in
// the body frame. With noise: the training's actor observation noise (on the quaternion at half
// the rotation matrix's, as R is about 2 q to first order).
rotorlab_state_t estimator_reading(const QuadrotorState<float>& s, const rotorlab::MdpConfig* noise,
                                   rotorlab::Rng* rng) {
  rotorlab_state_t out{};
  for (int i = 0; i < 3; ++i) {
    out.position[i] = s.position()[i];
    out.velocity[i] = s.linear_velocity()[i];
    out.gyro_deg_s[i] = static_cast<float>(s.angular_velocity()[i] * (180.0 / kPi));
  }
  for (int i = 0; i < 4; ++i) out.quaternion[i] = s.orientation()[i];
  if (noise != nullptr) {
    for (int i = 0; i < 3; ++i) {
      out.position[i] += noise->noise_position * rng->normal();
      out.velocity[i] += noise->noise_linear_velocity * rng->normal();
      out.gyro_deg_s[i] += static_cast<float>(noise->noise_angular_velocity * rng->normal() * (180.0 / kPi));
    }
    for (int i = 0; i < 4; ++i) out.quaternion[i] += 0.5f * noise->noise_orientation * rng->normal();
  }
  return out;
}

// Motor commands M1..M4 -> the simulator's rotor actions, a = 2 pwm / 65535 - 1.
std::array<float, 4> rotor_actions(const uint16_t motor[4]) {
  std::array<float, 4> action{};
  for (int m = 0; m < 4; ++m) action[kRotorOfMotor[m]] = 2.0f * static_cast<float>(motor[m]) / 65535.0f - 1.0f;
  return action;
}

std::array<float, 4> axis_angle(double x, double y, double z, double degrees) {
  const double n = std::sqrt(x * x + y * y + z * z), h = degrees * kPi / 360.0;
  return {static_cast<float>(std::cos(h)), static_cast<float>(std::sin(h) * x / n),
          static_cast<float>(std::sin(h) * y / n), static_cast<float>(std::sin(h) * z / n)};
}

std::array<float, 4> multiply(const std::array<float, 4>& a, const std::array<float, 4>& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

struct Scenario {
  std::string name;
  std::array<float, 3> target{};  // the commander's position setpoint (figure eight: its centre)
  QuadrotorState<float> start{};
  double duration_s = 20;
  bool figure_eight = false;
  float period_s = 15, scale = 1;
  uint64_t noise_seed = 1;
  bool noise = true;        // the MDP's observation noise, when the run was trained with it
  bool disturbance = true;  // the MDP's disturbance magnitudes, when the run was trained with them
  int policy_hz = 500;      // the firmware's rate; the loop runs at twice this
  double state_delay_s = 0; // the estimate reaches the controller this late (a real estimator's lag)
};

struct Flight {
  bool crashed = false;
  std::string why;
  double crash_time_s = 0;
  double flown_s = 0;
  double mean_error_last_10s_m = 0, max_error_last_10s_m = 0;  // distance to the reference
  double rmse_m = 0, max_error_m = 0;                         // over the whole flight
  double mean_abs_z_error_m = 0;
  uint32_t policy_calls = 0, deadline_misses = 0;
};

// The reference the drone should be at, computed here from the paper's formula (reference §5)
// rather than read back from the controller.
std::array<double, 3> reference_at(const Scenario& sc, double t) {
  std::array<double, 3> r = {sc.target[0], sc.target[1], sc.target[2]};
  if (sc.figure_eight) {
    const double phase = 2 * kPi * t / sc.period_s;
    r[0] += sc.scale * std::cos(phase);
    r[1] += sc.scale * std::sin(2 * phase) / 2;
  }
  return r;
}

// The training's disturbance magnitudes as one fixed draw: one standard deviation of force
// (m |g| / 20 N) and torque (m |g| / 10000 N m) on every axis, signs (+, -, +).
Disturbance<float> scenario_disturbance(const TrainingConfig& config, const Scenario& sc) {
  Disturbance<float> disturbance{};
  if (config.mdp.disturbances && sc.disturbance) {
    const float weight = static_cast<float>(config.model.mass * config.model.gravity.norm());
    const float f = weight * config.mdp.disturbance_force, t = weight * config.mdp.disturbance_torque;
    disturbance.force = {f, -f, f};
    disturbance.torque = {t, -t, t};
  }
  return disturbance;
}

Flight fly(const Scenario& sc) {
  const TrainingConfig config = run_config();
  const double period = 1.0 / (2 * sc.policy_hz);  // one loop call: 1 ms in the firmware
  QuadrotorModel model = config.model;
  model.dt = period;  // one RK4 step per stabiliser tick, rotor lag integrated as in training
  const rotorlab::DynamicsConstants<float> constants(model, config.mdp.rotor_delay);
  const rotorlab::MdpConfig& mdp = config.mdp;
  const Disturbance<float> disturbance = scenario_disturbance(config, sc);
  rotorlab::Rng rng(sc.noise_seed);

  rotorlab_config_t controller_config;
  rotorlab_config_default(&controller_config);
  controller_config.policy_hz = static_cast<uint32_t>(sc.policy_hz);
  controller_config.loop_hz = 2 * controller_config.policy_hz;
  rotorlab_controller_t controller;
  EXPECT_EQ(rotorlab_controller_init(&controller, &controller_config, rotorlab_compiled_policy()), 0);
  controller.params.figure_eight = sc.figure_eight ? 1 : 0;
  controller.params.figure_eight_period_s = sc.period_s;
  controller.params.figure_eight_scale = sc.scale;

  rotorlab_input_t input{};
  input.has_setpoint = 1;
  for (int i = 0; i < 3; ++i) input.setpoint_position[i] = sc.target[i];
  const uint16_t hover = hover_pwm(config.model);
  for (auto& m : input.stock_motor) m = hover;  // the stock controller hovering at the hand-over

  QuadrotorState<float> s = sc.start;
  const long ticks = std::lround(sc.duration_s / period);
  const long last_10s_from = ticks - std::lround(10.0 / period);
  std::FILE* trace = nullptr;
  if (const char* dir = std::getenv("ROTORLAB_SIL_TRACE")) {
    trace = std::fopen((std::filesystem::path(dir) / (sc.name + ".csv")).c_str(), "w");
    if (trace) std::fprintf(trace, "t,x,y,z,rx,ry,rz,qw,qx,qy,qz,m1,m2,m3,m4\n");
  }

  Flight flight;
  double sum_sq = 0, sum_last = 0, sum_abs_z = 0;
  long samples = 0, samples_last = 0;
  // The readings of the last `late` ticks: the controller gets the oldest (the first one
  // until the flight is that old).
  const long late = std::lround(sc.state_delay_s / period);
  std::vector<rotorlab_state_t> readings(static_cast<size_t>(late + 1));
  for (long tick = 0; tick < ticks; ++tick) {
    input.now_us = static_cast<uint32_t>(std::lround(tick * period * 1e6));
    const rotorlab_state_t now = estimator_reading(s, mdp.observation_noise && sc.noise ? &mdp : nullptr, &rng);
    if (tick == 0) std::fill(readings.begin(), readings.end(), now);
    readings[static_cast<size_t>(tick % (late + 1))] = now;
    input.state = readings[static_cast<size_t>((tick + 1) % (late + 1))];
    if (tick % std::lround(0.05 / period) == 0) rotorlab_controller_trigger(&controller, input.now_us);
    rotorlab_output_t out;
    rotorlab_controller_step(&controller, &input, &out);
    const double t = (tick + 1) * period;
    const auto fail = [&](const std::string& why) {
      flight.crashed = true;
      flight.why = why;
      flight.crash_time_s = t;
    };
    if (out.use_stock || controller.mode != ROTORLAB_MODE_POLICY) {
      fail("the controller left the policy (mode " + std::to_string(controller.mode) + ")");
      break;
    }
    if (out.motor[0] == 0 && out.motor[1] == 0 && out.motor[2] == 0 && out.motor[3] == 0) {
      fail("all motors off");
      break;
    }
    for (int k = 0; k < 4; ++k) input.stock_motor[k] = out.motor[k];  // what motorsGetRatio reads next
    const std::array<float, 4> action = rotor_actions(out.motor);
    rotorlab::rk4_step(constants, s, action.data(), disturbance);

    bool finite = true;
    for (float v : s.values) finite &= std::isfinite(v);
    if (!finite) {
      fail("non-finite simulator state");
      break;
    }
    const std::array<double, 3> ref = reference_at(sc, t);
    double sq = 0;
    bool outside = false;
    for (int i = 0; i < 3; ++i) {
      const double e = s.position()[i] - ref[i];
      sq += e * e;
      outside |= std::abs(e) > kBoxM;
    }
    if (trace && tick % 10 == 9)
      std::fprintf(trace, "%.3f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%u,%u,%u,%u\n", t, s.position()[0],
                   s.position()[1], s.position()[2], ref[0], ref[1], ref[2], s.orientation()[0], s.orientation()[1],
                   s.orientation()[2], s.orientation()[3], out.motor[0], out.motor[1], out.motor[2], out.motor[3]);
    if (outside) {
      fail("left the +-0.6 m box around the reference");
      break;
    }
    const double e = std::sqrt(sq);
    sum_sq += sq;
    sum_abs_z += std::abs(s.position()[2] - ref[2]);
    ++samples;
    flight.max_error_m = std::max(flight.max_error_m, e);
    if (tick >= last_10s_from) {
      sum_last += e;
      ++samples_last;
      flight.max_error_last_10s_m = std::max(flight.max_error_last_10s_m, e);
    }
    flight.flown_s = t;
  }
  if (trace) std::fclose(trace);
  flight.rmse_m = samples ? std::sqrt(sum_sq / samples) : 0;
  flight.mean_abs_z_error_m = samples ? sum_abs_z / samples : 0;
  flight.mean_error_last_10s_m = samples_last ? sum_last / samples_last : 0;
  flight.policy_calls = controller.policy_calls;
  flight.deadline_misses = controller.deadline_misses;
  std::printf(
      "[sil] %s: policy seed %llu, %lld steps; %s after %.3f s%s%s; mean |e| last 10 s %.4f m, max %.4f m; "
      "RMSE %.4f m, max |e| %.4f m, mean |e_z| %.4f m; %u policy calls, %u deadline misses\n",
      sc.name.c_str(), rotorlab_compiled_policy_seed(), rotorlab_compiled_policy_steps(),
      flight.crashed ? "CRASHED" : "flew", flight.flown_s, flight.crashed ? ": " : "", flight.why.c_str(),
      flight.mean_error_last_10s_m, flight.max_error_last_10s_m, flight.rmse_m, flight.max_error_m,
      flight.mean_abs_z_error_m, flight.policy_calls, flight.deadline_misses);
  return flight;
}

// The same flight in the trainer's own Environment, without any firmware code: the policy at
// the training's 100 Hz on the Environment's observation, same start, disturbance and noise
// magnitudes. The Environment's target is the origin, so positions are taken relative to the
// commander's target, and the reference's offset and velocity are subtracted from the
// observation (clipped as deployed) the way reference §5 describes tracking; integral
// action, if the run has it, integrates that offset (as rotorlab::PolicyController does).
Flight environment_flight(const Scenario& sc) {
  const TrainingConfig config = run_config();
  rotorlab::MdpConfig mdp = rotorlab::with_state_on_time(config.mdp);  // a scenario's own delay is the firmware's
  mdp.observation_noise = mdp.observation_noise && sc.noise;
  mdp.position_limit = INFINITY;  // the box is checked against the moving reference below
  const rotorlab::PositionIntegral integral = rotorlab::position_integral(mdp, config.model.dt);
  mdp.position_integral_gain = 0;  // integrated here, on the offset to the moving reference
  float shift[3] = {0, 0, 0};
  rotorlab::Environment env(config.model, mdp);
  rotorlab::EpisodeStart start{sc.start, scenario_disturbance(config, sc), std::nullopt};  // mdp's delay (none)
  for (int i = 0; i < 3; ++i) start.state.position()[i] -= sc.target[i];
  env.reset(start);
  rotorlab::Rng rng(sc.noise_seed);
  rotorlab_config_t deployed;
  rotorlab_config_default(&deployed);
  const float position_clip = sc.figure_eight ? deployed.position_clip_figure_eight_m : deployed.position_clip_m;
  std::vector<float> observation(static_cast<size_t>(mdp.actor_observation_dim()));
  const double dt = config.model.dt;
  const long steps = std::lround(sc.duration_s / dt), last_10s_from = steps - std::lround(10.0 / dt);
  const auto relative_reference = [&](double t) {
    std::array<double, 3> r = reference_at(sc, t);
    for (int i = 0; i < 3; ++i) r[i] -= sc.target[i];
    return r;
  };
  Flight flight;
  double sum_sq = 0, sum_last = 0;
  long samples = 0, samples_last = 0;
  for (long k = 0; k < steps; ++k) {
    const double t = k * dt, h = 1e-6;
    env.observe(observation.data(), nullptr, rng);
    const std::array<double, 3> r = relative_reference(t), r_next = relative_reference(t + h);
    float offset[3];
    for (int i = 0; i < 3; ++i) {
      const float reference_velocity = static_cast<float>((r_next[i] - r[i]) / h);
      offset[i] = observation[i] - static_cast<float>(r[i]);
      observation[i] = rotorlab_clip(offset[i], position_clip);
      observation[12 + i] = rotorlab_clip(observation[12 + i] - reference_velocity, deployed.velocity_clip_m_s);
    }
    if (integral.on()) {
      rotorlab::advance_position_integral(integral, offset, shift);
      for (int i = 0; i < 3; ++i) observation[i] += shift[i];
    }
    float action[4];
    rotorlab_compiled_policy()->eval(observation.data(), action);
    env.step(action, mdp.reward.weights.target);
    const float* p = env.state().position();
    const std::array<double, 3> e_ref = relative_reference((k + 1) * dt);
    double sq = 0;
    bool outside = !std::isfinite(p[0] + p[1] + p[2]);
    for (int i = 0; i < 3; ++i) {
      const double e = p[i] - e_ref[i];
      sq += e * e;
      outside |= std::abs(e) > kBoxM;
    }
    if (outside) {
      flight.crashed = true;
      flight.why = "left the +-0.6 m box around the reference";
      flight.crash_time_s = (k + 1) * dt;
      break;
    }
    sum_sq += sq;
    ++samples;
    if (k >= last_10s_from) {
      sum_last += std::sqrt(sq);
      ++samples_last;
    }
    flight.flown_s = (k + 1) * dt;
  }
  flight.rmse_m = samples ? std::sqrt(sum_sq / samples) : 0;
  flight.mean_error_last_10s_m = samples_last ? sum_last / samples_last : 0;
  std::printf("[sil] %s in the Environment (100 Hz, no firmware code): %s after %.2f s; mean |e| last 10 s %.4f m, "
              "RMSE %.4f m\n",
              sc.name.c_str(), flight.crashed ? "CRASHED" : "flew", flight.flown_s, flight.mean_error_last_10s_m,
              flight.rmse_m);
  return flight;
}

QuadrotorState<float> hovering_at(const std::array<float, 3>& position, const QuadrotorModel& model) {
  QuadrotorState<float> s{};
  for (int i = 0; i < 3; ++i) s.position()[i] = position[i];
  s.set(s.orientation(), {1, 0, 0, 0});
  for (int r = 0; r < 4; ++r) s.rpm()[r] = static_cast<float>(rotorlab::hover_rpm(model));
  return s;
}

TEST(firmware_sil, policy_header_self_test) {
  // The header compiled into this test is the one the trainer wrote, and it evaluates here as
  // in the trainer.
  EXPECT_EQ(rotorlab_compiled_policy_self_test(), 1);
  const TrainingConfig config = run_config();
  EXPECT_EQ(rotorlab_compiled_policy()->action_history, config.mdp.action_history);
  EXPECT_EQ(rotorlab_compiled_policy()->observation_dim, config.mdp.actor_observation_dim());
}

Scenario perturbed_hover() {
  const TrainingConfig config = run_config();
  Scenario sc;
  sc.name = "hover";
  sc.target = {0.3f, -0.2f, 1.0f};
  sc.start = hovering_at({0.4f, -0.3f, 1.05f}, config.model);
  const auto q = multiply(axis_angle(0, 0, 1, 15), axis_angle(1, 1, 0, 20));
  sc.start.set(sc.start.orientation(), {q[0], q[1], q[2], q[3]});
  sc.start.set(sc.start.linear_velocity(), {0.3f, -0.2f, 0.2f});
  sc.start.set(sc.start.angular_velocity(), {0.5f, -0.5f, 0.3f});
  sc.duration_s = 20;
  return sc;
}

// 20 s of hover from a perturbed hand-over: 0.1 m off in x and y, 0.05 m in z, tilted 20 deg
// about a horizontal diagonal and yawed 15 deg, moving at (0.3, -0.2, 0.2) m/s and rotating
// at (0.5, -0.5, 0.3) rad/s, with the training's noise and disturbance magnitudes.
TEST(firmware_sil, hover) {
  const Scenario sc = perturbed_hover();
  const Flight f = fly(sc);
  EXPECT_FALSE(f.crashed) << f.why << " at " << f.crash_time_s << " s";
  EXPECT_LT(f.mean_error_last_10s_m, kHoverMeanErrorBoundM);
  EXPECT_EQ(f.deadline_misses, 0u);
  EXPECT_EQ(f.policy_calls, 10000u);  // 500 Hz for 20 s
  const Flight trained = environment_flight(sc);
  EXPECT_FALSE(trained.crashed);
  EXPECT_LT(std::abs(f.mean_error_last_10s_m - trained.mean_error_last_10s_m), kAgreementBoundM)
      << "the firmware flies differently from the Environment the policy was trained in";
}

// The same hover with the state estimate one control step (10 ms at the training's 100 Hz)
// late, as a real Crazyflie's estimator delivers it: the policy must hold it (the readiness
// suite's "state 1 step late", here through the firmware).
TEST(firmware_sil, hover_one_step_late) {
  Scenario sc = perturbed_hover();
  sc.name = "hover_one_step_late";
  sc.state_delay_s = run_config().model.dt;
  const Flight f = fly(sc);
  EXPECT_FALSE(f.crashed) << f.why << " at " << f.crash_time_s << " s";
  EXPECT_LT(f.mean_error_last_10s_m, kHoverMeanErrorBoundM);
  EXPECT_EQ(f.deadline_misses, 0u);
  EXPECT_EQ(f.policy_calls, 10000u);
}

// One cycle of the firmware's own figure-eight mode, the paper's slow cycle (T = 15 s, scale
// 1 m, reference §5), from a hover at the figure's start point, with the training's noise and
// disturbance magnitudes.
TEST(firmware_sil, figure_eight) {
  const TrainingConfig config = run_config();
  Scenario sc;
  sc.name = "figure_eight";
  sc.target = {0.0f, 0.0f, 1.0f};
  sc.figure_eight = true;
  sc.period_s = 15;
  sc.scale = 1;
  sc.start = hovering_at({1.0f, 0.0f, 1.0f}, config.model);
  sc.duration_s = sc.period_s;
  const Flight f = fly(sc);
  EXPECT_FALSE(f.crashed) << f.why << " at " << f.crash_time_s << " s";
  EXPECT_LT(f.rmse_m, kFigureEightRmseBoundM);
  EXPECT_EQ(f.deadline_misses, 0u);
  const Flight trained = environment_flight(sc);
  EXPECT_FALSE(trained.crashed);
  EXPECT_LT(std::abs(f.rmse_m - trained.rmse_m), kAgreementBoundM)
      << "the firmware tracks differently from the Environment the policy was trained in";
}

// The controller at the training's rate (loop and policy at 100 Hz, one output per history
// entry) against the Environment, flying the same episode: at every step the firmware's
// observation equals the Environment's (position and velocity clipped as the firmware
// deploys them), and the motors the firmware commands are the actions the trainer's policy
// takes. Unit conversions, frames, the history's order and the rotor order all enter.
TEST(firmware_sil, matches_environment) {
  const TrainingConfig config = run_config();
  rotorlab::MdpConfig mdp = rotorlab::with_state_on_time(config.mdp);  // the firmware reads the estimate it is given
  mdp.observation_noise = false;
  rotorlab::Environment env(config.model, mdp);
  const int dim = mdp.actor_observation_dim();
  std::vector<float> env_obs(static_cast<size_t>(dim));
  rotorlab::Rng rng(12345);

  rotorlab_config_t cc;
  rotorlab_config_default(&cc);
  cc.loop_hz = static_cast<uint32_t>(rotorlab_compiled_policy()->control_hz);
  cc.policy_hz = cc.loop_hz;
  const uint32_t period_us = 1000000u / cc.loop_hz;

  int compared = 0;
  float worst_observation = 0, worst_action = 0;
  for (int episode = 0; episode < 8; ++episode) {
    env.reset(rotorlab::sample_episode_start(config.model, mdp, rng));
    rotorlab_controller_t controller;
    ASSERT_EQ(rotorlab_controller_init(&controller, &cc, rotorlab_compiled_policy()), 0);
    rotorlab_input_t input{};
    input.has_setpoint = 1;  // the training's target: the origin, at rest
    // The training's episode start: history filled with action 0.0, i.e. motors at half speed.
    for (auto& m : input.stock_motor) m = rotorlab_action_to_pwm(rotorlab_built_airframe(), 0.0f);
    for (int step = 0; step < mdp.episode_steps; ++step) {
      env.observe(env_obs.data(), nullptr, rng);
      input.now_us = static_cast<uint32_t>(step) * period_us;
      input.state = estimator_reading(env.state(), nullptr, nullptr);
      rotorlab_controller_trigger(&controller, input.now_us);
      rotorlab_output_t out;
      rotorlab_controller_step(&controller, &input, &out);
      ASSERT_EQ(out.policy_ran, 1) << "episode " << episode << " step " << step;
      for (int i = 0; i < dim; ++i) {
        float& expected = env_obs[static_cast<size_t>(i)];
        // p is clipped as deployed, the integral action's shift (zero without it) added after.
        if (i < 3) expected = rotorlab_clip(expected - env.integral_shift()[i], cc.position_clip_m) + env.integral_shift()[i];
        if (i >= 12 && i < 15) expected = rotorlab_clip(expected, cc.velocity_clip_m_s);
        const float d = std::abs(controller.observation[i] - expected);
        worst_observation = std::max(worst_observation, d);
        ASSERT_LE(d, kObservationTolerance) << "observation entry " << i << ", episode " << episode << " step " << step;
      }
      // The policy's action for the observation the firmware built (equal to the
      // Environment's within the tolerance above): only the PWM rounding may differ. Taken
      // from the Environment's observation instead, the difference would also carry the
      // observation's float differences times the policy's gain, which training sets.
      float reference[4];
      rotorlab_compiled_policy()->eval(controller.observation, reference);
      const std::array<float, 4> action = rotor_actions(out.motor);
      for (int r = 0; r < 4; ++r) {
        const float d = std::abs(action[r] - std::clamp(reference[r], -1.0f, 1.0f));
        worst_action = std::max(worst_action, d);
        ASSERT_LE(d, 2e-4f) << "rotor " << r << ", episode " << episode << " step " << step;
      }
      ++compared;
      if (env.step(action.data(), mdp.reward.weights.target).terminated) break;
    }
  }
  std::printf("[sil] matches_environment: %d steps compared, largest observation difference %.3g, "
              "largest action difference %.3g\n",
              compared, worst_observation, worst_action);
  EXPECT_GT(compared, 1000);
}

}  // namespace
