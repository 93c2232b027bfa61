/* Compiles a downloaded policy header as firmware would (C99, all warnings as errors) and
 * runs its self-test: the header's forward pass against the trainer's own output. */
#include <stdio.h>

#include ROTORLAB_POLICY_HEADER

int main(void)
{
  float action[ROTORLAB_POLICY_ACTION_DIM];
  int i;
  rotorlab_policy_eval(rotorlab_policy_test_obs, action);
  for (i = 0; i < ROTORLAB_POLICY_ACTION_DIM; ++i) {
    printf("%s%.6f", i ? " " : "", (double)action[i]);
  }
  printf("\n");
  if (!rotorlab_policy_self_test(1e-5f)) {
    printf("self-test failed\n");
    return 1;
  }
  printf("self-test passed\n");
  return 0;
}
