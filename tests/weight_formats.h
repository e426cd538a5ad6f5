/*
 * The weight formats the library under test keeps: both, or HSART_WEIGHT_BITS's alone (options.h). A suite
 * compiled with the library's HSART_WEIGHT_BITS runs the parts of the format kept, and expects the other
 * refused (tests/meson.build's _w16 and _w8 variants).
 */
#ifndef HSART_TESTS_WEIGHT_FORMATS_H
#define HSART_TESTS_WEIGHT_FORMATS_H

#ifdef HSART_WEIGHT_BITS
#define TEST_KEEPS_16 (HSART_WEIGHT_BITS == 16)
#define TEST_KEEPS_8 (HSART_WEIGHT_BITS == 8)
#else
#define TEST_KEEPS_16 1
#define TEST_KEEPS_8 1
#endif

#endif /* HSART_TESTS_WEIGHT_FORMATS_H */
