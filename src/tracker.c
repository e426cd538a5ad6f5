/* One tracker per robot (include/hsart/tracker.h). */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "hsart/tracker.h"
#include "art_internal.h"
#include "compiler.h"
#include "hs_internal.h"
#include "loop_internal.h"
#include "seq_internal.h"
#include "tracker_internal.h"

hsart_tracker_config_t hsart_tracker_config_default(void)
{
    /* One constant from the modules' own initializers (each default defined once, in their headers), which
     * GCC builds in place with a memset and stores: 100 B smaller on Cortex-M0+ than the four modules'
     * defaults called, their copies and the stores of the rest. */
    static const hsart_tracker_config_t defaults = {
        .describe = HS_DESCRIBE_CONFIG_DEFAULTS,
        .memory = HSART_ART_CONFIG_DEFAULTS(0), /* dim 0: the descriptor's length */
        .candidate = HSART_LOOP_CONFIG_DEFAULTS(HSART_SEQ_DEFAULT_EXCLUSION), /* the sequence's exclusion */
        .sequence = HSART_SEQ_CONFIG_DEFAULTS,
        .history = 4096,
        .learn = 1,
        .min_trajectory_match = HSART_TRACKER_MIN_TRAJECTORY_MATCH,
        .min_recognised = HSART_TRACKER_MIN_RECOGNISED,
        .min_follow_score = HSART_TRACKER_MIN_FOLLOW_SCORE,
        .min_follow_match = HSART_TRACKER_MIN_FOLLOW_MATCH,
        .hold = HSART_TRACKER_HOLD,
        .backfill = HSART_TRACKER_BACKFILL,
        .keep_path = HSART_TRACKER_KEEP_PATH,
    };
    return defaults;
}

/* The largest value of an option, 2^bits or 2^bits - 1, as a byte of option_max: bits, then 1 for - 1. */
#define POWER_OF_2(bits) ((uint8_t)((bits) << 1))
#define BELOW_POWER_OF_2(bits) ((uint8_t)(((bits) << 1) | 1))
#define OPTION_MAX(byte) ((1u << ((byte) >> 1)) - ((byte) & 1u))

/* The largest value of each of the tracker's own options, learn to keep_path: the configuration's 32-bit
 * fields in this order (checked below). min_follow_score, int32_t, is read as its uint32_t, which is at most
 * 2^30 exactly when it lies in 0..2^30. A table of bytes rather than eight compares of fields far into the
 * struct. */
static const uint8_t option_max[] = {
    BELOW_POWER_OF_2(1),  /* learn, 0 or 1 */
    BELOW_POWER_OF_2(16), /* min_trajectory_match, unorm16 */
    POWER_OF_2(6),        /* min_recognised, HSART_SEQ_MAX_LENGTH */
    POWER_OF_2(30),       /* min_follow_score */
    BELOW_POWER_OF_2(16), /* min_follow_match, unorm16 */
    POWER_OF_2(8),        /* hold, 256 */
    BELOW_POWER_OF_2(6),  /* backfill, below HSART_SEQ_MAX_LENGTH */
    BELOW_POWER_OF_2(1)}; /* keep_path, 0 or 1 */

#if HSART_SEQ_MAX_LENGTH != 64
#error "option_max has HSART_SEQ_MAX_LENGTH as 2^6"
#endif

/* The options' place in the configuration: min_follow_score the fourth, keep_path the last (build stops). */
#define OPTION_INDEX(field) \
    ((offsetof(hsart_tracker_config_t, field) - offsetof(hsart_tracker_config_t, learn)) / sizeof(uint32_t))
typedef char hsart_tracker_options_in_order[OPTION_INDEX(min_follow_score) == 3u &&
                                                    OPTION_INDEX(keep_path) + 1u ==
                                                        sizeof option_max / sizeof option_max[0]
                                                ? 1
                                                : -1];

int hsart_tracker_options_valid(const hsart_tracker_config_t *c)
{
    const unsigned char *option = (const unsigned char *)c + offsetof(hsart_tracker_config_t, learn);
    size_t i;
    for (i = 0; i < sizeof option_max / sizeof option_max[0]; i++) {
        if (*(const uint32_t *)(const void *)(option + 4u * i) > OPTION_MAX(option_max[i])) {
            return 0;
        }
    }
    return 1;
}

