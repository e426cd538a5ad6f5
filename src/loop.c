/* Loop-closure decisions from view-cell re-activation, with a temporal-consistency filter. */
#include <stdint.h>
#include <string.h>

#include "hsart/loop.h"
#include "loop_internal.h"

#define MAX_TOLERANCE 1000u
#define MAX_EXCLUSION 0x80000000u

hsart_loop_config_t hsart_loop_config_default(void)
{
    /* A constant copied out: smaller in flash than the stores that would build it. */
    static const hsart_loop_config_t defaults = HSART_LOOP_CONFIG_DEFAULTS(HSART_LOOP_DEFAULT_EXCLUSION);
    return defaults;
}

/* The configuration in range (hsart_loop_init's HSART_ERR_LOOP_CONFIG). */
static bool config_is_valid(const hsart_loop_config_t *c)
{
    return c->consistency != 0 && c->consistency <= HSART_LOOP_MAX_CONSISTENCY && c->tolerance <= MAX_TOLERANCE &&
           c->exclusion_frames <= MAX_EXCLUSION && c->max_gap != 0 && c->max_gap <= MAX_TOLERANCE;
}

/* hsart_loop_reset's work on an initialized loop. */
static void forget(hsart_loop_t *loop)
{
    loop->chain_length = 0;
    loop->chain_head = 0;
    loop->last_frame = HSART_LOOP_NO_FRAME;
    /* Every cell, not only the ones committed later: a memory loaded from a
     * blob activates cells this detector never saw committed. No run yet:
     * all four frames HSART_LOOP_NO_FRAME, all bits set. */
    if (loop->capacity > 0) {
        memset(loop->cells, 0xFF, (size_t)loop->capacity * sizeof *loop->cells);
    }
}

