/* Declarations for the glue compile check only (see README.md): DEBUG_PRINT is printf-like,
 * so the format check catches argument mistakes. */
#pragma once
int consolePrintf(const char *format, ...) __attribute__((format(printf, 1, 2)));
#define DEBUG_PRINT(...) consolePrintf(__VA_ARGS__)
