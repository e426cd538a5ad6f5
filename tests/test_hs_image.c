/* hs_image.c: image checks and pixel sizes. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "hsart/hs.h"

static void pixel_sizes(void **state)
{
    (void)state;
    assert_int_equal(hsart_pixel_size(HSART_PIXEL_RGB888), 3);
    assert_int_equal(hsart_pixel_size(HSART_PIXEL_BGR888), 3);
    assert_int_equal(hsart_pixel_size(HSART_PIXEL_RGBA8888), 4);
    assert_int_equal(hsart_pixel_size(HSART_PIXEL_BGRA8888), 4);
    assert_int_equal(hsart_pixel_size(HSART_PIXEL_RGB565), 2);
    assert_int_equal(hsart_pixel_size((hsart_pixel_format_t)99), 0);
}

static void validation(void **state)
{
    static const uint8_t px[64];
    hsart_image_t img = {px, 4, 4, 12, HSART_PIXEL_RGB888};
    (void)state;
    assert_int_equal(hsart_image_validate(&img), HSART_OK);
    assert_int_equal(hsart_image_validate(NULL), HSART_ERR_NULL_POINTER);
    img.data = NULL;
    assert_int_equal(hsart_image_validate(&img), HSART_ERR_NULL_POINTER);
    img.data = px;
    img.format = (hsart_pixel_format_t)5;
    assert_int_equal(hsart_image_validate(&img), HSART_ERR_PIXEL_FORMAT);
    img.format = HSART_PIXEL_RGB888;
    img.width = 0;
    assert_int_equal(hsart_image_validate(&img), HSART_ERR_IMAGE_SIZE);
    img.width = 4;
    img.height = 0;
    assert_int_equal(hsart_image_validate(&img), HSART_ERR_IMAGE_SIZE);
    img.height = HSART_HS_MAX_IMAGE_SIDE + 1;
    assert_int_equal(hsart_image_validate(&img), HSART_ERR_IMAGE_SIZE);
    img.height = 4;
    img.stride = 11;
    assert_int_equal(hsart_image_validate(&img), HSART_ERR_STRIDE);
    img.format = HSART_PIXEL_RGBA8888;
    img.stride = 12;
    assert_int_equal(hsart_image_validate(&img), HSART_ERR_STRIDE);
    img.format = HSART_PIXEL_RGB565;
    img.stride = 8;
    assert_int_equal(hsart_image_validate(&img), HSART_OK);
}

/* The last byte's offset (height - 1) * stride + row bytes must fit in size_t. */
static void stride_overflow(void **state)
{
    static const uint8_t px[4];
    hsart_image_t img = {px, 1, 3, SIZE_MAX / 2, HSART_PIXEL_RGB888};
    (void)state;
    assert_int_equal(hsart_image_validate(&img), HSART_ERR_SIZE_OVERFLOW);
    img.height = 2;
    img.stride = SIZE_MAX - 2; /* (2-1) * stride + 3 = SIZE_MAX + 1 */
    assert_int_equal(hsart_image_validate(&img), HSART_ERR_SIZE_OVERFLOW);
    img.stride = SIZE_MAX - 3; /* last byte at SIZE_MAX - 1: representable */
    assert_int_equal(hsart_image_validate(&img), HSART_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pixel_sizes),
        cmocka_unit_test(validation),
        cmocka_unit_test(stride_overflow),
    };
    return cmocka_run_group_tests_name("hs_image", tests, NULL, NULL);
}