hsart_status_t hsart_tracker_plan(const hsart_tracker_config_t *c, hsart_tracker_layout_t *l)
{
    hsart_status_t status;
    size_t at = 0, capacity = 0;
    /* hsart_describe_length and hsart_describe_scratch_length, once the bins and the grid are in range. */
    status = hs_describe_shape_status(&c->describe);
    if (status != HSART_OK) {
        return status;
    }
    l->dim = HSART_DESCRIBE_LENGTH(c->describe.grid_cols, c->describe.grid_rows, c->describe.hue_bins,
                                   c->describe.sat_bins);
    l->scratch_len = HSART_DESCRIBE_SCRATCH_LENGTH(c->describe.hue_bins, c->describe.sat_bins);
    status = hs_table565_status(&c->describe);
    if (status != HSART_OK) {
        return status; /* at init, not at the first frame */
    }
    if (c->memory.dim != 0 && c->memory.dim != l->dim) {
        /* Descriptors of another length: frames are refused, so no describe scratch (hsart_tracker_frame
         * reads its zero length as this mark). */
        if (c->memory.dim > HSART_ART_MAX_DIM) {
            return HSART_ERR_DIMENSION;
        }
        l->dim = c->memory.dim;
        l->scratch_len = 0;
    }
    if (c->history == 0) {
        return HSART_ERR_CAPACITY;
    }
    if (c->sequence.length == 0 || c->sequence.length > HSART_SEQ_MAX_LENGTH) {
        return HSART_ERR_LOOP_CONFIG;
    }
    l->memory = c->memory;
    l->memory.dim = (uint32_t)l->dim; /* <= 131072, checked against HSART_ART_MAX_DIM by the memory */
    /* Both lengths start at 0 for clang-analyzer, which otherwise takes them as unwritten after the call
     * (it passes l->memory, of the same *l, through a const pointer). */
    l->weights_len = 0;
    status = hsart_art_buffer_lengths(&l->memory, &l->weights_len, &capacity);
    if (status != HSART_OK) {
        return status;
    }
    l->cells_len = capacity;
    /* capacity < 2^31 and length <= 64: the rows' element count fits 64 bits; compare in size_t. */
    if ((uint64_t)c->sequence.length * capacity > SIZE_MAX) {
        return HSART_ERR_SIZE_OVERFLOW;
    }
    l->rows_len = (size_t)c->sequence.length * capacity;
    l->history_words = HSART_SEQ_HISTORY_WORDS(capacity, c->history);
    /* capacity < 2^31, so 4 * capacity fits 64 bits; on a 32-bit size_t the weights already bound it
     * (hsart_art_buffer_lengths). */
    if ((uint64_t)capacity * 4u > SIZE_MAX) {
        return HSART_ERR_SIZE_OVERFLOW;
    }
    {
        /* Each buffer's words, in the arena's order (hsart_tracker_layout_offset). */
        const size_t words[HSART_TRACKER_BUFFERS] = {
            HSART_TRACKER_HALF_WORDS(l->weights_len), 4u * capacity, 4u * capacity, HSART_TRACKER_HALF_WORDS(capacity),
            HSART_TRACKER_HALF_WORDS(l->rows_len), 2u * capacity, l->history_words, c->history, c->history,
            HSART_TRACKER_HALF_WORDS(l->dim), HSART_TRACKER_HALF_WORDS(l->dim), l->scratch_len};
        size_t i;
        for (i = 0; i < HSART_TRACKER_BUFFERS; i++) {
            if (at > SIZE_MAX - words[i]) {
                return HSART_ERR_SIZE_OVERFLOW;
            }
            *hsart_tracker_layout_offset(l, i) = at;
            at += words[i];
        }
        l->total = at;
    }
    return HSART_OK;
}

