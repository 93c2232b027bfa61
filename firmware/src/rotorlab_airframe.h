/*
 * The airframes this firmware can be built for, and the check that a policy header was
 * trained for the one it runs on.
 *
 * A policy only flies the airframe it was trained for: the header names it
 * (ROTORLAB_POLICY_AIRFRAME, the model's name) and gives the RPM range its actions span.
 * The build picks its airframe (make AIRFRAME=crazyflie_brushless, see ../Makefile, defines
 * ROTORLAB_AIRFRAME_CRAZYFLIE_BRUSHLESS; the default is the brushed Crazyflie 2.x), and
 * rotorlab_controller_init refuses a header for another airframe or RPM range, so the drone
 * boots with the stock controller and a failed self test instead of flying a policy that
 * commands the wrong motors.
 *
 * The numbers are models/<name>.json's (name, rpm_range); tests/firmware_airframe_test.cpp
 * checks that they agree with the trainer's presets.
 */
#ifndef ROTORLAB_AIRFRAME_H
#define ROTORLAB_AIRFRAME_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  const char *name;       /* the model's name, as the header's ROTORLAB_POLICY_AIRFRAME */
  float rpm_min, rpm_max; /* the model's rotor speed range: actions -1 and 1 */
  /* motor_for_rotor[i]: index (0 = M1 ... 3 = M4) of the motor that the model's rotor r_i is */
  int motor_for_rotor[4];
} rotorlab_airframe_t;

/* Crazyflie 2.x (brushed motors, the paper's model) and Crazyflie 2.1 Brushless. */
extern const rotorlab_airframe_t rotorlab_airframe_crazyflie;
extern const rotorlab_airframe_t rotorlab_airframe_crazyflie_brushless;

/* The airframe this build is for. */
const rotorlab_airframe_t *rotorlab_built_airframe(void);

/* 1 when a header's airframe name and RPM range are `airframe`'s (RPM to 0.5), else 0. */
int rotorlab_airframe_matches(const rotorlab_airframe_t *airframe, const char *header_airframe, float header_rpm_min,
                              float header_rpm_max);

#ifdef __cplusplus
}
#endif

#endif /* ROTORLAB_AIRFRAME_H */
