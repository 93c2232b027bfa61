// The portable controller's safety state machine and timing, driven at the stabiliser's
// 1 kHz with a scripted stand-in policy, plus the compiled-in (generated) policy header.
extern "C" {
#include "rotorlab_controller.h"
#include "rotorlab_figure_eight.h"
#include "rotorlab_motor_map.h"
#include "rotorlab_policy_binding.h"
}

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

namespace {

constexpr int kHistory = 32;
constexpr int kObsDim = 18 + 4 * kHistory;

// The stand-in policy: records every observation it is shown and answers with a script.
struct FakePolicy {
  static std::vector<std::vector<float>> observations;
  static std::function<void(int call, float* action)> script;
  static void eval(const float* obs, float* action) {
    observations.emplace_back(obs, obs + kObsDim);
    script(static_cast<int>(observations.size()) - 1, action);
  }
};
std::vector<std::vector<float>> FakePolicy::observations;
std::function<void(int, float*)> FakePolicy::script;

class firmware_controller : public ::testing::Test {
 protected:
  void SetUp() override {
    FakePolicy::observations.clear();
    FakePolicy::script = [](int, float* a) {
      for (int i = 0; i < 4; ++i) a[i] = 0.3f;
    };
    rotorlab_config_default(&config);
    policy = rotorlab_policy_t{&FakePolicy::eval, kObsDim, kHistory, 100, "crazyflie", 0.0f, 21702.0f,
                               ROTORLAB_OBSERVATION_LAYOUT_OFFSET, 0, 0};
    ASSERT_EQ(rotorlab_controller_init(&controller, &config, &policy), 0);
    input = rotorlab_input_t{};
    input.state.quaternion[0] = 1.0f;
    input.state.position[2] = 1.0f;
    input.has_setpoint = 1;
    input.setpoint_position[2] = 1.0f;
  }

  // One 1 kHz tick at time tick * 1 ms, with a trigger packet when asked.
  rotorlab_output_t step(std::uint32_t tick, bool trigger) {
    input.now_us = base_us + tick * 1000u;
    if (trigger) rotorlab_controller_trigger(&controller, input.now_us);
    rotorlab_output_t out;
    rotorlab_controller_step(&controller, &input, &out);
    return out;
  }

  // Runs ticks [from, to) with a trigger every 50 ms (starting at from).
  void fly(std::uint32_t from, std::uint32_t to) {
    for (std::uint32_t t = from; t < to; ++t) step(t, (t - from) % 50 == 0);
  }

  std::vector<float> history_slot(const std::vector<float>& obs, int slot) const {
    return std::vector<float>(obs.begin() + 18 + 4 * slot, obs.begin() + 18 + 4 * slot + 4);
  }

