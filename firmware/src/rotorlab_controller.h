/*
 * The portable heart of the Crazyflie deployment: safety state machine, rates, references,
 * observation, policy call and motor commands. No firmware includes: the firmware glue
 * (controller_rotorlab.c) converts the firmware's structs into rotorlab_input_t, and the host
 * tests and the software-in-the-loop test drive exactly this code.
 *
 * Modes (rotorlab_mode_t), re-evaluated on every call:
 *   STOCK   no live trigger: the caller runs the stock controller (output.use_stock = 1).
 *   WARMUP  trigger live, motors on average below the warm-up speed: all motors held at the
 *           warm-up command for warmup_us (500 ms). The default command, action 0.0 = half
 *           speed, is the rotor speed every training episode starts from and is below hover,
 *           so the drone stays on the ground while the motors spin up gently instead of
 *           drawing the inrush of a jump to full thrust (which can brown out the supply).
 *   POLICY  the policy flies, at policy_hz (500) inside the loop_hz (1000) calls.
 *   FAULT   a NaN or infinity in the observation or the action: motors off, latched until
 *           the trigger stops (then STOCK). An undefined command must never reach a motor.
 * A trigger is "live" while the last one is at most trigger_timeout_us (200 ms) old: losing
 * the radio link or releasing the operator's switch hands control back to the stock
 * controller within 200 ms, from any mode.
 *
 * Taking over in the air: when the motors already run at or above the warm-up speed on
 * average (the stock controller is flying), WARMUP is skipped and the history is filled with
 * the stock controller's current motor commands, so the policy sees the motor state it is in.
 * Taking over on the ground: after WARMUP the history holds the warm-up action, matching the
 * training's start (history 0.0, rotors at half speed).
 *
 * Reference: the setpoint's position and velocity when the caller has a position setpoint,
 * otherwise the position where the policy took over (hold); plus params.target_offset; in
 * figure-eight mode the figure is centred there and its time starts when the mode is
 * switched on (or the policy takes over with it on).
 *
 * Deadline misses: counted when two policy calls are further apart than 1.5 policy periods
 * (the loop ran late, whatever the cause) and when the caller reports that one policy step
 * took longer than a policy period (rotorlab_controller_report_compute_time).
 */
#ifndef ROTORLAB_CONTROLLER_H
#define ROTORLAB_CONTROLLER_H

#include <stdint.h>

#include "rotorlab_airframe.h"
#include "rotorlab_history.h"
#include "rotorlab_observation.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ROTORLAB_OBSERVATION_CAPACITY (ROTORLAB_OBSERVATION_STATE_DIM + ROTORLAB_ACTION_DIM * ROTORLAB_HISTORY_CAPACITY)

typedef enum {
  ROTORLAB_MODE_STOCK = 0,
  ROTORLAB_MODE_WARMUP = 1,
  ROTORLAB_MODE_POLICY = 2,
  ROTORLAB_MODE_FAULT = 3
} rotorlab_mode_t;

/* The network, as a function plus the dimensions its header declares. */
typedef struct {
  void (*eval)(const float *observation, float *action);
  int observation_dim; /* must be 18 + 4 * action_history */
  int action_history;  /* N_H */
  int control_hz;      /* training rate of the history, 100 */
  const char *airframe;    /* the header's ROTORLAB_POLICY_AIRFRAME */
  float rpm_min, rpm_max;  /* the header's RPM range */
  int observation_layout;        /* ROTORLAB_OBSERVATION_LAYOUT_*, what observation[0..2] holds */
  float position_integral_gain;  /* k_i in 1/s, layout 2 */
  float position_integral_limit; /* m, bound on k_i * integral per axis, layout 2 */
} rotorlab_policy_t;

/* Fixed at init. rotorlab_config_default gives the values of reference §6. */
typedef struct {
  uint32_t loop_hz;            /* rate of rotorlab_controller_step calls: the stabiliser's 1000 Hz */
  uint32_t policy_hz;          /* 500; loop_hz must be a multiple, and policy_hz of control_hz */
  uint32_t trigger_timeout_us; /* 200000 */
  uint32_t warmup_us;          /* 500000 */
  float warmup_action;         /* 0.0: half speed, the training's initial rotor speed */
  float position_clip_m;       /* 0.5 */
  float position_clip_figure_eight_m; /* 0.6: figure eights need a little more room */
  float velocity_clip_m_s;     /* 2.0 */
  const rotorlab_airframe_t *airframe; /* rotorlab_built_airframe(): motors and RPM range flown */
} rotorlab_config_t;

