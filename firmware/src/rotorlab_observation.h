/*
 * Observation builder: turns what the Crazyflie's state estimator and gyro report into the
 * first 18 entries of the actor observation the policy was trained on (the action history
 * follows, see rotorlab_history.h).
 *
 * Frames and units, the same on both sides (reference §1, §6):
 *   world frame z up; body frame x forward, y left, z up;
 *   the estimator's quaternion (w, x, y, z), Hamilton, body to world;
 *   position (m) and velocity (m/s) in the world frame; gyro in deg/s, body frame.
 * Observation entries:
 *   [0..2]   p = position - target, clipped per axis
 *   [3..11]  R(q) row-major
 *   [12..14] v = velocity - target velocity, clipped per axis
 *   [15..17] w = gyro in rad/s
 * Portable C99: no firmware includes, so the host tests run exactly this code.
 */
#ifndef ROTORLAB_OBSERVATION_H
#define ROTORLAB_OBSERVATION_H

#ifdef __cplusplus
extern "C" {
#endif

#define ROTORLAB_OBSERVATION_STATE_DIM 18

/* What the first three entries hold (the header's ROTORLAB_POLICY_OBSERVATION_LAYOUT):
 *   1  p, the clipped position error;
 *   2  p + s, s = k_i * integral of the unclipped error, each axis bounded by a limit:
 *      integral action, which the policy trained with (rotorlab_integral_advance,
 *      position_integral.hpp in core/).
 * Everything after them is the same in both. */
#define ROTORLAB_OBSERVATION_LAYOUT_OFFSET 1
#define ROTORLAB_OBSERVATION_LAYOUT_OFFSET_INTEGRAL 2

typedef struct {
  float position[3];   /* m, world frame */
  float velocity[3];   /* m/s, world frame */
  float quaternion[4]; /* w, x, y, z, body to world */
  float gyro_deg_s[3]; /* deg/s, body frame, as sensorData_t.gyro */
} rotorlab_state_t;

typedef struct {
  float position[3]; /* m, world frame */
  float velocity[3]; /* m/s, world frame */
} rotorlab_reference_t;

/* x limited to [-limit, limit]; NaN stays NaN so the controller's finiteness check sees it. */
float rotorlab_clip(float x, float limit);

/* Body-to-world rotation matrix, row-major, from (w, x, y, z). The quaternion is normalised
 * first (the estimator's is unit up to rounding); a zero quaternion gives NaN on purpose. */
void rotorlab_rotation_matrix(const float quaternion_wxyz[4], float rotation[9]);

/* One control step of integral action: shift[i] += gain_dt * error[i], clamped to +-limit,
 * the same arithmetic as training. */
void rotorlab_integral_advance(const float error[3], float gain_dt, float limit, float shift[3]);

/* Writes ROTORLAB_OBSERVATION_STATE_DIM floats to out. position_error (3 floats, may be NULL)
 * receives the unclipped position error for logging. */
void rotorlab_observation_state(const rotorlab_state_t *state, const rotorlab_reference_t *reference,
                                float position_clip_m, float velocity_clip_m_s, float *out,
                                float *position_error);

#ifdef __cplusplus
}
#endif

#endif /* ROTORLAB_OBSERVATION_H */
