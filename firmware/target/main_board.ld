/*
 * Memory of the main board's soft core inside the Spartan-3 XC3S400.
 *
 * The chip has 16 block RAMs of 18 Kbit (2 KiB of data plus parity each: 32 KiB of
 * data, 36 KiB counting parity). The processor gets 15 of them; the last one (2 KiB)
 * holds the FPGA cores' FIFOs (radio and kicker-link UARTs, 512 B each way); the
 * cores' registers and the hall/encoder capture use flip-flops and distributed RAM.
 *
 *   IMEM  12 block RAMs  24 KiB  code and constants, loaded with the bitstream
 *   DMEM   3 block RAMs   6 KiB  data, bss and a reserved stack that holds the robot
 *                                struct (main()'s frame, about 2 KiB)
 *
 * The link fails when a region overflows or the reserved stack does not fit;
 * tools/fw_image_check.py then checks the worst-case stack depth against
 * __stack_size and rejects any floating-point routine.
 */
OUTPUT_ARCH(riscv)
ENTRY(_start)

MEMORY
{
    IMEM (rx) : ORIGIN = 0x00000000, LENGTH = 24K
    DMEM (rw) : ORIGIN = 0x00010000, LENGTH = 6K
}

__stack_size = 4K;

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