/* Changeable at any time (the firmware exposes them as parameters). */
typedef struct {
  float target_offset[3];      /* m, world frame, added to the reference */
  uint8_t figure_eight;        /* 0 off, 1 on */
  float figure_eight_period_s; /* T, default 5.5 s */
  float figure_eight_scale;    /* m, default 1.0 */
} rotorlab_params_t;

typedef struct {
  uint32_t now_us;         /* monotonic microseconds; wrap-around is handled */
  rotorlab_state_t state;  /* estimator and gyro */
  int has_setpoint;        /* 1 when setpoint_position is an absolute position target */
  float setpoint_position[3];
  float setpoint_velocity[3];
  uint16_t stock_motor[ROTORLAB_ACTION_DIM]; /* motor commands now applied, M1..M4 */
} rotorlab_input_t;

typedef struct {
  int use_stock;       /* 1: run the stock controller this call; motor[] is then unused */
  int policy_ran;      /* 1: the policy was evaluated in this call */
  uint16_t motor[ROTORLAB_ACTION_DIM]; /* M1..M4 PWM ratio, 0..65535 */
} rotorlab_output_t;

typedef struct {
  rotorlab_config_t config;
  rotorlab_policy_t policy;
  rotorlab_params_t params;
  uint32_t loop_calls_per_policy;    /* loop_hz / policy_hz */
  uint32_t policy_period_us;

  uint8_t mode;                      /* rotorlab_mode_t, uint8_t so the firmware can log it */
  uint32_t mode_since_us;
  int trigger_seen;
  uint32_t last_trigger_us;
  uint32_t calls_in_mode;            /* calls since entering POLICY, for the rate division */

  float hold_position[3];            /* reference when there is no setpoint */
  uint8_t figure_eight_active;       /* figure_eight as seen on the previous policy call */
  uint32_t figure_eight_since_us;

  rotorlab_history_t history;
  float observation[ROTORLAB_OBSERVATION_CAPACITY];
  float action[ROTORLAB_ACTION_DIM]; /* last policy output, clamped to [-1, 1] */
  uint16_t motor[ROTORLAB_ACTION_DIM];
  float position_error[3];           /* unclipped, for logging */
  float integral_shift[3];           /* s of layout 2, zero at every take-over */

  int have_last_policy_call;
  uint32_t last_policy_us;
  uint32_t deadline_misses;
  uint32_t faults;                   /* times FAULT was entered */
  uint32_t policy_calls;
  uint32_t last_compute_us;
} rotorlab_controller_t;

void rotorlab_config_default(rotorlab_config_t *config);
void rotorlab_params_default(rotorlab_params_t *params);

/* rotorlab_controller_init's answer for a policy trained for another airframe or RPM range
 * than config->airframe. */
#define ROTORLAB_INIT_WRONG_AIRFRAME (-7)
/* ... and for an observation layout this firmware does not compute, or a bad integral gain
 * or limit. */
#define ROTORLAB_INIT_WRONG_OBSERVATION (-8)

/* Returns 0, or a negative number when the configuration and the policy do not fit together
 * (rates not dividing, history longer than ROTORLAB_HISTORY_CAPACITY, observation_dim not
 * 18 + 4 N_H, no eval function, ROTORLAB_INIT_WRONG_AIRFRAME, ROTORLAB_INIT_WRONG_OBSERVATION).
 * The controller starts in STOCK with default params. */
int rotorlab_controller_init(rotorlab_controller_t *controller, const rotorlab_config_t *config,
                             const rotorlab_policy_t *policy);

/* One trigger packet arrived at now_us. */
void rotorlab_controller_trigger(rotorlab_controller_t *controller, uint32_t now_us);

/* One call of the loop (loop_hz). */
void rotorlab_controller_step(rotorlab_controller_t *controller, const rotorlab_input_t *input,
                              rotorlab_output_t *output);

/* The caller's measurement of a step in which the policy ran. */
void rotorlab_controller_report_compute_time(rotorlab_controller_t *controller, uint32_t elapsed_us);

#ifdef __cplusplus
}
#endif

#endif /* ROTORLAB_CONTROLLER_H */
