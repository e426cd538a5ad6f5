/* Fuzzy ART visual memory over caller-owned buffers (docs/contract.md section 4). */
#include <stdint.h>
#include <string.h>

#include "art_internal.h"
#include "art_match.h"
#include "hsart/art.h"

#define UNORM16_ONE 65535u

hsart_art_config_t hsart_art_config_default(void)
{
    /* A constant copied out: smaller in flash than the stores that would build it. */
    static const hsart_art_config_t defaults = HSART_ART_CONFIG_DEFAULTS(128);
    return defaults;
}

hsart_status_t hsart_art_buffer_lengths(const hsart_art_config_t *config, size_t *weights_len,
                                        size_t *cells_len)
{
    size_t per_cell;

    if (config == NULL || weights_len == NULL || cells_len == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (config->dim == 0 || config->dim > HSART_ART_MAX_DIM) {
        return HSART_ERR_DIMENSION;
    }
    if (config->capacity > HSART_ART_MAX_CAPACITY) {
        return HSART_ERR_CAPACITY;
    }
    if ((config->weight_bits != 0u && config->weight_bits != 8u && config->weight_bits != 16u) ||
        !hsart_art_weight_bits_kept(config->weight_bits)) {
        return HSART_ERR_WEIGHT_BITS;
    }
    /* uint16_t elements a cell: 2 * dim weights, or 2 * dim bytes with 8-bit weights (<= 65536). */
    per_cell = (hsart_art_is_narrow(config) ? 1u : 2u) * (size_t)config->dim;
    /* The weights' bytes within size_t: capacity <= floor(max / (2 * per_cell)), per_cell >= 1 (one 32-bit
     * division on a 32-bit size_t rather than a 64-bit product); the cells' in 64 bits (capacity < 2^31). */
    if (config->capacity > SIZE_MAX / sizeof(uint16_t) / per_cell ||
        (uint64_t)config->capacity * sizeof(hsart_cell_t) > SIZE_MAX) {
        return HSART_ERR_SIZE_OVERFLOW;
    }
    *weights_len = per_cell * config->capacity;
    *cells_len = config->capacity;
    return HSART_OK;
}

hsart_status_t hsart_art_init(hsart_art_t *art, const hsart_art_config_t *config, uint16_t *weights,
                              size_t weights_len, hsart_cell_t *cells, size_t cells_len)
{
    size_t need_weights, need_cells;
    hsart_status_t status;

    if (art == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    memset(art, 0, sizeof *art);
    status = hsart_art_buffer_lengths(config, &need_weights, &need_cells);
    if (status == HSART_OK) {
        status = hsart_art_bind(art, config, weights, cells); /* the choice and the learning rate first */
    }
    if (status == HSART_OK && config->capacity > 0 && (weights == NULL || cells == NULL)) {
        status = HSART_ERR_NULL_POINTER;
    } else if (status == HSART_OK && (weights_len < need_weights || cells_len < need_cells)) {
        status = HSART_ERR_BUFFER_TOO_SMALL;
    }
    if (status != HSART_OK) {
        memset(art, 0, sizeof *art); /* bound before the buffers' checks: uninitialized again */
    }
    return status;
}

hsart_status_t hsart_art_bind(hsart_art_t *art, const hsart_art_config_t *config, uint16_t *weights,
                              hsart_cell_t *cells)
{
    if (config->choice == 0) {
        return HSART_ERR_CHOICE;
    }
    if (config->learning_rate == 0) {
        return HSART_ERR_LEARNING_RATE;
    }
    art->config = *config;
    art->config.weight_bits = hsart_art_is_narrow(config) ? 8u : 16u; /* 0 is 16 */
    art->weights = weights;
    art->cells = cells;
    art->initialized = HSART_ART_INITIALIZED;
    return HSART_OK;
}

hsart_status_t hsart_art_reset(hsart_art_t *art)
{
    if (art == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (art->initialized != HSART_ART_INITIALIZED) {
        return HSART_ERR_NOT_INITIALIZED;
    }
    if (art->restore_map != NULL) {
        return art->restore_map(art); /* map.c, linked only by a firmware that uses a map */
    }
    art->count = 0;
    art->frames = 0;
    return HSART_OK;
}

/* Element i of a buffer of unorm8 (narrow) or unorm16 values. */
static uint32_t element(const void *values, size_t i, int narrow)
{
    return narrow ? ((const uint8_t *)values)[i] : ((const uint16_t *)values)[i];
}

static void set_element(void *values, size_t i, uint32_t v, int narrow)
{
    if (narrow) {
        ((uint8_t *)values)[i] = (uint8_t)v;
    } else {
        ((uint16_t *)values)[i] = (uint16_t)v;
    }
}

/*
 * Learn: w <- floor((beta * min(I, w) + (65535 - beta) * w + 32767) / 65535), in unorm16 or unorm8
 * (I = (a, one - a), one = 65535 or 255); returns the new |w| in unorm16 units (257 |w| for unorm8).
 */
static uint32_t learn(const hsart_art_t *art, const void *a, void *w)
{
    const int narrow = hsart_art_is_narrow(&art->config);
    const uint32_t dim = art->config.dim, beta = art->config.learning_rate, one = narrow ? 255u : UNORM16_ONE;
    uint32_t sum = 0, i;
    for (i = 0; i < 2u * dim; i++) {
        uint32_t x = i < dim ? element(a, i, narrow) : one - element(a, i - dim, narrow);
        uint32_t old = element(w, i, narrow);
        uint32_t lo = x < old ? x : old;
        /* <= 65535 * 65535 + 32767 < 2^32; the quotient is <= old. */
        uint32_t updated = (beta * lo + (UNORM16_ONE - beta) * old + 32767u) / UNORM16_ONE;
        set_element(w, i, updated, narrow);
        sum += updated;
    }
    /* 8-bit: sum <= 2 * 32768 * 255, times 257 below 2^32. */
    return narrow ? sum * HSART_UNORM8_SCALE : sum;
}

/* The 2 * dim weights of a learned cell j (map_cells <= j <= capacity, so the offset fits size_t). */
static void *learned_weights(const hsart_art_t *art, uint32_t j)
{
    return (uint8_t *)(void *)art->weights + (size_t)(j - art->map_cells) * hsart_art_cell_bytes(&art->config);
}

/* The 2 * dim weights of any cell j: in the map below map_cells, else in the weights buffer. */
static const void *weights_of(const hsart_art_t *art, uint32_t j)
{
    const uint8_t *segment = (const uint8_t *)art->map;
    if (j >= art->map_cells) {
        segment = (const uint8_t *)(const void *)art->weights;
        j -= art->map_cells;
    }
    return segment + (size_t)j * hsart_art_cell_bytes(&art->config);
}

/* A new cell w = I at index count; |w| = dim * 65535 in unorm16 units for either format. */
static void commit(hsart_art_t *art, const void *a, uint32_t frame)
{
    const int narrow = hsart_art_is_narrow(&art->config);
    const uint32_t dim = art->config.dim, one = narrow ? 255u : UNORM16_ONE;
    void *w = learned_weights(art, art->count);
    hsart_cell_t *cell = &art->cells[art->count];
    uint32_t i;
    for (i = 0; i < dim; i++) {
        const uint32_t x = element(a, i, narrow);
        set_element(w, i, x, narrow);
        set_element(w, dim + i, one - x, narrow);
    }
    cell->weight_sum = dim * UNORM16_ONE;
    cell->activations = 1;
    cell->first_frame = frame;
    cell->last_frame = frame;
    art->count++;
}

/*
 * present, and with scores != NULL the match of every cell (hsart_art_present_scores). narrow: the
 * descriptor is unorm8 (hsart_art_present8), which must be the memory's weight format.
 */
static hsart_status_t present(hsart_art_t *art, const void *descriptor, int narrow, size_t length, bool learn_now,
                              hsart_art_result_t *result, uint16_t *scores)
{
    uint32_t dim, done, n, k, threshold, best_s = 0, best_w = 0, alpha, input_norm, match = 0, scale;
    uint32_t sums[ART_MATCH_BLOCK] = {0}; /* zeroed only to quiet -Wmaybe-uninitialized */
    int32_t best = HSART_ART_NO_CELL;
    bool backward;
    art_match_t matcher;

    if (art == NULL || descriptor == NULL || result == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (art->initialized != HSART_ART_INITIALIZED) {
        return HSART_ERR_NOT_INITIALIZED;
    }
    dim = art->config.dim;
    if (dim == 0 || dim > HSART_ART_MAX_DIM) {
        return HSART_ERR_NOT_INITIALIZED; /* a damaged instance: never divide by |I| = 0 */
    }
    if (narrow != hsart_art_is_narrow(&art->config)) {
        return HSART_ERR_WEIGHT_BITS;
    }
    if (length != dim) {
        return HSART_ERR_DESCRIPTOR_LENGTH;
    }
    if (learn_now && art->frames == UINT32_MAX) {
        return HSART_ERR_SIZE_OVERFLOW;
    }
    /* S * 65535 >= rho * dim * 65535  <=>  S >= rho * dim  (< 2^31). */
    threshold = (uint32_t)art->config.vigilance * dim;
    alpha = art->config.choice;
    /* An 8-bit sum S8 counts in 1/255 units: S = 257 * S8 puts it in the 16-bit format's (section 4.6). */
    scale = narrow ? HSART_UNORM8_SCALE : 1u;
    if (narrow) {
        art_match_init8(&matcher, (const uint8_t *)descriptor, dim);
    } else {
        art_match_init(&matcher, (const uint16_t *)descriptor, dim);
    }
    /* The pass runs forward on even frame counts and backward on odd ones:
     * a learning stream alternates, so each pass begins with the cells the
     * previous one read last, still in the data cache when the weights are
     * a few times its size. Ties still go to the lowest index. */
    backward = (art->frames & 1u) != 0;
    for (done = 0; done < art->count; done += n) {
        /* The matches of a block of n cells from index first, then the
         * rules cell by cell; backward, the blocks and the cells in each
         * run from the top down. */
        const uint32_t left = art->count - done; /* >= 1 */
        uint32_t first, in_segment = left;
        /* A block never straddles the map's end (map.h): its weights are in one buffer. */
        if (backward) {
            if (left > art->map_cells) {
                in_segment = left - art->map_cells;
            }
        } else if (done < art->map_cells) {
            in_segment = art->map_cells - done;
        }
        n = in_segment > ART_MATCH_BLOCK ? ART_MATCH_BLOCK : in_segment;
        first = backward ? left - n : done;
        if (narrow) {
            art_match8_sums(&matcher, (const uint8_t *)weights_of(art, first), n, sums);
        } else {
            art_match_sums(&matcher, (const uint16_t *)weights_of(art, first), n, sums);
        }
        /* cppcheck 2.10 takes left for 0 when ART_MATCH_BLOCK is 1 and calls this loop dead. */
        /* cppcheck-suppress knownConditionTrueFalse */
        for (k = 0; k < n; k++) {
            const uint32_t at = backward ? n - 1u - k : k;
            const uint32_t j = first + at, s = sums[at] * scale; /* <= dim * 65535 */
            const uint32_t wj = art->cells[j].weight_sum;
            uint64_t t_j, t_best;
            if (scores != NULL) {
                scores[j] = (uint16_t)(s / dim); /* floor(S_j * 65535 / |I|), |I| = dim * 65535 */
            }
            if (s < threshold) {
                continue;
            }
            /* T_j > T_best, exactly: both products < 2^32 * 2^32. The sums alpha + |w| fit 32 bits: |w| <=
             * 2 * dim * 65535 <= 2^32 - 2^16 (every weight_sum is computed from its weights, dim <=
             * HSART_ART_MAX_DIM) and alpha < 2^16. */
            t_j = (uint64_t)s * (alpha + best_w);
            t_best = (uint64_t)best_s * (alpha + wj);
            if (best < 0 || t_j > t_best || (backward && t_j == t_best)) {
                best = (int32_t)j;
                best_s = s;
                best_w = wj;
            }
        }
    }

    /* The result is built from locals: the memory's buffers are the
     * caller's and could overlap *result. */
    input_norm = dim * UNORM16_ONE;
    memset(result, 0, sizeof *result);
    result->cell = best;
    result->input_norm = input_norm;
    result->frame = art->frames;
    if (best >= 0) {
        hsart_cell_t *cell = &art->cells[best];
        match = best_s;
        result->previous_frame = cell->last_frame;
        result->first_frame = cell->first_frame;
        if (learn_now) {
            if ((uint32_t)best >= art->map_cells) { /* a map's cells keep their weights as taught */
                cell->weight_sum = learn(art, descriptor, learned_weights(art, (uint32_t)best));
            }
            cell->activations += cell->activations < UINT32_MAX;
            cell->last_frame = art->frames;
            art->frames++;
        }
    } else if (learn_now) {
        if (art->count >= art->config.capacity) {
            return HSART_ERR_MEMORY_FULL; /* result is written, the memory is not */
        }
        result->cell = (int32_t)art->count;
        result->is_new = true;
        match = input_norm;
        result->previous_frame = art->frames;
        result->first_frame = art->frames;
        commit(art, descriptor, art->frames);
        art->frames++;
        if (scores != NULL) {
            scores[result->cell] = UNORM16_ONE;
        }
    }
    result->match = match;
    /* floor(match * 65535 / input_norm) with input_norm = dim * 65535: floor(match / dim) <= 65535. */
    result->match_q = (uint16_t)(match / dim);
    return HSART_OK;
}

hsart_status_t hsart_art_present(hsart_art_t *art, const uint16_t *descriptor, size_t length, bool learn_now,
                                 hsart_art_result_t *result)
{
    return present(art, descriptor, 0, length, learn_now, result, NULL);
}

hsart_status_t hsart_art_present8(hsart_art_t *art, const uint8_t *descriptor, size_t length, bool learn_now,
                                  hsart_art_result_t *result)
{
    return present(art, descriptor, 1, length, learn_now, result, NULL);
}

/* hsart_art_present_scores and its 8-bit form: the scores buffer checked, then present. */
static hsart_status_t present_scores(hsart_art_t *art, const void *descriptor, int narrow, size_t length,
                                     bool learn_now, hsart_art_result_t *result, uint16_t *scores,
                                     size_t scores_len)
{
    if (art == NULL || scores == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (art->initialized == HSART_ART_INITIALIZED && scores_len < art->config.capacity) {
        return HSART_ERR_BUFFER_TOO_SMALL;
    }
    return present(art, descriptor, narrow, length, learn_now, result, scores);
}

hsart_status_t hsart_art_present_bound(hsart_art_t *art, const void *descriptor, int narrow, size_t length, bool learn_now,
                                      hsart_art_result_t *result, uint16_t *scores)
{
    return present(art, descriptor, narrow, length, learn_now, result, scores);
}

hsart_status_t hsart_art_present_scores(hsart_art_t *art, const uint16_t *descriptor, size_t length, bool learn_now,
                                        hsart_art_result_t *result, uint16_t *scores, size_t scores_len)
{
    return present_scores(art, descriptor, 0, length, learn_now, result, scores, scores_len);
}

hsart_status_t hsart_art_present_scores8(hsart_art_t *art, const uint8_t *descriptor, size_t length,
                                         bool learn_now, hsart_art_result_t *result, uint16_t *scores,
                                         size_t scores_len)
{
    return present_scores(art, descriptor, 1, length, learn_now, result, scores, scores_len);
}

/* Cell j's weights when the memory's format is the asked one (narrow: 8-bit), else NULL. */
static const void *cell_weights(const hsart_art_t *art, uint32_t j, int narrow)
{
    if (art == NULL || art->initialized != HSART_ART_INITIALIZED || j >= art->count ||
        hsart_art_is_narrow(&art->config) != narrow) {
        return NULL;
    }
    return weights_of(art, j);
}

const uint16_t *hsart_art_cell_weights(const hsart_art_t *art, uint32_t j)
{
    return (const uint16_t *)cell_weights(art, j, 0);
}

const uint8_t *hsart_art_cell_weights8(const hsart_art_t *art, uint32_t j)
{
    return (const uint8_t *)cell_weights(art, j, 1);
}

uint32_t hsart_art_cells_match(const hsart_art_t *art, uint32_t a, uint32_t b)
{
    const uint32_t dim = art != NULL ? art->config.dim : 0u, n = 2u * dim;
    const int narrow = art != NULL && hsart_art_is_narrow(&art->config);
    const void *wa = cell_weights(art, a, narrow), *wb = cell_weights(art, b, narrow);
    uint32_t k, sum = 0;
    if (wa == NULL || wb == NULL || dim == 0) {
        return 0;
    }
    /* sum <= 2 * dim * 65535 < 2^32 (dim <= HSART_ART_MAX_DIM); for 8-bit weights, 257 * sum likewise. */
    if (narrow) {
        const uint8_t *x = (const uint8_t *)wa, *y = (const uint8_t *)wb;
        for (k = 0; k < n; k++) {
            sum += x[k] < y[k] ? x[k] : y[k];
        }
        sum *= 257u;
    } else {
        const uint16_t *x = (const uint16_t *)wa, *y = (const uint16_t *)wb;
        for (k = 0; k < n; k++) {
            sum += x[k] < y[k] ? x[k] : y[k];
        }
    }
    return sum / dim;
}

hsart_status_t hsart_art_narrow(const uint16_t *descriptor, size_t length, uint8_t *out)
{
    size_t i;
    if (descriptor == NULL || out == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    /* Forward: out[i] is written after element i (bytes 2i, 2i + 1 >= i) was read, so out may be the
     * descriptor's own bytes. */
    for (i = 0; i < length; i++) {
        /* round(a * 255 / 65535) = floor((a + 128) / 257), computed without a divider. */
        const uint32_t x = (uint32_t)descriptor[i] + 128u;
        out[i] = (uint8_t)((x - (x >> 8)) >> 8);
    }
    return HSART_OK;
}
