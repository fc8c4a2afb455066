/*
 * Reset entry of the soft core: set up gp and sp, copy .data from IMEM to DMEM, clear
 * .bss, install the trap handler, run main. A trap or a return from main parks the
 * core; the FPGA watchdog then switches every gate off.
 */
    .section .text.start, "ax"
    .globl _start
    .type _start, @function
_start:
    .option push
    .option norelax
    la gp, __global_pointer$
    .option pop
    la sp, __stack_top
    la t0, trap_park
    csrw mtvec, t0

    la t0, __data_load
    la t1, __data_start
    la t2, __data_end
1:  bgeu t1, t2, 2f
    lw t3, 0(t0)
    sw t3, 0(t1)
    addi t0, t0, 4
    addi t1, t1, 4
    j 1b
2:  la t1, __bss_start
    la t2, __bss_end
3:  bgeu t1, t2, 4f
    sw zero, 0(t1)
    addi t1, t1, 4
    j 3b
4:  call main
    j trap_park
    .size _start, . - _start

    .align 2
    .type trap_park, @function
trap_park:
    wfi
    j trap_park
    .size trap_park, . - trap_park
