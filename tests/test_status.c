/* status.c: every status has its own name. */
#include <setjmp.h>
#include <stdarg.h>
#include <limits.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "hsart/status.h"

static const int all_statuses[] = {
    HSART_OK, HSART_IN_PROGRESS, HSART_ERR_NULL_POINTER, HSART_ERR_BUFFER_TOO_SMALL, HSART_ERR_SIZE_OVERFLOW,
    HSART_ERR_PIXEL_FORMAT, HSART_ERR_IMAGE_SIZE, HSART_ERR_STRIDE, HSART_ERR_HUE_BINS, HSART_ERR_SAT_BINS,
    HSART_ERR_GRID, HSART_ERR_STEP, HSART_ERR_ROI, HSART_ERR_HORIZON, HSART_ERR_EMPTY_PATCH, HSART_ERR_NORM,
    HSART_ERR_DIMENSION, HSART_ERR_CHOICE, HSART_ERR_LEARNING_RATE, HSART_ERR_MEMORY_FULL,
    HSART_ERR_DESCRIPTOR_LENGTH, HSART_ERR_NOT_INITIALIZED, HSART_ERR_CAPACITY, HSART_ERR_MAP, HSART_ERR_LOOP_CONFIG, HSART_ERR_FRAME_ORDER, HSART_ERR_NO_CELL,
    HSART_ERR_BAD_MAGIC, HSART_ERR_UNSUPPORTED_VERSION, HSART_ERR_HEADER_LENGTH, HSART_ERR_TRUNCATED,
    HSART_ERR_CRC_MISMATCH, HSART_ERR_CORRUPT, HSART_ERR_FLASH, HSART_ERR_NO_SNAPSHOT, HSART_ERR_FLASH_LAYOUT,
    HSART_ERR_CHANGED,
};
#define COUNT (sizeof all_statuses / sizeof all_statuses[0])

static void names_are_distinct_and_prefixed(void **state)
{
    size_t i, j;
    (void)state;
    for (i = 0; i < COUNT; i++) {
        const char *name = hsart_status_str(all_statuses[i]);
        assert_non_null(name);
#ifdef HSART_NO_ERRMSG
        assert_string_equal(name, "");
#else
        assert_true(strncmp(name, "HSART_", 6) == 0);
        for (j = 0; j < i; j++) {
            assert_string_not_equal(name, hsart_status_str(all_statuses[j]));
        }
#endif
    }
#ifndef HSART_NO_ERRMSG
    assert_string_equal(hsart_status_str(HSART_OK), "HSART_OK");
    assert_string_equal(hsart_status_str(HSART_ERR_STRIDE), "HSART_ERR_STRIDE");
    assert_string_equal(hsart_status_str(HSART_ERR_NULL_POINTER), "HSART_ERR_NULL_POINTER");
    assert_string_equal(hsart_status_str(HSART_ERR_LOOP_CONFIG), "HSART_ERR_LOOP_CONFIG");
    assert_string_equal(hsart_status_str(HSART_ERR_FLASH_LAYOUT), "HSART_ERR_FLASH_LAYOUT");
    assert_string_equal(hsart_status_str(HSART_ERR_CHANGED), "HSART_ERR_CHANGED");
    assert_string_equal(hsart_status_str(HSART_ERR_MAP), "HSART_ERR_MAP");
    assert_string_equal(hsart_status_str(HSART_IN_PROGRESS), "HSART_IN_PROGRESS");
#endif
    (void)j;
}

static void unknown_status_has_a_name(void **state)
{
    (void)state;
#ifndef HSART_NO_ERRMSG
    assert_string_equal(hsart_status_str(-9999), "HSART_ERR_UNKNOWN");
    assert_string_equal(hsart_status_str(7), "HSART_ERR_UNKNOWN");
    assert_string_equal(hsart_status_str(-4), "HSART_ERR_UNKNOWN");   /* gaps between the groups */
    assert_string_equal(hsart_status_str(-60), "HSART_ERR_UNKNOWN");
    assert_string_equal(hsart_status_str(2), "HSART_ERR_UNKNOWN");
    assert_string_equal(hsart_status_str(-255), "HSART_ERR_UNKNOWN"); /* -255 & 0xFF is HSART_IN_PROGRESS's */
    assert_string_equal(hsart_status_str(-256), "HSART_ERR_UNKNOWN"); /* -256 & 0xFF would be 0 */
    assert_string_equal(hsart_status_str(INT_MIN), "HSART_ERR_UNKNOWN");
#else
    assert_string_equal(hsart_status_str(-9999), "");
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(names_are_distinct_and_prefixed),
        cmocka_unit_test(unknown_status_has_a_name),
    };
    return cmocka_run_group_tests_name("status", tests, NULL, NULL);
}