hsart_status_t hsart_loop_init(hsart_loop_t *loop, const hsart_loop_config_t *config, hsart_loop_cell_t *cells,
                               uint32_t capacity)
{
    if (loop == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    memset(loop, 0, sizeof *loop);
    if (config == NULL || (cells == NULL && capacity > 0)) {
        return HSART_ERR_NULL_POINTER;
    }
    if (!config_is_valid(config)) {
        return HSART_ERR_LOOP_CONFIG;
    }
    if (capacity > HSART_ART_MAX_CAPACITY) {
        return HSART_ERR_CAPACITY;
    }
    return hsart_loop_bind(loop, config, cells, capacity);
}

hsart_status_t hsart_loop_bind(hsart_loop_t *loop, const hsart_loop_config_t *config, hsart_loop_cell_t *cells,
                               uint32_t capacity)
{
    if (!config_is_valid(config)) {
        return HSART_ERR_LOOP_CONFIG;
    }
    loop->config = *config;
    loop->cells = cells;
    loop->capacity = capacity;
    loop->initialized = HSART_LOOP_INITIALIZED;
    forget(loop);
    return HSART_OK;
}

hsart_status_t hsart_loop_reset(hsart_loop_t *loop)
{
    if (loop == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (loop->initialized != HSART_LOOP_INITIALIZED) {
        return HSART_ERR_NOT_INITIALIZED;
    }
    forget(loop);
    return HSART_OK;
}

/*
 * Track the cell's runs; return its candidate's matched frame, or
 * HSART_LOOP_NO_FRAME when this activation does not revisit an older run.
 */
static uint32_t track_runs(hsart_loop_cell_t *cell, bool is_new, uint32_t t, uint32_t exclusion)
{
    uint32_t offset;
    if (is_new || cell->run_last == HSART_LOOP_NO_FRAME) { /* committed now, or first seen by this detector */
        cell->run_first = cell->run_last = t;
        cell->old_first = cell->old_last = HSART_LOOP_NO_FRAME;
        return HSART_LOOP_NO_FRAME;
    }
    if (t - cell->run_last > exclusion) { /* a new visit: the latest run becomes the old one */
        cell->old_first = cell->run_first;
        cell->old_last = cell->run_last;
        cell->run_first = t;
    }
    cell->run_last = t;
    if (cell->old_last == HSART_LOOP_NO_FRAME) {
        return HSART_LOOP_NO_FRAME;
    }
    /* old_last < run_first - exclusion <= t - exclusion: the match is never too recent. */
    offset = t - cell->run_first;
    return offset > cell->old_last - cell->old_first ? cell->old_last : cell->old_first + offset;
}

/*
 * Do consecutive candidates advance together: |(m_b - m_a) - (t_b - t_a)| <= tolerance? Both differences
 * signed, in 64 bits (each takes 33: a restored chain's frame is not checked against t), and the test as one
 * unsigned compare, drift + tolerance <= 2 * tolerance.
 */
static bool consistent(const hsart_loop_candidate_t *a, uint32_t matched_b, uint32_t t_b, uint32_t tolerance)
{
    const int64_t drift = ((int64_t)matched_b - a->matched) - ((int64_t)t_b - a->frame);
    return (uint64_t)(drift + tolerance) <= 2u * (uint64_t)tolerance;
}

hsart_status_t hsart_loop_update(hsart_loop_t *loop, const hsart_art_result_t *result,
                                 hsart_loop_decision_t *decision)
{
    if (loop == NULL || result == NULL || decision == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (loop->initialized != HSART_LOOP_INITIALIZED || loop->config.consistency == 0 ||
        loop->config.consistency > HSART_LOOP_MAX_CONSISTENCY) {
        return HSART_ERR_NOT_INITIALIZED; /* k out of range: a damaged instance */
    }
    return hsart_loop_advance(loop, result, decision);
}

hsart_status_t hsart_loop_advance(hsart_loop_t *loop, const hsart_art_result_t *result, hsart_loop_decision_t *decision)
{
    const uint32_t t = result->frame;
    const uint32_t k = loop->config.consistency;
    hsart_loop_candidate_t c;
    uint32_t i, sum = 0;

    if (loop->last_frame != HSART_LOOP_NO_FRAME && t <= loop->last_frame) {
        return HSART_ERR_FRAME_ORDER;
    }
    if (result->cell >= 0 && (uint32_t)result->cell >= loop->capacity) {
        return HSART_ERR_CAPACITY;
    }

    loop->last_frame = t; /* every path from here on takes the frame */
    memset(decision, 0, sizeof *decision);
    decision->frame = t;
    decision->candidate_frame = HSART_LOOP_NO_FRAME;
    decision->matched_frame = HSART_LOOP_NO_FRAME;
    c.frame = t;
    c.matched = HSART_LOOP_NO_FRAME;
    c.score = result->match_q;
    if (result->cell >= 0) {
        c.matched = track_runs(&loop->cells[result->cell], result->is_new, t, loop->config.exclusion_frames);
    }
    if (c.matched == HSART_LOOP_NO_FRAME || c.score < loop->config.min_match) {
        return HSART_OK; /* the chain may resume within max_gap frames */
    }
    decision->candidate = true;
    decision->candidate_frame = c.matched;
    decision->candidate_score = c.score;

    /* Extend the chain when a candidate at most max_gap frames back leads to this one. */
    if (loop->chain_length > 0 && t - loop->chain[loop->chain_head].frame <= loop->config.max_gap &&
        consistent(&loop->chain[loop->chain_head], c.matched, t, loop->config.tolerance)) {
        loop->chain_length += loop->chain_length < k;
    } else {
        loop->chain_length = 1;
    }
    loop->chain_head = (loop->chain_head + 1u) % HSART_LOOP_MAX_CONSISTENCY;
    loop->chain[loop->chain_head] = c;

    if (loop->chain_length >= k) {
        for (i = 0; i < k; i++) {
            sum += loop->chain[(loop->chain_head + HSART_LOOP_MAX_CONSISTENCY - i) % HSART_LOOP_MAX_CONSISTENCY].score;
        }
        decision->loop = true;
        decision->matched_frame = c.matched;
        decision->score = (uint16_t)(sum / k); /* k * 65535 < 2^32 */
    }
    return HSART_OK;
}
