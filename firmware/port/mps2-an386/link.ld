/*
 * link.ld - MPS2 AN386 (Cortex-M4F) as qemu-system-arm -M mps2-an386 emulates it.
 *
 * Memory map (qemu hw/arm/mps2.c, ARM AN386): ZBT SSRAM1, 4 MB at 0x00000000,
 * holds code and read-only data (the "flash" of this board: the boot image is
 * loaded there and the vector table is fetched from address 0); ZBT SSRAM2/3,
 * 4 MB at 0x20000000, is data RAM. The budgets of the flash-ready controller
 * (96 KB flash with int16 tables, 2 KB RAM with the stack) are checked by
 * `make bench-fw`, not here, so that the float32 image still links.
 */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

INCLUDE sections.ld
