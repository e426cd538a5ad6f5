/*
 * libFuzzer target: what `hsart run` reads of a dataset.json (tools/cli/dataset_meta.h) on arbitrary bytes.
 * Every input gets one of the three verdicts, a found exclusion is in range, a refused one says why, and
 * the verdict does not depend on the whitespace around the object.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "dataset_meta.h"

enum { MAX_INPUT = 1 << 16 };

static char padded[MAX_INPUT + 2];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char fault[200], again_fault[200];
    uint32_t exclusion = UINT32_MAX, again = UINT32_MAX;
    cli_meta_status_t verdict, padded_verdict;
    if (size > MAX_INPUT) {
        return 0;
    }
    fault[0] = '\0';
    verdict = cli_meta_exclusion((const char *)data, size, &exclusion, fault, sizeof fault);
    if (verdict == CLI_META_FOUND && exclusion > CLI_MAX_EXCLUSION) {
        abort();
    }
    if (verdict != CLI_META_FOUND && exclusion != UINT32_MAX) {
        abort(); /* set only when found */
    }
    if (verdict == CLI_META_BAD && fault[0] == '\0') {
        abort();
    }
    if (verdict != CLI_META_FOUND && verdict != CLI_META_ABSENT && verdict != CLI_META_BAD) {
        abort();
    }
    padded[0] = '\n';
    memcpy(padded + 1, data, size);
    padded[size + 1] = ' ';
    padded_verdict = cli_meta_exclusion(padded, size + 2, &again, again_fault, sizeof again_fault);
    if (padded_verdict != verdict || (verdict == CLI_META_FOUND && again != exclusion)) {
        abort();
    }
    return 0;
}
