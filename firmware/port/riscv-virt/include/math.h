/* math.h - the few <math.h> names the freestanding core uses, as GCC builtins, for
 * a RISC-V toolchain installed without a C library (Debian's riscv64-unknown-elf
 * gcc has no newlib). isfinite, sqrtf and fabsf become instructions (sqrtf with
 * -fno-math-errno); expf and logf stay calls, which only the reward makes: the
 * images link the greedy controller, the PIL server and the determinism probe,
 * which need neither. */
#ifndef RLARM_RV_MATH_H
#define RLARM_RV_MATH_H
#define isfinite(x) __builtin_isfinite(x)
#define isnan(x) __builtin_isnan(x)
#define sqrtf(x) __builtin_sqrtf(x)
#define expf(x) __builtin_expf(x)
#define logf(x) __builtin_logf(x)
#define fabsf(x) __builtin_fabsf(x)
#define floorf(x) __builtin_floorf(x)
#define INFINITY (__builtin_inff())
#define NAN (__builtin_nanf(""))
#endif
