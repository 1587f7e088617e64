/*
 * start.S - reset entry of the RISC-V port (qemu -M virt -bios none: the reset ROM
 * jumps to 0x80000000, machine mode, hart 0; a real RV32IMAFC part the same way).
 *   1. gp for the linker's gp-relative data, sp;
 *   2. mtvec: every trap (exception or interrupt: none is enabled) enters
 *      rv_trap, which reports mcause through board_safe_state;
 *   3. the FPU: mstatus.FS = Initial (01); with FS = Off the first float
 *      instruction traps as illegal. fcsr = 0: round to nearest, no flags;
 *   4. .bss zeroed (the loader put .data in RAM already), main, then
 *      board_exit(main's status) through the virt test device.
 */
    .section .text.start
    .globl _start
_start:
    .option push
    .option norelax
    la gp, __global_pointer$
    .option pop
    la sp, __stack_top
    la t0, trap_entry
    csrw mtvec, t0
    li t0, 0x2000          /* mstatus.FS (bits 13..14) = 01, Initial */
    csrs mstatus, t0
    fscsr zero
    la t0, __bss_start
    la t1, __bss_end
1:  bgeu t0, t1, 2f
    sw zero, 0(t0)
    addi t0, t0, 4
    j 1b
2:  call main
    call board_exit        /* a0: main's status; does not return */
3:  j 3b

    .align 2               /* mtvec direct mode: 4-byte aligned */
trap_entry:
    la sp, __stack_top     /* a trap is the end of the run: a fresh stack for the report */
    csrr a0, mcause
    csrr a1, mepc
    call rv_trap
4:  j 4b
