#include "rotorlab_figure_eight.h"

#include <math.h>

#define ROTORLAB_TWO_PI 6.283185307179586f

int rotorlab_figure_eight(float t_s, float period_s, float scale, float position[3], float velocity[3])
{
  int i;
  /* Negated comparisons so that NaN parameters are refused as well. */
  if (!(period_s >= ROTORLAB_FIGURE_EIGHT_MIN_PERIOD_S) || !(fabsf(scale) < 1e3f) || !(t_s >= 0.0f)) {
    for (i = 0; i < 3; ++i) {
      position[i] = 0.0f;
      velocity[i] = 0.0f;
    }
    return -1;
  }
  {
    const float omega = ROTORLAB_TWO_PI / period_s;
    /* Phase taken modulo one period so that long flights keep full float precision. */
    const float phase = omega * fmodf(t_s, period_s);
    position[0] = scale * cosf(phase);
    position[1] = scale * 0.5f * sinf(2.0f * phase);
    position[2] = 0.0f;
    velocity[0] = -scale * omega * sinf(phase);
    velocity[1] = scale * omega * cosf(2.0f * phase);
    velocity[2] = 0.0f;
  }
  return 0;
}
