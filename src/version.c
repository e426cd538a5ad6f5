/* Version queries, so that a binding can check the ABI it loaded. */
#include "hsart/version.h"

uint32_t hsart_abi_version(void)
{
    return HSART_ABI_VERSION;
}

const char *hsart_version_string(void)
{
    return HSART_VERSION_STRING;
}
