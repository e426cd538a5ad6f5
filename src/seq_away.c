/* The sequence matcher's scoring for a working memory (wm.h): the terms of frames away imputed. */
/* Blocks of 16 candidates, not 32: the block's sums and counts (6 bytes a candidate) are on the stack of
 * hsart_wm_frame's deepest path, within its 512 B on a Cortex-M0+ (tools/footprint.py). */
#define SEQ_BLOCK 16u
#include "seq_block.h"
#include "seq_internal.h"

/* Query frame t's n candidates, from the oldest frame in the history (as hsart_seq_update finds them). */
void hsart_seq_scores_away(const hsart_seq_t *seq, uint32_t t, uint32_t n, int32_t *out)
{
    const uint32_t lowest = t + 1u - hsart_seq_reach(seq);
    seq_all_scores(seq, t, n, lowest, t % seq->config.length, lowest % seq->history_frames, out, 1);
}
