/* link.ld - a generic RV32 memory map (qemu virt: RAM at 0x80000000) for the
 * link-only RISC-V build; .data is not copied (the image is loaded into RAM). */
ENTRY(_start)
MEMORY { RAM (rwx) : ORIGIN = 0x80000000, LENGTH = 8M }
SECTIONS
{
    .text : { *(.text.start) *(.text .text.*) *(.rodata .rodata.* .srodata .srodata.*) } > RAM
    .data : { *(.data .data.* .sdata .sdata.*) } > RAM
    .bss (NOLOAD) : ALIGN(4) { __bss_start = .; *(.bss .bss.* .sbss .sbss.* COMMON) . = ALIGN(4); __bss_end = .; } > RAM
    .stack (NOLOAD) : ALIGN(16) { . += 2048; __stack_top = .; } > RAM
}
