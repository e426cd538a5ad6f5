/* Command-line parsing of the hsart tool (cli_options.h). */
#define _GNU_SOURCE /* getopt_long */
#include "cli_options.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage[] =
    "usage: hsart describe [OPTIONS] IMAGE...\n"
    "       hsart run [OPTIONS] SOURCE\n"
    "\n"
    "describe  prints one descriptor per image (CSV: file, then the elements; or JSON lines).\n"
    "run       streams SOURCE (an image folder, or a dataset folder with images/, in natural\n"
    "          order; a video file; or a camera index such as 0) through the descriptor, the\n"
    "          visual memory and loop detection, and prints one line per frame:\n"
    "          " CLI_RUN_COLUMNS "\n"
    "          (frames -1 for none; score in deviations above the frame's other candidates,\n"
    "          with --filter chain the chain's, in [0, 1];\n"
    "          candidate_score, trajectory_match and follow_match in [0, 1]; best_frame: the\n"
    "          sequence filter's best candidate, a loop or not; recognised: of the last\n"
    "          --length frames; follow_match: the frame's cell against best_frame's (a\n"
    "          loop kept on its path, --keep-path: against matched_frame's);\n"
    "          followed: 1 when the frame is a loop only because it lies on the path of an\n"
    "          earlier loop; held: 1 when the camera stood still (--hold) and the frame\n"
    "          repeats the last kept frame's line; taken_back: 1 when the frame was no\n"
    "          loop and a later loop took it back (--backfill), so each line comes\n"
    "          --backfill frames late; with --filter chain, best_frame is the matched\n"
    "          frame, trajectory_match, recognised, follow_match, followed and\n"
    "          taken_back are 0 and no line waits).\n"
    "          Memory use is fixed by --capacity.\n"
    "\n"
    "descriptor (docs/contract.md section 3):\n"
    "  --hue-bins N          hue bins, 1..32 (default 8)\n"
    "  --sat-bins N          saturation bins, 1..16 (default 4)\n"
    "  --grid COLSxROWS      patch grid, 1..16 each (default 2x2)\n"
    "  --step N              count every N-th column and row (default 1)\n"
    "  --norm sum|max        patch normalization (default sum)\n"
    "  --roi X,Y,W,H         attention window in pixels (default: the rows above the horizon)\n"
    "  --horizon N           rows above the horizon (default: half the height)\n"
    "memory (docs/contract.md section 4):\n"
    "  --vigilance X         in [0, 1] (default 0.98)\n"
    "  --choice X            in (0, 1] (default 0.001)\n"
    "  --learning-rate X     in (0, 1] (default 1)\n"
    "  --capacity N          most view cells, 1..2^24 (default 65536, or the loaded memory's;\n"
    "                        about 40 bytes a cell are written at the start, the rest as cells\n"
    "                        are made). A full memory learns no new cell: a frame that resonates\n"
    "                        with none is filed under its best cell, and is no evidence of a revisit\n"
    "  --weight-bits 16|8    weight format: 16 (default) or 8 bits, half the RAM a cell\n"
    "                        (section 4.6); --load and --map keep the saved memory's\n"
    ;

/* The rest of the text (one string literal may hold at most 4,095 characters in C99). */
static const char usage_more[] =
    "loop detection (run):\n"
    "  --filter sequence|chain  the temporal filter: sequence matching over the view cells\n"
    "                        (default), or the consistency chain of single-frame candidates\n"
    "  --exclusion N         frames too recent to match (default 10, or a dataset folder's\n"
    "                        dataset.json exclusion_frames)\n"
    "  --length N            sequence: frames per sequence, 1..64 (default 12)\n"
    "  --history N           sequence: frames a loop can reach back (default 4096, or a folder's\n"
    "                        frames when it has more, as hsart.eval; 10 bytes each, 12 above\n"
    "                        65536 cells; each frame costs history x length x slopes additions)\n"
    "  --min-score X         sequence: how far the best candidate must stand above the frame's\n"
    "                        other candidates, in their mean absolute deviations, for a loop that\n"
    "                        is not followed (default 3.25)\n"
    "  --min-trajectory-match X  sequence: how well, in [0, 1], the cells of the last length frames\n"
    "                        must match those of the best candidate's stretch (default 0.968;\n"
    "                        0: no such test)\n"
    "  --min-recognised N    sequence: a loop needs no trajectory test when N of its last length\n"
    "                        frames are filed under cells already seen exclusion frames\n"
    "                        before them, 0..64 (default 3; 0: always the test)\n"
    ;
