/* Internals shared by tracker.c, tracker_ram.c, snapshot.c and journal.c. */
#ifndef HSART_TRACKER_INTERNAL_H
#define HSART_TRACKER_INTERNAL_H

#include <stddef.h>

#include "hsart/tracker.h"
#include "persist_internal.h"

/* The arena's buffers, in words from its start, for one configuration. */
typedef struct hsart_tracker_layout {
    size_t weights, cells, runs, scores, rows, means, history, candidates, camera, reference, descriptor, scratch, total;
    size_t weights_len, cells_len, rows_len, history_words, scratch_len, dim;
    hsart_art_config_t memory; /* the configuration's memory at dim, which the memory's init takes */
} hsart_tracker_layout_t;

/* The arena's buffers, in the order of HSART_TRACKER_ARENA_WORDS. */
#define HSART_TRACKER_BUFFERS 12u

/* Each buffer's index in that order (hsart_tracker_layout_offset, hsart_tracker_layout_at). */
enum {
    HSART_TRACKER_BUF_WEIGHTS, HSART_TRACKER_BUF_CELLS, HSART_TRACKER_BUF_RUNS, HSART_TRACKER_BUF_SCORES,
    HSART_TRACKER_BUF_ROWS, HSART_TRACKER_BUF_MEANS, HSART_TRACKER_BUF_HISTORY, HSART_TRACKER_BUF_CANDIDATES,
    HSART_TRACKER_BUF_CAMERA, HSART_TRACKER_BUF_REFERENCE, HSART_TRACKER_BUF_DESCRIPTOR, HSART_TRACKER_BUF_SCRATCH
};

/* Offset i of layout l: i below HSART_TRACKER_BUFFERS, buffer i's in the arena's order (weights .. scratch),
 * i = HSART_TRACKER_BUFFERS, the total; each buffer's words the distance to the next. hsart_tracker_plan
 * places them, hsart_tracker_bind binds them, tracker_map.c moves them back past a map's weights and
 * tracker_ram.c measures them. Read or written without an array of pointers: the offsets are l's first
 * members, all size_t, so offset i lies i size_t from l's start (checked below). */
static inline size_t *hsart_tracker_layout_offset(hsart_tracker_layout_t *l, size_t i)
{
    return (size_t *)(void *)((unsigned char *)l + i * sizeof(size_t));
}

/* Offset i of layout l, read: as hsart_tracker_layout_offset. */
static inline size_t hsart_tracker_layout_at(const hsart_tracker_layout_t *l, size_t i)
{
    return *(const size_t *)(const void *)((const unsigned char *)l + i * sizeof(size_t));
}

/* The offsets in their order, one size_t apart: a negative array size stops the build otherwise. */
typedef char hsart_tracker_layout_offsets_packed[offsetof(hsart_tracker_layout_t, weights) == 0 &&
                                                         offsetof(hsart_tracker_layout_t, scratch) ==
                                                             (HSART_TRACKER_BUFFERS - 1u) * sizeof(size_t) &&
                                                         offsetof(hsart_tracker_layout_t, total) ==
                                                             HSART_TRACKER_BUFFERS * sizeof(size_t)
                                                     ? 1
                                                     : -1];

/* The tracker's own options in range (learn 0 or 1, min_trajectory_match and min_follow_match unorm16,
 * min_recognised at most HSART_SEQ_MAX_LENGTH, min_follow_score 0..2^30, hold 0..256, backfill below
 * HSART_SEQ_MAX_LENGTH, keep_path 0 or 1): checked by both inits (tracker.c). */
int hsart_tracker_options_valid(const hsart_tracker_config_t *c);

/* The arena's layout for a configuration, every size checked (tracker.c); *l is all written on HSART_OK only
 * (every caller reads it then only). */
hsart_status_t hsart_tracker_plan(const hsart_tracker_config_t *c, hsart_tracker_layout_t *l);

/* hsart_describe of image into the descriptor buffer of an initialized tracker, with its configuration and
 * scratch (hsart_tracker_frame, hsart_wm_frame); HSART_ERR_DIMENSION for a tracker of descriptors of another
 * length, which the plan gave no scratch. */
static inline hsart_status_t hsart_tracker_describe_image(hsart_tracker_t *tracker, const hsart_image_t *image)
{
    if (tracker->scratch_len == 0) {
        /* A tracker for descriptors of another length (the plan's mark: its dim, which no load changes, is not
         * the descriptor's). */
        return HSART_ERR_DIMENSION;
    }
    return hsart_describe(image, &tracker->config.describe, tracker->scratch, tracker->scratch_len,
                          tracker->descriptor, tracker->memory.config.dim);
}

/* The rest of an init once tracker->memory is set up (the rest of *tracker zeroed): the candidate layer
 * and the sequence matcher in their buffers of l, the configuration, the scratch pointers. On error the
 * tracker is zeroed. */
hsart_status_t hsart_tracker_bind(hsart_tracker_t *tracker, const hsart_tracker_config_t *config,
                                  const hsart_tracker_layout_t *l, uint32_t *arena);

/* Forget the frames, the candidates and the sequences; keep the memory (an initialized tracker). */
hsart_status_t hsart_tracker_restart(hsart_tracker_t *tracker);

/* Stream the tracker's snapshot (snapshot.h) to sink in chunks at increasing offsets; window NULL for all of it. */
hsart_status_t hsart_snapshot_encode(const hsart_tracker_t *tracker, hsart_persist_sink_t sink, void *context,
                                     const hsart_window_t *window);

/*
 * Check the snapshot (version 3 or 2) or memory blob (version 1) of length bytes
 * that source reads, completely, and its fit into tracker; then, if load is
 * nonzero, load it with a second read. A failed check changes nothing.
 */
hsart_status_t hsart_snapshot_decode(hsart_tracker_t *tracker, hsart_persist_source_t source, void *context,
                                     size_t length, int load);

#endif /* HSART_TRACKER_INTERNAL_H */
