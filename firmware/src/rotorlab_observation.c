#include "rotorlab_observation.h"

#include <math.h>
#include <stddef.h>

/* deg/s -> rad/s; the gyro reports deg/s, training used rad/s */
#define ROTORLAB_DEG_TO_RAD 0.017453292519943295f

float rotorlab_clip(float x, float limit)
{
  if (x > limit) {
    return limit;
  }
  if (x < -limit) {
    return -limit;
  }
  return x;
}

void rotorlab_integral_advance(const float error[3], float gain_dt, float limit, float shift[3])
{
  int i;
  for (i = 0; i < 3; ++i) {
    shift[i] = rotorlab_clip(shift[i] + gain_dt * error[i], limit);
  }
}

void rotorlab_rotation_matrix(const float quaternion_wxyz[4], float rotation[9])
{
  const float norm = sqrtf(quaternion_wxyz[0] * quaternion_wxyz[0] + quaternion_wxyz[1] * quaternion_wxyz[1] +
                           quaternion_wxyz[2] * quaternion_wxyz[2] + quaternion_wxyz[3] * quaternion_wxyz[3]);
  const float w = quaternion_wxyz[0] / norm;
  const float x = quaternion_wxyz[1] / norm;
  const float y = quaternion_wxyz[2] / norm;
  const float z = quaternion_wxyz[3] / norm;

  rotation[0] = 1.0f - 2.0f * (y * y + z * z);
  rotation[1] = 2.0f * (x * y - w * z);
  rotation[2] = 2.0f * (x * z + w * y);
  rotation[3] = 2.0f * (x * y + w * z);
  rotation[4] = 1.0f - 2.0f * (x * x + z * z);
  rotation[5] = 2.0f * (y * z - w * x);
  rotation[6] = 2.0f * (x * z - w * y);
  rotation[7] = 2.0f * (y * z + w * x);
  rotation[8] = 1.0f - 2.0f * (x * x + y * y);
}

void rotorlab_observation_state(const rotorlab_state_t *state, const rotorlab_reference_t *reference,
                                float position_clip_m, float velocity_clip_m_s, float *out,
                                float *position_error)
{
  int i;
  for (i = 0; i < 3; ++i) {
    /* The policy was trained to bring p to the origin, so it sees the drone relative to the
     * target. Clipping keeps far-away targets inside what training covered: the policy then
     * flies towards the target at the speed it learned near the boundary. */
    const float error = state->position[i] - reference->position[i];
    if (position_error != NULL) {
      position_error[i] = error;
    }
    out[i] = rotorlab_clip(error, position_clip_m);
  }
  rotorlab_rotation_matrix(state->quaternion, out + 3);
  for (i = 0; i < 3; ++i) {
    out[12 + i] = rotorlab_clip(state->velocity[i] - reference->velocity[i], velocity_clip_m_s);
  }
  for (i = 0; i < 3; ++i) {
    /* The Crazyflie's gyro axes are already the body frame used in training (x forward,
     * y left, z up): no sign flips, only the unit. */
    out[15 + i] = state->gyro_deg_s[i] * ROTORLAB_DEG_TO_RAD;
  }
}