  rotorlab_config_t config;
  rotorlab_policy_t policy;
  rotorlab_controller_t controller;
  rotorlab_input_t input;
  std::uint32_t base_us = 5000000u;
};

TEST_F(firmware_controller, StockControllerWithoutTrigger) {
  input.stock_motor[0] = 1234;
  for (std::uint32_t t = 0; t < 100; ++t) {
    const rotorlab_output_t out = step(t, false);
    EXPECT_EQ(out.use_stock, 1);
    EXPECT_EQ(out.policy_ran, 0);
  }
  EXPECT_EQ(controller.mode, ROTORLAB_MODE_STOCK);
  EXPECT_EQ(controller.motor[0], 1234);  // the log shows what the motors get
  EXPECT_TRUE(FakePolicy::observations.empty());
}

TEST_F(firmware_controller, WarmsUpFor500msFromTheGroundThenFlies) {
  // Motors off (on the ground): warm-up at the training's initial rotor speed, action 0.0.
  rotorlab_output_t out = step(0, true);
  EXPECT_EQ(controller.mode, ROTORLAB_MODE_WARMUP);
  EXPECT_EQ(out.use_stock, 0);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(out.motor[k], 32768);
  for (std::uint32_t t = 1; t < 500; ++t) {
    out = step(t, t % 50 == 0);
    ASSERT_EQ(controller.mode, ROTORLAB_MODE_WARMUP) << t;
    for (int k = 0; k < 4; ++k) ASSERT_EQ(out.motor[k], 32768);
  }
  EXPECT_TRUE(FakePolicy::observations.empty());
  out = step(500, true);
  EXPECT_EQ(controller.mode, ROTORLAB_MODE_POLICY);
  EXPECT_EQ(out.policy_ran, 1);
  ASSERT_EQ(FakePolicy::observations.size(), 1u);
  // The first observation's history is the warm-up action everywhere.
  for (int i = 18; i < kObsDim; ++i) EXPECT_EQ(FakePolicy::observations[0][static_cast<std::size_t>(i)], 0.0f);
  // The motors follow the policy: 0.3 -> 42598.
  for (int k = 0; k < 4; ++k) EXPECT_EQ(out.motor[k], rotorlab_action_to_pwm(config.airframe, 0.3f));
}

TEST_F(firmware_controller, HandsOverInTheAirWithoutWarmUp) {
  // The stock controller is hovering: motors above the warm-up speed.
  const std::uint16_t stock[4] = {42000, 43000, 44000, 45000};
  for (int k = 0; k < 4; ++k) input.stock_motor[k] = stock[k];
  const rotorlab_output_t out = step(0, true);
  EXPECT_EQ(controller.mode, ROTORLAB_MODE_POLICY);
  EXPECT_EQ(out.policy_ran, 1);
  ASSERT_EQ(FakePolicy::observations.size(), 1u);
  // The history describes the motors as they are: each rotor's slot holds its motor's command.
  for (int slot = 0; slot < kHistory; ++slot) {
    const std::vector<float> entry = history_slot(FakePolicy::observations[0], slot);
    for (int rotor = 0; rotor < 4; ++rotor) EXPECT_NEAR(entry[static_cast<std::size_t>(rotor)], rotorlab_pwm_to_action(config.airframe, stock[rotor]), 1e-6f);
  }
}

TEST_F(firmware_controller, OneMotorDippingInAManoeuvreStillHandsOverInTheAir) {
  // A warm-up in the air would hold every motor at half speed for 500 ms and drop the drone.
  for (int k = 0; k < 4; ++k) input.stock_motor[k] = 46000;
  input.stock_motor[2] = 30000;
  step(0, true);
  EXPECT_EQ(controller.mode, ROTORLAB_MODE_POLICY);
}

TEST_F(firmware_controller, IdleThrustOnTheGroundMeansWarmUp) {
  for (int k = 0; k < 4; ++k) input.stock_motor[k] = 4000;  // brushless idle thrust
  step(0, true);
  EXPECT_EQ(controller.mode, ROTORLAB_MODE_WARMUP);
}

TEST_F(firmware_controller, PolicyRunsAt500HzInsideThe1kHzLoop) {
  for (int k = 0; k < 4; ++k) input.stock_motor[k] = 45000;
  int ran = 0;
  for (std::uint32_t t = 0; t < 1000; ++t) {
    const rotorlab_output_t out = step(t, t % 50 == 0);
    EXPECT_EQ(out.policy_ran, t % 2 == 0 ? 1 : 0) << t;
    ran += out.policy_ran;
    EXPECT_EQ(out.use_stock, 0);
  }
  EXPECT_EQ(ran, 500);
  EXPECT_EQ(controller.deadline_misses, 0u);
}

TEST_F(firmware_controller, HistoryNewestSlotIsTheMeanOfThePrevious10ms) {
  for (int k = 0; k < 4; ++k) input.stock_motor[k] = 45000;
  // Call n answers n / 100 (+ rotor / 1000), so every window has a known mean.
  FakePolicy::script = [](int n, float* a) {
    for (int i = 0; i < 4; ++i) a[i] = static_cast<float>(n) / 100.0f + static_cast<float>(i) / 1000.0f;
  };
  for (std::uint32_t t = 0; t < 60; ++t) step(t, t == 0);
  const auto& obs = FakePolicy::observations;
  ASSERT_EQ(obs.size(), 30u);
  const float initial = rotorlab_pwm_to_action(config.airframe, 45000);
  // Calls 0..4 (first window) see the hand-over history; all 5 the same.
  for (int n = 0; n < 5; ++n) {
    EXPECT_NEAR(history_slot(obs[static_cast<std::size_t>(n)], kHistory - 1)[0], initial, 1e-6f) << n;
  }
  // Calls 5..9 see, as newest entry, the mean of outputs 0..4 = 0.02; the one before it is
  // still the hand-over value. Calls 10..14 see mean(5..9) = 0.07 newest, 0.02 before it.
  for (int n = 5; n < 10; ++n) {
    const auto& o = obs[static_cast<std::size_t>(n)];
    EXPECT_NEAR(history_slot(o, kHistory - 1)[0], 0.02f, 1e-6f) << n;
    EXPECT_NEAR(history_slot(o, kHistory - 1)[3], 0.023f, 1e-6f) << n;
    EXPECT_NEAR(history_slot(o, kHistory - 2)[0], initial, 1e-6f) << n;
  }
  for (int n = 10; n < 15; ++n) {
    const auto& o = obs[static_cast<std::size_t>(n)];
    EXPECT_NEAR(history_slot(o, kHistory - 1)[0], 0.07f, 1e-6f) << n;
    EXPECT_NEAR(history_slot(o, kHistory - 2)[0], 0.02f, 1e-6f) << n;
  }
  // In time: the history shifts every 10 ms (every 5th policy call).
  for (std::size_t n = 1; n < obs.size(); ++n) {
    const bool shifted = history_slot(obs[n], kHistory - 1) != history_slot(obs[n - 1], kHistory - 1);
    EXPECT_EQ(shifted, n % 5 == 0) << n;
  }
}

TEST_F(firmware_controller, TriggerTimeoutReturnsToStockAfter200ms) {
  for (int k = 0; k < 4; ++k) input.stock_motor[k] = 45000;
  step(0, true);
  EXPECT_EQ(controller.mode, ROTORLAB_MODE_POLICY);
  for (std::uint32_t t = 1; t <= 200; ++t) {
    const rotorlab_output_t out = step(t, false);
    ASSERT_EQ(out.use_stock, 0) << "still live at " << t << " ms";
  }
  const rotorlab_output_t out = step(201, false);
  EXPECT_EQ(out.use_stock, 1);
  EXPECT_EQ(controller.mode, ROTORLAB_MODE_STOCK);
  // A late trigger starts over (here: in the air again, so straight to the policy).
  step(300, true);
  EXPECT_EQ(controller.mode, ROTORLAB_MODE_POLICY);
}

TEST_F(firmware_controller, TriggerLossDuringWarmUpReturnsToStock) {
  step(0, true);
  EXPECT_EQ(controller.mode, ROTORLAB_MODE_WARMUP);
  const rotorlab_output_t out = step(250, false);
  EXPECT_EQ(out.use_stock, 1);
  EXPECT_EQ(controller.mode, ROTORLAB_MODE_STOCK);
}

TEST_F(firmware_controller, NanInTheStateCutsTheMotorsUntilTheTriggerStops) {
  for (int k = 0; k < 4; ++k) input.stock_motor[k] = 45000;
  fly(0, 20);
  ASSERT_EQ(controller.mode, ROTORLAB_MODE_POLICY);
  const std::size_t calls_before = FakePolicy::observations.size();
  input.state.quaternion[2] = NAN;
  rotorlab_output_t out = step(20, false);
  EXPECT_EQ(controller.mode, ROTORLAB_MODE_FAULT);
  EXPECT_EQ(out.use_stock, 0);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(out.motor[k], 0);
  EXPECT_EQ(FakePolicy::observations.size(), calls_before) << "the policy must not see a NaN";
  EXPECT_EQ(controller.faults, 1u);
  // The estimate recovers but the fault is latched while the operator keeps triggering.
  input.state.quaternion[2] = 0.0f;
  for (std::uint32_t t = 21; t < 300; ++t) {
    out = step(t, t % 50 == 0);
    ASSERT_EQ(controller.mode, ROTORLAB_MODE_FAULT);
    for (int k = 0; k < 4; ++k) ASSERT_EQ(out.motor[k], 0);
  }
  // Releasing the trigger hands back to the stock controller.
  out = step(600, false);
  EXPECT_EQ(out.use_stock, 1);
}

TEST_F(firmware_controller, InfinityInPositionOrGyroFaults) {
  for (int k = 0; k < 4; ++k) input.stock_motor[k] = 45000;
  input.state.gyro_deg_s[1] = INFINITY;
  step(0, true);
  EXPECT_EQ(controller.mode, ROTORLAB_MODE_FAULT);

  ASSERT_EQ(rotorlab_controller_init(&controller, &config, &policy), 0);
  input.state.gyro_deg_s[1] = 0.0f;
  input.state.position[0] = NAN;  // clipping would not hide a NaN
  step(1000, true);
  EXPECT_EQ(controller.mode, ROTORLAB_MODE_FAULT);
}

TEST_F(firmware_controller, NanOrInfinityFromThePolicyCutsTheMotors) {
  for (int k = 0; k < 4; ++k) input.stock_motor[k] = 45000;
  FakePolicy::script = [](int n, float* a) {
    for (int i = 0; i < 4; ++i) a[i] = 0.3f;
    if (n == 3) a[1] = NAN;
  };
  rotorlab_output_t out{};
  for (std::uint32_t t = 0; t < 7; ++t) out = step(t, t == 0);
  EXPECT_EQ(controller.mode, ROTORLAB_MODE_FAULT);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(out.motor[k], 0);

  ASSERT_EQ(rotorlab_controller_init(&controller, &config, &policy), 0);
  FakePolicy::script = [](int, float* a) {
    for (int i = 0; i < 4; ++i) a[i] = -INFINITY;
  };
  out = step(1000, true);
  EXPECT_EQ(controller.mode, ROTORLAB_MODE_FAULT);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(out.motor[k], 0);
}

TEST_F(firmware_controller, CountsDeadlineMisses) {
  for (int k = 0; k < 4; ++k) input.stock_motor[k] = 45000;
  for (std::uint32_t t = 0; t < 10; ++t) step(t, t == 0);
  EXPECT_EQ(controller.deadline_misses, 0u);
  // The loop stalls: the next call comes 5 ms late instead of 1 ms.
  step(15, false);  // call index 10: even, the policy runs 7 ms after the previous one
  EXPECT_EQ(controller.deadline_misses, 1u);
  // A policy step that took longer than its 2 ms period.
  rotorlab_controller_report_compute_time(&controller, 1900);
  EXPECT_EQ(controller.deadline_misses, 1u);
  rotorlab_controller_report_compute_time(&controller, 2100);
  EXPECT_EQ(controller.deadline_misses, 2u);
  EXPECT_EQ(controller.last_compute_us, 2100u);
}

TEST_F(firmware_controller, ReferenceIsSetpointPlusOffset) {
  for (int k = 0; k < 4; ++k) input.stock_motor[k] = 45000;
  controller.params.target_offset[0] = 0.2f;
  input.setpoint_position[0] = 1.0f;
  input.setpoint_velocity[1] = 0.5f;
  input.state.position[0] = 1.1f;
  input.state.velocity[1] = 0.75f;
  step(0, true);
  ASSERT_EQ(FakePolicy::observations.size(), 1u);
  EXPECT_NEAR(FakePolicy::observations[0][0], 1.1f - 1.2f, 1e-6f);
  EXPECT_NEAR(FakePolicy::observations[0][13], 0.25f, 1e-6f);
  EXPECT_NEAR(controller.position_error[0], -0.1f, 1e-6f);
}

TEST_F(firmware_controller, WithoutSetpointHoldsWhereThePolicyTookOver) {
  for (int k = 0; k < 4; ++k) input.stock_motor[k] = 45000;
  input.has_setpoint = 0;
  input.state.position[0] = 0.3f;
  input.state.position[1] = -0.2f;
  input.state.position[2] = 0.8f;
  step(0, true);
  input.state.position[0] = 0.4f;
  step(1, false);  // odd call: no policy
  step(2, false);
  ASSERT_EQ(FakePolicy::observations.size(), 2u);
  EXPECT_NEAR(FakePolicy::observations[0][0], 0.0f, 1e-6f);
  EXPECT_NEAR(FakePolicy::observations[1][0], 0.1f, 1e-6f);
  EXPECT_NEAR(FakePolicy::observations[1][2], 0.0f, 1e-6f);
}

TEST_F(firmware_controller, FigureEightModeTracksTheLissajousWithWiderClip) {
  for (int k = 0; k < 4; ++k) input.stock_motor[k] = 45000;
  controller.params.figure_eight = 1;
  controller.params.figure_eight_period_s = 4.0f;
  controller.params.figure_eight_scale = 1.0f;
  // Sitting at the figure's centre: at t = 0 the reference is at (+1, 0, 0) from it.
  step(0, true);
  ASSERT_EQ(FakePolicy::observations.size(), 1u);
  EXPECT_NEAR(FakePolicy::observations[0][0], -0.6f, 1e-6f);  // -1 m clipped to the 0.6 m figure-eight clip
  EXPECT_NEAR(FakePolicy::observations[0][13], -2.0f * 3.14159265f / 4.0f, 1e-5f);  // -(v_ref y)
  // A quarter period later (1 s): reference (0, 0, 0) + centre, velocity (-2 pi / T, -2 pi / T, 0).
  for (std::uint32_t t = 1; t <= 1000; ++t) step(t, t % 50 == 0);
  const auto& obs = FakePolicy::observations.back();
  EXPECT_NEAR(obs[0], 0.0f, 1e-4f);
  EXPECT_NEAR(obs[1], 0.0f, 1e-4f);
  EXPECT_NEAR(obs[12], 2.0f * 3.14159265f / 4.0f, 1e-4f);
  EXPECT_NEAR(obs[13], 2.0f * 3.14159265f / 4.0f, 1e-4f);
}

TEST(firmware_figure_eight, ShapeVelocityAndPeriod) {
  float p[3], v[3];
  ASSERT_EQ(rotorlab_figure_eight(0.0f, 5.5f, 2.0f, p, v), 0);
  EXPECT_NEAR(p[0], 2.0f, 1e-6f);
  EXPECT_NEAR(p[1], 0.0f, 1e-6f);
  EXPECT_NEAR(v[1], 2.0f * 2.0f * 3.14159265f / 5.5f, 1e-5f);
  // Velocity is the derivative of position.
  for (float t = 0.1f; t < 11.0f; t += 0.37f) {
    float p0[3], p1[3], v0[3], unused[3];
    rotorlab_figure_eight(t - 1e-3f, 5.5f, 1.0f, p0, unused);
    rotorlab_figure_eight(t + 1e-3f, 5.5f, 1.0f, p1, unused);
    rotorlab_figure_eight(t, 5.5f, 1.0f, p, v0);
    for (int i = 0; i < 2; ++i) EXPECT_NEAR((p1[i] - p0[i]) / 2e-3f, v0[i], 5e-3f) << t;
    EXPECT_EQ(p[2], 0.0f);
    EXPECT_LE(std::fabs(p[1]), 0.5f + 1e-6f);  // sin(4 pi t / T) / 2
  }
  // Periodic in T.
  float q[3];
  rotorlab_figure_eight(1.3f, 3.5f, 1.0f, p, v);
  rotorlab_figure_eight(1.3f + 3.5f * 10.0f, 3.5f, 1.0f, q, v);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p[i], q[i], 1e-4f);
}

