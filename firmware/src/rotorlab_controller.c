#include "rotorlab_controller.h"

#include <math.h>
#include <string.h>

#include "rotorlab_figure_eight.h"
#include "rotorlab_motor_map.h"

void rotorlab_config_default(rotorlab_config_t *config)
{
  config->loop_hz = 1000;
  config->policy_hz = 500;
  config->trigger_timeout_us = 200000;
  config->warmup_us = 500000;
  config->warmup_action = 0.0f;
  config->position_clip_m = 0.5f;
  config->position_clip_figure_eight_m = 0.6f;
  config->velocity_clip_m_s = 2.0f;
  config->airframe = rotorlab_built_airframe();
}

void rotorlab_params_default(rotorlab_params_t *params)
{
  int i;
  for (i = 0; i < 3; ++i) {
    params->target_offset[i] = 0.0f;
  }
  params->figure_eight = 0;
  params->figure_eight_period_s = 5.5f;
  params->figure_eight_scale = 1.0f;
}

int rotorlab_controller_init(rotorlab_controller_t *controller, const rotorlab_config_t *config,
                             const rotorlab_policy_t *policy)
{
  memset(controller, 0, sizeof(*controller));
  if (policy == 0 || policy->eval == 0) {
    return -1;
  }
  if (config->policy_hz == 0 || config->loop_hz < config->policy_hz || config->loop_hz % config->policy_hz != 0) {
    return -2;
  }
  if (policy->control_hz <= 0 || config->policy_hz % (uint32_t)policy->control_hz != 0) {
    return -3;
  }
  if (policy->action_history < 0 || policy->action_history > ROTORLAB_HISTORY_CAPACITY) {
    return -4;
  }
  if (policy->observation_dim != ROTORLAB_OBSERVATION_STATE_DIM + ROTORLAB_ACTION_DIM * policy->action_history) {
    return -5;
  }
  if (!(config->warmup_action >= -1.0f && config->warmup_action <= 1.0f)) {
    return -6;
  }
  if (!rotorlab_airframe_matches(config->airframe, policy->airframe, policy->rpm_min, policy->rpm_max)) {
    return ROTORLAB_INIT_WRONG_AIRFRAME;
  }
  /* A policy trained on another observation would fly on inputs it never saw: refused. */
  if (policy->observation_layout != ROTORLAB_OBSERVATION_LAYOUT_OFFSET &&
      !(policy->observation_layout == ROTORLAB_OBSERVATION_LAYOUT_OFFSET_INTEGRAL &&
        policy->position_integral_gain >= 0.0f && policy->position_integral_gain < 1e6f &&
        policy->position_integral_limit > 0.0f && policy->position_integral_limit < 1e6f)) {
    return ROTORLAB_INIT_WRONG_OBSERVATION;
  }
  controller->config = *config;
  controller->policy = *policy;
  rotorlab_params_default(&controller->params);
  controller->loop_calls_per_policy = config->loop_hz / config->policy_hz;
  controller->policy_period_us = 1000000u / config->policy_hz;
  if (rotorlab_history_init(&controller->history, policy->action_history,
                            (int)(config->policy_hz / (uint32_t)policy->control_hz)) != 0) {
    return -4;
  }
  controller->mode = ROTORLAB_MODE_STOCK;
  return 0;
}

void rotorlab_controller_trigger(rotorlab_controller_t *controller, uint32_t now_us)
{
  controller->trigger_seen = 1;
  controller->last_trigger_us = now_us;
}

void rotorlab_controller_report_compute_time(rotorlab_controller_t *controller, uint32_t elapsed_us)
{
  controller->last_compute_us = elapsed_us;
  if (elapsed_us > controller->policy_period_us) {
    controller->deadline_misses += 1;
  }
}

static void enter_mode(rotorlab_controller_t *controller, rotorlab_mode_t mode, uint32_t now_us)
{
  controller->mode = (uint8_t)mode;
  controller->mode_since_us = now_us;
  controller->calls_in_mode = 0;
}

