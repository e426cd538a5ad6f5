/* Private to hsart: the compiler attributes the library uses, empty where the compiler has none. */
#ifndef HSART_COMPILER_H
#define HSART_COMPILER_H

/* Keeps a helper out of line: its buffers out of its caller's frame, where the caller then calls deeper
 * (the stack budget, 512 B, is for the deepest path), or its loop's values in registers of its own. */
#if defined(__GNUC__)
#define HSART_NOINLINE __attribute__((noinline))
#else
#define HSART_NOINLINE
#endif

#endif /* HSART_COMPILER_H */