hsart_status_t hsart_tracker_init(hsart_tracker_t *tracker, const hsart_tracker_config_t *config, uint32_t *arena,
                                  size_t arena_words)
{
    hsart_status_t status;
    hsart_tracker_layout_t l;
    if (tracker == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    memset(tracker, 0, sizeof *tracker);
    if (config == NULL || arena == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (!hsart_tracker_options_valid(config)) {
        return HSART_ERR_LOOP_CONFIG;
    }
    status = hsart_tracker_plan(config, &l);
    if (status != HSART_OK) {
        return status;
    }
    if (arena_words < l.total) {
        return HSART_ERR_BUFFER_TOO_SMALL;
    }
    /* The arena is uint32_t words: every buffer starts on a 4-byte boundary,
     * enough for each element type (at most 4 bytes wide). */
    /* The plan accepted l.memory's lengths (hsart_art_buffer_lengths) and gave the buffers their lengths in
     * the arena: of hsart_art_init's checks, the choice and the learning rate are left. */
    status = hsart_art_bind(&tracker->memory, &l.memory, (uint16_t *)(void *)(arena + l.weights),
                            (hsart_cell_t *)(void *)(arena + l.cells));
    /* On error the memory is untouched, zero as the rest of the tracker still. */
    return status == HSART_OK ? hsart_tracker_bind(tracker, config, &l, arena) : status;
}

hsart_status_t hsart_tracker_bind(hsart_tracker_t *tracker, const hsart_tracker_config_t *config,
                                  const hsart_tracker_layout_t *l, uint32_t *arena)
{
    const uint32_t capacity = tracker->memory.config.capacity;
    uint32_t *buffer[HSART_TRACKER_BUFFERS]; /* each buffer's start, in the arena's order */
    hsart_status_t status;
    size_t i;
    for (i = 0; i < HSART_TRACKER_BUFFERS; i++) {
        buffer[i] = arena + hsart_tracker_layout_at(l, i);
    }
    /* hsart_loop_init's checks but the configuration's: the arena is not NULL, the plan bounded capacity. */
    status = hsart_loop_bind(&tracker->candidate, &config->candidate,
                             (hsart_loop_cell_t *)(void *)buffer[HSART_TRACKER_BUF_RUNS], capacity);
    if (status == HSART_OK) {
        /* hsart_seq_init's checks but the configuration's and the rows' overflow: the plan bounded capacity,
         * refused no history and sized the buffers in the arena. */
        status = hsart_seq_bind(&tracker->sequence, &config->sequence, capacity, config->history,
                                (int16_t *)(void *)buffer[HSART_TRACKER_BUF_ROWS],
                                (hsart_seq_cell_t *)(void *)buffer[HSART_TRACKER_BUF_MEANS],
                                buffer[HSART_TRACKER_BUF_HISTORY],
                                (int32_t *)(void *)buffer[HSART_TRACKER_BUF_CANDIDATES]);
    }
    if (status != HSART_OK) {
        memset(tracker, 0, sizeof *tracker);
        return status;
    }
    tracker->config = *config;
    tracker->scores = (uint16_t *)(void *)buffer[HSART_TRACKER_BUF_SCORES];
    tracker->camera = buffer[HSART_TRACKER_BUF_CAMERA];
    tracker->reference = (uint16_t *)(void *)buffer[HSART_TRACKER_BUF_REFERENCE];
    tracker->descriptor = (uint16_t *)(void *)buffer[HSART_TRACKER_BUF_DESCRIPTOR];
    tracker->scratch = buffer[HSART_TRACKER_BUF_SCRATCH];
    tracker->scratch_len = l->scratch_len;
    tracker->initialized = HSART_TRACKER_INITIALIZED;
    return HSART_OK;
}

hsart_status_t hsart_tracker_reset(hsart_tracker_t *tracker)
{
    hsart_status_t status;
    if (tracker == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (tracker->initialized != HSART_TRACKER_INITIALIZED) {
        return HSART_ERR_NOT_INITIALIZED;
    }
    status = hsart_art_reset(&tracker->memory);
    return status == HSART_OK ? hsart_tracker_restart(tracker) : status;
}

hsart_status_t hsart_tracker_restart(hsart_tracker_t *tracker)
{
    hsart_status_t status = hsart_loop_reset(&tracker->candidate);
    if (status == HSART_OK) {
        status = hsart_seq_reset(&tracker->sequence);
    }
    tracker->frame = tracker->kept = 0;
    tracker->follow = 0;
    tracker->hold_frames = tracker->hold_mean = tracker->held_frames = 0;
    memset(&tracker->last, 0, sizeof tracker->last);
    return status;
}

#if HSART_ART_NO_CELL != -1
#error "hsart_tracker_descriptor masks a cell to HSART_ART_NO_CELL as -1"
#endif

/* The cell that matches best (ties: the lowest index), or HSART_ART_NO_CELL for an empty memory. */
static int32_t best_cell(const uint16_t *scores, uint32_t count)
{
    uint32_t j, best = 0;
    if (count == 0) {
        return HSART_ART_NO_CELL;
    }
    for (j = 1; j < count; j++) {
        if (scores[j] > scores[best]) {
            best = j;
        }
    }
    return (int32_t)best;
}

#if HSART_LOOP_NO_FRAME != UINT32_MAX
#error "filed_by_learning's compare needs HSART_LOOP_NO_FRAME + 1 to wrap to 0"
#endif

/*
 * Whether frame u, filed under cell (below the count), is evidence of the place. In a learning tracker a
 * frame that resonates (or commits a cell) extends the cell's latest run to it; a frame filed under a cell
 * with no run, or after its latest run, came when the memory was full and resonated with no cell, so it
 * was filed under its best cell without learning (a taught map's or a loaded memory's cell has no run
 * until a frame resonates with it). A frame filed so before a later resonance with the same cell counts:
 * the runs cannot tell it apart. A recognise-only tracker files every frame without learning and records
 * no run: the trajectory test keeps all its frames (it has nothing else to go on).
 */
static int filed_by_learning(const hsart_tracker_t *tracker, uint32_t cell, uint32_t u)
{
    /* u <= last for a run's last frame; HSART_LOOP_NO_FRAME (UINT32_MAX), no run, + 1 wraps to 0: none is. */
    const uint32_t last = tracker->candidate.cells[cell].run_last;
    return tracker->config.learn == 0 || u < last + 1u;
}

/* No cell: learned_cell's answer for a frame that takes no part in a pair. */
#define NOT_LEARNED UINT32_MAX

/* The cell frame u (in the history) is filed under, when it is in RAM (below the count: not a working
 * memory's mark of a cell away) and u was filed by learning; else NOT_LEARNED (a count is below 2^31). */
HSART_NOINLINE static uint32_t learned_cell(const hsart_tracker_t *tracker, uint32_t u)
{
    const hsart_seq_t *seq = &tracker->sequence;
    const uint32_t cell = hsart_seq_history_get(seq, u % seq->history_frames);
    return cell < tracker->memory.count && filed_by_learning(tracker, cell, u) ? cell : NOT_LEARNED;
}

/*
 * hsart_art_cells_match of the cells of frames u and v (in the history), with *measured 1, when both cells
 * are in RAM and both frames were filed by learning (learned_cell): a pair of the trajectory test, and the
 * decision's follow_match. Otherwise 0, with *measured 0.
 */
static uint32_t pair_match(const hsart_tracker_t *tracker, uint32_t u, uint32_t v, uint32_t *measured)
{
    const uint32_t a = learned_cell(tracker, u), b = learned_cell(tracker, v);
    *measured = a != NOT_LEARNED && b != NOT_LEARNED;
    return *measured ? hsart_art_cells_match(&tracker->memory, a, b) : 0u;
}

/* No step: trajectory_pair's answer past the trajectory's last step (a match is at most 65535). */
#define NO_STEP UINT32_MAX

/*
 * Step i of the best frame's trajectory at its best slope: pair_match (*measured) of query frame t - i and its
 * reference frame best - off(i), while i < length, the query frame is seen (i <= t - start) and the reference
 * frame still lies in the history (off(i) <= best - lowest); else NO_STEP. The trajectory test's steps, and the
 * backfill's.
 */
HSART_NOINLINE static uint32_t trajectory_pair(const hsart_tracker_t *tracker, uint32_t t, uint32_t best,
                                               uint32_t slope, uint32_t i, uint32_t *measured)
{
    const hsart_seq_t *seq = &tracker->sequence;
    const uint32_t off = hsart_seq_off(slope, i), lowest = t + 1u - hsart_seq_reach(seq);
    return i < seq->config.length && i <= t - seq->start && off <= best - lowest
               ? pair_match(tracker, t - i, best - off, measured)
               : NO_STEP;
}

/*
 * The decision's trajectory_match (tracker.h): frame t's last `length` frames t - i against the frames
 * best - off_v(i) of the best frame's own best slope v, while the query frame is seen (i <= t - start) and
 * the reference frame is still in the history (trajectory_pair); a pair whose cell is away (a working
 * memory's mark, not below the count) is skipped, and so is one with a frame a full memory filed without
 * learning.
 */
HSART_NOINLINE static uint32_t trajectory_match(const hsart_tracker_t *tracker, uint32_t t, uint32_t best,
                                                uint32_t slope)
{
    uint32_t i, match, measured, pairs = 0, sum = 0; /* sum <= 64 * 65535 */
    for (i = 0; (match = trajectory_pair(tracker, t, best, slope, i, &measured)) != NO_STEP; i++) {
        sum += match;
        pairs += measured;
    }
    return sum / (pairs + (pairs == 0)); /* no pair measured: sum 0, over 1 */
}

/*
 * The decision's recognised (tracker.h): the last `length` frames t - i, while seen and in the history,
 * filed under a cell in RAM that the single-frame candidate saw at least exclusion frames before t - i, at
 * the start of the older of the two runs it keeps of the cell (of its only run when it keeps one). A cell
 * that layer has not seen (a loaded memory's or a map's) has no frame of this tracker to be revisited: it
 * does not count. Nor does a frame a full memory filed under its best cell without learning
 * (filed_by_learning): it need not resemble the cell. Nor does a cell first seen before the history's
 * oldest frame: the stretch it revisits is out of the matcher's reach, so it cannot be the one matched. A
 * recognise-only tracker counts none: it files frames by their best cell, and learns no run to tell which
 * of them resonated.
 */
HSART_NOINLINE static uint32_t recognised_frames(const hsart_tracker_t *tracker, uint32_t t)
{
    const hsart_seq_t *seq = &tracker->sequence;
    const uint32_t exclusion = seq->config.exclusion_frames, reach = hsart_seq_reach(seq);
    const uint32_t lowest = t + 1u - reach; /* the history's oldest frame */
    uint32_t i, recognised = 0;
    if (tracker->config.learn == 0) {
        return 0;
    }
    for (i = 0; i < seq->config.length && i < reach; i++) {
        const uint32_t u = t - i, cell = learned_cell(tracker, u);
        if (cell != NOT_LEARNED) {
            const hsart_loop_cell_t *runs = &tracker->candidate.cells[cell];
            const uint32_t first = runs->old_first != HSART_LOOP_NO_FRAME ? runs->old_first : runs->run_first;
            /* first <= u: the frame was filed under the cell, so the cell was seen by then (a working
             * memory's slot may have taken another cell since); NO_FRAME, never seen, fails it. first in
             * [lowest, u] as one unsigned compare (u >= lowest). */
            recognised += first - lowest <= u - lowest && u - first >= exclusion;
        }
    }
    return recognised;
}

/*
 * The decision's backfilled (tracker.h): frames t - i, i = 1 .. min(backfill, length - 1), against best - off(i)
 * at the best slope, while the query frame is seen, kept with no frame held after it (its camera frame is this
 * frame's - i), its reference in the history (as the trajectory test's: trajectory_pair), and the pair's
 * cells match (pair_match, measured) at least min_follow_match. The camera ring still holds the reference's
 * camera frame after this frame's: this frame took the slot of kept frame t - history, before the history's
 * oldest.
 */
HSART_NOINLINE static uint32_t backfilled_frames(const hsart_tracker_t *tracker, uint32_t t, uint32_t best,
                                                 uint32_t slope)
{
    const uint32_t h = tracker->config.history;
    uint32_t i;
    /* i <= t - start first: the query frame t - i is seen, so its camera slot was written. */
    for (i = 1; i <= tracker->config.backfill && i < h && i <= t - tracker->sequence.start; i++) {
        uint32_t match, measured;
        if (tracker->camera[(t - i) % h] != tracker->frame - i ||
            (match = trajectory_pair(tracker, t, best, slope, i, &measured)) == NO_STEP ||
            match < tracker->config.min_follow_match || !measured) {
            break;
        }
    }
    return i - 1u;
}

/* Whether a pair's cells match as a followed frame's must: measured (pair_match gives 0 otherwise), nonzero,
 * and at least min_follow_match. */
static int follows_match(const hsart_tracker_config_t *c, uint32_t match)
{
    return match != 0 && match >= c->min_follow_match;
}

#if HSART_TRACKER_FOLLOW_TOLERANCE > 2
#error "kept_on_path and decide's on_path compare need predicted + tolerance <= UINT32_MAX"
#endif

/*
 * keep_path (tracker.h): the frame of the path, within HSART_TRACKER_FOLLOW_TOLERANCE of the predicted one,
 * that scores best among the candidates (hsart_seq_path_frame), when it stands min_follow_score out and the
 * pair of its cell and frame t's matches as a followed frame's must (follows_match), which becomes the
 * decision's follow_match; else HSART_SEQ_NO_FRAME, and nothing changes.
 */
HSART_NOINLINE static uint32_t kept_on_path(const hsart_tracker_t *tracker, uint32_t t, uint32_t predicted,
                                            hsart_tracker_decision_t *decision)
{
    const hsart_tracker_config_t *c = &tracker->config;
    const uint32_t tolerance = HSART_TRACKER_FOLLOW_TOLERANCE;
    /* predicted <= UINT32_MAX - 2 (decide): + tolerance does not wrap. */
    const uint32_t from = predicted > tolerance ? predicted - tolerance : 0u, to = predicted + tolerance;
    uint32_t frame, measured, match;
    if (hsart_seq_path_frame(&tracker->sequence, t, from, to, &frame) < c->min_follow_score) {
        return HSART_SEQ_NO_FRAME;
    }
    match = pair_match(tracker, t, frame, &measured);
    if (!follows_match(c, match)) {
        return HSART_SEQ_NO_FRAME;
    }
    decision->follow_match = match;
    return frame;
}

/*
 * The tests of a decided frame (d has a best frame): the trajectory test or recognised frames, else
 * following the path of an earlier loop (tracker.h, docs/contract.md 7.2); then, for a loop that starts a
 * path, the frames it takes back, whose best frame and slope the tracker keeps for hsart_tracker_backfill
 * (its one write to the tracker). Returns the frame the path
 * predicts for the next frame's best: this frame's matched frame + 1 after a loop (its best frame, or the
 * path's own frame when keep_path kept it), its best frame + 1 when that stays on the path it was predicted
 * at; 0 when it leaves it (and the path is not kept), when there was no path, and always when following is
 * off (min_follow_score 0). slope: the best frame's best slope (hsart_seq_best_slope). Out of line: inlined in
 * hsart_tracker_descriptor it took more code than its call.
 */
HSART_NOINLINE static uint32_t decide(hsart_tracker_t *tracker, hsart_tracker_decision_t *decision, uint32_t slope)
{
    hsart_seq_decision_t *d = &decision->sequence;
    const hsart_tracker_config_t *c = &tracker->config;
    const uint32_t best = d->best_frame;
    uint32_t at = best; /* the frame the decision matches: the best, or the path's own (keep_path) */
    uint32_t measured, predicted;
    int on_path;
    decision->trajectory_match = trajectory_match(tracker, d->frame, best, slope);
    decision->recognised = recognised_frames(tracker, d->frame);
    /* The best frame lies in the history: the matcher scores only the frames it holds. */
    decision->follow_match = pair_match(tracker, d->frame, best, &measured);
    predicted = tracker->follow;
    /* |best - predicted| <= tolerance as one compare: predicted - best + tolerance, modulo 2^32, is at most 2
     * tolerance exactly then (it wraps when best lies above the prediction). 1 <= predicted <= t - 1 <=
     * UINT32_MAX - 2 (a matched frame + 1, below this frame) and best <= t leave no other wrap. */
    on_path = predicted != 0 &&
              predicted - best + HSART_TRACKER_FOLLOW_TOLERANCE <= 2u * HSART_TRACKER_FOLLOW_TOLERANCE;
    if (decision->trajectory_match < c->min_trajectory_match &&
        (c->min_recognised == 0 || decision->recognised < c->min_recognised)) {
        d->loop = false;
    }
    if (d->loop) {
        /* A loop of the tests (not followed) starts a path after a frame that was no loop. */
        if (!tracker->last.sequence.loop && c->backfill > 0) {
            decision->backfilled = backfilled_frames(tracker, d->frame, best, slope);
            tracker->back_best = best;
            tracker->back_slope = slope;
        }
    } else if (predicted != 0 && c->min_follow_score > 0) {
        /* On the path: its best frame, when it stands out enough and matches; off it: the path's own. */
        uint32_t kept = HSART_SEQ_NO_FRAME;
        if (on_path) {
            if (d->best_score >= c->min_follow_score && follows_match(c, decision->follow_match)) {
                kept = best;
            }
        } else if (c->keep_path) {
            kept = kept_on_path(tracker, d->frame, predicted, decision);
        }
        if (kept != HSART_SEQ_NO_FRAME) {
            at = kept;
            d->loop = true;
            decision->followed = 1;
        }
    }
    d->matched_frame = d->loop ? at : HSART_SEQ_NO_FRAME;
    /* at < frame < UINT32_MAX: + 1 neither wraps nor reads as none. No following, no path kept. */
    return c->min_follow_score > 0 && (d->loop || on_path) ? at + 1u : 0u;
}

/* Present the frame's input (unorm16, or unorm8 when narrow) with the match of every cell. Out of line: with one
 * weight format built (HSART_WEIGHT_BITS) GCC inlined it, and the stacked arguments of its call took 8 B more of
 * hsart_tracker_descriptor's frame, on the working memory's deepest path (tools/footprint.py). */
HSART_NOINLINE static hsart_status_t present(hsart_tracker_t *tracker, const void *input, int narrow, size_t length,
                                             bool learn, hsart_art_result_t *r)
{
    /* The scores buffer is the arena's, of the memory's capacity: no check of it a frame. */
    return hsart_art_present_bound(&tracker->memory, input, narrow, length, learn, r, tracker->scores);
}

/* The largest distance the hold's mean takes: its differences and updates stay within int32. */
#define HOLD_MAX_DISTANCE (1u << 30)

/* The L1 distance of two descriptors of n elements (unorm16, or unorm8 when narrow, counted in unorm16 units:
 * x 257), clamped to HOLD_MAX_DISTANCE. */
static uint32_t distance(const void *a, const void *b, int narrow, size_t n)
{
    const uint16_t *a16 = (const uint16_t *)a, *b16 = (const uint16_t *)b;
    const uint8_t *a8 = (const uint8_t *)a, *b8 = (const uint8_t *)b;
    const uint32_t unit = narrow ? 257u : 1u;
    uint32_t sum = 0;
    size_t i;
    for (i = 0; i < n; i++) {
        const uint32_t x = narrow ? a8[i] : a16[i], y = narrow ? b8[i] : b16[i];
        sum += (x > y ? x - y : y - x) * unit;
        if (sum > HOLD_MAX_DISTANCE) { /* below 2^30 + 2^16 here: no wrap */
            return HOLD_MAX_DISTANCE;
        }
    }
    return sum;
}

#if HSART_TRACKER_HOLD_STAY > 2
#error "is_held's 32-bit threshold needs stay * hold <= 512"
#endif

/*
 * Whether the frame is held (tracker.h, docs/contract.md 7.4): a reference, at least
 * HSART_TRACKER_HOLD_WARMUP distances in the mean, and the frame's distance to the reference below hold / 256
 * of the mean, or below HSART_TRACKER_HOLD_STAY times that while the frame before was held (a stop seen
 * through sensor noise stays held). *dist is that distance (with a reference, whatever the hold), for the
 * mean when it is kept.
 */
HSART_NOINLINE static int is_held(const hsart_tracker_t *tracker, const void *input, int narrow, size_t length, uint32_t *dist)
{
    uint32_t mean, p;
    if (tracker->hold_frames == 0) {
        return 0; /* no reference: the first frame, or the first since a restart */
    }
    *dist = distance(input, tracker->reference, narrow, length);
    mean = tracker->hold_mean;
    /* p = stay * hold <= 2 * 256 (HSART_TRACKER_HOLD_STAY, init's range of hold). */
    p = (tracker->held_frames > 0 ? HSART_TRACKER_HOLD_STAY : 1u) * tracker->config.hold;
    /* dist * 256 < p * mean, in 32 bits: with mean = 256 mh + ml (ml < 256) it is dist < p mh + ceil(p ml
     * / 256) (dist is whole), and mean <= 2^30 keeps p mh <= 2^31 and the sum below 2^32. No division. */
    return tracker->hold_frames - 1u >= HSART_TRACKER_HOLD_WARMUP &&
           *dist < p * (mean >> 8) + ((p * (mean & 255u) + 255u) >> 8);
}

/* A kept frame: its distance into the hold's mean (the exact mean up to the window, then exponential, as
 * seq.h's cell means), and its input (the memory's: unorm8 when narrow) becomes the reference. */
HSART_NOINLINE static void keep(hsart_tracker_t *tracker, const void *input, int narrow, size_t length, uint32_t dist)
{
    if (tracker->hold_frames > 0) {
        const uint32_t n = tracker->hold_frames < HSART_TRACKER_HOLD_WINDOW ? tracker->hold_frames
                                                                           : HSART_TRACKER_HOLD_WINDOW;
        const int32_t step = ((int32_t)dist - (int32_t)tracker->hold_mean) / (int32_t)n; /* both <= 2^30 */
        tracker->hold_mean = (uint32_t)((int32_t)tracker->hold_mean + step);
    }
    if (tracker->hold_frames <= HSART_TRACKER_HOLD_WINDOW) {
        tracker->hold_frames++;
    }
    memcpy(tracker->reference, input, length * (narrow ? 1u : sizeof(uint16_t)));
}

/*
 * The camera frame of kept frame k, which a layer names (none stays none). The history's kept frames are
 * in the ring; an older one (the single-frame candidate's runs reach further back) is numbered with the
 * offset of the history's oldest kept frame: exact when no frame was held between the two. One ring read
 * for both: k + (camera(slot) - slot), modulo 2^32, is camera(k) itself when the slot is k's.
 */
static uint32_t camera_frame(const hsart_tracker_t *tracker, uint32_t k, uint32_t none)
{
    const uint32_t h = tracker->config.history, now = tracker->kept; /* now: this frame, in the ring */
    const uint32_t oldest = now >= h - 1u ? now - (h - 1u) : 0u;
    const uint32_t slot = k >= oldest ? k : oldest;
    if (k == none) {
        return none;
    }
    return k + (tracker->camera[slot % h] - slot);
}

/* The decision's frames, the layers' kept frames, as the camera's. */
HSART_NOINLINE static void number_as_camera(const hsart_tracker_t *tracker, hsart_tracker_decision_t *decision)
{
    hsart_loop_decision_t *c = &decision->candidate;
    hsart_seq_decision_t *d = &decision->sequence;
    decision->frame = c->frame = d->frame = tracker->frame;
    c->candidate_frame = camera_frame(tracker, c->candidate_frame, HSART_LOOP_NO_FRAME);
    c->matched_frame = camera_frame(tracker, c->matched_frame, HSART_LOOP_NO_FRAME);
    d->best_frame = camera_frame(tracker, d->best_frame, HSART_SEQ_NO_FRAME);
    d->matched_frame = camera_frame(tracker, d->matched_frame, HSART_SEQ_NO_FRAME);
}

/* A held frame: the last kept frame's decision, this frame's number, nothing learned. */
HSART_NOINLINE static void repeat_last(const hsart_tracker_t *tracker, hsart_tracker_decision_t *decision)
{
    *decision = tracker->last;
    decision->frame = decision->candidate.frame = decision->sequence.frame = tracker->frame;
    decision->is_new = 0;
    decision->learned = 0;
    decision->backfilled = 0;
    decision->held = 1;
}

hsart_status_t hsart_tracker_descriptor(hsart_tracker_t *tracker, const uint16_t *descriptor, size_t length,
                                        hsart_tracker_decision_t *decision)
{
    hsart_art_t *memory;
    hsart_art_result_t r;
    hsart_status_t status;
    const void *input = descriptor;
    int narrow;
    uint32_t follow = 0; /* the next frame's prediction (decide) */
    uint32_t dist = 0;   /* to the last kept frame (is_held) */
    bool learn;
    if (tracker == NULL || descriptor == NULL || decision == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (tracker->initialized != HSART_TRACKER_INITIALIZED) {
        return HSART_ERR_NOT_INITIALIZED;
    }
    if (tracker->frame == UINT32_MAX) { /* and so kept, never above frame (a snapshot's is checked so) */
        return HSART_ERR_SIZE_OVERFLOW;
    }
    memory = &tracker->memory;
    if (length != memory->config.dim) {
        return HSART_ERR_DESCRIPTOR_LENGTH;
    }
    learn = tracker->config.learn != 0;
    narrow = hsart_art_is_narrow(&memory->config);
    if (narrow) {
        /* 8-bit weights take the 8-bit descriptor, rounded once into the descriptor buffer (dim elements; in
         * place when the descriptor is the buffer, from hsart_tracker_frame). The hold compares these too. */
        (void)hsart_art_narrow(descriptor, length, (uint8_t *)(void *)tracker->descriptor);
        input = tracker->descriptor;
    }
    if (is_held(tracker, input, narrow, length, &dist)) {
        repeat_last(tracker, decision);
        tracker->frame++;
        tracker->held_frames++; /* < frame: no wrap */
        return HSART_OK;
    }
    /* A full memory changed nothing: present again, recognising only (which never finds the memory full). One
     * call in a loop rather than a second call's setup of its arguments. */
    while ((status = present(tracker, input, narrow, length, learn, &r)) == HSART_ERR_MEMORY_FULL) {
        learn = false;
    }
    if (status != HSART_OK) {
        return status;
    }
    memset(decision, 0, sizeof *decision);
    decision->learned = learn;
    decision->is_new = r.is_new;
    /* The memory's frames count learning presentations; the other layers see the kept frames. */
    r.frame = tracker->kept;
    {
        /* Nothing learned: no run for the single-frame candidate (the cell HSART_ART_NO_CELL, -1, all bits
         * set, as learn - 1 is without learning: a select GCC would thread into two calls), but the
         * sequence matcher files the frame under the cell it resonated with, else its best cell. */
        const int32_t resonated = r.cell;
        r.cell |= (int32_t)learn - 1;
        status = hsart_loop_advance(&tracker->candidate, &r, &decision->candidate); /* bound by the init */
        if (!learn) {
            r.cell = resonated >= 0 ? resonated : best_cell(tracker->scores, memory->count);
            r.match_q = r.cell >= 0 ? tracker->scores[r.cell] : 0;
        }
    }
    decision->cell = r.cell;
    decision->match_q = r.match_q;
    if (status == HSART_OK && r.cell >= 0) {
        hsart_seq_decision_t *d = &decision->sequence;
        /* The tracker's own matcher, sound since its init: hsart_seq_update's checks of the frame only. */
        status = hsart_seq_advance(&tracker->sequence, &r, tracker->scores, memory->count, d);
        if (status == HSART_OK && d->best_frame != HSART_SEQ_NO_FRAME) {
            /* The best slope found here, not in decide: the matcher's scorer takes the deepest frame of a
             * tracker's frame, and decide's own would add to it (tools/footprint.py's stack limit). */
            const uint32_t v = hsart_seq_best_slope(&tracker->sequence, d->best_frame);
            follow = decide(tracker, decision, tracker->sequence.config.slopes[v]);
        }
    } else if (status == HSART_OK) {
        /* No cell to file under: the sequences break here and start again at the next frame. */
        status = hsart_seq_reset(&tracker->sequence);
        decision->sequence.best_frame = decision->sequence.matched_frame = HSART_SEQ_NO_FRAME;
        decision->sequence.best_score = decision->sequence.sequence_score = INT32_MIN;
    }
    if (status == HSART_OK) {
        tracker->camera[tracker->kept % tracker->config.history] = tracker->frame;
        number_as_camera(tracker, decision);
        keep(tracker, input, narrow, length, dist);
        tracker->last = *decision;
        tracker->held_frames = 0;
        tracker->follow = follow; /* 0 without a cell or a best frame: the path is lost */
        tracker->kept++;
        tracker->frame++;
    }
    return status;
}

hsart_status_t hsart_tracker_frame(hsart_tracker_t *tracker, const hsart_image_t *image,
                                   hsart_tracker_decision_t *decision)
{
    hsart_status_t status;
    if (tracker == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    if (tracker->initialized != HSART_TRACKER_INITIALIZED) {
        return HSART_ERR_NOT_INITIALIZED;
    }
    status = hsart_tracker_describe_image(tracker, image);
    if (status != HSART_OK) {
        return status;
    }
    return hsart_tracker_descriptor(tracker, tracker->descriptor, tracker->memory.config.dim, decision);
}

hsart_status_t hsart_tracker_backfill(const hsart_tracker_t *tracker, uint32_t *frames, uint32_t *matched, size_t n,
                                      size_t *count)
{
    uint32_t i, backfilled;
    if (tracker == NULL || count == NULL || (n > 0 && (frames == NULL || matched == NULL))) {
        return HSART_ERR_NULL_POINTER;
    }
    if (tracker->initialized != HSART_TRACKER_INITIALIZED) {
        return HSART_ERR_NOT_INITIALIZED;
    }
    /* The last kept frame's, right after it: kept - 1 is its kept frame, frame - 1 its camera frame. */
    backfilled = tracker->held_frames == 0 ? tracker->last.backfilled : 0u;
    *count = backfilled;
    if (n < backfilled) {
        return HSART_ERR_BUFFER_TOO_SMALL;
    }
    for (i = 1; i <= backfilled; i++) {
        /* best - off lies in the decision's history (backfilled_frames); that frame's camera frame took the
         * slot of the kept frame before the history's oldest: the ring still holds the reference's. */
        frames[i - 1u] = tracker->frame - 1u - i;
        matched[i - 1u] = tracker->camera[(tracker->back_best - hsart_seq_off(tracker->back_slope, i)) %
                                          tracker->config.history];
    }
    return HSART_OK;
}
