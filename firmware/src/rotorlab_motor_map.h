/*
 * Policy action -> Crazyflie motor command, for the airframe the firmware is built for
 * (rotorlab_airframe.h).
 *
 * The model's rotors (reference §1), body frame x forward, y left, z up:
 *   r0 (+, -) front-right, yaw torque -z
 *   r1 (-, -) back-right,  yaw torque +z
 *   r2 (-, +) back-left,   yaw torque -z
 *   r3 (+, +) front-left,  yaw torque +z
 * (0.028 m per axis on the Crazyflie 2.x, 0.0354 m on the Brushless.) The Crazyflie motors,
 * read off the stock force/torque mixer (power_distribution_quadrotor.c, the same on both
 * platforms): motor i gets thrust - roll - pitch - yaw for M1, - roll + pitch + yaw for M2,
 * + roll + pitch - yaw for M3, + roll - pitch + yaw for M4, where a positive roll torque
 * (about +x) needs more thrust on the left (+y) side and a positive pitch torque (about +y)
 * more thrust at the back (-x). Hence
 *   M1: right (-roll), front (-pitch), yaw -z  = r0
 *   M2: right, back (+pitch), yaw +z           = r1
 *   M3: left (+roll), back, yaw -z             = r2
 *   M4: left, front, yaw +z                    = r3
 * The orders agree position by position and in the spin direction, so action[i] drives
 * motor M(i+1): the airframes' tables are the identity, kept as tables so it is written down.
 *
 * Command: the action's rotor speed setpoint rpm = rpm_min + (a + 1) / 2 * (rpm_max - rpm_min)
 * (the training's), as PWM ratio rpm / rpm_max * 65535: rotor speed assumed proportional to
 * the PWM ratio, full ratio giving rpm_max. On the Crazyflie 2.x (rpm_min 0) this is the
 * paper's (a + 1) / 2 * 65535; on the Brushless a = -1 commands 7327 RPM (the firmware's
 * minimum thrust, 0.0214 N), PWM 22166.
 */
#ifndef ROTORLAB_MOTOR_MAP_H
#define ROTORLAB_MOTOR_MAP_H

#include <stdint.h>

#include "rotorlab_airframe.h"
#include "rotorlab_history.h" /* ROTORLAB_ACTION_DIM */

#ifdef __cplusplus
extern "C" {
#endif

#define ROTORLAB_PWM_MAX 65535

/* a clamped to [-1, 1], then the airframe's PWM ratio (above), rounded to nearest. NaN gives 0 (off). */
uint16_t rotorlab_action_to_pwm(const rotorlab_airframe_t *airframe, float action);

/* Inverse for the hand-over from the stock controller, clamped to [-1, 1] (a stock command
 * below the airframe's minimum speed is the action -1). */
float rotorlab_pwm_to_action(const rotorlab_airframe_t *airframe, uint16_t pwm);

/* motor[k] for k = M1..M4 from the policy's action[r] for rotors r0..r3. */
void rotorlab_actions_to_motors(const rotorlab_airframe_t *airframe, const float action[ROTORLAB_ACTION_DIM],
                                uint16_t motor[ROTORLAB_ACTION_DIM]);

#ifdef __cplusplus
}
#endif

#endif /* ROTORLAB_MOTOR_MAP_H */
