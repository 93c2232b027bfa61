/* Declarations for the glue compile check only (see README.md). */
#pragma once
void appMain(void);
