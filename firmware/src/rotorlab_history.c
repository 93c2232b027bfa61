#include "rotorlab_history.h"

#include <string.h>

static void start_window(rotorlab_history_t *history)
{
  int j;
  for (j = 0; j < ROTORLAB_ACTION_DIM; ++j) {
    history->window_sum[j] = 0.0f;
  }
  history->window_count = 0;
}

int rotorlab_history_init(rotorlab_history_t *history, int length, int decimation)
{
  static const float zero[ROTORLAB_ACTION_DIM] = {0.0f, 0.0f, 0.0f, 0.0f};
  if (length < 0 || length > ROTORLAB_HISTORY_CAPACITY || decimation < 1) {
    return -1;
  }
  history->length = length;
  history->decimation = decimation;
  rotorlab_history_fill(history, zero);
  return 0;
}

void rotorlab_history_fill(rotorlab_history_t *history, const float action[ROTORLAB_ACTION_DIM])
{
  int i;
  int j;
  for (i = 0; i < ROTORLAB_HISTORY_CAPACITY; ++i) {
    for (j = 0; j < ROTORLAB_ACTION_DIM; ++j) {
      history->entries[i][j] = action[j];
    }
  }
  start_window(history);
}

int rotorlab_history_push(rotorlab_history_t *history, const float action[ROTORLAB_ACTION_DIM])
{
  int j;
  for (j = 0; j < ROTORLAB_ACTION_DIM; ++j) {
    history->window_sum[j] += action[j];
  }
  history->window_count += 1;
  if (history->window_count < history->decimation) {
    return 0;
  }
  if (history->length > 0) {
    /* 4 * (N_H - 1) floats every 10 ms: a memmove is cheaper than reasoning about a ring. */
    memmove(&history->entries[0][0], &history->entries[1][0],
            sizeof(history->entries[0]) * (size_t)(history->length - 1));
    for (j = 0; j < ROTORLAB_ACTION_DIM; ++j) {
      history->entries[history->length - 1][j] = history->window_sum[j] / (float)history->decimation;
    }
  }
  start_window(history);
  return 1;
}

void rotorlab_history_write(const rotorlab_history_t *history, float *out)
{
  if (history->length > 0) {
    memcpy(out, &history->entries[0][0], sizeof(history->entries[0]) * (size_t)history->length);
  }
}
