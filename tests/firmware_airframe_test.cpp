// The firmware's airframes (firmware/src/rotorlab_airframe.h): the tables agree with the
// trainer's presets, the controller refuses a header for another airframe, and the Brushless
// motors get what its policy's actions mean.
extern "C" {
#include "rotorlab_controller.h"
#include "rotorlab_motor_map.h"
}

#include <gtest/gtest.h>

#include <cmath>

#include "core/sim/model_presets.hpp"

namespace {

const rotorlab_airframe_t* const kBrushless = &rotorlab_airframe_crazyflie_brushless;

void eval_zero(const float*, float* action) {
  for (int i = 0; i < 4; ++i) action[i] = 0.0f;
}

rotorlab_policy_t policy_for(const char* airframe, float rpm_min, float rpm_max) {
  return rotorlab_policy_t{&eval_zero, 18 + 4 * 32, 32, 100, airframe, rpm_min, rpm_max,
                           ROTORLAB_OBSERVATION_LAYOUT_OFFSET, 0.0f, 0.0f};
}

TEST(firmware_airframe, TablesAreThePresets) {
  for (const rotorlab_airframe_t* a : {&rotorlab_airframe_crazyflie, &rotorlab_airframe_crazyflie_brushless}) {
    const rotorlab::QuadrotorModel m = rotorlab::model_preset(a->name);
    EXPECT_EQ(a->rpm_min, static_cast<float>(m.rpm_min)) << a->name;
    EXPECT_EQ(a->rpm_max, static_cast<float>(m.rpm_max)) << a->name;
  }
  // Built without ROTORLAB_AIRFRAME_CRAZYFLIE_BRUSHLESS: the brushed Crazyflie.
  EXPECT_STREQ(rotorlab_built_airframe()->name, "crazyflie");
}

TEST(firmware_airframe, ControllerRefusesAHeaderForAnotherAirframe) {
  rotorlab_config_t config;
  rotorlab_config_default(&config);
  rotorlab_controller_t controller;
  const rotorlab_policy_t brushed = policy_for("crazyflie", 0.0f, 21702.0f);
  const rotorlab_policy_t brushless = policy_for("crazyflie_brushless", 7327.0f, 21662.0f);
  EXPECT_EQ(rotorlab_controller_init(&controller, &config, &brushed), 0);
  EXPECT_EQ(rotorlab_controller_init(&controller, &config, &brushless), ROTORLAB_INIT_WRONG_AIRFRAME);
  // The same name with another RPM range is another airframe too (the actions would mean
  // other speeds), as is a header without a name.
  const rotorlab_policy_t stretched = policy_for("crazyflie", 0.0f, 25000.0f);
  EXPECT_EQ(rotorlab_controller_init(&controller, &config, &stretched), ROTORLAB_INIT_WRONG_AIRFRAME);
  const rotorlab_policy_t unnamed = policy_for(nullptr, 0.0f, 21702.0f);
  EXPECT_EQ(rotorlab_controller_init(&controller, &config, &unnamed), ROTORLAB_INIT_WRONG_AIRFRAME);
  // A Brushless build takes the Brushless header and refuses the brushed one.
  config.airframe = kBrushless;
  EXPECT_EQ(rotorlab_controller_init(&controller, &config, &brushless), 0);
  EXPECT_EQ(rotorlab_controller_init(&controller, &config, &brushed), ROTORLAB_INIT_WRONG_AIRFRAME);
}

TEST(firmware_airframe, BrushlessPwmIsTheActionsRotorSpeedOverFullSpeed) {
  const rotorlab::QuadrotorModel m = rotorlab::model_preset("crazyflie_brushless");
  // First principles: PWM ratio = commanded rpm / rpm_max, rpm = rpm_min + (a + 1) / 2 range.
  for (int i = -100; i <= 100; ++i) {
    const float a = static_cast<float>(i) / 100.0f;
    const double rpm = m.rpm_setpoint(a);
    EXPECT_LE(std::fabs(rotorlab_action_to_pwm(kBrushless, a) - rpm / m.rpm_max * 65535), 0.5 + 2e-2) << a;
  }
  EXPECT_EQ(rotorlab_action_to_pwm(kBrushless, 1.0f), 65535);
  EXPECT_EQ(rotorlab_action_to_pwm(kBrushless, -1.0f), 22167);  // 7327 / 21662 of full: never stops in flight
  EXPECT_EQ(rotorlab_action_to_pwm(kBrushless, -5.0f), 22167);
  EXPECT_EQ(rotorlab_action_to_pwm(kBrushless, NAN), 0);         // undefined: motors off
  // Hover: the action of hover_rpm commands hover_rpm / rpm_max of full.
  const float hover = static_cast<float>(rotorlab::hover_action(m));
  EXPECT_NEAR(rotorlab_action_to_pwm(kBrushless, hover), rotorlab::hover_rpm(m) / m.rpm_max * 65535, 1.0);
  // The hand-over inverts it, and reads a stock command below the range as the action -1.
  for (int pwm = 22167; pwm <= 65535; pwm += 101)
    EXPECT_NEAR(rotorlab_action_to_pwm(kBrushless, rotorlab_pwm_to_action(kBrushless, static_cast<uint16_t>(pwm))), pwm, 1);
  EXPECT_EQ(rotorlab_pwm_to_action(kBrushless, 1000), -1.0f);
}

TEST(firmware_airframe, BrushlessRotorsLandOnTheMotorsTheStockMixerSays) {
  // The preset's geometry against crazyflie-firmware's quadrotor mixer (shared by both
  // platforms), as firmware_motor_map checks the brushed model: per motor M1..M4, the sign
  // of roll torque, pitch torque and yaw torque in that motor's thrust.
  const rotorlab::QuadrotorModel m = rotorlab::model_preset("crazyflie_brushless");
  const int mixer_roll[4] = {-1, -1, +1, +1}, mixer_pitch[4] = {-1, +1, +1, -1}, mixer_yaw[4] = {-1, +1, -1, +1};
  for (int rotor = 0; rotor < 4; ++rotor) {
    const int motor = kBrushless->motor_for_rotor[rotor];
    const auto& r = m.rotors[static_cast<std::size_t>(rotor)];
    EXPECT_EQ(r.position.y() > 0 ? 1 : -1, mixer_roll[motor]) << rotor;
    EXPECT_EQ(-r.position.x() > 0 ? 1 : -1, mixer_pitch[motor]) << rotor;
    EXPECT_EQ(r.torque_direction.z() > 0 ? 1 : -1, mixer_yaw[motor]) << rotor;
  }
  const float action[4] = {-1.0f, -0.5f, 0.5f, 1.0f};
  uint16_t motor[4];
  rotorlab_actions_to_motors(kBrushless, action, motor);
  EXPECT_EQ(motor[0], 22167);  // M1 = r0 front-right
  EXPECT_EQ(motor[1], rotorlab_action_to_pwm(kBrushless, -0.5f));
  EXPECT_GT(motor[2], motor[1]);
  EXPECT_EQ(motor[3], 65535);  // M4 = r3 front-left
}

}  // namespace
