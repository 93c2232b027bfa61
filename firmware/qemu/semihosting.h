/*
 * ARM semihosting (the "Angel" interface QEMU implements with -semihosting-config
 * enable=on): a BKPT 0xAB with the operation in r0 and its argument in r1. Only the two
 * calls the test program needs, so no C library I/O (and no syscall stubs) is linked.
 */
#ifndef ROTORLAB_SEMIHOSTING_H
#define ROTORLAB_SEMIHOSTING_H

/* Prints a NUL-terminated string on QEMU's stdout (SYS_WRITE0). */
void semihosting_write0(const char *text);

/* Ends the emulation (SYS_EXIT): QEMU exits with status 0 when success is non-zero, 1
 * otherwise (32-bit semihosting passes only a reason code). */
void semihosting_exit(int success) __attribute__((noreturn));

#endif /* ROTORLAB_SEMIHOSTING_H */
