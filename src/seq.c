/* Sequence matching over view cells (include/hsart/seq.h). */
#include <stdint.h>
#include <string.h>

#include "hsart/seq.h"
#include "div_internal.h"
#include "seq_internal.h"

/* The default slopes: 0.8 to 1.25 reference frames per query frame, 1.0 among them. */
static const uint16_t default_slopes[] = {205, 228, 256, 288, 320};

hsart_seq_config_t hsart_seq_config_default(void)
{
    hsart_seq_config_t c;
    uint32_t i;
    memset(&c, 0, sizeof c);
    c.length = 12;
    c.exclusion_frames = 10;
    c.min_score = 1536; /* 6.0 mean absolute deviations above the candidates' mean */
    c.cell_mean_window = 256;
    c.min_candidates = 22;
    c.peak_drop = 26; /* 0.1 */
    c.slope_count = (uint32_t)(sizeof default_slopes / sizeof default_slopes[0]);
    for (i = 0; i < c.slope_count; i++) {
        c.slopes[i] = default_slopes[i];
    }
    return c;
}

static bool config_is_valid(const hsart_seq_config_t *c)
{
    uint32_t i;
    if (c->length == 0 || c->length > HSART_SEQ_MAX_LENGTH || c->exclusion_frames > 0x80000000u ||
        c->cell_mean_window > HSART_SEQ_MAX_CELL_MEAN_WINDOW || c->min_candidates < 2 ||
        c->min_candidates > 0x80000000u || c->peak_drop > HSART_SEQ_ONE || c->slope_count == 0 ||
        c->slope_count > HSART_SEQ_MAX_SLOPES) {
        return false;
    }
    for (i = 0; i < c->slope_count; i++) {
        if (c->slopes[i] == 0 || c->slopes[i] > HSART_SEQ_MAX_SLOPE) {
            return false;
        }
    }
    return true;
}

