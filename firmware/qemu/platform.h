/*
 * What the scenario program needs from the machine it runs on: print a line, read an
 * instruction counter, stop. Implemented for QEMU's STM32F405 with semihosting
 * (platform_qemu.c) and for the host (platform_host.c), so one scenario source produces the
 * outputs that firmware_qemu_matches_host compares.
 */
#ifndef ROTORLAB_PLATFORM_H
#define ROTORLAB_PLATFORM_H

#include <stdint.h>

void platform_write_line(const char *line);

/* 1 when platform_instructions() counts executed instructions (QEMU with -icount). */
int platform_has_instruction_counter(void);

/* Instructions executed since platform_counter_start(), valid below 2^24 SysTick counts
 * (about 100 million instructions): measure in chunks. */
void platform_counter_start(void);
uint32_t platform_instructions(void);

#endif /* ROTORLAB_PLATFORM_H */