TEST(firmware_figure_eight, RefusesUnsafeParameters) {
  float p[3], v[3];
  EXPECT_EQ(rotorlab_figure_eight(1.0f, 0.5f, 1.0f, p, v), -1);
  EXPECT_EQ(p[0], 0.0f);
  EXPECT_EQ(v[1], 0.0f);
  EXPECT_EQ(rotorlab_figure_eight(1.0f, NAN, 1.0f, p, v), -1);
  EXPECT_EQ(rotorlab_figure_eight(1.0f, 5.5f, NAN, p, v), -1);
}

TEST_F(firmware_controller, RejectsConfigurationsThatDoNotFit) {
  rotorlab_policy_t bad = policy;
  bad.observation_dim = 145;
  EXPECT_NE(rotorlab_controller_init(&controller, &config, &bad), 0);
  bad = policy;
  bad.action_history = ROTORLAB_HISTORY_CAPACITY + 1;
  bad.observation_dim = 18 + 4 * bad.action_history;
  EXPECT_NE(rotorlab_controller_init(&controller, &config, &bad), 0);
  bad = policy;
  bad.eval = nullptr;
  EXPECT_NE(rotorlab_controller_init(&controller, &config, &bad), 0);
  bad = policy;
  bad.control_hz = 300;  // 500 Hz is not a multiple
  EXPECT_NE(rotorlab_controller_init(&controller, &config, &bad), 0);
  rotorlab_config_t odd = config;
  odd.policy_hz = 300;  // 1000 Hz loop is not a multiple
  EXPECT_NE(rotorlab_controller_init(&controller, &odd, &policy), 0);
}