static const char usage_follow[] =
    "  --min-follow-score X  sequence: a frame that is no loop (below --min-score, or failing both\n"
    "                        tests) is one all the same when it lies on the path of an earlier\n"
    "                        loop and its best candidate stands X deviations out, X in\n"
    "                        [0, 2^22], rounded to 1/256 (default 2.5; 0: no following)\n"
    "  --min-follow-match X  sequence: how well, in [0, 1], a followed frame's cell must match its\n"
    "                        best candidate's (default 0.955)\n"
    "  --min-candidates N    sequence: candidates a decision needs, 2..2^31 (default 22)\n"
    "  --peak-drop X         sequence: fraction of the best score's height that bounds its peak,\n"
    "                        whose centre is the matched frame, in [0, 1] (default 0.1)\n"
    "  --slopes A,B,...      sequence: reference frames per query frame searched, 1 to 16 values\n"
    "                        in (0, 4] (default 0.8,0.89,1,1.125,1.25)\n"
    "  --hold X              hold a frame whose descriptor lies closer to the last kept frame's\n"
    "                        than X times the mean distance between kept frames (a camera that\n"
    "                        stands still): it repeats that frame's decision, X in [0, 1], rounded\n"
    "                        to 1/256 (default 0.25; 0: hold none)\n"
    "  --backfill N          sequence: a loop that starts a path takes back as loops up to N of\n"
    "                        the frames before it along its trajectory (--length - 1 at most),\n"
    "                        each one's cell matching its reference's at least\n"
    "                        --min-follow-match, 0..63 (default 4; 0: none)\n"
    "  --keep-path 0|1       sequence: 1 keeps the path of an earlier loop when a frame's best\n"
    "                        candidate leaves it: the frame is followed at the path's own frame\n"
    "                        when that one stands --min-follow-score out and its cell matches\n"
    "                        --min-follow-match; 0 ends the path there (default 1)\n"
    ;
static const char usage_rest[] =
    "  --cell-mean-window N  sequence: frames in each cell's mean match, which is subtracted\n"
    "                        from it (against perceptual aliasing), 0 (off)..65535 (default 256)\n"
    "  --consistency N       chain: consecutive consistent candidates, 1..32 (default 3)\n"
    "  --tolerance N         chain: frames of slack between matched frames, 0..1000 (default 2)\n"
    "  --min-match X         chain: drop candidates whose match is below X, in [0, 1] (default 0)\n"
    "  --max-gap N           chain: frames a chain may skip, 1..1000 (default 1)\n"
    "input and output:\n"
    "  --format csv|json     output format (default csv)\n"
    "  --load FILE           resume from a snapshot that --save wrote (every later decision as\n"
    "                        if the run had not stopped; it keeps its vigilance, choice, learning\n"
    "                        rate, sequence length and history, and its capacity unless --capacity\n"
    "                        is given), or start from a version-1 memory blob (a map)\n"
    "  --map FILE            run over a taught map read in place, whose cells never learn\n"
    "                        (include/hsart/map.h): a memory blob, or the memory of a snapshot;\n"
    "                        its vigilance, choice and learning rate, and its capacity unless\n"
    "                        --capacity is given (which counts the map's cells too)\n"
    "  --save FILE           save a snapshot of the whole tracker at the end (format version 3;\n"
    "                        atomically: a temporary file, then rename; a link is written\n"
    "                        through); FILE must be a regular file or a new name in a folder\n"
    "                        that can be written, checked before the first frame\n"
    "  --on-error skip|stop  an undecodable frame is reported on stderr, then skipped (default)\n"
    "                        or ends the run with exit status 5\n"
    "  --stats               timing on stderr: frames per second with and without decoding\n"
    "  --help                this text\n"
    "\n"
    "exit status: 0 done; 1 library error (its status named on stderr);\n"
    "2 bad command line; 3 input missing or unopenable, or a dataset folder's dataset.json\n"
    "that hsart.eval would refuse (docs/cli.md); 4 no frame (a folder without images,\n"
    "a video without a readable frame);\n"
    "5 undecodable frame (describe: any; run: with --on-error stop, or every frame); 6 --load/--map/--save\n"
    "failed.\n";

