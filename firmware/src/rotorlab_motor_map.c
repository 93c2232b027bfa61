#include "rotorlab_motor_map.h"

uint16_t rotorlab_action_to_pwm(const rotorlab_airframe_t *airframe, float action)
{
  const float bottom = airframe->rpm_min / airframe->rpm_max; /* PWM ratio of a = -1 */
  /* Written so that NaN fails the first test: an undefined action must never spin a motor. */
  if (!(action > -1.0f)) {
    return action <= -1.0f ? (uint16_t)(bottom * (float)ROTORLAB_PWM_MAX + 0.5f) : 0;
  }
  if (action >= 1.0f) {
    return ROTORLAB_PWM_MAX;
  }
  return (uint16_t)((bottom + (1.0f - bottom) * ((action + 1.0f) * 0.5f)) * (float)ROTORLAB_PWM_MAX + 0.5f);
}

float rotorlab_pwm_to_action(const rotorlab_airframe_t *airframe, uint16_t pwm)
{
  const float bottom = airframe->rpm_min / airframe->rpm_max;
  const float action = ((float)pwm / (float)ROTORLAB_PWM_MAX - bottom) / (1.0f - bottom) * 2.0f - 1.0f;
  return action < -1.0f ? -1.0f : action > 1.0f ? 1.0f : action;
}

void rotorlab_actions_to_motors(const rotorlab_airframe_t *airframe, const float action[ROTORLAB_ACTION_DIM],
                                uint16_t motor[ROTORLAB_ACTION_DIM])
{
  int rotor;
  for (rotor = 0; rotor < ROTORLAB_ACTION_DIM; ++rotor) {
    motor[airframe->motor_for_rotor[rotor]] = rotorlab_action_to_pwm(airframe, action[rotor]);
  }
}
