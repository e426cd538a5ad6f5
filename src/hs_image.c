/* Image description checks and pixel-format facts. */
#include <stdint.h>

#include "hs_internal.h"

/* Indexed by hsart_pixel_format_t, then the entry of an unknown format. */
static const hs_channel_offsets_t formats[] = {
    {0, 1, 2, 3}, /* HSART_PIXEL_RGB888 */
    {2, 1, 0, 3}, /* HSART_PIXEL_BGR888 */
    {0, 1, 2, 4}, /* HSART_PIXEL_RGBA8888 */
    {2, 1, 0, 4}, /* HSART_PIXEL_BGRA8888 */
    {0, 0, 0, 2}, /* HSART_PIXEL_RGB565: a size, no byte offsets */
    {0, 0, 0, 0}, /* unknown */
};

const hs_channel_offsets_t *hs_channel_offsets(hsart_pixel_format_t format)
{
    const unsigned unknown = sizeof formats / sizeof formats[0] - 1u;
    /* An enum may hold any int: compare as unsigned so negatives are refused too. */
    return &formats[(unsigned)format < unknown ? (unsigned)format : unknown];
}

size_t hsart_pixel_size(hsart_pixel_format_t format)
{
    return hs_channel_offsets(format)->size;
}

hsart_status_t hsart_image_validate(const hsart_image_t *image)
{
    size_t pixel_size, row_bytes;

    if (image == NULL || image->data == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    pixel_size = hsart_pixel_size(image->format);
    if (pixel_size == 0) {
        return HSART_ERR_PIXEL_FORMAT;
    }
    if (image->width == 0 || image->height == 0 || image->width > HSART_HS_MAX_IMAGE_SIDE ||
        image->height > HSART_HS_MAX_IMAGE_SIDE) {
        return HSART_ERR_IMAGE_SIZE;
    }
    /* width <= 65535 and pixel_size <= 4: row_bytes < 2^18 cannot overflow. */
    row_bytes = (size_t)image->width * pixel_size;
    if (image->stride < row_bytes) {
        return HSART_ERR_STRIDE;
    }
    /* The last byte read is at (height - 1) * stride + row_bytes - 1. */
    if ((size_t)(image->height - 1u) > (SIZE_MAX - row_bytes) / image->stride) {
        return HSART_ERR_SIZE_OVERFLOW;
    }
    return HSART_OK;
}
