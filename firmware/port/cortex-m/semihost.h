/* semihost.h - the two ARM semihosting calls the port uses (qemu -semihosting). */
#ifndef RLARM_SEMIHOST_H
#define RLARM_SEMIHOST_H

/* Write a NUL-terminated string to the debugger's console (SYS_WRITE0). */
void semihost_write0(const char *s);

/* End the program: status 0 reports ADP_Stopped_ApplicationExit (qemu exits 0),
 * anything else ADP_Stopped_RunTimeErrorUnknown (qemu exits 1). Never returns. */
void semihost_exit(int status) __attribute__((noreturn));

#endif /* RLARM_SEMIHOST_H */