enum {
    OPT_HUE = 256, OPT_SAT, OPT_GRID, OPT_STEP, OPT_NORM, OPT_ROI, OPT_HORIZON, OPT_VIGILANCE, OPT_CHOICE,
    OPT_RATE, OPT_CAPACITY, OPT_EXCLUSION, OPT_CONSISTENCY, OPT_TOLERANCE, OPT_MIN_MATCH, OPT_MAX_GAP, OPT_FORMAT,
    OPT_LOAD, OPT_SAVE, OPT_ON_ERROR, OPT_STATS, OPT_HELP, OPT_FILTER, OPT_LENGTH, OPT_HISTORY, OPT_MIN_SCORE,
    OPT_CELL_MEAN_WINDOW, OPT_MIN_CANDIDATES, OPT_PEAK_DROP, OPT_SLOPES, OPT_MAP, OPT_WEIGHT_BITS, OPT_MIN_TRAJECTORY_MATCH,
    OPT_MIN_RECOGNISED, OPT_MIN_FOLLOW_SCORE, OPT_MIN_FOLLOW_MATCH, OPT_HOLD,
    OPT_BACKFILL,
    OPT_KEEP_PATH
};

/* 1 for the options describe takes (the descriptor's, the output format and help), and for getopt's faults,
 * which the switch reports. */
static int describes(int c)
{
    return c == OPT_HUE || c == OPT_SAT || c == OPT_GRID || c == OPT_STEP || c == OPT_NORM || c == OPT_ROI ||
           c == OPT_HORIZON || c == OPT_FORMAT || c == OPT_HELP || c == 'h' || c == ':' || c == '?';
}

static const struct option long_options[] = {
    {"hue-bins", required_argument, NULL, OPT_HUE}, {"sat-bins", required_argument, NULL, OPT_SAT},
    {"grid", required_argument, NULL, OPT_GRID}, {"step", required_argument, NULL, OPT_STEP},
    {"norm", required_argument, NULL, OPT_NORM}, {"roi", required_argument, NULL, OPT_ROI},
    {"horizon", required_argument, NULL, OPT_HORIZON}, {"vigilance", required_argument, NULL, OPT_VIGILANCE},
    {"choice", required_argument, NULL, OPT_CHOICE}, {"learning-rate", required_argument, NULL, OPT_RATE},
    {"capacity", required_argument, NULL, OPT_CAPACITY}, {"exclusion", required_argument, NULL, OPT_EXCLUSION},
    {"weight-bits", required_argument, NULL, OPT_WEIGHT_BITS},
    {"consistency", required_argument, NULL, OPT_CONSISTENCY}, {"tolerance", required_argument, NULL, OPT_TOLERANCE},
    {"min-match", required_argument, NULL, OPT_MIN_MATCH}, {"max-gap", required_argument, NULL, OPT_MAX_GAP},
    {"format", required_argument, NULL, OPT_FORMAT}, {"load", required_argument, NULL, OPT_LOAD},
    {"map", required_argument, NULL, OPT_MAP},
    {"save", required_argument, NULL, OPT_SAVE}, {"on-error", required_argument, NULL, OPT_ON_ERROR},
    {"stats", no_argument, NULL, OPT_STATS}, {"help", no_argument, NULL, OPT_HELP},
    {"filter", required_argument, NULL, OPT_FILTER}, {"length", required_argument, NULL, OPT_LENGTH},
    {"history", required_argument, NULL, OPT_HISTORY}, {"min-score", required_argument, NULL, OPT_MIN_SCORE},
    {"min-trajectory-match", required_argument, NULL, OPT_MIN_TRAJECTORY_MATCH},
    {"min-recognised", required_argument, NULL, OPT_MIN_RECOGNISED},
    {"min-follow-score", required_argument, NULL, OPT_MIN_FOLLOW_SCORE},
    {"min-follow-match", required_argument, NULL, OPT_MIN_FOLLOW_MATCH},
    {"cell-mean-window", required_argument, NULL, OPT_CELL_MEAN_WINDOW},
    {"min-candidates", required_argument, NULL, OPT_MIN_CANDIDATES},
    {"peak-drop", required_argument, NULL, OPT_PEAK_DROP}, {"slopes", required_argument, NULL, OPT_SLOPES},
    {"hold", required_argument, NULL, OPT_HOLD},
    {"backfill", required_argument, NULL, OPT_BACKFILL},
    {"keep-path", required_argument, NULL, OPT_KEEP_PATH},
    {NULL, 0, NULL, 0},
};

