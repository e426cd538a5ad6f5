/* Sequence matching over view cells (include/hsart/seq.h). */
#include <stdint.h>
#include <string.h>

#include "hsart/seq.h"

hsart_seq_config_t hsart_seq_config_default(void)
{
    hsart_seq_config_t c;
    memset(&c, 0, sizeof c);
    c.length = 12;
    c.exclusion_frames = 10;
    c.min_score = 512; /* 2.0 mean absolute deviations above the mean */
    c.cell_mean_window = 256;
    return c;
}

hsart_status_t hsart_seq_init(hsart_seq_t *seq, const hsart_seq_config_t *config, int16_t *rows, size_t rows_len,
                              hsart_seq_cell_t *cell_means, size_t cell_means_len, uint32_t cells,
                              uint32_t *history, uint32_t frames)
{
    if (seq == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    memset(seq, 0, sizeof *seq);
    if (config == NULL || history == NULL || ((rows == NULL || cell_means == NULL) && cells > 0)) {
        return HSART_ERR_NULL_POINTER;
    }
    if (config->length == 0 || config->length > HSART_SEQ_MAX_LENGTH || config->exclusion_frames > 0x80000000u ||
        config->cell_mean_window > HSART_SEQ_MAX_CELL_MEAN_WINDOW) {
        return HSART_ERR_LOOP_CONFIG;
    }
    if (cells > HSART_ART_MAX_CAPACITY || frames == 0) {
        return HSART_ERR_CAPACITY;
    }
    /* length <= 64 and cells < 2^31: the product fits 64 bits; compare with size_t. */
    if ((uint64_t)config->length * cells > SIZE_MAX / sizeof(int16_t)) {
        return HSART_ERR_SIZE_OVERFLOW;
    }
    if (rows_len < HSART_SEQ_ROWS_LENGTH(config->length, cells) || cell_means_len < cells) {
        return HSART_ERR_BUFFER_TOO_SMALL;
    }
    seq->config = *config;
    seq->rows = rows;
    seq->cell_means = cell_means;
    seq->cells = cells;
    seq->history = history;
    seq->frames = frames;
    seq->initialized = HSART_SEQ_INITIALIZED;
    return HSART_OK;
}

hsart_status_t hsart_seq_reset(hsart_seq_t *seq)
{
    if (seq == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (seq->initialized != HSART_SEQ_INITIALIZED) {
        return HSART_ERR_NOT_INITIALIZED;
    }
    seq->seen = 0;
    seq->start = 0;
    seq->next = 0;
    seq->cells_seen = 0;
    return HSART_OK;
}

static int16_t clamp_int16(int32_t x)
{
    return (int16_t)(x > INT16_MAX ? INT16_MAX : x < INT16_MIN ? INT16_MIN : x);
}

/* Row `row` <- the scores centred on their mean, over their mean absolute deviation, Q8. */
static void normalize(int16_t *row, const uint16_t *scores, uint32_t n)
{
    uint64_t sum = 0, dev = 0;
    uint32_t j, mean, mad;
    for (j = 0; j < n; j++) {
        sum += scores[j];
    }
    mean = n ? (uint32_t)(sum / n) : 0; /* <= 65535 */
    for (j = 0; j < n; j++) {
        dev += scores[j] >= mean ? scores[j] - mean : mean - scores[j];
    }
    mad = n ? (uint32_t)(dev / n) : 0;
    if (mad == 0) {
        mad = 1;
    }
    for (j = 0; j < n; j++) {
        /* |s - mean| * 256 < 2^24: int32. */
        int32_t z = (((int32_t)scores[j] - (int32_t)mean) * HSART_SEQ_ONE) / (int32_t)mad;
        row[j] = clamp_int16(z);
    }
}

/*
 * Centre row[j] on cell j's mean of the earlier frames, then fold the
 * uncentred value into that mean (seq.h, Formats). Cells beyond cells_seen
 * appear here for the first time and start from an empty mean.
 */
static void centre_on_cells(hsart_seq_t *seq, int16_t *row, uint32_t n)
{
    const uint32_t window = seq->config.cell_mean_window;
    uint32_t j;
    for (; seq->cells_seen < n; seq->cells_seen++) {
        seq->cell_means[seq->cells_seen].mean = 0;
        seq->cell_means[seq->cells_seen].frames = 0;
    }
    for (j = 0; j < n; j++) {
        hsart_seq_cell_t *cell = &seq->cell_means[j];
        const int32_t z = row[j];
        /* 1..window. A mean made of values |z * 256| <= 2^23 stays within them; the
         * clamp only matters for a buffer changed by hand, and keeps the
         * arithmetic below inside int32 whatever it holds. */
        const uint32_t frames = cell->frames < window ? cell->frames + 1u : window;
        const int32_t mean = cell->mean > (1 << 23) ? (1 << 23) : cell->mean < -(1 << 23) ? -(1 << 23) : cell->mean;
        /* floor(mean / 256) by a shift of the mean made non-negative (C99's >>
         * of a negative value is implementation-defined): 2^23 / 256 = 32768. */
        const int32_t centred = z - ((int32_t)((uint32_t)(mean + (1 << 23)) >> 8) - 32768);
        cell->frames = frames;
        cell->mean = mean + (z * 256 - mean) / (int32_t)frames;
        row[j] = clamp_int16(centred);
    }
}

hsart_status_t hsart_seq_update(hsart_seq_t *seq, const hsart_art_result_t *result, const uint16_t *scores,
                                uint32_t scored, hsart_seq_decision_t *decision)
{
    uint32_t t, k, i, m, lowest, reach, slot, slot_m;
    int32_t best = INT32_MIN;
    uint32_t best_m = HSART_SEQ_NO_FRAME;

    if (seq == NULL || result == NULL || decision == NULL || (scores == NULL && scored > 0)) {
        return HSART_ERR_NULL_POINTER;
    }
    if (seq->initialized != HSART_SEQ_INITIALIZED || seq->config.length == 0 ||
        seq->config.length > HSART_SEQ_MAX_LENGTH || seq->frames == 0) {
        return HSART_ERR_NOT_INITIALIZED;
    }
    if (result->cell < 0) {
        return HSART_ERR_DESCRIPTOR_LENGTH;
    }
    if ((uint32_t)result->cell >= seq->cells || scored > seq->cells || (uint32_t)result->cell >= scored) {
        return HSART_ERR_CAPACITY;
    }
    t = result->frame;
    if (seq->seen > 0 && t != seq->next) {
        return HSART_ERR_LOOP_CONFIG;
    }
    if (t == UINT32_MAX) {
        return HSART_ERR_SIZE_OVERFLOW; /* next would wrap */
    }
    if (seq->seen == 0) {
        seq->start = t;
    }

    k = seq->config.length;
    slot = t % k;
    normalize(seq->rows + (size_t)slot * seq->cells, scores, scored);
    if (seq->config.cell_mean_window > 0) {
        centre_on_cells(seq, seq->rows + (size_t)slot * seq->cells, scored);
    }
    seq->scored[slot] = scored;
    seq->history[t % seq->frames] = (uint32_t)result->cell;
    seq->next = t + 1;
    seq->seen += seq->seen < UINT32_MAX;

    memset(decision, 0, sizeof *decision);
    decision->frame = t;
    decision->best_frame = HSART_SEQ_NO_FRAME;
    decision->matched_frame = HSART_SEQ_NO_FRAME;
    decision->best_score = INT32_MIN;

    /* Frames still in the history: [lowest, t]. Candidates: [lowest, t - exclusion). */
    reach = seq->seen < seq->frames ? seq->seen : seq->frames;
    lowest = t + 1 - reach;
    if (t - lowest <= seq->config.exclusion_frames) {
        return HSART_OK;
    }
    /* The row of frame t - i and the history slot of frame m - i are stepped
     * back, not divided for: the inner loop runs history x length times per
     * frame, and a Cortex-M0 has no divider. */
    slot_m = lowest % seq->frames;
    for (m = lowest; m < t - seq->config.exclusion_frames; m++) {
        int32_t q = 0; /* |q| <= 64 * 32768 < 2^22 */
        uint32_t row = slot, h = slot_m;
        for (i = 0; i < k && i <= m - lowest && i <= t - seq->start; i++) {
            const uint32_t cell = seq->history[h]; /* the cell of frame m - i, row of frame t - i */
            if (cell < seq->scored[row]) {
                q += seq->rows[(size_t)row * seq->cells + cell];
            }
            row = row == 0 ? k - 1u : row - 1u;
            h = h == 0 ? seq->frames - 1u : h - 1u;
        }
        if (q > best) { /* ties: the earliest frame */
            best = q;
            best_m = m;
        }
        slot_m = slot_m + 1u == seq->frames ? 0 : slot_m + 1u;
    }
    if (best_m != HSART_SEQ_NO_FRAME) {
        /* floor(q / k), toward minus infinity. */
        int32_t mean = best >= 0 ? best / (int32_t)k : -((-best + (int32_t)k - 1) / (int32_t)k);
        decision->best_frame = best_m;
        decision->best_score = mean;
        decision->loop = mean >= seq->config.min_score;
        decision->matched_frame = decision->loop ? best_m : HSART_SEQ_NO_FRAME;
    }
    return HSART_OK;
}