static int trigger_live(rotorlab_controller_t *controller, uint32_t now_us)
{
  if (controller->trigger_seen && (uint32_t)(now_us - controller->last_trigger_us) > controller->config.trigger_timeout_us) {
    /* Forget an expired trigger: otherwise the unsigned difference would wrap round after
     * 71 minutes and make an old trigger look fresh for a moment. */
    controller->trigger_seen = 0;
  }
  return controller->trigger_seen;
}

static void set_all_motors(rotorlab_controller_t *controller, uint16_t value)
{
  int k;
  for (k = 0; k < ROTORLAB_ACTION_DIM; ++k) {
    controller->motor[k] = value;
  }
}

static int all_finite(const float *values, int count)
{
  int i;
  for (i = 0; i < count; ++i) {
    if (!isfinite(values[i])) {
      return 0;
    }
  }
  return 1;
}

static void start_policy(rotorlab_controller_t *controller, const rotorlab_input_t *input, int in_air)
{
  float fill[ROTORLAB_ACTION_DIM];
  int rotor;
  int i;
  for (rotor = 0; rotor < ROTORLAB_ACTION_DIM; ++rotor) {
    fill[rotor] = in_air ? rotorlab_pwm_to_action(controller->config.airframe,
                                                  input->stock_motor[controller->config.airframe->motor_for_rotor[rotor]])
                         : controller->config.warmup_action;
  }
  rotorlab_history_fill(&controller->history, fill);
  for (i = 0; i < 3; ++i) {
    controller->hold_position[i] = input->state.position[i];
    controller->integral_shift[i] = 0.0f; /* as every training episode starts */
  }
  controller->figure_eight_active = 0;
  controller->have_last_policy_call = 0;
  enter_mode(controller, ROTORLAB_MODE_POLICY, input->now_us);
}

static void enter_fault(rotorlab_controller_t *controller, uint32_t now_us)
{
  enter_mode(controller, ROTORLAB_MODE_FAULT, now_us);
  controller->faults += 1;
  set_all_motors(controller, 0);
}

static void compute_reference(rotorlab_controller_t *controller, const rotorlab_input_t *input,
                              rotorlab_reference_t *reference, float *position_clip)
{
  const rotorlab_params_t *params = &controller->params;
  int i;
  for (i = 0; i < 3; ++i) {
    const float base = input->has_setpoint ? input->setpoint_position[i] : controller->hold_position[i];
    reference->position[i] = base + params->target_offset[i];
    reference->velocity[i] = input->has_setpoint ? input->setpoint_velocity[i] : 0.0f;
  }
  *position_clip = controller->config.position_clip_m;
  if (!params->figure_eight) {
    controller->figure_eight_active = 0;
    return;
  }
  if (!controller->figure_eight_active) {
    controller->figure_eight_active = 1;
    controller->figure_eight_since_us = input->now_us;
  }
  {
    float offset[3];
    float velocity[3];
    const float t_s = (float)(uint32_t)(input->now_us - controller->figure_eight_since_us) * 1e-6f;
    /* A refused figure (bad period or scale) gives zero offsets: hover at the centre. */
    (void)rotorlab_figure_eight(t_s, params->figure_eight_period_s, params->figure_eight_scale, offset, velocity);
    for (i = 0; i < 3; ++i) {
      reference->position[i] += offset[i];
      reference->velocity[i] = velocity[i]; /* the centre is fixed: its velocity is not added */
    }
  }
  *position_clip = controller->config.position_clip_figure_eight_m;
}

