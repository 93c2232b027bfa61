/* Declarations for the glue compile check only (see README.md). */
#pragma once
#include <stdint.h>
#define MOTOR_M1 0
#define MOTOR_M2 1
#define MOTOR_M3 2
#define MOTOR_M4 3
uint16_t motorsGetRatio(uint32_t id);
