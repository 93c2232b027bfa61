/*
 * The cross-check program: built for the host and for the Cortex-M4F (run under QEMU), from
 * this one source, with the same policy header and the same recorded data. Both print
 *   M <label> <integers...>   must match exactly
 *   A <label> <float bits...> actions, must match to 1e-5
 *   U <label> <integers...>   motor commands, must match to 1 count (rounding of 1e-5 diffs)
 *   T <label> <integer>       timing (instructions), only meaningful under QEMU -icount
 * and firmware_qemu_matches_host compares the two outputs. Floats are printed as their bit
 * patterns, so no float formatting (and no printf) is needed on the target.
 *
 * Parts: the header's test pair; the policy on recorded observations; the full portable
 * controller replaying a recorded input sequence (warm-up, policy at 500 Hz, history, motor
 * mapping, trigger timeout, in-air hand-over, NaN fault); instruction counts per inference.
 */
#include <stdint.h>
#include <string.h>

#include "platform.h"
#include "rotorlab_controller.h"
#include "rotorlab_policy_binding.h"
#include "rotorlab_test_data.h"

static char line[256];
static unsigned line_length;

static void put_text(const char *text)
{
  while (*text != '\0' && line_length + 1 < sizeof(line)) {
    line[line_length++] = *text++;
  }
  line[line_length] = '\0';
}

static void put_u32(uint32_t value)
{
  char digits[11];
  int n = 0;
  do {
    digits[n++] = (char)('0' + value % 10u);
    value /= 10u;
  } while (value != 0u);
  put_text(" ");
  while (n > 0) {
    const char digit[2] = {digits[--n], '\0'};
    put_text(digit);
  }
}

static void put_float_bits(float value)
{
  static const char hex[] = "0123456789abcdef";
  uint32_t bits;
  char text[10];
  int i;
  memcpy(&bits, &value, sizeof(bits));
  text[0] = ' ';
  for (i = 0; i < 8; ++i) {
    text[1 + i] = hex[(bits >> (28 - 4 * i)) & 0xFu];
  }
  text[9] = '\0';
  put_text(text);
}

static void begin(char kind, const char *label, uint32_t index)
{
  line_length = 0;
  line[0] = kind;
  line[1] = ' ';
  line[2] = '\0';
  line_length = 2;
  put_text(label);
  put_u32(index);
}

static void finish(void)
{
  platform_write_line(line);
}

static void print_action(const char *label, uint32_t index, const float *action)
{
  int i;
  begin('A', label, index);
  for (i = 0; i < ROTORLAB_ACTION_DIM; ++i) {
    put_float_bits(action[i]);
  }
  finish();
}

static void load_input(uint32_t tick, rotorlab_input_t *input)
{
  const float *row = rotorlab_test_inputs[tick];
  int i;
  input->now_us = tick * 1000u; /* the stabiliser's 1 kHz */
  for (i = 0; i < 3; ++i) {
    input->state.position[i] = row[ROTORLAB_TEST_IN_POSITION + i];
    input->state.velocity[i] = row[ROTORLAB_TEST_IN_VELOCITY + i];
    input->state.gyro_deg_s[i] = row[ROTORLAB_TEST_IN_GYRO + i];
    input->setpoint_position[i] = row[ROTORLAB_TEST_IN_SETPOINT_POSITION + i];
    input->setpoint_velocity[i] = row[ROTORLAB_TEST_IN_SETPOINT_VELOCITY + i];
  }
  for (i = 0; i < 4; ++i) {
    input->state.quaternion[i] = row[ROTORLAB_TEST_IN_QUATERNION + i];
    input->stock_motor[i] = (uint16_t)row[ROTORLAB_TEST_IN_STOCK_MOTOR + i];
  }
  input->has_setpoint = row[ROTORLAB_TEST_IN_HAS_SETPOINT] != 0.0f;
}

static rotorlab_controller_t controller;

