/*
 * The layout of every public struct: its size and the offset of each field
 * that follows a field whose size could depend on the compiler's enum
 * setting. tests/meson.build builds this twice, with and without
 * -fshort-enums, and the two outputs must be equal.
 */
#include <stddef.h>
#include <stdio.h>

#include "hsart/hsart.h"

#define SIZE(type) printf("%s %zu\n", #type, sizeof(type))
#define AT(type, field) printf("%s.%s %zu\n", #type, #field, offsetof(type, field))

int main(void)
{
    SIZE(hsart_image_t);
    AT(hsart_image_t, format);
    SIZE(hsart_describe_config_t);
    AT(hsart_describe_config_t, norm);
    AT(hsart_describe_config_t, use_roi);
    AT(hsart_describe_config_t, horizon);
    SIZE(hsart_art_config_t);
    SIZE(hsart_cell_t);
    SIZE(hsart_art_t);
    SIZE(hsart_art_result_t);
    SIZE(hsart_loop_config_t);
    SIZE(hsart_loop_cell_t);
    SIZE(hsart_loop_t);
    SIZE(hsart_loop_decision_t);
    SIZE(hsart_seq_config_t);
    SIZE(hsart_seq_cell_t);
    SIZE(hsart_seq_t);
    AT(hsart_seq_t, candidate_mean);
    AT(hsart_seq_t, candidate_mad);
    AT(hsart_seq_t, scored);
    SIZE(hsart_seq_decision_t);
    SIZE(hsart_tracker_config_t);
    AT(hsart_tracker_config_t, memory);
    AT(hsart_tracker_config_t, candidate);
    AT(hsart_tracker_config_t, sequence);
    AT(hsart_tracker_config_t, history);
    AT(hsart_tracker_config_t, backfill);
    AT(hsart_tracker_config_t, keep_path);
    SIZE(hsart_tracker_t);
    AT(hsart_tracker_t, memory);
    AT(hsart_tracker_t, scratch_len);
    AT(hsart_tracker_t, reference);
    AT(hsart_tracker_t, camera);
    AT(hsart_tracker_t, frame);
    AT(hsart_tracker_t, kept);
    AT(hsart_tracker_t, held_frames);
    AT(hsart_tracker_t, last);
    AT(hsart_tracker_t, initialized);
    AT(hsart_tracker_decision_t, held);
    SIZE(hsart_tracker_decision_t);
    SIZE(hsart_flash_t);
    AT(hsart_flash_t, program_unit);
    SIZE(hsart_journal_saver_t);
    AT(hsart_journal_saver_t, status);
    AT(hsart_journal_saver_t, buffer);
    return 0;
}
