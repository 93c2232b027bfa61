/*
 * The one translation unit that includes the exported policy header (rotorlab_policy.h, from
 * `rotorlab train` / `rotorlab export`): it turns the header's static inline function and
 * defines into a rotorlab_policy_t for the controller. Keeping the header out of every other
 * file means its static arrays exist once in flash and the controller builds without it.
 */
#ifndef ROTORLAB_POLICY_BINDING_H
#define ROTORLAB_POLICY_BINDING_H

#include "rotorlab_controller.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The compiled-in policy. */
const rotorlab_policy_t *rotorlab_compiled_policy(void);

/* 1 when the compiled policy reproduces the header's test pair to 1e-5 on this machine. */
int rotorlab_compiled_policy_self_test(void);

/* The header's test pair: ROTORLAB_OBSERVATION_STATE_DIM + 4 N_H and 4 floats. */
const float *rotorlab_compiled_policy_test_observation(void);
const float *rotorlab_compiled_policy_test_action(void);

/* Seed and steps of the training run, for the boot message. */
unsigned long long rotorlab_compiled_policy_seed(void);
long long rotorlab_compiled_policy_steps(void);

#ifdef __cplusplus
}
#endif

#endif /* ROTORLAB_POLICY_BINDING_H */