static int replay(void)
{
  rotorlab_config_t config;
  uint32_t tick;
  rotorlab_config_default(&config);
  if (rotorlab_controller_init(&controller, &config, rotorlab_compiled_policy()) != 0) {
    return 0;
  }
  for (tick = 0; tick < ROTORLAB_TEST_INPUT_COUNT; ++tick) {
    rotorlab_input_t input;
    rotorlab_output_t output;
    int k;
    load_input(tick, &input);
    if (tick == 950) {
      /* the second episode flies the figure eight: sin/cos and the wider clip on target too */
      controller.params.figure_eight = 1;
      controller.params.figure_eight_period_s = 3.5f;
      controller.params.figure_eight_scale = 0.5f;
    }
    if (rotorlab_test_inputs[tick][ROTORLAB_TEST_IN_TRIGGER] != 0.0f) {
      rotorlab_controller_trigger(&controller, input.now_us);
    }
    rotorlab_controller_step(&controller, &input, &output);
    begin('M', "step", tick);
    put_u32(controller.mode);
    put_u32((uint32_t)output.use_stock);
    put_u32((uint32_t)output.policy_ran);
    finish();
    begin('U', "motor", tick);
    for (k = 0; k < ROTORLAB_ACTION_DIM; ++k) {
      put_u32(output.motor[k]);
    }
    finish();
    if (output.policy_ran) {
      print_action("action", tick, controller.action);
    }
  }
  begin('M', "replay_summary", 0);
  put_u32(controller.policy_calls);
  put_u32(controller.faults);
  put_u32(controller.deadline_misses);
  finish();
  return 1;
}

/* Average instructions of one rotorlab_policy_eval, and of one controller step with the
 * policy (observation, history, checks, mapping on top). */
static void measure(void)
{
  const rotorlab_policy_t *policy = rotorlab_compiled_policy();
  float action[ROTORLAB_ACTION_DIM];
  uint32_t m;
  uint32_t total;
  if (!platform_has_instruction_counter()) {
    return;
  }
  begin('T', "controller_static_ram_bytes", 0);
  put_u32((uint32_t)sizeof(rotorlab_controller_t));
  finish();
  platform_counter_start();
  for (m = 0; m < ROTORLAB_TEST_OBSERVATION_COUNT; ++m) {
    policy->eval(rotorlab_test_observations[m], action);
  }
  total = platform_instructions();
  begin('T', "eval_instructions", ROTORLAB_TEST_OBSERVATION_COUNT);
  put_u32(total / ROTORLAB_TEST_OBSERVATION_COUNT);
  finish();
  {
    /* One policy step through the controller: trigger kept alive, motors spinning (in-air
     * hand-over), every second call evaluates. */
    rotorlab_config_t config;
    rotorlab_input_t input;
    rotorlab_output_t output;
    uint32_t steps = 0;
    rotorlab_config_default(&config);
    (void)rotorlab_controller_init(&controller, &config, policy);
    load_input(0, &input);
    for (m = 0; m < 4; ++m) {
      input.stock_motor[m] = 45000;
    }
    input.state.quaternion[0] = 1.0f;
    input.state.quaternion[1] = input.state.quaternion[2] = input.state.quaternion[3] = 0.0f;
    platform_counter_start();
    for (m = 0; m < 64; ++m) {
      input.now_us = m * 2000u;
      rotorlab_controller_trigger(&controller, input.now_us);
      rotorlab_controller_step(&controller, &input, &output);
      steps += (uint32_t)output.policy_ran;
    }
    total = platform_instructions();
    begin('T', "policy_step_instructions", steps);
    put_u32(steps > 0 ? total / steps : 0);
    finish();
  }
}

int main(void)
{
  float action[ROTORLAB_ACTION_DIM];
  uint32_t m;
  const int self_test = rotorlab_compiled_policy_self_test();
  int ok;

  begin('M', "self_test", 0);
  put_u32((uint32_t)self_test);
  finish();

  rotorlab_compiled_policy()->eval(rotorlab_compiled_policy_test_observation(), action);
  print_action("test_action", 0, action);

  for (m = 0; m < ROTORLAB_TEST_OBSERVATION_COUNT; ++m) {
    rotorlab_compiled_policy()->eval(rotorlab_test_observations[m], action);
    print_action("recorded", m, action);
  }

  ok = replay();
  measure();

  begin('M', "done", 0);
  put_u32((uint32_t)(ok && self_test));
  finish();
  return ok && self_test ? 0 : 1;
}
