// Action -> PWM and the rotor -> motor order. The order is checked against the geometry: for
// each model rotor, the Crazyflie motor it drives must sit on the same side and spin the same
// way as the stock force/torque mixer says that motor does.
extern "C" {
#include "rotorlab_motor_map.h"
}

#include <gtest/gtest.h>

#include <cmath>

namespace {

const rotorlab_airframe_t* const kCrazyflie = &rotorlab_airframe_crazyflie;

TEST(firmware_motor_map, ActionToPwmEndpointsAndRounding) {
  EXPECT_EQ(rotorlab_action_to_pwm(kCrazyflie, -1.0f), 0);
  EXPECT_EQ(rotorlab_action_to_pwm(kCrazyflie, 1.0f), 65535);
  EXPECT_EQ(rotorlab_action_to_pwm(kCrazyflie, 0.0f), 32768);  // 32767.5 rounds up
  // Hover in the model: action 0.334 -> (1.334 / 2) * 65535 = 43711.8
  EXPECT_EQ(rotorlab_action_to_pwm(kCrazyflie, 0.334f), 43712);
  for (int i = -1000; i <= 1000; ++i) {
    const float a = static_cast<float>(i) / 1000.0f;
    const double exact = (a + 1.0) / 2.0 * 65535.0;
    EXPECT_LE(std::fabs(rotorlab_action_to_pwm(kCrazyflie, a) - exact), 0.5 + 1e-3) << a;
  }
}

TEST(firmware_motor_map, ClampsAndTurnsNanIntoMotorOff) {
  EXPECT_EQ(rotorlab_action_to_pwm(kCrazyflie, -3.0f), 0);
  EXPECT_EQ(rotorlab_action_to_pwm(kCrazyflie, 7.0f), 65535);
  EXPECT_EQ(rotorlab_action_to_pwm(kCrazyflie, INFINITY), 65535);
  EXPECT_EQ(rotorlab_action_to_pwm(kCrazyflie, -INFINITY), 0);
  EXPECT_EQ(rotorlab_action_to_pwm(kCrazyflie, NAN), 0);
}

TEST(firmware_motor_map, PwmToActionInvertsTheMapping) {
  for (int pwm = 0; pwm <= 65535; pwm += 97) {
    EXPECT_NEAR(rotorlab_action_to_pwm(kCrazyflie, rotorlab_pwm_to_action(kCrazyflie, static_cast<std::uint16_t>(pwm))), pwm, 1);
  }
  EXPECT_EQ(rotorlab_pwm_to_action(kCrazyflie, 0), -1.0f);
  EXPECT_EQ(rotorlab_pwm_to_action(kCrazyflie, 65535), 1.0f);
}

TEST(firmware_motor_map, RotorOrderMatchesTheCrazyflieMotorsGeometrically) {
  // Model (reference §1): positions (x, y) and yaw torque direction.
  const float x[4] = {0.028f, -0.028f, -0.028f, 0.028f};
  const float y[4] = {-0.028f, -0.028f, 0.028f, 0.028f};
  const int yaw[4] = {-1, +1, -1, +1};
  // Crazyflie stock force/torque mixer, per motor M1..M4: the sign with which roll torque
  // (about +x), pitch torque (about +y) and yaw torque enter that motor's thrust.
  const int mixer_roll[4] = {-1, -1, +1, +1};
  const int mixer_pitch[4] = {-1, +1, +1, -1};
  const int mixer_yaw[4] = {-1, +1, -1, +1};
  for (int rotor = 0; rotor < 4; ++rotor) {
    const int motor = kCrazyflie->motor_for_rotor[rotor];
    ASSERT_GE(motor, 0);
    ASSERT_LT(motor, 4);
    // Thrust f at (x, y) gives torque (y f, -x f) about (x, y): its signs are the mixer's.
    EXPECT_EQ(y[rotor] > 0 ? 1 : -1, mixer_roll[motor]) << "rotor " << rotor;
    EXPECT_EQ(-x[rotor] > 0 ? 1 : -1, mixer_pitch[motor]) << "rotor " << rotor;
    EXPECT_EQ(yaw[rotor], mixer_yaw[motor]) << "rotor " << rotor;
  }
}

TEST(firmware_motor_map, ActionsLandOnTheirMotors) {
  const float action[4] = {-1.0f, -0.5f, 0.5f, 1.0f};
  std::uint16_t motor[4];
  rotorlab_actions_to_motors(kCrazyflie, action, motor);
  EXPECT_EQ(motor[0], 0);      // M1 = r0 front-right
  EXPECT_EQ(motor[1], 16384);  // M2 = r1 back-right
  EXPECT_EQ(motor[2], 49151);  // M3 = r2 back-left
  EXPECT_EQ(motor[3], 65535);  // M4 = r3 front-left
}

}  // namespace
