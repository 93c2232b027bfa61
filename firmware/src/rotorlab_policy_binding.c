#include "rotorlab_policy_binding.h"

#include "rotorlab_policy.h"

#ifndef ROTORLAB_POLICY_AIRFRAME
#error "the policy header names no airframe (ROTORLAB_POLICY_AIRFRAME): export it again with this rotorlab"
#endif
#if ROTORLAB_POLICY_ACTION_DIM != ROTORLAB_ACTION_DIM
#error "the policy header must have 4 actions, one per rotor"
#endif
#if ROTORLAB_POLICY_ACTION_HISTORY > ROTORLAB_HISTORY_CAPACITY
#error "the policy's action history is longer than ROTORLAB_HISTORY_CAPACITY"
#endif
#if ROTORLAB_POLICY_OBS_DIM != ROTORLAB_OBSERVATION_STATE_DIM + ROTORLAB_ACTION_DIM * ROTORLAB_POLICY_ACTION_HISTORY
#error "the policy header's observation is not the actor layout 18 + 4 * N_H"
#endif

#ifndef ROTORLAB_POLICY_OBSERVATION_LAYOUT
#error "the policy header says nothing of its observation layout: export it again with this rotorlab"
#endif

static void evaluate(const float *observation, float *action)
{
  rotorlab_policy_eval(observation, action);
}

const rotorlab_policy_t *rotorlab_compiled_policy(void)
{
  static const rotorlab_policy_t policy = {evaluate,
                                           ROTORLAB_POLICY_OBS_DIM,
                                           ROTORLAB_POLICY_ACTION_HISTORY,
                                           ROTORLAB_POLICY_CONTROL_HZ,
                                           ROTORLAB_POLICY_AIRFRAME,
                                           ROTORLAB_POLICY_RPM_MIN,
                                           ROTORLAB_POLICY_RPM_MAX,
                                           ROTORLAB_POLICY_OBSERVATION_LAYOUT,
                                           ROTORLAB_POLICY_POSITION_INTEGRAL_GAIN,
                                           ROTORLAB_POLICY_POSITION_INTEGRAL_LIMIT};
  return &policy;
}

int rotorlab_compiled_policy_self_test(void)
{
  return rotorlab_policy_self_test(1e-5f);
}

const float *rotorlab_compiled_policy_test_observation(void)
{
  return rotorlab_policy_test_obs;
}

const float *rotorlab_compiled_policy_test_action(void)
{
  return rotorlab_policy_test_action;
}

unsigned long long rotorlab_compiled_policy_seed(void)
{
  return ROTORLAB_POLICY_SEED;
}

long long rotorlab_compiled_policy_steps(void)
{
  return ROTORLAB_POLICY_STEPS;
}
