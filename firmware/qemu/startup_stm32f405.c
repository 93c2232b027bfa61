/*
 * Minimal bare-metal start for the STM32F405 (QEMU's netduinoplus2): vector table, FPU
 * enable, .data copy and .bss clear, then main. Only what the scenario program needs.
 */
#include <stdint.h>

#include "semihosting.h"

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
int main(void);

/* Coprocessor access control: CP10 and CP11 are the single-precision FPU. */
#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)

void Reset_Handler(void);
void Fault_Handler(void);

void Reset_Handler(void)
{
  /* Full access to CP10/CP11 before the first floating-point instruction: the code is built
   * with -mfloat-abi=hard, and without this the first VLDR raises a UsageFault (NOCP). */
  SCB_CPACR |= (0xFu << 20);
  __asm__ volatile("dsb\n\tisb" : : : "memory");

  {
    const uint32_t *source = &_sidata;
    uint32_t *destination = &_sdata;
    while (destination < &_edata) {
      *destination++ = *source++;
    }
    for (destination = &_sbss; destination < &_ebss; ++destination) {
      *destination = 0;
    }
  }
  semihosting_exit(main() == 0);
}

/* Any fault or unexpected interrupt ends the run as a failure instead of hanging the test. */
void Fault_Handler(void)
{
  semihosting_write0("FAULT: unexpected exception\n");
  semihosting_exit(0);
}

typedef void (*vector_t)(void);

/* Cortex-M4 core vectors; the STM32's peripheral interrupts are never enabled here. */
__attribute__((section(".isr_vector"), used)) static const vector_t vectors[16] = {
    (vector_t)(uintptr_t)&_estack, /* initial stack pointer */
    Reset_Handler,
    Fault_Handler, /* NMI */
    Fault_Handler, /* HardFault */
    Fault_Handler, /* MemManage */
    Fault_Handler, /* BusFault */
    Fault_Handler, /* UsageFault */
    0, 0, 0, 0,
    Fault_Handler, /* SVCall */
    Fault_Handler, /* DebugMonitor */
    0,
    Fault_Handler, /* PendSV */
    Fault_Handler, /* SysTick */
};
