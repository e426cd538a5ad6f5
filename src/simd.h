/*
 * Private to hsart: whether the host's vector unit is used.
 *
 * SSE2 is part of every x86-64 processor, so on x86-64 (and 32-bit x86
 * built with -msse2) the hot loops use it without any runtime detection.
 * Every other target (Cortex-M, RISC-V, Arm Linux) compiles the portable C
 * loops, which are bit-identical: the test suite runs every unit test with
 * HSART_NO_SIMD as well, and the qemu stage runs the portable loops on Arm.
 * A build without vector registers (-mgeneral-regs-only, the kernel's
 * -mno-sse) has no __SSE2__ and gets the portable loops too.
 */
#ifndef HSART_SIMD_H
#define HSART_SIMD_H

#if defined(__SSE2__) && !defined(HSART_NO_SIMD)
#define HSART_SIMD_SSE2 1
#include <emmintrin.h>
#else
#define HSART_SIMD_SSE2 0
#endif

#endif /* HSART_SIMD_H */
