/* The RAM queries, hsart_tracker_arena_words and hsart_tracker_ram (include/hsart/tracker.h). A file of
 * their own: a firmware that sizes its arena with HSART_TRACKER_ARENA_WORDS does not link them. */
#include <stdint.h>

#include "hsart/tracker.h"
#include "tracker_internal.h"

hsart_status_t hsart_tracker_arena_words(const hsart_tracker_config_t *config, size_t *words)
{
    hsart_tracker_layout_t l;
    hsart_status_t status;
    if (config == NULL || words == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    status = hsart_tracker_plan(config, &l);
    if (status == HSART_OK) {
        *words = l.total;
    }
    return status;
}

hsart_status_t hsart_tracker_ram(const hsart_tracker_config_t *config, hsart_tracker_ram_t *ram)
{
    hsart_tracker_layout_t l;
    hsart_status_t status;
    if (config == NULL || ram == NULL) {
        return HSART_ERR_NULL_POINTER;
    }
    status = hsart_tracker_plan(config, &l);
    if (status != HSART_OK) {
        return status;
    }
    if (l.total > (SIZE_MAX - sizeof(hsart_tracker_t)) / 4u) {
        return HSART_ERR_SIZE_OVERFLOW;
    }
    /* Each buffer's words: the distance to the next one (the plan's order). */
    ram->weights = 4u * (l.cells - l.weights);
    ram->cells = 4u * (l.runs - l.cells);
    ram->runs = 4u * (l.scores - l.runs);
    ram->scores = 4u * (l.rows - l.scores);
    ram->rows = 4u * (l.means - l.rows);
    ram->means = 4u * (l.history - l.means);
    ram->history = 4u * (l.candidates - l.history);
    ram->candidates = 4u * (l.camera - l.candidates);
    ram->camera = 4u * (l.reference - l.camera);
    ram->reference = 4u * (l.descriptor - l.reference);
    ram->descriptor = 4u * (l.scratch - l.descriptor);
    ram->scratch = 4u * (l.total - l.scratch);
    ram->arena = 4u * l.total;
    ram->total = ram->arena + sizeof(hsart_tracker_t);
    return HSART_OK;
}
