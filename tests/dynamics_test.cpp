// The simulator against first principles (reference §1).
#include <gtest/gtest.h>

#include <cmath>

#include "core/sim/quadrotor_dynamics.hpp"

using namespace rotorlab;

namespace {

template <typename T>
QuadrotorState<T> level_at_origin(T rpm) {
  QuadrotorState<T> s{};
  s.set(s.orientation(), {1, 0, 0, 0});
  s.set(s.rpm(), {rpm, rpm, rpm, rpm});
  return s;
}

template <typename T>
void step_with_rpm_action(const DynamicsConstants<T>& c, const QuadrotorModel& m, QuadrotorState<T>& s, double rpm) {
  const T a = T(m.action_for_rpm(rpm));
  const T action[4] = {a, a, a, a};
  rk4_step(c, s, action, Disturbance<T>{});
}

}  // namespace

TEST(Dynamics, HoverRpmHoldsEquilibrium) {
  const QuadrotorModel m = crazyflie_model();
  const double hover = hover_rpm(m);
  EXPECT_NEAR(hover, 14476, 5);  // reference: ~14476 RPM
  EXPECT_NEAR(m.action_for_rpm(hover), 0.334, 2e-3);
  const DynamicsConstants<double> c(m);
  auto s = level_at_origin(hover);
  for (int t = 0; t < 500; ++t) step_with_rpm_action(c, m, s, hover);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.position()[i], 0, 1e-9);
    EXPECT_NEAR(s.linear_velocity()[i], 0, 1e-9);
    EXPECT_NEAR(s.angular_velocity()[i], 0, 1e-9);
  }
  EXPECT_NEAR(s.orientation()[0], 1, 1e-12);
}

TEST(Dynamics, FreeFallWithRotorsOff) {
  const QuadrotorModel m = crazyflie_model();
  const DynamicsConstants<double> c(m);
  auto s = level_at_origin(0.0);
  const int steps = 100;
  for (int t = 0; t < steps; ++t) step_with_rpm_action(c, m, s, 0.0);
  const double t = steps * m.dt;
  EXPECT_NEAR(s.position()[2], -9.81 * t * t / 2, 1e-9);
  EXPECT_NEAR(s.linear_velocity()[2], -9.81 * t, 1e-9);
  EXPECT_NEAR(s.position()[0], 0, 1e-12);
}

TEST(Dynamics, DifferentialRpmYawsAsTorqueDirectionsSay) {
  const QuadrotorModel m = crazyflie_model();
  const DynamicsConstants<double> c(m);
  const double hover = hover_rpm(m);
  // Speed up the rotors whose yaw torque points +z (1 and 3), slow the others: the body
  // must turn counter-clockwise seen from above (positive yaw rate).
  auto s = level_at_origin(hover);
  const double up = m.action_for_rpm(hover * 1.05), down = m.action_for_rpm(hover * 0.95);
  const double action[4] = {down, up, down, up};
  for (int t = 0; t < 50; ++t) rk4_step(c, s, action, Disturbance<double>{});
  EXPECT_GT(s.angular_velocity()[2], 0.1);
  EXPECT_NEAR(s.angular_velocity()[0], 0, 1e-9);
  EXPECT_NEAR(s.angular_velocity()[1], 0, 1e-9);
  // Reversed, it yaws the other way.
  auto r = level_at_origin(hover);
  const double reversed[4] = {up, down, up, down};
  for (int t = 0; t < 50; ++t) rk4_step(c, r, reversed, Disturbance<double>{});
  EXPECT_NEAR(r.angular_velocity()[2], -s.angular_velocity()[2], 1e-6);
}

TEST(Dynamics, RollTorqueFromRotorGeometry) {
  // Rotors 2 and 3 sit at +y: more thrust there rolls the body about -x... by the right
  // hand rule r x f with r = +y, f = +z gives +x torque.
  const QuadrotorModel m = crazyflie_model();
  const DynamicsConstants<double> c(m);
  const double hover = hover_rpm(m);
  auto s = level_at_origin(hover);
  const double up = m.action_for_rpm(hover * 1.02), down = m.action_for_rpm(hover * 0.98);
  const double action[4] = {down, down, up, up};
  for (int t = 0; t < 10; ++t) rk4_step(c, s, action, Disturbance<double>{});
  EXPECT_GT(s.angular_velocity()[0], 0.01);
}

