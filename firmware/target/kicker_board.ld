/*
 * Memory of the kicker board's soft core (the same rv32im core as the main board, in a
 * small FPGA of the Spartan-3 family; docs/kicker.md justifies the budget).
 *
 *   IMEM  4 block RAMs   8 KiB  code and constants, loaded with the bitstream
 *   DMEM  1 block RAM    2 KiB  data, bss and a reserved stack
 *
 * The firmware keeps all of its state in main()'s frame (about 250 B), so DMEM is
 * almost all stack. The link fails when a region overflows; tools/fw_image_check.py
 * checks the worst-case stack against __stack_size and rejects floating point.
 */
OUTPUT_ARCH(riscv)
ENTRY(_start)

MEMORY
{
    IMEM (rx) : ORIGIN = 0x00000000, LENGTH = 8K
    DMEM (rw) : ORIGIN = 0x00010000, LENGTH = 2K
}

__stack_size = 1536;

SECTIONS
{
    .text : {
        KEEP(*(.text.start))
        *(.text .text.*)
    } > IMEM

    .rodata : ALIGN(4) {
        *(.rodata .rodata.* .srodata .srodata.*)
    } > IMEM

    .data : ALIGN(4) {
        __data_start = .;
        __global_pointer$ = . + 0x800;
        *(.sdata .sdata.* .data .data.*)
        . = ALIGN(4);
        __data_end = .;
    } > DMEM AT > IMEM
    __data_load = LOADADDR(.data);

    .bss (NOLOAD) : ALIGN(4) {
        __bss_start = .;
        *(.sbss .sbss.* .bss .bss.* COMMON)
        . = ALIGN(4);
        __bss_end = .;
    } > DMEM

    .stack (NOLOAD) : ALIGN(16) {
        __stack_bottom = .;
        . += __stack_size;
        __stack_top = .;
    } > DMEM

    /DISCARD/ : { *(.eh_frame .eh_frame_hdr .comment .note .note.*) }
}