static void print_usage(FILE *to)
{
    fputs(usage, to);
    fputs(usage_more, to);
    fputs(usage_follow, to);
    fputs(usage_rest, to);
}

static int bad(const char *option, const char *value, const char *want)
{
    fprintf(stderr, "hsart: --%s %s: %s\n", option, value, want);
    return EXIT_USAGE;
}

/* 1 when text is a whole decimal number in [low, high] (high < 2^32), written to *out; 0 otherwise. */
static int whole_number(const char *text, unsigned long low, unsigned long high, uint32_t *out)
{
    char *end;
    unsigned long v;
    errno = 0;
    v = strtoul(text, &end, 10);
    if (text[0] == '-' || text[0] == '\0' || *end != '\0' || errno != 0 || v < low || v > high) {
        return 0;
    }
    *out = (uint32_t)v;
    return 1;
}

/* A whole decimal number in [low, high]. */
static int parse_uint(const char *option, const char *text, unsigned long low, unsigned long high, uint32_t *out)
{
    if (!whole_number(text, low, high, out)) {
        char want[96];
        snprintf(want, sizeof want, "expected a whole number in [%lu, %lu]", low, high);
        return bad(option, text, want);
    }
    return 0;
}

/* A real in [0, 1] (or (0, 1] when low_open), the number as given: NaN, text and numbers that would round
 * into the range are refused. */
static int parse_unit(const char *option, const char *text, bool low_open, double *value)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(text, &end);
    if (text[0] == '\0' || *end != '\0' || errno != 0 || !(v >= 0.0 && v <= 1.0) || (low_open && !(v > 0.0))) {
        return bad(option, text, low_open ? "expected a number in (0, 1]" : "expected a number in [0, 1]");
    }
    *value = v;
    return 0;
}

/* A real in [0, 1] (or (0, 1]) as the unorm16 floor(x * 65535 + 0.5), as the Python shim computes it. */
static int parse_fraction(const char *option, const char *text, bool low_open, uint16_t *out)
{
    double v = 0.0, q;
    const int r = parse_unit(option, text, low_open, &v);
    if (r != 0) {
        return r;
    }
    q = floor(v * 65535.0 + 0.5);
    if (low_open && q < 1.0) {
        return bad(option, text, "rounds to 0 in unorm16; the smallest is 1/65535");
    }
    *out = (uint16_t)q;
    return 0;
}

/* A real score as Q8 (floor(x * 256 + 0.5)), finite, within +-2^22; *value, unless NULL, the number itself. */
static int parse_q8(const char *option, const char *text, int32_t *out, double *value)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(text, &end);
    if (text[0] == '\0' || *end != '\0' || errno != 0 || !(v >= -4194304.0 && v <= 4194304.0)) {
        return bad(option, text, "expected a finite number within +-2^22");
    }
    *out = (int32_t)floor(v * HSART_SEQ_ONE + 0.5);
    if (value != NULL) {
        *value = v;
    }
    return 0;
}

/* A fraction in [0, 1] as Q8, 0..256 (floor(x * 256 + 0.5), as the shim's); the number as given is checked:
 * -0.001 and 1.001 round into [0, 256] but are refused, and so are NaN and text. */
static int parse_q8_fraction(const char *option, const char *text, uint32_t *out)
{
    double v = 0.0;
    const int r = parse_unit(option, text, false, &v);
    if (r == 0) {
        *out = (uint32_t)floor(v * HSART_SEQ_ONE + 0.5);
    }
    return r;
}

