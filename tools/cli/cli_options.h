/**
 * @file cli_options.h
 * @brief Command line of the hsart tool: every parameter of the descriptor,
 *        the memory and loop detection, parsed and range-checked before any
 *        work starts.
 */
#ifndef HSART_CLI_OPTIONS_H
#define HSART_CLI_OPTIONS_H

#include <stdbool.h>

#include "hsart/hsart.h"

/** Exit codes of the tool (documented in --help and the README). */
enum cli_exit {
    EXIT_OK = 0,         /**< every frame processed */
    EXIT_LIBRARY = 1,    /**< the library refused (e.g. HSART_ERR_MEMORY_FULL), named on stderr */
    EXIT_USAGE = 2,      /**< bad command line */
    EXIT_OPEN = 3,       /**< an input does not exist or cannot be opened */
    EXIT_EMPTY = 4,      /**< the input holds no frame: a folder without images, a video without a readable frame */
    EXIT_DECODE = 5,     /**< a frame or image could not be decoded (run stops with --on-error stop) */
    EXIT_MEMORY_FILE = 6 /**< --load, --map or --save failed (bad blob, unwritable file) */
};

/** The tool's default capacity, in cells (the library's is 1024): 38 MB of arena at the default
 *  descriptor, of which only the cells made are ever written, so a recording of about 100,000 frames or
 *  more (some 3 frames a cell) fills it. */
#define CLI_DEFAULT_CAPACITY 65536u

/** The largest --history: 2^28 frames (2.5 GiB of history at 10 bytes a frame). Without --history a folder
 *  of more frames than the library's default (4096) takes its frame count, up to this, so that a loop
 *  reaches back to the folder's first frame as in hsart.eval, which keeps the whole recording. */
#define CLI_MAX_HISTORY (1ul << 28)

/** The columns `hsart run` prints, one row per frame: those of hsart.eval's frames.csv. */
#define CLI_RUN_COLUMNS \
    "frame,cell,new,loop,matched_frame,score,candidate_frame,candidate_score,best_frame,trajectory_match,recognised," \
    "follow_match,followed,held,taken_back"

typedef enum cli_command { CLI_DESCRIBE, CLI_RUN } cli_command_t;
typedef enum cli_format { CLI_CSV, CLI_JSON } cli_format_t;

typedef struct cli_options {
    cli_command_t command;
    /** The tracker's configuration, every field from the options: describe, memory, candidate (the
     *  single-frame layer, --filter chain), sequence, history (--history: frames a sequence loop can reach
     *  back), min_trajectory_match, min_recognised, min_follow_score, min_follow_match, hold, backfill and
     *  keep_path (their --options, in hsart_tracker_config_t's units). */
    hsart_tracker_config_t tracker;
    bool chain;         /**< --filter chain (default sequence) */
    cli_format_t format;
    bool stop_on_error; /**< --on-error stop (default skip) */
    bool stats;         /**< timing summary on stderr */
    const char *load;   /**< --load FILE or NULL */
    const char *map;    /**< --map FILE or NULL: a taught map (include/hsart/map.h) */
    const char *save;   /**< --save FILE or NULL */
    bool capacity_set;  /**< --capacity given (else the loaded blob's, or the default) */
    bool exclusion_set; /**< --exclusion given (else a dataset folder's dataset.json's, or the default) */
    bool history_set;   /**< --history given (a --load'ed snapshot's history still replaces it; else the default,
                             or a folder's frames) */
    bool weight_bits_set; /**< --weight-bits given: a --load or --map blob must have that format */
    char **inputs;      /**< IMAGE... or SOURCE */
    int input_count;
} cli_options_t;

/** Parse argv; on error prints the reason and returns EXIT_USAGE; --help prints and returns -1. */
int cli_parse(int argc, char **argv, cli_options_t *options);

#endif /* HSART_CLI_OPTIONS_H */
