#include "platform.h"
#include "semihosting.h"

/* SysTick, clocked from the core clock (CLKSOURCE = 1), counting down from 2^24 - 1. */
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SYSTICK_MAX 0x00FFFFFFu

/* Under -icount shift=0 QEMU advances virtual time by 1 ns per instruction, and SysTick
 * counts that virtual time at the modelled core clock. Instead of trusting the modelled
 * clock, calibrate: a loop of known instruction count gives counts per instruction. */
static uint32_t counts_per_million_instructions;
static uint32_t start_count;

static uint32_t systick_now(void)
{
  return SYST_CVR & SYSTICK_MAX;
}

static uint32_t elapsed_counts(uint32_t from)
{
  return (from - systick_now()) & SYSTICK_MAX; /* counts down */
}

static void calibrate(void)
{
  uint32_t n = 500000u; /* 2 instructions per iteration: 1,000,000 instructions */
  uint32_t from;
  SYST_RVR = SYSTICK_MAX;
  SYST_CVR = 0;
  SYST_CSR = 0x5u; /* enable, core clock, no interrupt */
  from = systick_now();
  __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
  counts_per_million_instructions = elapsed_counts(from);
}

void platform_write_line(const char *line)
{
  semihosting_write0(line);
  semihosting_write0("\n");
}

int platform_has_instruction_counter(void)
{
  if (counts_per_million_instructions == 0) {
    calibrate();
  }
  return counts_per_million_instructions > 0;
}

void platform_counter_start(void)
{
  (void)platform_has_instruction_counter();
  start_count = systick_now();
}

uint32_t platform_instructions(void)
{
  const uint64_t counts = elapsed_counts(start_count);
  if (counts_per_million_instructions == 0) {
    return 0;
  }
  return (uint32_t)(counts * 1000000u / counts_per_million_instructions);
}
