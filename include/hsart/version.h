/**
 * @file version.h
 * @brief Library version and ABI version.
 */
#ifndef HSART_VERSION_H
#define HSART_VERSION_H

#include "hsart/api.h"

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The one place the version number is written: meson.build reads these three
 * lines (tools/version.py), and the Python package takes its version from
 * meson and from this library. */
/** Major version: changes that break a caller. */
#define HSART_VERSION_MAJOR 0
/** Minor version. */
#define HSART_VERSION_MINOR 3
/** Patch version. */
#define HSART_VERSION_PATCH 0
/** @cond */
#define HSART_VERSION_TEXT_(x) #x
#define HSART_VERSION_TEXT(x) HSART_VERSION_TEXT_(x)
/** @endcond */
/** The version as text, "MAJOR.MINOR.PATCH", made from the three numbers above. */
#define HSART_VERSION_STRING \
    HSART_VERSION_TEXT(HSART_VERSION_MAJOR) "." HSART_VERSION_TEXT(HSART_VERSION_MINOR) "." HSART_VERSION_TEXT(HSART_VERSION_PATCH)

/**
 * ABI version: bumped whenever a public struct layout, a function signature
 * or a status value changes. The Python shim refuses a library whose
 * hsart_abi_version() differs from the one it was written for.
 */
#define HSART_ABI_VERSION 3

/** @brief HSART_ABI_VERSION of the compiled library. @return that number */
HSART_API uint32_t hsart_abi_version(void);

/** @brief HSART_VERSION_STRING of the compiled library. @return that string, static */
HSART_API const char *hsart_version_string(void);

#ifdef __cplusplus
}
#endif

#endif /* HSART_VERSION_H */
