// The mixer inverts the Crazyflie's allocation: the wrench of the rotor speeds it picks is
// the wrench asked for; hover needs the hover speed on every rotor; out-of-reach wrenches
// keep the torque's direction and stay within the rotor range.
#include <gtest/gtest.h>

#include "core/control/mixer.hpp"

using namespace rotorlab;

TEST(Mixer, HoverThrustGivesTheHoverSpeed) {
  const QuadrotorModel m = crazyflie_model();
  const Mixer mixer(m);
  const Eigen::Vector4d rpm = mixer.rpm(m.mass * m.gravity.norm(), Eigen::Vector3d::Zero());
  for (int r = 0; r < 4; ++r) EXPECT_NEAR(rpm[r], hover_rpm(m), 1e-6);
  float action[4];
  mixer.actions(rpm, action);
  for (float a : action) EXPECT_NEAR(a, 0.334f, 1e-3f);  // reference §1: hover ~ action 0.334
}

TEST(Mixer, ReachableWrenchesAreReproduced) {
  const QuadrotorModel m = crazyflie_model();
  const Mixer mixer(m);
  const double weight = m.mass * m.gravity.norm();
  for (const Eigen::Vector4d& want : {Eigen::Vector4d(weight, 1e-4, 0, 0), Eigen::Vector4d(weight * 1.5, -5e-5, 8e-5, 2e-5),
                                      Eigen::Vector4d(weight * 0.7, 0, 0, -1e-5)}) {
    const Eigen::Vector4d got = mixer.wrench(mixer.rpm(want[0], want.tail<3>()));
    EXPECT_NEAR(got[0], want[0], 1e-9);
    EXPECT_LT((got.tail<3>() - want.tail<3>()).norm(), 1e-12) << want.transpose();
  }
}

TEST(Mixer, OutOfReachKeepsTorqueDirectionWithinRange) {
  const QuadrotorModel m = crazyflie_model();
  const Mixer mixer(m);
  const double weight = m.mass * m.gravity.norm();
  // A roll torque beyond what the rotors can give at any collective thrust.
  const Eigen::Vector3d torque(5e-3, 2e-3, 0);
  const Eigen::Vector4d rpm = mixer.rpm(weight, torque);
  for (int r = 0; r < 4; ++r) {
    EXPECT_GE(rpm[r], m.rpm_min);
    EXPECT_LE(rpm[r], m.rpm_max);
  }
  const Eigen::Vector3d got = mixer.wrench(rpm).tail<3>();
  EXPECT_NEAR(got.normalized().dot(torque.normalized()), 1.0, 1e-6);
  EXPECT_LT(got.norm(), torque.norm());
  // Yaw yields to thrust: near full thrust a big yaw torque is cut, the thrust kept.
  const Eigen::Vector4d yawing = mixer.rpm(2 * weight, Eigen::Vector3d(0, 0, 1e-3));
  const Eigen::Vector4d w = mixer.wrench(yawing);
  EXPECT_NEAR(w[0], 2 * weight, 1e-9);
  EXPECT_GT(w[3], 0);
  EXPECT_LT(w[3], 1e-3);
  // A thrust beyond the rotors' maximum: all rotors at full speed.
  const Eigen::Vector4d full = mixer.rpm(10 * weight, Eigen::Vector3d::Zero());
  for (int r = 0; r < 4; ++r) EXPECT_DOUBLE_EQ(full[r], m.rpm_max);
}