static void run_policy(rotorlab_controller_t *controller, const rotorlab_input_t *input, rotorlab_output_t *output)
{
  rotorlab_reference_t reference;
  float position_clip;
  float raw[ROTORLAB_ACTION_DIM];
  int rotor;
  const uint32_t now_us = input->now_us;

  if (controller->have_last_policy_call &&
      (uint32_t)(now_us - controller->last_policy_us) > controller->policy_period_us + controller->policy_period_us / 2u) {
    controller->deadline_misses += 1;
  }
  controller->have_last_policy_call = 1;
  controller->last_policy_us = now_us;

  compute_reference(controller, input, &reference, &position_clip);
  rotorlab_observation_state(&input->state, &reference, position_clip, controller->config.velocity_clip_m_s,
                             controller->observation, controller->position_error);
  if (controller->policy.observation_layout == ROTORLAB_OBSERVATION_LAYOUT_OFFSET_INTEGRAL) {
    /* Integrated at the rate the policy runs: the same integral per second as training's. */
    int i;
    /* the unclipped error, as training integrates it (the limit bounds the shift) */
    rotorlab_integral_advance(controller->position_error,
                              controller->policy.position_integral_gain / (float)controller->config.policy_hz,
                              controller->policy.position_integral_limit, controller->integral_shift);
    for (i = 0; i < 3; ++i) {
      controller->observation[i] += controller->integral_shift[i];
    }
  }
  rotorlab_history_write(&controller->history, controller->observation + ROTORLAB_OBSERVATION_STATE_DIM);
  if (!all_finite(controller->observation, controller->policy.observation_dim)) {
    enter_fault(controller, now_us);
    return;
  }
  controller->policy.eval(controller->observation, raw);
  output->policy_ran = 1;
  controller->policy_calls += 1;
  if (!all_finite(raw, ROTORLAB_ACTION_DIM)) {
    enter_fault(controller, now_us);
    return;
  }
  for (rotor = 0; rotor < ROTORLAB_ACTION_DIM; ++rotor) {
    /* tanh keeps the output in [-1, 1]; the clamp is training's own and costs nothing */
    controller->action[rotor] = rotorlab_clip(raw[rotor], 1.0f);
  }
  (void)rotorlab_history_push(&controller->history, controller->action);
  rotorlab_actions_to_motors(controller->config.airframe, controller->action, controller->motor);
}

void rotorlab_controller_step(rotorlab_controller_t *controller, const rotorlab_input_t *input,
                              rotorlab_output_t *output)
{
  const uint32_t now_us = input->now_us;
  int k;
  output->use_stock = 0;
  output->policy_ran = 0;

  if (!trigger_live(controller, now_us)) {
    if (controller->mode != ROTORLAB_MODE_STOCK) {
      enter_mode(controller, ROTORLAB_MODE_STOCK, now_us);
    }
    for (k = 0; k < ROTORLAB_ACTION_DIM; ++k) {
      controller->motor[k] = input->stock_motor[k]; /* so the log shows what the motors get */
      output->motor[k] = input->stock_motor[k];
    }
    output->use_stock = 1;
    return;
  }

  if (controller->mode == ROTORLAB_MODE_STOCK) {
    /* In the air the stock controller keeps the mean command near hover (about 2/3 of full)
     * even while one motor dips during a manoeuvre; on the ground it is 0 or an idle
     * thrust. Half speed separates the two: a warm-up in the air would drop the drone. */
    const uint32_t warmup_pwm = rotorlab_action_to_pwm(controller->config.airframe, controller->config.warmup_action);
    uint32_t sum = 0;
    for (k = 0; k < ROTORLAB_ACTION_DIM; ++k) {
      sum += input->stock_motor[k];
    }
    if (sum >= warmup_pwm * (uint32_t)ROTORLAB_ACTION_DIM) {
      start_policy(controller, input, 1);
    } else {
      enter_mode(controller, ROTORLAB_MODE_WARMUP, now_us);
    }
  }

  if (controller->mode == ROTORLAB_MODE_WARMUP) {
    if ((uint32_t)(now_us - controller->mode_since_us) >= controller->config.warmup_us) {
      start_policy(controller, input, 0);
    } else {
      set_all_motors(controller, rotorlab_action_to_pwm(controller->config.airframe, controller->config.warmup_action));
    }
  }

  if (controller->mode == ROTORLAB_MODE_POLICY) {
    /* Every loop_calls_per_policy-th call evaluates; the calls between hold the command, as
     * a policy_hz controller inside the loop_hz stabiliser would. */
    const int due = controller->calls_in_mode % controller->loop_calls_per_policy == 0;
    controller->calls_in_mode += 1;
    if (due) {
      run_policy(controller, input, output);
    }
  }

  if (controller->mode == ROTORLAB_MODE_FAULT) {
    set_all_motors(controller, 0);
  }

  for (k = 0; k < ROTORLAB_ACTION_DIM; ++k) {
    output->motor[k] = controller->motor[k];
  }
}
