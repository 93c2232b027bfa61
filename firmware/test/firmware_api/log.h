/* Declarations for the glue compile check only (see README.md). Each LOG_ADD becomes a
 * compile-time check that the variable's type is exactly the declared log type. */
#pragma once
#include <stdint.h>
#define LOG_UINT8 1
#define LOG_UINT16 2
#define LOG_UINT32 3
#define LOG_FLOAT 4
#define ROTORLAB_LOG_TYPE_OF(address) \
  _Generic((address), uint8_t *: 1, uint16_t *: 2, uint32_t *: 3, float *: 4, default: 0)
#define LOG_GROUP_START(group)
#define LOG_GROUP_STOP(group)
#define LOG_ADD(type, name, address) \
  _Static_assert(ROTORLAB_LOG_TYPE_OF(address) == (type), "log variable " #name " has the wrong type");
