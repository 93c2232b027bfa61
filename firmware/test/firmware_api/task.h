/* Declarations for the glue compile check only (see README.md). */
#pragma once
#include <stdint.h>
void vTaskDelay(uint32_t ticks);
