/*
 * The vector table of a Cortex-M: the core reads the initial stack pointer
 * and the reset handler from address 0. The reset handler enables the FPU
 * on a core that has one (Cortex-M4F, M7: the FPU is off at reset and the
 * first floating-point instruction, newlib's own, would fault), then runs
 * newlib's _start (--specs=rdimon.specs: semihosting for printf and exit),
 * which sets up .data and .bss and calls main. hsart itself uses no
 * floating point. Link with -Wl,--section-start=.vectors=0x0
 * to put it at 0 and, with --gc-sections, -Wl,--undefined=vectors to keep it:
 * nothing refers to it, so the linker would drop it and the core would lock
 * up ("Lockup: can't escalate 3 to HardFault" on QEMU).
 */
#include <stdint.h>

extern void _start(void);

static void reset(void)
{
#if defined(__ARM_FP)
    /* CPACR (0xE000ED88): full access to coprocessors 10 and 11, the FPU. */
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20;
    __asm volatile("dsb\n\tisb" ::: "memory");
#endif
    _start();
}

/* A fault stops here (under QEMU: until the timeout) rather than resetting. */
static void fault(void)
{
    for (;;) {
    }
}

#define STACK_TOP 0x20400000u /* mps2-an385 and an386: the end of the 4 MiB SSRAM at 0x20000000 */

__attribute__((section(".vectors"), used)) const uintptr_t vectors[16] = {
    STACK_TOP,        (uintptr_t)reset,  (uintptr_t)fault, (uintptr_t)fault,
    (uintptr_t)fault, (uintptr_t)fault,  (uintptr_t)fault, 0,
    0,                0,                 0,                (uintptr_t)fault,
    (uintptr_t)fault, 0,                 (uintptr_t)fault, (uintptr_t)fault,
};
