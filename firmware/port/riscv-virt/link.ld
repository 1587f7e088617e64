/* link.ld - RV32 on qemu virt: RAM at 0x80000000, where -bios none starts the
 * hart and -kernel loads the image (so .data is not copied). */
ENTRY(_start)
MEMORY { RAM (rwx) : ORIGIN = 0x80000000, LENGTH = 8M }
SECTIONS
{
    .text : { *(.text.start) *(.text .text.*) *(.rodata .rodata.* .srodata .srodata.*) } > RAM
    .data : { *(.data .data.*) __global_pointer$ = . + 0x800; *(.sdata .sdata.*) } > RAM
    .bss (NOLOAD) : ALIGN(4) { __bss_start = .; *(.sbss .sbss.* .bss .bss.* COMMON) . = ALIGN(4); __bss_end = .; } > RAM
    .stack (NOLOAD) : ALIGN(16) { __stack_bottom = .; . += 1024; __stack_top = .; } > RAM
}
