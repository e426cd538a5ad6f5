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

/** Major version: changes that break a caller. */
#define HSART_VERSION_MAJOR 0
/** Minor version. */
#define HSART_VERSION_MINOR 3
/** Patch version. */
#define HSART_VERSION_PATCH 0
/** The version as text, "MAJOR.MINOR.PATCH". */
#define HSART_VERSION_STRING "0.3.0"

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
