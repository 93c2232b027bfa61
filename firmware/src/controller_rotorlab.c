/*
 * Crazyflie firmware glue for the rotorlab policy: the out-of-tree controller entry points,
 * parameters and log variables. Everything that decides anything lives in the portable
 * rotorlab_controller.c (tested on the host); this file only converts the firmware's structs
 * and units, and hands the motor commands back through the normalised-force control mode.
 *
 * Built by the firmware's out-of-tree build (see ../Makefile, ../app-config, README.md);
 * it cannot be compiled without a crazyflie-firmware checkout.
 */
#include <stdbool.h>
#include <stdint.h>

#include "FreeRTOS.h"
#include "task.h"

#include "app.h"
#include "controller.h"
#include "controller_pid.h"
#include "log.h"
#include "motors.h"
#include "param.h"
#include "usec_time.h"

#define DEBUG_MODULE "ROTORLAB"
#include "debug.h"

#include "rotorlab_controller.h"
#include "rotorlab_policy_binding.h"

static rotorlab_controller_t rotorlab;
static bool rotorlabReady;

/* The host writes a new value to rotorlab.trigger at least every 200 ms (e.g. a counter at
 * 20 Hz) while the operator holds the switch; every change counts as one trigger packet. */
static uint16_t triggerParam;
static uint16_t lastTriggerParam;

/* The app layer needs an entry point; the controller runs in the stabiliser task instead. */
void appMain(void)
{
  while (1) {
    vTaskDelay(M2T(2000));
  }
}

void controllerOutOfTreeInit(void)
{
  rotorlab_config_t config;
  rotorlab_config_default(&config);
  const rotorlab_policy_t *policy = rotorlab_compiled_policy();
  const int status = rotorlab_controller_init(&rotorlab, &config, policy);
  rotorlabReady = status == 0;
  if (status == ROTORLAB_INIT_WRONG_AIRFRAME) {
    /* Refused at boot: the self test below fails too, so the drone reports it. */
    DEBUG_PRINT("policy trained for airframe %s (%d-%d RPM), this firmware is built for %s (%d-%d RPM); "
                "stock controller only\n",
                policy->airframe, (int)policy->rpm_min, (int)policy->rpm_max, config.airframe->name,
                (int)config.airframe->rpm_min, (int)config.airframe->rpm_max);
  } else if (status == ROTORLAB_INIT_WRONG_OBSERVATION) {
    DEBUG_PRINT("policy header has observation layout %d, this firmware computes layouts 1 and 2; "
                "stock controller only\n",
                policy->observation_layout);
  } else if (!rotorlabReady) {
    DEBUG_PRINT("policy and controller configuration do not fit; stock controller only\n");
  } else {
    DEBUG_PRINT("policy for %s, seed %u, %u steps\n", policy->airframe, (unsigned)rotorlab_compiled_policy_seed(),
                (unsigned)rotorlab_compiled_policy_steps());
  }
  lastTriggerParam = triggerParam;
  controllerPidInit();
}

bool controllerOutOfTreeTest(void)
{
  /* The header's test pair, evaluated on this MCU: catches a header that was corrupted,
   * mis-compiled, or computes differently here than on the trainer's machine. */
  const bool policyOk = rotorlabReady && rotorlab_compiled_policy_self_test();
  if (!policyOk) {
    DEBUG_PRINT("policy self test FAILED\n");
  }
  return controllerPidTest() && policyOk;
}

static void buildInput(rotorlab_input_t *input, const setpoint_t *setpoint, const sensorData_t *sensors,
                       const state_t *state, uint32_t nowUs)
{
  input->now_us = nowUs;
  input->state.position[0] = state->position.x;
  input->state.position[1] = state->position.y;
  input->state.position[2] = state->position.z;
  input->state.velocity[0] = state->velocity.x; /* the estimator's velocity is in the world frame */
  input->state.velocity[1] = state->velocity.y;
  input->state.velocity[2] = state->velocity.z;
  input->state.quaternion[0] = state->attitudeQuaternion.w;
  input->state.quaternion[1] = state->attitudeQuaternion.x;
  input->state.quaternion[2] = state->attitudeQuaternion.y;
  input->state.quaternion[3] = state->attitudeQuaternion.z;
  input->state.gyro_deg_s[0] = sensors->gyro.x;
  input->state.gyro_deg_s[1] = sensors->gyro.y;
  input->state.gyro_deg_s[2] = sensors->gyro.z;

  input->has_setpoint = setpoint->mode.x == modeAbs && setpoint->mode.y == modeAbs && setpoint->mode.z == modeAbs;
  input->setpoint_position[0] = setpoint->position.x;
  input->setpoint_position[1] = setpoint->position.y;
  input->setpoint_position[2] = setpoint->position.z;
  input->setpoint_velocity[0] = setpoint->velocity.x;
  input->setpoint_velocity[1] = setpoint->velocity.y;
  input->setpoint_velocity[2] = setpoint->velocity.z;

  /* What the motors get now (the stock controller's output on the previous tick): decides
   * between warm-up and an in-air hand-over, and seeds the history for the latter. */
  input->stock_motor[0] = (uint16_t)motorsGetRatio(MOTOR_M1);
  input->stock_motor[1] = (uint16_t)motorsGetRatio(MOTOR_M2);
  input->stock_motor[2] = (uint16_t)motorsGetRatio(MOTOR_M3);
  input->stock_motor[3] = (uint16_t)motorsGetRatio(MOTOR_M4);
}

