/*
 * Thread safety: the core has no writable global state, so two instances
 * (each with its own buffers) may run in two threads at once. Two pipelines
 * (describe, memory, loop, blob) run in parallel give exactly what they give
 * one after the other.
 */
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "hsart/hsart.h"

enum { W = 64, H = 48, FRAMES = 300, CAP = 256, DIM = 128 };

typedef struct job {
    uint32_t seed;
    uint8_t image[H][W][3];
    uint32_t scratch[32];
    uint16_t descriptor[DIM];
    uint16_t weights[HSART_ART_WEIGHTS_LENGTH(DIM, CAP)];
    hsart_cell_t cells[CAP];
    hsart_loop_cell_t runs[CAP];
    uint8_t blob[HSART_PERSIST_BLOB_SIZE(DIM, CAP)];
    uint32_t digest; /* FNV-1a of every result */
    int failures;
} job_t;

static void mix(job_t *j, uint32_t v)
{
    j->digest = (j->digest ^ v) * 16777619u;
}

static void *run_job(void *arg)
{
    job_t *j = (job_t *)arg;
    hsart_describe_config_t dc = hsart_describe_config_default();
    hsart_art_config_t ac = hsart_art_config_default();
    hsart_loop_config_t lc = hsart_loop_config_default();
    hsart_image_t img = {j->image, W, H, W * 3, HSART_PIXEL_RGB888};
    hsart_art_t art;
    hsart_loop_t loop;
    hsart_art_result_t r;
    hsart_loop_decision_t d;
    uint32_t s = j->seed, t, x, y;
    size_t n = 0;

    j->digest = 2166136261u;
    ac.capacity = CAP;
    ac.vigilance = 60000;
    j->failures += hsart_art_init(&art, &ac, j->weights, sizeof j->weights / 2, j->cells, CAP) != HSART_OK;
    j->failures += hsart_loop_init(&loop, &lc, j->runs, CAP) != HSART_OK;
    for (t = 0; t < FRAMES; t++) {
        /* A scene that drifts through a few palettes, so that places recur. */
        uint32_t palette = (t / 7u) % 9u;
        for (y = 0; y < H; y++) {
            for (x = 0; x < W; x++) {
                s = s * 1664525u + 1013904223u;
                j->image[y][x][0] = (uint8_t)(palette * 28u + (s >> 28));
                j->image[y][x][1] = (uint8_t)((x * 4u + palette * 40u) ^ (s >> 29));
                j->image[y][x][2] = (uint8_t)(y * 5u + (s >> 30));
            }
        }
        j->failures += hsart_describe(&img, &dc, j->scratch, 32, j->descriptor, DIM) != HSART_OK;
        j->failures += hsart_art_present(&art, j->descriptor, DIM, true, &r) != HSART_OK;
        j->failures += hsart_loop_update(&loop, &r, &d) != HSART_OK;
        mix(j, (uint32_t)r.cell);
        mix(j, r.match);
        mix(j, d.loop ? d.matched_frame : 0xFFFFu);
    }
    j->failures += hsart_persist_save(&art, j->blob, sizeof j->blob, &n) != HSART_OK;
    mix(j, hsart_crc32(0, j->blob, n));
    mix(j, art.count);
    return NULL;
}

static job_t jobs[2], alone[2];

static void parallel_equals_sequential(void **state)
{
    pthread_t threads[2];
    int k;
    (void)state;
    for (k = 0; k < 2; k++) {
        alone[k].seed = 11u + 7u * (uint32_t)k;
        run_job(&alone[k]);
        assert_int_equal(alone[k].failures, 0);
    }
    assert_int_not_equal(alone[0].digest, alone[1].digest); /* the two jobs do differ */
    for (k = 0; k < 2; k++) {
        jobs[k].seed = alone[k].seed;
        assert_int_equal(pthread_create(&threads[k], NULL, run_job, &jobs[k]), 0);
    }
    for (k = 0; k < 2; k++) {
        assert_int_equal(pthread_join(threads[k], NULL), 0);
        assert_int_equal(jobs[k].failures, 0);
        assert_int_equal(jobs[k].digest, alone[k].digest);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(parallel_equals_sequential)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
