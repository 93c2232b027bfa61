#include "rotorlab_motor_map.h"

const int rotorlab_motor_for_rotor[ROTORLAB_ACTION_DIM] = {0, 1, 2, 3};

uint16_t rotorlab_action_to_pwm(float action)
{
  /* Written so that NaN fails the first test: an undefined action must never spin a motor. */
  if (!(action > -1.0f)) {
    return 0;
  }
  if (action >= 1.0f) {
    return ROTORLAB_PWM_MAX;
  }
  return (uint16_t)((action + 1.0f) * 0.5f * (float)ROTORLAB_PWM_MAX + 0.5f);
}

float rotorlab_pwm_to_action(uint16_t pwm)
{
  return (float)pwm / (float)ROTORLAB_PWM_MAX * 2.0f - 1.0f;
}

void rotorlab_actions_to_motors(const float action[ROTORLAB_ACTION_DIM], uint16_t motor[ROTORLAB_ACTION_DIM])
{
  int rotor;
  for (rotor = 0; rotor < ROTORLAB_ACTION_DIM; ++rotor) {
    motor[rotorlab_motor_for_rotor[rotor]] = rotorlab_action_to_pwm(action[rotor]);
  }
}
