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
    {
        /* Each buffer's bytes: 4 times its distance to the next one (the plan's order, which ram's fields
         * follow). */
        size_t *const bytes[HSART_TRACKER_BUFFERS] = {
            &ram->weights, &ram->cells,      &ram->runs,   &ram->scores,    &ram->rows,       &ram->means,
            &ram->history, &ram->candidates, &ram->camera, &ram->reference, &ram->descriptor, &ram->scratch};
        unsigned i;
        for (i = 0; i < HSART_TRACKER_BUFFERS; i++) {
            *bytes[i] = 4u * (hsart_tracker_layout_at(&l, i + 1u) - hsart_tracker_layout_at(&l, i));
        }
    }
    ram->arena = 4u * l.total;
    ram->total = ram->arena + sizeof(hsart_tracker_t);
    return HSART_OK;
}