TEST_F(firmware_controller, RefusesAnObservationLayoutItDoesNotCompute) {
  rotorlab_policy_t other = policy;
  other.observation_layout = 3;  // a layout from a newer trainer
  EXPECT_EQ(rotorlab_controller_init(&controller, &config, &other), ROTORLAB_INIT_WRONG_OBSERVATION);
  other.observation_layout = 0;  // a binding that forgot to say
  EXPECT_EQ(rotorlab_controller_init(&controller, &config, &other), ROTORLAB_INIT_WRONG_OBSERVATION);
  other.observation_layout = ROTORLAB_OBSERVATION_LAYOUT_OFFSET_INTEGRAL;
  other.position_integral_gain = 0.5f;
  other.position_integral_limit = 0.0f;  // no room for the shift
  EXPECT_EQ(rotorlab_controller_init(&controller, &config, &other), ROTORLAB_INIT_WRONG_OBSERVATION);
  other.position_integral_limit = 0.3f;
  other.position_integral_gain = NAN;
  EXPECT_EQ(rotorlab_controller_init(&controller, &config, &other), ROTORLAB_INIT_WRONG_OBSERVATION);
  other.position_integral_gain = 0.5f;
  EXPECT_EQ(rotorlab_controller_init(&controller, &config, &other), 0);
}

