/*
 * Action history at the training rate while the policy runs faster.
 *
 * In training the policy acts at 100 Hz, and its observation at step k holds the actions of
 * steps k-N_H .. k-1, oldest first, newest last: the newest entry is the action that was
 * applied during the previous 10 ms, never the one being chosen.
 *
 * On the Crazyflie the policy runs at 500 Hz, so each 10 ms window holds 5 outputs. This
 * module keeps the same meaning:
 *   - the observation's history holds only completed windows; each entry is the mean of the
 *     outputs of its window (the motors integrate the commands over those 10 ms, so the mean
 *     is the best single "100 Hz action" for the window);
 *   - the outputs of the window in progress are summed aside and are not in the observation;
 *   - after the 5th output of a window, the history shifts by one (oldest dropped) and the
 *     newest slot receives that window's mean.
 * So the 5 policy calls of one window all see the same history, whose newest slot is the
 * mean of the previous window's 5 outputs: exactly "the previous 100 Hz action". A running
 * mean of the current window in the newest slot would instead leak the partial current
 * action into the observation, which training never showed the policy.
 */
#ifndef ROTORLAB_HISTORY_H
#define ROTORLAB_HISTORY_H

#ifdef __cplusplus
extern "C" {
#endif

#define ROTORLAB_ACTION_DIM 4
/* Upper bound on N_H: the buffer is fixed so the controller's size does not depend on the
 * policy header (host tools and tests can link the controller without one). */
#define ROTORLAB_HISTORY_CAPACITY 64

typedef struct {
  int length;     /* N_H entries in the observation; 0 is allowed (ablation without history) */
  int decimation; /* policy outputs per history entry, e.g. 500 Hz / 100 Hz = 5 */
  float entries[ROTORLAB_HISTORY_CAPACITY][ROTORLAB_ACTION_DIM]; /* oldest first */
  float window_sum[ROTORLAB_ACTION_DIM];
  int window_count;
} rotorlab_history_t;

/* Returns 0, or -1 when length is outside [0, ROTORLAB_HISTORY_CAPACITY] or decimation < 1. */
int rotorlab_history_init(rotorlab_history_t *history, int length, int decimation);

/* Sets every entry to action and starts a new window: used when the policy takes over, so
 * that the history describes what the motors have been doing until then. */
void rotorlab_history_fill(rotorlab_history_t *history, const float action[ROTORLAB_ACTION_DIM]);

/* Adds one policy output; completes a window (shift + mean) every decimation-th call.
 * Returns 1 when the history shifted. */
int rotorlab_history_push(rotorlab_history_t *history, const float action[ROTORLAB_ACTION_DIM]);

/* Writes length * ROTORLAB_ACTION_DIM floats, oldest first: the observation's tail. */
void rotorlab_history_write(const rotorlab_history_t *history, float *out);

#ifdef __cplusplus
}
#endif

#endif /* ROTORLAB_HISTORY_H */
