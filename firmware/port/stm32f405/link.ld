/*
 * link.ld - STM32F405xG (RM0090 2.3, memory map; datasheet DS8626): 1 MB of
 * flash at 0x08000000 (aliased at 0 when BOOT0 = 0: the vector table is fetched
 * there), 112 KB SRAM1 + 16 KB SRAM2 contiguous at 0x20000000. The 64 KB of CCM
 * data RAM at 0x10000000 are left free: qemu 7.2's netduinoplus2 does not map
 * them (later versions do), and nothing here needs them. The main stack is at the
 * bottom of SRAM1 (sections.ld).
 */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}

INCLUDE sections.ld