TEST_F(firmware_controller, IntegralActionShiftsThePositionAsTrainingDoes) {
  policy.observation_layout = ROTORLAB_OBSERVATION_LAYOUT_OFFSET_INTEGRAL;
  policy.position_integral_gain = 2.0f;
  policy.position_integral_limit = 0.05f;
  ASSERT_EQ(rotorlab_controller_init(&controller, &config, &policy), 0);
  for (int k = 0; k < 4; ++k) input.stock_motor[k] = 45000;  // in the air: the policy takes over at once
  input.state.position[0] = 0.1f;                           // a steady 10 cm error in x, none in z
  input.state.position[1] = -0.04f;
  fly(0, 40);  // 20 policy calls at 500 Hz
  ASSERT_EQ(FakePolicy::observations.size(), 20u);
  // Call k sees p + s with s = k_i * (k + 1) / 500 s * p (integrated, then shown), until the limit.
  for (std::size_t k = 0; k < 20; ++k) {
    const float expect_x = 0.1f + std::min(2.0f * 0.1f * static_cast<float>(k + 1) / 500.0f, 0.05f);
    EXPECT_NEAR(FakePolicy::observations[k][0], expect_x, 1e-5f) << k;
    EXPECT_NEAR(FakePolicy::observations[k][1], -0.04f - 2.0f * 0.04f * static_cast<float>(k + 1) / 500.0f, 1e-5f);
    EXPECT_NEAR(FakePolicy::observations[k][2], 0.0f, 1e-6f);
  }
  // Far enough in, x is held at the limit (anti-windup).
  fly(40, 400);
  EXPECT_NEAR(FakePolicy::observations.back()[0], 0.15f, 1e-5f);
  // A new take-over starts from no shift, as every training episode does.
  step(1000, false);  // no trigger for 600 ms: stock
  ASSERT_EQ(controller.mode, ROTORLAB_MODE_STOCK);
  FakePolicy::observations.clear();
  step(1001, true);
  ASSERT_EQ(FakePolicy::observations.size(), 1u);
  EXPECT_NEAR(FakePolicy::observations[0][0], 0.1f + 2.0f * 0.1f / 500.0f, 1e-6f);
}

