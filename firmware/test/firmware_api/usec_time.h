/* Declarations for the glue compile check only (see README.md). */
#pragma once
#include <stdint.h>
uint64_t usecTimestamp(void);