hsart_status_t hsart_seq_init(hsart_seq_t *seq, const hsart_seq_config_t *config, uint32_t capacity,
                              uint32_t history_frames, int16_t *rows, size_t rows_len, hsart_seq_cell_t *cell_means,
                              size_t cell_means_len, uint32_t *history, size_t history_words,
                              int32_t *candidate_scores, size_t candidate_scores_len)
{
    if (seq == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    memset(seq, 0, sizeof *seq);
    if (config == NULL || history == NULL || candidate_scores == NULL ||
        ((rows == NULL || cell_means == NULL) && capacity > 0)) {
        return HSART_ERR_NULL_POINTER;
    }
    if (!config_is_valid(config)) {
        return HSART_ERR_LOOP_CONFIG;
    }
    if (capacity > HSART_ART_MAX_CAPACITY || history_frames == 0) {
        return HSART_ERR_CAPACITY;
    }
    /* length <= 64 and capacity < 2^31: the product fits 64 bits; compare with size_t. */
    if ((uint64_t)config->length * capacity > SIZE_MAX / sizeof(int16_t)) {
        return HSART_ERR_SIZE_OVERFLOW;
    }
    if (rows_len < HSART_SEQ_ROWS_LENGTH(config->length, capacity) || cell_means_len < capacity ||
        history_words < HSART_SEQ_HISTORY_WORDS(capacity, history_frames) || candidate_scores_len < history_frames) {
        return HSART_ERR_BUFFER_TOO_SMALL;
    }
    seq->config = *config;
    seq->rows = rows;
    seq->cell_means = cell_means;
    seq->capacity = capacity;
    seq->history = history;
    seq->history_width = HSART_SEQ_HISTORY_WIDTH(capacity);
    seq->candidate_scores = candidate_scores;
    seq->history_frames = history_frames;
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

/* floor(a / b) for b > 0, toward minus infinity. */
static int32_t floor_div(int32_t a, int32_t b)
{
    return a >= 0 ? a / b : -(int32_t)(((0u - (uint32_t)a) + (uint32_t)b - 1u) / (uint32_t)b); /* 0u - a: |a| */
}

/* Row `row` <- the scores centred on their mean, over their mean absolute deviation, Q8. */
static void normalize(int16_t *row, const uint16_t *scores, uint32_t n)
{
    uint64_t sum = 0, dev = 0;
    uint32_t j, mean, mad;
    for (j = 0; j < n; j++) {
        sum += scores[j];
    }
    mean = n ? hsart_div_small(sum, n, 17u) : 0; /* <= 65535 */
    for (j = 0; j < n; j++) {
        dev += scores[j] >= mean ? scores[j] - mean : mean - scores[j];
    }
    mad = n ? hsart_div_small(dev, n, 17u) : 0;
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

/*
 * Q(t, m) for the candidate m, whose history slot is slot_m: the best over
 * the slopes of the sum along the trajectory (seq.h). The row of frame
 * t - i is stepped back, not divided for, and the reference's slot is found
 * by one conditional add: the loop runs history x length x slopes times per
 * frame, and a Cortex-M0 has no divider.
 */
static int32_t candidate_score(const hsart_seq_t *seq, uint32_t t, uint32_t m, uint32_t lowest, uint32_t slot,
                               uint32_t slot_m)
{
    const uint32_t k = seq->config.length;
    const uint32_t back = m - lowest; /* the reference may go back at most this far */
    const uint32_t queries = t - seq->start; /* ... and the query at most this far */
    int32_t best = INT32_MIN;
    uint32_t v;
    for (v = 0; v < seq->config.slope_count; v++) {
        const uint32_t slope = seq->config.slopes[v];
        int32_t q = 0; /* |q| <= 64 * 32768 = 2^21 */
        uint32_t row = slot, i, step = 128; /* step = slope * i + 128: off(i) = step >> 8 */
        for (i = 0; i < k && i <= queries; i++, step += slope) {
            const uint32_t off = step >> 8;
            uint32_t h, cell;
            if (off > back) {
                break; /* older than the history: this term and the later ones are 0 */
            }
            h = slot_m >= off ? slot_m - off : slot_m + seq->history_frames - off;
            cell = hsart_seq_history_get(seq, h); /* the cell of frame m - off, row of frame t - i */
            if (cell < seq->scored[row]) {
                q += seq->rows[(size_t)row * seq->capacity + cell];
            }
            row = row == 0 ? k - 1u : row - 1u;
        }
        if (q > best) {
            best = q;
        }
    }
    return best;
}

/*
 * The decision over the n candidate scores Q (seq.h): the best, its scale
 * against the others, and the middle of its peak.
 */
static void decide(const hsart_seq_t *seq, const int32_t *q, uint32_t n, uint32_t lowest,
                   hsart_seq_decision_t *decision)
{
    const uint32_t k = seq->config.length;
    uint32_t m, best_m = 0, lo, hi;
    int64_t sum = 0;
    uint64_t dev = 0;
    int32_t mean, mad, limit;
    uint32_t score;
    if (n == 0 || k == 0) {
        return; /* not reached: n >= min_candidates >= 2 and 1 <= length (config_is_valid) */
    }
    for (m = 0; m < n; m++) {
        sum += q[m];
        if (q[m] > q[best_m]) { /* ties: the earliest */
            best_m = m;
        }
    }
    /* mean = floor(sum / n), within the range of q */
    mean = sum >= 0 ? (int32_t)hsart_div_small((uint64_t)sum, n, 24u)
                    : -(int32_t)hsart_div_small((uint64_t)-sum + n - 1u, n, 24u);
    for (m = 0; m < n; m++) {
        dev += (uint32_t)(q[m] >= mean ? q[m] - mean : mean - q[m]); /* < 2^22 */
    }
    mad = (int32_t)hsart_div_small(dev, n, 24u); /* < 2^22: means and deviations of Q are below 2^23 */
    if (mad == 0) {
        mad = 1;
    }
    /* limit = Q_best - floor((Q_best - mean) * peak_drop / 256): (Q_best - mean) < 2^22, times 256 < 2^30. */
    limit = q[best_m] - (int32_t)(((uint32_t)(q[best_m] - mean) * seq->config.peak_drop) >> 8);
    lo = best_m;
    hi = best_m;
    while (lo > 0 && best_m - lo < k && q[lo - 1] >= limit) {
        lo--;
    }
    while (hi + 1 < n && hi - best_m < k && q[hi + 1] >= limit) {
        hi++;
    }
    score = (uint32_t)(q[best_m] - mean) * (uint32_t)HSART_SEQ_ONE / (uint32_t)mad; /* < 2^30 */
    decision->best_frame = lowest + lo + (hi - lo) / 2;
    decision->best_score = (int32_t)score;
    decision->sequence_score = floor_div(q[best_m], (int32_t)k);
    decision->loop = decision->best_score >= seq->config.min_score;
    decision->matched_frame = decision->loop ? decision->best_frame : HSART_SEQ_NO_FRAME;
}

hsart_status_t hsart_seq_update(hsart_seq_t *seq, const hsart_art_result_t *result, const uint16_t *scores,
                                uint32_t scored, hsart_seq_decision_t *decision)
{
    uint32_t t, m, n, lowest, reach, slot, slot_m;

    if (seq == NULL || result == NULL || decision == NULL || (scores == NULL && scored > 0)) {
        return HSART_ERR_NULL_POINTER;
    }
    if (seq->initialized != HSART_SEQ_INITIALIZED || !config_is_valid(&seq->config) || seq->history_frames == 0 ||
        seq->candidate_scores == NULL) {
        return HSART_ERR_NOT_INITIALIZED;
    }
    if (result->cell < 0) {
        return HSART_ERR_NO_CELL;
    }
    if ((uint32_t)result->cell >= seq->capacity || scored > seq->capacity || (uint32_t)result->cell >= scored) {
        return HSART_ERR_CAPACITY;
    }
    t = result->frame;
    if (seq->seen > 0 && t != seq->next) {
        return HSART_ERR_FRAME_ORDER;
    }
    if (t == UINT32_MAX) {
        return HSART_ERR_SIZE_OVERFLOW; /* next would wrap */
    }
    if (seq->seen == 0) {
        seq->start = t;
    }

    slot = t % seq->config.length;
    normalize(seq->rows + (size_t)slot * seq->capacity, scores, scored);
    if (seq->config.cell_mean_window > 0) {
        centre_on_cells(seq, seq->rows + (size_t)slot * seq->capacity, scored);
    }
    seq->scored[slot] = scored;
    hsart_seq_history_set(seq, t % seq->history_frames, (uint32_t)result->cell);
    seq->next = t + 1;
    seq->seen += seq->seen < UINT32_MAX;

    memset(decision, 0, sizeof *decision);
    decision->frame = t;
    decision->best_frame = HSART_SEQ_NO_FRAME;
    decision->matched_frame = HSART_SEQ_NO_FRAME;
    decision->best_score = INT32_MIN;
    decision->sequence_score = INT32_MIN;

    /* Frames still in the history: [lowest, t]. Candidates: [lowest, t - exclusion). */
    reach = seq->seen < seq->history_frames ? seq->seen : seq->history_frames;
    lowest = t + 1 - reach;
    n = t - lowest > seq->config.exclusion_frames ? t - lowest - seq->config.exclusion_frames : 0;
    decision->candidates = n;
    if (n < seq->config.min_candidates) {
        return HSART_OK;
    }
    slot_m = lowest % seq->history_frames;
    for (m = 0; m < n; m++) {
        seq->candidate_scores[m] = candidate_score(seq, t, lowest + m, lowest, slot, slot_m);
        slot_m = slot_m + 1u == seq->history_frames ? 0 : slot_m + 1u;
    }
    decide(seq, seq->candidate_scores, n, lowest, decision);
    return HSART_OK;
}