TEST_F(firmware_controller, HandlesMicrosecondClockWrapAround) {
  base_us = 0xFFFFFFFFu - 100000u;  // wraps 100 ms in
  for (int k = 0; k < 4; ++k) input.stock_motor[k] = 45000;
  int ran = 0;
  for (std::uint32_t t = 0; t < 400; ++t) ran += step(t, t % 50 == 0).policy_ran;
  EXPECT_EQ(ran, 200);
  EXPECT_EQ(controller.deadline_misses, 0u);
}

TEST_F(firmware_controller, ExpiredTriggerDoesNotComeBackWhenTheClockWraps) {
  for (int k = 0; k < 4; ++k) input.stock_motor[k] = 45000;
  step(0, true);
  step(500, false);
  EXPECT_EQ(controller.mode, ROTORLAB_MODE_STOCK);
  // 2^32 us later the unsigned difference to the old trigger is small again.
  input.now_us = base_us + 0u;  // exactly 2^32 us after the trigger, modulo 2^32
  rotorlab_output_t out;
  rotorlab_controller_step(&controller, &input, &out);
  EXPECT_EQ(out.use_stock, 1);
}

TEST(firmware_compiled_policy, GeneratedHeaderPassesItsSelfTestAndFitsTheController) {
  const rotorlab_policy_t* compiled = rotorlab_compiled_policy();
  ASSERT_NE(compiled, nullptr);
  EXPECT_EQ(compiled->observation_dim, 146);
  EXPECT_EQ(compiled->action_history, 32);
  EXPECT_EQ(compiled->control_hz, 100);
  EXPECT_EQ(rotorlab_compiled_policy_self_test(), 1);
  rotorlab_config_t config;
  rotorlab_config_default(&config);
  rotorlab_controller_t controller;
  EXPECT_EQ(rotorlab_controller_init(&controller, &config, compiled), 0);
  float action[4];
  compiled->eval(rotorlab_compiled_policy_test_observation(), action);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(action[i], rotorlab_compiled_policy_test_action()[i], 1e-5f);
}

}  // namespace
