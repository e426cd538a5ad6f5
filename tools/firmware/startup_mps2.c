/*
 * Vector table for QEMU's mps2-an385 (Cortex-M3): the core fetches the
 * initial stack pointer and the reset handler from address 0. The reset
 * handler is newlib's _start (rdimon.specs: semihosting for stdio and exit),
 * which sets up .data/.bss and calls main. Linked with
 * -Wl,--section-start=.vectors=0x0; the rest of the image follows newlib's
 * default layout, in the board's 4 MiB SSRAM at 0.
 */
#include <stdint.h>

extern void _start(void);

/* A fault ends the run under QEMU's timeout rather than silently resetting. */
static void fault(void)
{
    for (;;) {
    }
}

#define STACK_TOP 0x20400000u /* end of the 4 MiB SSRAM at 0x20000000 */

__attribute__((section(".vectors"), used)) static const uintptr_t vectors[16] = {
    STACK_TOP,          (uintptr_t)_start, (uintptr_t)fault, (uintptr_t)fault,
    (uintptr_t)fault,   (uintptr_t)fault,  (uintptr_t)fault, 0,
    0,                  0,                 0,                (uintptr_t)fault,
    (uintptr_t)fault,   0,                 (uintptr_t)fault, (uintptr_t)fault,
};