TEST(Dynamics, RotorLagReaches63PercentAfterTimeConstant) {
  const QuadrotorModel m = crazyflie_model();
  const DynamicsConstants<double> c(m);
  auto s = level_at_origin(0.0);
  const int steps = static_cast<int>(std::lround(m.motor_time_constant / m.dt));
  for (int t = 0; t < steps; ++t) step_with_rpm_action(c, m, s, m.rpm_max);
  const double fraction = s.rpm()[0] / m.rpm_max;
  EXPECT_NEAR(fraction, 1 - std::exp(-1.0), 1e-4);
}

TEST(Dynamics, WithoutRotorDelayRotorsFollowSetpointInstantly) {
  const QuadrotorModel m = crazyflie_model();
  const DynamicsConstants<double> c(m, false);
  auto s = level_at_origin(0.0);
  step_with_rpm_action(c, m, s, 15000.0);
  EXPECT_NEAR(s.rpm()[0], 15000.0, 1e-6);
}

TEST(Dynamics, Rk4ErrorShrinksSixteenfoldWhenDtHalves) {
  // A tilted, spinning drone with rotors accelerating: compare the end state after 0.5 s
  // at dt, dt/2 against a dt/64 reference. Fourth order: error ratio ~ 2^4.
  QuadrotorModel m = crazyflie_model();
  QuadrotorState<double> start{};
  start.set(start.orientation(), {std::cos(0.3), std::sin(0.3) * 0.6, std::sin(0.3) * 0.8, 0});
  start.set(start.angular_velocity(), {2.0, -1.0, 3.0});
  start.set(start.linear_velocity(), {0.5, -0.2, 0.1});
  start.set(start.rpm(), {9000, 12000, 15000, 11000});
  const double action[4] = {0.9, -0.3, 0.5, 0.1};
  const auto run = [&](double dt) {
    QuadrotorModel mm = m;
    mm.dt = dt;
    const DynamicsConstants<double> c(mm);
    auto s = start;
    const int steps = static_cast<int>(std::lround(0.5 / dt));
    for (int t = 0; t < steps; ++t) rk4_step(c, s, action, Disturbance<double>{});
    return s;
  };
  const auto reference = run(0.01 / 64);
  const auto error = [&](const QuadrotorState<double>& s) {
    double e = 0;
    for (int k = 0; k < 13; ++k) e = std::max(e, std::abs(s[k] - reference[k]));
    return e;
  };
  const double e1 = error(run(0.01)), e2 = error(run(0.005));
  EXPECT_GT(e1, 1e-12);
  EXPECT_NEAR(e1 / e2, 16.0, 3.0) << "errors " << e1 << " " << e2;
}

TEST(Dynamics, QuaternionStaysUnit) {
  const QuadrotorModel m = crazyflie_model();
  const DynamicsConstants<float> c(m);
  QuadrotorState<float> s{};
  s.set(s.orientation(), {1, 0, 0, 0});
  s.set(s.angular_velocity(), {20, -15, 30});
  s.set(s.rpm(), {20000, 1000, 5000, 21000});
  // Fast but bounded rotation (tens of rad/s): RK4 alone would drift off the unit sphere.
  const float action[4] = {0.5f, 0.2f, 0.4f, 0.3f};
  for (int t = 0; t < 300; ++t) {
    rk4_step(c, s, action, Disturbance<float>{});
    const float* q = s.orientation();
    ASSERT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0f, 1e-6f);
  }
}

TEST(Dynamics, ActionsAreClampedAndRpmStaysInRange) {
  const QuadrotorModel m = crazyflie_model();
  const DynamicsConstants<float> c(m);
  auto s = level_at_origin(10000.0f);
  const float action[4] = {5, -5, 2, -2};
  for (int t = 0; t < 300; ++t) {
    rk4_step(c, s, action, Disturbance<float>{});
    for (int i = 0; i < 4; ++i) {
      const float w = s.rpm()[i];
      ASSERT_GE(w, 0.0f);
      ASSERT_LE(w, 21702.0f);
    }
  }
  EXPECT_NEAR(s.rpm()[0], 21702.0f, 1.0f);
  EXPECT_NEAR(s.rpm()[1], 0.0f, 1.0f);
}

TEST(Dynamics, DisturbanceForceAcceleratesAsNewtonSays) {
  const QuadrotorModel m = crazyflie_model();
  const DynamicsConstants<double> c(m);
  const double hover = hover_rpm(m);
  auto s = level_at_origin(hover);
  Disturbance<double> d{};
  d.force = {0.01, 0, 0};
  const double a = m.action_for_rpm(hover);
  const double action[4] = {a, a, a, a};
  rk4_step(c, s, action, d);
  EXPECT_NEAR(s.linear_velocity()[0], 0.01 / m.mass * m.dt, 1e-9);
}