void controllerOutOfTree(control_t *control, const setpoint_t *setpoint, const sensorData_t *sensors,
                         const state_t *state, const uint32_t tick)
{
  if (!rotorlabReady) {
    control->controlMode = controlModeLegacy;
    controllerPid(control, setpoint, sensors, state, tick);
    return;
  }

  const uint32_t startUs = (uint32_t)usecTimestamp();
  if (triggerParam != lastTriggerParam) {
    lastTriggerParam = triggerParam;
    rotorlab_controller_trigger(&rotorlab, startUs);
  }

  rotorlab_input_t input;
  rotorlab_output_t output;
  buildInput(&input, setpoint, sensors, state, startUs);
  rotorlab_controller_step(&rotorlab, &input, &output);

  if (output.use_stock) {
    control->controlMode = controlModeLegacy;
    controllerPid(control, setpoint, sensors, state, tick);
    return;
  }

  /* Normalised forces are written to the motors as PWM ratio f * 65535 (M1..M4 in order),
   * which is the paper's direct PWM command without the stock mixer. The half count makes
   * the firmware's truncating float-to-integer conversion give back exactly motor[k]. */
  control->controlMode = controlModeForce;
  for (int k = 0; k < 4; ++k) {
    control->normalizedForces[k] = ((float)output.motor[k] + 0.5f) / 65535.0f;
  }
  if (output.policy_ran) {
    rotorlab_controller_report_compute_time(&rotorlab, (uint32_t)usecTimestamp() - startUs);
  }
}

/**
 * rotorlab policy controller: trigger, target offset and figure-eight mode
 */
PARAM_GROUP_START(rotorlab)
/** @brief Change at least every 200 ms to keep the policy active */
PARAM_ADD(PARAM_UINT16, trigger, &triggerParam)
/** @brief Target offset x (m, world frame) */
PARAM_ADD(PARAM_FLOAT, offx, &rotorlab.params.target_offset[0])
/** @brief Target offset y (m, world frame) */
PARAM_ADD(PARAM_FLOAT, offy, &rotorlab.params.target_offset[1])
/** @brief Target offset z (m, world frame) */
PARAM_ADD(PARAM_FLOAT, offz, &rotorlab.params.target_offset[2])
/** @brief Figure-eight mode: 0 off, 1 on */
PARAM_ADD(PARAM_UINT8, fig8, &rotorlab.params.figure_eight)
/** @brief Figure-eight period T (s, at least 1) */
PARAM_ADD(PARAM_FLOAT, fig8T, &rotorlab.params.figure_eight_period_s)
/** @brief Figure-eight scale (m) */
PARAM_ADD(PARAM_FLOAT, fig8s, &rotorlab.params.figure_eight_scale)
PARAM_GROUP_STOP(rotorlab)

/**
 * rotorlab policy controller state
 */
LOG_GROUP_START(rotorlab)
/** @brief 0 stock, 1 warm-up, 2 policy, 3 fault (motors off) */
LOG_ADD(LOG_UINT8, mode, &rotorlab.mode)
/** @brief Motor command M1 (PWM ratio) */
LOG_ADD(LOG_UINT16, m1, &rotorlab.motor[0])
/** @brief Motor command M2 (PWM ratio) */
LOG_ADD(LOG_UINT16, m2, &rotorlab.motor[1])
/** @brief Motor command M3 (PWM ratio) */
LOG_ADD(LOG_UINT16, m3, &rotorlab.motor[2])
/** @brief Motor command M4 (PWM ratio) */
LOG_ADD(LOG_UINT16, m4, &rotorlab.motor[3])
/** @brief Position error x (m, unclipped) */
LOG_ADD(LOG_FLOAT, ex, &rotorlab.position_error[0])
/** @brief Position error y (m, unclipped) */
LOG_ADD(LOG_FLOAT, ey, &rotorlab.position_error[1])
/** @brief Position error z (m, unclipped) */
LOG_ADD(LOG_FLOAT, ez, &rotorlab.position_error[2])
/** @brief Deadline misses since boot */
LOG_ADD(LOG_UINT32, misses, &rotorlab.deadline_misses)
/** @brief Time of the last policy step (us) */
LOG_ADD(LOG_UINT32, computeUs, &rotorlab.last_compute_us)
/** @brief NaN/inf faults since boot */
LOG_ADD(LOG_UINT32, faults, &rotorlab.faults)
LOG_GROUP_STOP(rotorlab)
