/*
 * An outside client: sees only the installed public header, as firmware
 * would, and uses static buffers sized by the public macros. Exits 0 on
 * success, so it needs no test framework (it also runs on bare metal).
 */
#include <hsart/hsart.h>

#define NH 8
#define NS 4
enum { W = 16, H = 12 };

static uint8_t frame[H][W][2]; /* RGB565 */
static uint32_t scratch[HSART_DESCRIBE_SCRATCH_LENGTH(NH, NS)];
static uint16_t descriptor[HSART_DESCRIBE_LENGTH(2, 2, NH, NS)];

int main(void)
{
    hsart_describe_config_t cfg = hsart_describe_config_default();
    hsart_image_t img;
    uint32_t sum = 0;
    size_t i;
    int x, y;

    for (y = 0; y < H; y++) {
        for (x = 0; x < W; x++) {
            uint16_t word = (uint16_t)((x * 2u) << 11 | (y * 5u) << 5 | 31u);
            frame[y][x][0] = (uint8_t)(word & 0xFF);
            frame[y][x][1] = (uint8_t)(word >> 8);
        }
    }
    img.data = frame;
    img.width = W;
    img.height = H;
    img.stride = sizeof frame[0];
    img.format = HSART_PIXEL_RGB565;
    if (hsart_abi_version() != HSART_ABI_VERSION) {
        return 1;
    }
    if (hsart_describe(&img, &cfg, scratch, sizeof scratch / sizeof scratch[0], descriptor,
                       sizeof descriptor / sizeof descriptor[0]) != HSART_OK) {
        return 2;
    }
    for (i = 0; i < NH * NS; i++) {
        sum += descriptor[i];
    }
    /* One patch's 32 elements sum to 65535 within rounding (each within 1/2). */
    if (sum + 16 < 65535u || sum > 65535u + 16) {
        return 3;
    }
    if (hsart_describe(&img, &cfg, scratch, 1, descriptor, 128) != HSART_ERR_BUFFER_TOO_SMALL) {
        return 4;
    }
    return 0;
}