/* "A,B,...": 1 to HSART_SEQ_MAX_SLOPES slopes, each a number in (0, 4] as Q8 (floor(x * 256 + 0.5) >= 1). */
static int parse_slopes(const char *text, hsart_seq_config_t *seq)
{
    const char *p = text;
    uint32_t n = 0;
    for (;;) {
        char *end;
        double v;
        errno = 0;
        v = strtod(p, &end);
        if (end == p || errno != 0 || !(v > 0.0 && v <= HSART_SEQ_MAX_SLOPE / (double)HSART_SEQ_ONE) ||
            (*end != ',' && *end != '\0') || floor(v * HSART_SEQ_ONE + 0.5) < 1.0) {
            return bad("slopes", text, "expected numbers in (0, 4] separated by commas, e.g. 0.8,1,1.25");
        }
        if (n == HSART_SEQ_MAX_SLOPES) {
            return bad("slopes", text, "at most 16 slopes");
        }
        seq->slopes[n++] = (uint16_t)floor(v * HSART_SEQ_ONE + 0.5);
        if (*end == '\0') {
            break;
        }
        p = end + 1;
    }
    seq->slope_count = n;
    return 0;
}

/* "AxB" or "A,B,C,D": count whole numbers in [low, high] separated by sep; a fault names the whole value. */
static int parse_list(const char *option, const char *text, char sep, int count, uint32_t *out, unsigned long low,
                      unsigned long high)
{
    const char *p = text;
    char want[96];
    int i;
    snprintf(want, sizeof want,
             sep == 'x' ? "expected COLSxROWS, whole numbers in [%lu, %lu], e.g. 2x2"
                        : "expected X,Y,W,H, whole numbers of pixels in [%lu, %lu]",
             low, high);
    for (i = 0; i < count; i++) {
        char part[32];
        const char *stop = i + 1 < count ? strchr(p, sep) : p + strlen(p);
        size_t n = stop ? (size_t)(stop - p) : 0;
        if (stop == NULL || n == 0 || n >= sizeof part) {
            return bad(option, text, want);
        }
        memcpy(part, p, n);
        part[n] = '\0';
        if (!whole_number(part, low, high, &out[i])) {
            return bad(option, text, want);
        }
        p = stop + 1;
    }
    return 0;
}

