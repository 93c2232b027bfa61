/* Declarations for the glue compile check only (see README.md). Each PARAM_ADD becomes a
 * compile-time check that the variable's type is exactly the declared parameter type. */
#pragma once
#include <stdint.h>
#define PARAM_UINT8 1
#define PARAM_UINT16 2
#define PARAM_UINT32 3
#define PARAM_FLOAT 4
#define ROTORLAB_PARAM_TYPE_OF(address) \
  _Generic((address), uint8_t *: 1, uint16_t *: 2, uint32_t *: 3, float *: 4, default: 0)
#define PARAM_GROUP_START(group)
#define PARAM_GROUP_STOP(group)
#define PARAM_ADD(type, name, address) \
  _Static_assert(ROTORLAB_PARAM_TYPE_OF(address) == (type), "parameter " #name " has the wrong type");
