// The firmware's observation builder must hand the policy exactly the frames and units of
// training: position/velocity error in the world frame, clipped; R(q) row-major body to
// world; gyro deg/s -> rad/s in the body frame.
extern "C" {
#include "rotorlab_observation.h"
}

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

rotorlab_state_t level_state() {
  rotorlab_state_t s{};
  s.quaternion[0] = 1.0f;
  return s;
}

TEST(firmware_observation, PositionAndVelocityErrorsAreStateMinusTargetInWorldFrame) {
  rotorlab_state_t s = level_state();
  s.position[0] = 1.2f;
  s.position[1] = -0.3f;
  s.position[2] = 0.9f;
  s.velocity[0] = 0.5f;
  s.velocity[1] = -0.25f;
  s.velocity[2] = 0.1f;
  rotorlab_reference_t r{};
  r.position[0] = 1.0f;
  r.position[1] = 0.0f;
  r.position[2] = 1.0f;
  r.velocity[0] = 0.25f;
  float obs[ROTORLAB_OBSERVATION_STATE_DIM];
  float error[3];
  rotorlab_observation_state(&s, &r, 0.5f, 2.0f, obs, error);
  EXPECT_FLOAT_EQ(obs[0], 0.2f);
  EXPECT_FLOAT_EQ(obs[1], -0.3f);
  EXPECT_NEAR(obs[2], -0.1f, 1e-6f);
  EXPECT_FLOAT_EQ(obs[12], 0.25f);
  EXPECT_FLOAT_EQ(obs[13], -0.25f);
  EXPECT_FLOAT_EQ(obs[14], 0.1f);
  EXPECT_FLOAT_EQ(error[0], 0.2f);
}

TEST(firmware_observation, ClipsPositionAndVelocityPerAxis) {
  rotorlab_state_t s = level_state();
  s.position[0] = 3.0f;
  s.position[1] = -0.7f;
  s.position[2] = 0.45f;
  s.velocity[0] = -5.0f;
  s.velocity[1] = 2.5f;
  s.velocity[2] = 1.9f;
  rotorlab_reference_t r{};
  float obs[ROTORLAB_OBSERVATION_STATE_DIM];
  float error[3];
  rotorlab_observation_state(&s, &r, 0.5f, 2.0f, obs, error);
  EXPECT_EQ(obs[0], 0.5f);
  EXPECT_EQ(obs[1], -0.5f);
  EXPECT_EQ(obs[2], 0.45f);
  EXPECT_EQ(obs[12], -2.0f);
  EXPECT_EQ(obs[13], 2.0f);
  EXPECT_EQ(obs[14], 1.9f);
  EXPECT_EQ(error[0], 3.0f);  // the log keeps the real error
  rotorlab_observation_state(&s, &r, 0.6f, 2.0f, obs, nullptr);
  EXPECT_EQ(obs[0], 0.6f);  // figure-eight clip
}

TEST(firmware_observation, ClipLetsNanThroughForTheSafetyCheck) {
  EXPECT_TRUE(std::isnan(rotorlab_clip(NAN, 0.5f)));
  EXPECT_EQ(rotorlab_clip(INFINITY, 0.5f), 0.5f);  // clipped inputs are finite; R and gyro are checked
}

TEST(firmware_observation, RotationMatrixIsRowMajorBodyToWorld) {
  // 90 degrees yaw: body x (forward) points along world y.
  const float q[4] = {std::sqrt(0.5f), 0.0f, 0.0f, std::sqrt(0.5f)};
  float R[9];
  rotorlab_rotation_matrix(q, R);
  const float expected[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1};
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(R[i], expected[i], 1e-6f) << i;
  // Body forward in world coordinates is the first column: (R00, R10, R20) = (0, 1, 0).
  EXPECT_NEAR(R[3], 1.0f, 1e-6f);
}

TEST(firmware_observation, RotationMatrixMatchesEigenForRandomQuaternions) {
  std::mt19937 rng(4);
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Quaternionf q(n(rng), n(rng), n(rng), n(rng));  // (w, x, y, z), not normalised
    const float wxyz[4] = {q.w(), q.x(), q.y(), q.z()};
    float R[9];
    rotorlab_rotation_matrix(wxyz, R);
    const Eigen::Matrix3f expected = q.normalized().toRotationMatrix();
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) EXPECT_NEAR(R[row * 3 + col], expected(row, col), 2e-6f);
    }
  }
}

TEST(firmware_observation, GyroIsConvertedToRadiansWithoutAxisChanges) {
  rotorlab_state_t s = level_state();
  s.gyro_deg_s[0] = 180.0f;
  s.gyro_deg_s[1] = -90.0f;
  s.gyro_deg_s[2] = 57.2957795f;
  rotorlab_reference_t r{};
  float obs[ROTORLAB_OBSERVATION_STATE_DIM];
  rotorlab_observation_state(&s, &r, 0.5f, 2.0f, obs, nullptr);
  EXPECT_NEAR(obs[15], 3.14159265f, 1e-6f);
  EXPECT_NEAR(obs[16], -1.57079633f, 1e-6f);
  EXPECT_NEAR(obs[17], 1.0f, 1e-6f);
}

TEST(firmware_observation, VelocityStaysInWorldFrameWhateverTheAttitude) {
  rotorlab_state_t s{};
  // Rolled 90 degrees: a body-frame conversion would move velocity between axes.
  s.quaternion[0] = std::sqrt(0.5f);
  s.quaternion[1] = std::sqrt(0.5f);
  s.velocity[1] = 0.7f;
  rotorlab_reference_t r{};
  float obs[ROTORLAB_OBSERVATION_STATE_DIM];
  rotorlab_observation_state(&s, &r, 0.5f, 2.0f, obs, nullptr);
  EXPECT_EQ(obs[12], 0.0f);
  EXPECT_EQ(obs[13], 0.7f);
  EXPECT_EQ(obs[14], 0.0f);
}

TEST(firmware_observation, ZeroQuaternionGivesNan) {
  rotorlab_state_t s{};
  rotorlab_reference_t r{};
  float obs[ROTORLAB_OBSERVATION_STATE_DIM];
  rotorlab_observation_state(&s, &r, 0.5f, 2.0f, obs, nullptr);
  EXPECT_TRUE(std::isnan(obs[3]));
}

}  // namespace
