#include <stdio.h>

#include "platform.h"

void platform_write_line(const char *line)
{
  fputs(line, stdout);
  fputc('\n', stdout);
}

int platform_has_instruction_counter(void)
{
  return 0;
}

void platform_counter_start(void)
{
}

uint32_t platform_instructions(void)
{
  return 0;
}
