#include "rotorlab_airframe.h"

#include <string.h>

/*
 * Both Crazyflies: rotors r0..r3 of the model are front-right, back-right, back-left,
 * front-left with yaw torque -z, +z, -z, +z, and crazyflie-firmware drives M1..M4 through
 * one quadrotor mixer (power_distribution_quadrotor.c) on both platforms, read off in
 * rotorlab_motor_map.h: the mapping is the identity for both.
 */
const rotorlab_airframe_t rotorlab_airframe_crazyflie = {"crazyflie", 0.0f, 21702.0f, {0, 1, 2, 3}};
const rotorlab_airframe_t rotorlab_airframe_crazyflie_brushless = {"crazyflie_brushless", 7327.0f, 21662.0f,
                                                                   {0, 1, 2, 3}};

const rotorlab_airframe_t *rotorlab_built_airframe(void)
{
#if defined(ROTORLAB_AIRFRAME_CRAZYFLIE_BRUSHLESS)
  return &rotorlab_airframe_crazyflie_brushless;
#else
  return &rotorlab_airframe_crazyflie;
#endif
}

static int near(float a, float b)
{
  const float d = a - b;
  return d <= 0.5f && d >= -0.5f;
}

int rotorlab_airframe_matches(const rotorlab_airframe_t *airframe, const char *header_airframe, float header_rpm_min,
                              float header_rpm_max)
{
  return airframe != 0 && header_airframe != 0 && strcmp(airframe->name, header_airframe) == 0 &&
         near(airframe->rpm_min, header_rpm_min) && near(airframe->rpm_max, header_rpm_max);
}