int cli_parse(int argc, char **argv, cli_options_t *o)
{
    int c, r = 0, index = 0; /* index: the long option getopt_long found */
    uint32_t list[4] = {0, 0, 0, 0};
    memset(o, 0, sizeof *o);
    {
        /* Every default is the tracker's (include/hsart/tracker.h), as the Python Tracker's, but the
         * capacity: a host streams recordings of any length, whose cells a firmware's 1024 would not hold. */
        o->tracker = hsart_tracker_config_default();
        o->tracker.memory.capacity = CLI_DEFAULT_CAPACITY;
    }
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        print_usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? EXIT_USAGE : -1;
    }
    if (strcmp(argv[1], "describe") == 0) {
        o->command = CLI_DESCRIBE;
    } else if (strcmp(argv[1], "run") == 0) {
        o->command = CLI_RUN;
    } else {
        fprintf(stderr, "hsart: unknown command '%s' (describe or run; see hsart --help)\n", argv[1]);
        return EXIT_USAGE;
    }
    optind = 2;
    opterr = 0;
    while (r == 0 && (c = getopt_long(argc, argv, ":h", long_options, &index)) != -1) {
        if (o->command == CLI_DESCRIBE && !describes(c)) { /* given and ignored, it would mislead */
            fprintf(stderr, "hsart describe: --%s is an option of run (describe takes the descriptor's options and "
                    "--format)\n", long_options[index].name);
            return EXIT_USAGE;
        }
        if ((c == OPT_LOAD && o->load) || (c == OPT_MAP && o->map) || (c == OPT_SAVE && o->save)) {
            fprintf(stderr, "hsart: --%s given twice (one file each)\n", long_options[index].name);
            return EXIT_USAGE;
        }
        switch (c) {
        case OPT_HUE:
            r = parse_uint("hue-bins", optarg, 1, HSART_HS_MAX_HUE_BINS, &o->tracker.describe.hue_bins);
            break;
        case OPT_SAT:
            r = parse_uint("sat-bins", optarg, 1, HSART_HS_MAX_SAT_BINS, &o->tracker.describe.sat_bins);
            break;
        case OPT_GRID:
            r = parse_list("grid", optarg, 'x', 2, list, 1, HSART_HS_MAX_GRID);
            o->tracker.describe.grid_cols = list[0];
            o->tracker.describe.grid_rows = list[1];
            break;
        case OPT_STEP: r = parse_uint("step", optarg, 1, 65535, &o->tracker.describe.step); break;
        case OPT_NORM:
            if (strcmp(optarg, "sum") == 0) o->tracker.describe.norm = HSART_NORM_SUM;
            else if (strcmp(optarg, "max") == 0) o->tracker.describe.norm = HSART_NORM_MAX;
            else r = bad("norm", optarg, "expected sum or max");
            break;
        case OPT_ROI:
            r = parse_list("roi", optarg, ',', 4, list, 0, HSART_HS_MAX_IMAGE_SIDE);
            o->tracker.describe.use_roi = true;
            o->tracker.describe.roi_x = list[0];
            o->tracker.describe.roi_y = list[1];
            o->tracker.describe.roi_width = list[2];
            o->tracker.describe.roi_height = list[3];
            break;
        case OPT_HORIZON:
            r = parse_uint("horizon", optarg, 1, HSART_HS_MAX_IMAGE_SIDE, &o->tracker.describe.horizon);
            break;
        case OPT_VIGILANCE: r = parse_fraction("vigilance", optarg, false, &o->tracker.memory.vigilance); break;
        case OPT_CHOICE: r = parse_fraction("choice", optarg, true, &o->tracker.memory.choice); break;
        case OPT_RATE: r = parse_fraction("learning-rate", optarg, true, &o->tracker.memory.learning_rate); break;
        case OPT_CAPACITY:
            r = parse_uint("capacity", optarg, 1, 1u << 24, &o->tracker.memory.capacity);
            o->capacity_set = true;
            break;
        case OPT_WEIGHT_BITS: {
            uint32_t bits = 0;
            r = parse_uint("weight-bits", optarg, 8, 16, &bits);
            if (r == 0 && bits != 8 && bits != 16) r = bad("weight-bits", optarg, "expected 16 or 8");
            o->tracker.memory.weight_bits = (uint16_t)bits;
            o->weight_bits_set = true;
            break;
        }
        case OPT_EXCLUSION:
            r = parse_uint("exclusion", optarg, 0, 1ul << 31, &o->tracker.candidate.exclusion_frames);
            o->tracker.sequence.exclusion_frames = o->tracker.candidate.exclusion_frames;
            o->exclusion_set = true;
            break;
        case OPT_FILTER:
            if (strcmp(optarg, "sequence") == 0) o->chain = false;
            else if (strcmp(optarg, "chain") == 0) o->chain = true;
            else r = bad("filter", optarg, "expected sequence or chain");
            break;
        case OPT_LENGTH: r = parse_uint("length", optarg, 1, HSART_SEQ_MAX_LENGTH, &o->tracker.sequence.length); break;
        case OPT_HISTORY:
            r = parse_uint("history", optarg, 1, CLI_MAX_HISTORY, &o->tracker.history);
            o->history_set = true;
            break;
        case OPT_MIN_SCORE: r = parse_q8("min-score", optarg, &o->tracker.sequence.min_score, NULL); break;
        case OPT_MIN_TRAJECTORY_MATCH: {
            uint16_t q = 0;
            r = parse_fraction("min-trajectory-match", optarg, false, &q);
            o->tracker.min_trajectory_match = q;
            break;
        }
        case OPT_MIN_RECOGNISED:
            r = parse_uint("min-recognised", optarg, 0, HSART_SEQ_MAX_LENGTH, &o->tracker.min_recognised);
            break;
        case OPT_MIN_FOLLOW_SCORE: {
            double v = 0.0; /* the number as given: -0.001 rounds to 0 but is refused */
            r = parse_q8("min-follow-score", optarg, &o->tracker.min_follow_score, &v);
            if (r == 0 && v < 0) r = bad("min-follow-score", optarg, "expected 0 or more");
            break;
        }
        case OPT_MIN_FOLLOW_MATCH: {
            uint16_t q = 0;
            r = parse_fraction("min-follow-match", optarg, false, &q);
            o->tracker.min_follow_match = q;
            break;
        }
        case OPT_CELL_MEAN_WINDOW:
            r = parse_uint("cell-mean-window", optarg, 0, HSART_SEQ_MAX_CELL_MEAN_WINDOW,
                           &o->tracker.sequence.cell_mean_window);
            break;
        case OPT_MIN_CANDIDATES:
            r = parse_uint("min-candidates", optarg, 2, 1ul << 31, &o->tracker.sequence.min_candidates);
            break;
        case OPT_PEAK_DROP: r = parse_q8_fraction("peak-drop", optarg, &o->tracker.sequence.peak_drop); break;
        case OPT_HOLD: r = parse_q8_fraction("hold", optarg, &o->tracker.hold); break;
        case OPT_BACKFILL: r = parse_uint("backfill", optarg, 0, HSART_SEQ_MAX_LENGTH - 1, &o->tracker.backfill); break;
        case OPT_KEEP_PATH: r = parse_uint("keep-path", optarg, 0, 1, &o->tracker.keep_path); break;
        case OPT_SLOPES: r = parse_slopes(optarg, &o->tracker.sequence); break;
        case OPT_CONSISTENCY:
            r = parse_uint("consistency", optarg, 1, HSART_LOOP_MAX_CONSISTENCY, &o->tracker.candidate.consistency);
            break;
        case OPT_TOLERANCE: r = parse_uint("tolerance", optarg, 0, 1000, &o->tracker.candidate.tolerance); break;
        case OPT_MIN_MATCH: r = parse_fraction("min-match", optarg, false, &o->tracker.candidate.min_match); break;
        case OPT_MAX_GAP: r = parse_uint("max-gap", optarg, 1, 1000, &o->tracker.candidate.max_gap); break;
        case OPT_FORMAT:
            if (strcmp(optarg, "csv") == 0) o->format = CLI_CSV;
            else if (strcmp(optarg, "json") == 0) o->format = CLI_JSON;
            else r = bad("format", optarg, "expected csv or json");
            break;
        case OPT_LOAD: o->load = optarg; break;
        case OPT_MAP: o->map = optarg; break;
        case OPT_SAVE: o->save = optarg; break;
        case OPT_ON_ERROR:
            if (strcmp(optarg, "skip") == 0) o->stop_on_error = false;
            else if (strcmp(optarg, "stop") == 0) o->stop_on_error = true;
            else r = bad("on-error", optarg, "expected skip or stop");
            break;
        case OPT_STATS: o->stats = true; break;
        case 'h':
        case OPT_HELP: print_usage(stdout); return -1;
        case ':':
            fprintf(stderr, "hsart: %s needs a value (see hsart --help)\n", argv[optind - 1]);
            return EXIT_USAGE;
        default:
            fprintf(stderr, "hsart: unknown option '%s' (see hsart --help)\n", optind > 0 ? argv[optind - 1] : "?");
            return EXIT_USAGE;
        }
    }
    if (r != 0) {
        return r;
    }
    o->inputs = argv + optind;
    o->input_count = argc - optind;
    if (o->command == CLI_DESCRIBE && o->input_count < 1) {
        fprintf(stderr, "hsart describe: give at least one IMAGE\n");
        return EXIT_USAGE;
    }
    if (o->load != NULL && o->map != NULL) {
        fprintf(stderr, "hsart run: give --load or --map, not both (a snapshot resumes a tracker; a map is "
                        "read in place)\n");
        return EXIT_USAGE;
    }
    if (o->command == CLI_RUN && o->input_count != 1) {
        fprintf(stderr, "hsart run: give exactly one SOURCE (a folder, a video file or a camera index)\n");
        return EXIT_USAGE;
    }
    o->tracker.memory.dim = (uint32_t)hsart_describe_length(&o->tracker.describe);
    return 0;
}
