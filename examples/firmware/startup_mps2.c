/*
 * Vector table for QEMU's mps2-an385 (Cortex-M3) and mps2-an386 (Cortex-M4):
 * the core fetches the initial stack pointer and the reset handler from
 * address 0. The reset handler turns the FPU on where the build targets one
 * (a Cortex-M4F starts with it off, and newlib's first floating-point
 * instruction would fault), then runs newlib's _start (rdimon.specs:
 * semihosting for stdio and exit), which sets up .data/.bss and calls main.
 * Linked with
 * -Wl,--section-start=.vectors=0x0; the rest of the image follows newlib's
 * default layout, in the board's 4 MiB SSRAM at 0.
 */
#include <stdint.h>

extern void _start(void);

static void reset(void)
{
#if defined(__ARM_FP)
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20; /* CPACR: coprocessors 10 and 11, the FPU */
    __asm volatile("dsb\n\tisb" ::: "memory");
#endif
    _start();
}

/* A fault ends the run under QEMU's timeout rather than silently resetting. */
static void fault(void)
{
    for (;;) {
    }
}

#define STACK_TOP 0x20400000u /* end of the 4 MiB SSRAM at 0x20000000 (both boards) */

__attribute__((section(".vectors"), used)) static const uintptr_t vectors[16] = {
    STACK_TOP,          (uintptr_t)reset,  (uintptr_t)fault, (uintptr_t)fault,
    (uintptr_t)fault,   (uintptr_t)fault,  (uintptr_t)fault, 0,
    0,                  0,                 0,                (uintptr_t)fault,
    (uintptr_t)fault,   0,                 (uintptr_t)fault, (uintptr_t)fault,
};
