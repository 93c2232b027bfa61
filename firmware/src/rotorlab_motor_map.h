/*
 * Policy action -> Crazyflie motor command.
 *
 * The model's rotors (reference §1), body frame x forward, y left, z up:
 *   r0 (+0.028, -0.028) front-right, yaw torque -z
 *   r1 (-0.028, -0.028) back-right,  yaw torque +z
 *   r2 (-0.028, +0.028) back-left,   yaw torque -z
 *   r3 (+0.028, +0.028) front-left,  yaw torque +z
 * The Crazyflie 2.x motors, read off the stock force/torque mixer
 * (power_distribution_quadrotor.c): motor i gets thrust - roll - pitch - yaw for M1,
 * - roll + pitch + yaw for M2, + roll + pitch - yaw for M3, + roll - pitch + yaw for M4, where
 * a positive roll torque (about +x) needs more thrust on the left (+y) side and a positive
 * pitch torque (about +y) more thrust at the back (-x). Hence
 *   M1: right (-roll), front (-pitch), yaw -z  = r0
 *   M2: right, back (+pitch), yaw +z           = r1
 *   M3: left (+roll), back, yaw -z             = r2
 *   M4: left, front, yaw +z                    = r3
 * The orders agree position by position and in the spin direction, so action[i] drives
 * motor M(i+1): the mapping is the identity, kept as a table so it is written down once.
 *
 * Command: PWM ratio = (a + 1) / 2 * 65535 (0 = off, 65535 = full), the training's RPM
 * setpoint (a + 1) / 2 * 21702 under the assumption RPM is linear in PWM.
 */
#ifndef ROTORLAB_MOTOR_MAP_H
#define ROTORLAB_MOTOR_MAP_H

#include <stdint.h>

#include "rotorlab_history.h" /* ROTORLAB_ACTION_DIM */

#ifdef __cplusplus
extern "C" {
#endif

#define ROTORLAB_PWM_MAX 65535

/* rotorlab_motor_for_rotor[i]: index (0 = M1 ... 3 = M4) of the motor that rotor r_i is. */
extern const int rotorlab_motor_for_rotor[ROTORLAB_ACTION_DIM];

/* a clamped to [-1, 1], then (a + 1) / 2 * 65535, rounded to nearest. NaN gives 0 (off). */
uint16_t rotorlab_action_to_pwm(float action);

/* Inverse for the hand-over from the stock controller: pwm / 65535 * 2 - 1. */
float rotorlab_pwm_to_action(uint16_t pwm);

/* motor[k] for k = M1..M4 from the policy's action[r] for rotors r0..r3. */
void rotorlab_actions_to_motors(const float action[ROTORLAB_ACTION_DIM], uint16_t motor[ROTORLAB_ACTION_DIM]);

#ifdef __cplusplus
}
#endif

#endif /* ROTORLAB_MOTOR_MAP_H */
