/*
 * Private to hsart: whether the host's vector unit is used.
 *
 * SSE2 is part of every x86-64 processor, so on x86-64 (and 32-bit x86
 * built with -msse2) the hot loops use it without any runtime detection.
 * Every other target (Cortex-M, RISC-V, Arm Linux) compiles the portable C
 * loops, but for the memory's min-sums on Arm cores with the 32-bit SIMD
 * instructions (__ARM_FEATURE_SIMD32: Cortex-M4, M7, ARMv7-A; art_match.h,
 * art_match8.h), which are all bit-identical: the test suite runs every unit
 * test with HSART_NO_SIMD as well, and the qemu stage runs the Arm loops
 * (armhf) and the portable ones (arm64).
 * A build without vector registers (-mgeneral-regs-only, the kernel's
 * -mno-sse) has no __SSE2__ and gets the portable loops too.
 *
 * AVX2 is not in every x86-64 processor, so its loops are compiled beside
 * the SSE2 ones with the compiler's target attribute and chosen at run time:
 * GCC's and Clang's __builtin_cpu_supports("avx2"), which reads the CPU
 * model the compiler's runtime (libgcc or compiler-rt) records at program
 * start and also requires the OS to save the 256-bit registers. Called
 * before that record exists (from another library's constructor), it reads
 * false and the SSE2 loop runs: slower, the same results. A build with
 * -mavx2 needs no check. Three modules have AVX2 loops: the memory's
 * min-sum (art_match.h), the HS binning and counting (hs_bin_run.h,
 * hs_describe.c) and the sequence matcher's candidate scores (seq.c). HSART_NO_AVX2 leaves AVX2 out (SSE2 stays); the test
 * suite runs those modules' suites (art, loop, seq, tracker, hs_quantize,
 * hs_describe) that way too.
 */
#ifndef HSART_SIMD_H
#define HSART_SIMD_H

#if defined(__SSE2__) && !defined(HSART_NO_SIMD)
#define HSART_SIMD_SSE2 1
#include <emmintrin.h>
#else
#define HSART_SIMD_SSE2 0
#endif

#if HSART_SIMD_SSE2 && !defined(HSART_NO_AVX2) && defined(__GNUC__)
#define HSART_SIMD_AVX2 1
#include <immintrin.h>
#if defined(__AVX2__)
#define hsart_cpu_has_avx2() 1
#else
#define hsart_cpu_has_avx2() (__builtin_cpu_supports("avx2") != 0)
#endif
#else
#define HSART_SIMD_AVX2 0
#endif

/* Arm's 32-bit SIMD instructions (USADA8, USUB16, SEL and kin: Cortex-M4, M7, M33 with DSP, ARMv7-A), used
 * by the 16- and 8-bit min-sums (art_match.h, art_match8.h); every core that has them has them, no runtime
 * check. */
#if !HSART_SIMD_SSE2 && defined(__ARM_FEATURE_SIMD32) && __ARM_FEATURE_SIMD32 && !defined(HSART_NO_SIMD)
#define HSART_SIMD_ARM32 1
#include <arm_acle.h>
#else
#define HSART_SIMD_ARM32 0
#endif

#endif /* HSART_SIMD_H */
