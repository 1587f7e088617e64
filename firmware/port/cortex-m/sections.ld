/*
 * sections.ld - the output sections of the Cortex-M4F ports, INCLUDEd by each
 * port's link.ld after its MEMORY (regions FLASH and RAM).
 */
ENTRY(Reset_Handler)

/* Main stack, bytes; the control step needs far less (see `make bench-fw`). */
__stack_size = DEFINED(__stack_size) ? __stack_size : 1024;

SECTIONS
{
    .text : ALIGN(4)
    {
        KEEP(*(.vectors))
        KEEP(*(.vectors.irq))
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    .ARM.exidx : ALIGN(4)
    {
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    } > FLASH

    /* At the bottom of RAM: an overflow leaves mapped memory and faults (BusFault,
     * then the safe state) instead of running into .data and .bss. */
    .stack (NOLOAD) : ALIGN(8)
    {
        __stack_bottom = .;
        . += __stack_size;
        . = ALIGN(8);
        __stack_top = .;
    } > RAM

    .data : ALIGN(4)
    {
        __data_start = .;
        *(.data .data.*)
        . = ALIGN(4);
        __data_end = .;
    } > RAM AT > FLASH
    __data_load = LOADADDR(.data);

    .bss (NOLOAD) : ALIGN(4)
    {
        __bss_start = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        __bss_end = .;
    } > RAM

    /DISCARD/ : { *(.note.GNU-stack) *(.comment) }
}
