/*
 * hsart: describe images, or stream an image folder, a video or a camera
 * through the descriptor, the visual memory and loop detection.
 * See `hsart --help` (cli_options.c) for the options and exit codes.
 */
#define _XOPEN_SOURCE 700 /* POSIX 2008 with XSI: clock_gettime, fsync, fileno, lstat, realpath */
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli_options.h"
#include "cv_adapter.h"
#include "dataset_meta.h"
#include "hsart/hsart.h"

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* A file name as a JSON string. */
/* Bytes of the well-formed UTF-8 sequence at s (1 to 4), or 0 when s does not start one (RFC 3629: no
 * overlong form, no surrogate, nothing above U+10FFFF). */
static size_t utf8_length(const unsigned char *s)
{
    const unsigned char c = s[0];
    size_t n, i;
    unsigned char low = 0x80, high = 0xBF; /* the second byte's range */
    if (c < 0x80) {
        return 1;
    }
    if (c >= 0xC2 && c <= 0xDF) {
        n = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
        n = 3;
        low = c == 0xE0 ? 0xA0 : 0x80;
        high = c == 0xED ? 0x9F : 0xBF;
    } else if (c >= 0xF0 && c <= 0xF4) {
        n = 4;
        low = c == 0xF0 ? 0x90 : 0x80;
        high = c == 0xF4 ? 0x8F : 0xBF;
    } else {
        return 0;
    }
    for (i = 1; i < n; i++) { /* a NUL ends the string first: it is outside every range */
        if (s[i] < (i == 1 ? low : 0x80) || s[i] > (i == 1 ? high : 0xBF)) {
            return 0;
        }
    }
    return n;
}

/* s as a JSON string: a byte that is not UTF-8 (a file name may hold any) becomes U+FFFD, as JSON holds text. */
static void print_json_string(const char *s)
{
    const unsigned char *u = (const unsigned char *)s;
    putchar('"');
    while (*u) {
        const size_t n = utf8_length(u);
        if (n == 0) {
            printf("\\ufffd");
            u++;
        } else if (*u == '"' || *u == '\\') {
            printf("\\%c", *u++);
        } else if (*u < 0x20) {
            printf("\\u%04x", *u++);
        } else {
            fwrite(u, 1, n, stdout);
            u += n;
        }
    }
    putchar('"');
}

/* s as a CSV field (RFC 4180): quoted, its quotes doubled, when it holds a comma, a quote or a line break. */
static void print_csv_field(const char *s)
{
    if (strpbrk(s, ",\"\r\n") == NULL) {
        fputs(s, stdout);
        return;
    }
    putchar('"');
    for (; *s; s++) {
        if (*s == '"') {
            putchar('"');
        }
        putchar(*s);
    }
    putchar('"');
}

static int library_error(const char *what, const char *name, hsart_status_t status)
{
    fprintf(stderr, "hsart: %s%s%s: %s\n", name ? name : "", name ? ": " : "", what, hsart_status_str(status));
    return EXIT_LIBRARY;
}

/* A frame the descriptor refused: the status, with the image's size and what it lacks when the fault is its
 * size against the options. */
static int image_error(const char *what, const char *name, hsart_status_t status, uint32_t width, uint32_t height)
{
    const char *lacks = status == HSART_ERR_HORIZON      ? "no row above the horizon (--horizon)"
                        : status == HSART_ERR_EMPTY_PATCH ? "a patch of the grid with no pixel (--grid, --step, --roi)"
                        : status == HSART_ERR_ROI         ? "--roi does not lie inside it"
                        : status == HSART_ERR_IMAGE_SIZE  ? "a side of 0 or above 65535"
                                                          : NULL;
    if (lacks == NULL) {
        return library_error(what, name, status);
    }
    fprintf(stderr, "hsart: %s: %s: %s (a %ux%u image: %s)\n", name, what, hsart_status_str(status),
            (unsigned)width, (unsigned)height, lacks);
    return EXIT_LIBRARY;
}

static hsart_image_t rgb_image(const uint8_t *rgb, uint32_t width, uint32_t height, size_t stride)
{
    hsart_image_t image;
    image.data = rgb;
    image.width = width;
    image.height = height;
    image.stride = stride;
    image.format = HSART_PIXEL_RGB888;
    return image;
}

/* --- describe ------------------------------------------------------------- */

static int command_describe(const cli_options_t *o)
{
    const size_t length = o->tracker.memory.dim;
    uint32_t scratch[HSART_DESCRIBE_SCRATCH_LENGTH(HSART_HS_MAX_HUE_BINS, HSART_HS_MAX_SAT_BINS)];
    uint16_t *descriptor = malloc(length * sizeof *descriptor);
    int i, result = EXIT_OK;
    size_t k;
    if (descriptor == NULL) {
        fprintf(stderr, "hsart: out of memory\n");
        return EXIT_LIBRARY;
    }
    if (o->format == CLI_CSV) {
        printf("image");
        for (k = 0; k < length; k++) {
            printf(",d%zu", k);
        }
        printf("\n");
    }
    for (i = 0; i < o->input_count; i++) {
        const char *path = o->inputs[i];
        uint8_t *rgb = NULL;
        uint32_t w = 0, h = 0;
        hsart_image_t image;
        hsart_status_t status;
        hsart_cv_status_t cv = hsart_cv_decode_file(path, &rgb, &w, &h);
        if (cv != HSART_CV_OK) {
            struct stat st;
            fprintf(stderr, "hsart: %s: %s\n", path,
                    cv != HSART_CV_ERR_OPEN      ? "cannot be decoded as an image"
                    : stat(path, &st) != 0       ? (errno == ENOENT ? "no such file" : strerror(errno))
                    : S_ISDIR(st.st_mode)        ? "a folder, not an image (hsart run takes a folder)"
                                                 : "not a regular file");
            result = result == EXIT_OK ? (cv == HSART_CV_ERR_OPEN ? EXIT_OPEN : EXIT_DECODE) : result;
            continue;
        }
        image = rgb_image(rgb, w, h, (size_t)w * 3u);
        status = hsart_describe(&image, &o->tracker.describe, scratch, sizeof scratch / sizeof scratch[0], descriptor,
                                length);
        hsart_cv_free(rgb);
        if (status != HSART_OK) {
            result = image_error("describe", path, status, w, h);
            continue;
        }
        if (o->format == CLI_CSV) {
            print_csv_field(path);
            for (k = 0; k < length; k++) {
                printf(",%u", (unsigned)descriptor[k]);
            }
        } else {
            printf("{\"image\": ");
            print_json_string(path);
            printf(", \"descriptor\": [");
            for (k = 0; k < length; k++) {
                printf("%s%u", k ? ", " : "", (unsigned)descriptor[k]);
            }
            printf("]}");
        }
        printf("\n");
    }
    free(descriptor);
    return result;
}

/* --- the memory file --------------------------------------------------------- */

/* The whole file at path, malloc'ed; NULL with a message naming the option on failure. Only a regular file:
 * a FIFO would block, a device never end. */
static uint8_t *read_file(const char *option, const char *path, size_t *size)
{
    FILE *f = cli_open_regular(path); /* judged as opened: a FIFO swapped in cannot block the read */
    uint8_t *data = NULL;
    long n;
    if (f == NULL) {
        fprintf(stderr, "hsart: %s %s: %s%s\n", option, path, errno == 0 ? "not a regular file" : "cannot read the file: ",
                errno == 0 ? "" : strerror(errno));
        return NULL;
    }
    if (fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fprintf(stderr, "hsart: %s %s: cannot read the file: %s\n", option, path, strerror(errno));
        fclose(f);
        return NULL;
    }
    data = malloc(n > 0 ? (size_t)n : 1);
    if (data == NULL || fread(data, 1, (size_t)n, f) != (size_t)n) {
        fprintf(stderr, "hsart: %s %s: cannot read the file\n", option, path);
        free(data);
        data = NULL;
    }
    fclose(f);
    *size = (size_t)n;
    return data;
}

/*
 * Whether --save can write path, checked before any frame is read, so that a long run does not end with its
 * state lost: 1, or 0 after naming the fault. The path is a regular file (or a link to one) or a new name in
 * a folder that can be written: a rename over a link, a FIFO or a device would replace it, not write it.
 */
static int save_path_usable(const char *path)
{
    struct stat st;
    char folder[4096], *target = NULL; /* target: an existing file's real path, beside which the rename writes */
    const char *name = path, *slash;
    size_t n;
    int usable = 0;
    if (path[0] == '\0') {
        fprintf(stderr, "hsart: --save needs a file name\n");
        return 0;
    }
    if (stat(path, &st) == 0) {
        if (!S_ISREG(st.st_mode)) {
            fprintf(stderr, "hsart: --save %s: exists and is not a regular file\n", path);
            return 0;
        }
        if ((target = realpath(path, NULL)) == NULL) {
            fprintf(stderr, "hsart: --save %s: %s\n", path, strerror(errno));
            return 0;
        }
        name = target;
    } else if (errno != ENOENT || lstat(path, &st) == 0) { /* lstat: a link to nothing */
        fprintf(stderr, "hsart: --save %s: %s\n", path, errno != ENOENT ? strerror(errno) : "a link to nothing");
        return 0;
    }
    slash = strrchr(name, '/');
    n = slash == NULL ? 1 : slash == name ? 1 : (size_t)(slash - name);
    if (n >= sizeof folder) {
        fprintf(stderr, "hsart: --save %s: path too long\n", path);
    } else {
        memcpy(folder, slash == NULL ? "." : name, n);
        folder[n] = '\0';
        if (stat(folder, &st) != 0 || (S_ISDIR(st.st_mode) && access(folder, W_OK | X_OK) != 0)) {
            fprintf(stderr, "hsart: --save %s: cannot write into %s: %s\n", path, folder, strerror(errno));
        } else if (!S_ISDIR(st.st_mode)) {
            fprintf(stderr, "hsart: --save %s: %s is not a folder\n", path, folder);
        } else {
            usable = 1;
        }
    }
    free(target);
    return usable;
}

/*
 * Write data to path through a temporary file and a rename: the old file survives a crash. A link to a
 * regular file is written through: its target is replaced. 0 with errno set on failure.
 */
static int write_file_atomically(const char *path, const uint8_t *data, size_t size)
{
    char tmp[4096 + 32], *target = realpath(path, NULL); /* NULL: a new file, written under its own name */
    const char *name = target != NULL ? target : path;
    FILE *f;
    int ok = 0, saved_errno;
    if ((size_t)snprintf(tmp, sizeof tmp, "%s.tmp.%ld", name, (long)getpid()) < sizeof tmp &&
        (f = fopen(tmp, "wb")) != NULL) {
        ok = fwrite(data, 1, size, f) == size && fflush(f) == 0 && fsync(fileno(f)) == 0;
        saved_errno = errno; /* the write's fault, when it failed */
        if (fclose(f) != 0 && ok) {
            ok = 0;
            saved_errno = errno; /* the close's */
        }
        if (ok && rename(tmp, name) != 0) {
            ok = 0;
            saved_errno = errno;
        }
        if (!ok) {
            remove(tmp);
            errno = saved_errno;
        }
    } else if (errno == 0) {
        errno = ENAMETOOLONG;
    }
    saved_errno = errno;
    free(target);
    errno = saved_errno;
    return ok;
}

/* 1 when a blob's weight format (peeked: 16 or 8) contradicts --weight-bits, after naming both on stderr. */
static int weight_bits_conflict(const cli_options_t *o, const char *option, const char *path,
                                const hsart_art_config_t *saved)
{
    if (!o->weight_bits_set || saved->weight_bits == o->tracker.memory.weight_bits) {
        return 0;
    }
    fprintf(stderr, "hsart: %s %s: the memory has %u-bit weights, --weight-bits %u asks for %u\n", option, path,
            (unsigned)saved->weight_bits, (unsigned)o->tracker.memory.weight_bits,
            (unsigned)o->tracker.memory.weight_bits);
    return 1;
}


/* 1 when a file's count cells fit the capacity; else 0, after saying so naming the option. */
static int cells_fit(const char *option, const char *path, uint32_t count, uint32_t capacity)
{
    if (count <= capacity) {
        return 1;
    }
    fprintf(stderr, "hsart: %s %s: %u cells do not fit --capacity %u\n", option, path, (unsigned)count,
            (unsigned)capacity);
    return 0;
}

/* An arena the system would not give: its size, and the options that size it, named (exit 1). saved: the
 * capacity is a loaded file's. */
static int out_of_memory(size_t words, const hsart_tracker_config_t *config, int saved)
{
    fprintf(stderr, "hsart: out of memory for the tracker: %.0f MB for %u cells (%s) and a history of %u frames "
            "(--history)\n", (double)words * 4.0 / 1e6, (unsigned)config->memory.capacity,
            saved ? "the file's capacity; --capacity sets another" : "--capacity", (unsigned)config->history);
    return EXIT_LIBRARY;
}
/*
 * The tracker over a taught map (--map): the memory blob of FILE (or of the
 * snapshot FILE is), read in place from *map_blob, which the caller frees
 * after the tracker. Its vigilance, choice and learning rate are the map's;
 * the capacity is --capacity or the map's saved one.
 */
static int tracker_over_map(const cli_options_t *o, hsart_tracker_config_t *config, hsart_tracker_t *t,
                            uint32_t **arena, uint8_t **map_blob)
{
    hsart_art_config_t taught;
    size_t size = 0, words = 0;
    const uint8_t *memory;
    uint32_t count = 0;
    hsart_status_t status;

    if ((*map_blob = read_file("--map", o->map, &size)) == NULL) {
        return EXIT_MEMORY_FILE;
    }
    memory = *map_blob;
    /* A snapshot (format version 3, or 2) holds a memory blob at offset 32, its length at 8 (storage-format.md). */
    if (size >= 32 && memory[0] == 'H' && memory[1] == 'S' && memory[2] == 'A' && memory[3] == 'M' &&
        (memory[4] == 2 || memory[4] == 3) && memory[5] == 0) {
        const size_t inner = (size_t)memory[8] | ((size_t)memory[9] << 8) | ((size_t)memory[10] << 16) |
                             ((size_t)memory[11] << 24);
        memory += 32;
        size = inner <= size - 32 ? inner : size - 32;
    }
    status = hsart_persist_check(memory, size);
    if (status == HSART_OK) {
        status = hsart_persist_peek(memory, size, &taught, &count);
    }
    if (status != HSART_OK) {
        fprintf(stderr, "hsart: --map %s: not a valid memory: %s\n", o->map, hsart_status_str(status));
        return EXIT_MEMORY_FILE;
    }
    if (taught.dim != o->tracker.memory.dim) {
        fprintf(stderr, "hsart: --map %s: the map holds descriptors of length %u, these options make %u\n", o->map,
                (unsigned)taught.dim, (unsigned)o->tracker.memory.dim);
        return EXIT_MEMORY_FILE;
    }
    if (weight_bits_conflict(o, "--map", o->map, &taught)) {
        return EXIT_MEMORY_FILE;
    }
    config->memory = taught;
    if (o->capacity_set) {
        config->memory.capacity = o->tracker.memory.capacity;
    }
    if (!cells_fit("--map", o->map, count, config->memory.capacity)) {
        return EXIT_MEMORY_FILE;
    }
    status = hsart_tracker_map_arena_words(config, count, &words); /* the map's weights stay in the blob */
    if (status == HSART_OK && (*arena = malloc((words ? words : 1) * sizeof **arena)) == NULL) {
        return out_of_memory(words, config, !o->capacity_set);
    }
    if (status == HSART_OK) {
        status = hsart_tracker_init_map(t, config, memory, size, *arena, words);
    }
    return status == HSART_OK ? EXIT_OK : library_error("tracker", NULL, status);
}

/*
 * The tracker over a malloc'd arena: fresh, from --load (a snapshot, or a
 * version-1 memory), or over --map. The caller frees *arena and *map_blob
 * (NULL without --map) after the tracker, whatever the result.
 */
static int tracker_setup(const cli_options_t *o, hsart_tracker_t *t, uint32_t **arena, uint8_t **map_blob)
{
    hsart_tracker_config_t config;
    uint8_t *blob = NULL;
    size_t blob_size = 0, words = 0;
    uint32_t count = 0;
    hsart_status_t status = HSART_OK;

    *arena = NULL;
    *map_blob = NULL;
    config = o->tracker;
    if (o->map != NULL) {
        return tracker_over_map(o, &config, t, arena, map_blob);
    }
    if (o->load != NULL) {
        hsart_art_config_t saved;
        uint32_t length = 0, history = 0; /* 0: a version-1 memory, which saves no sequences */
        if ((blob = read_file("--load", o->load, &blob_size)) == NULL) {
            return EXIT_MEMORY_FILE;
        }
        status = hsart_snapshot_peek(blob, blob_size, &saved, &count, &length, &history);
        if (length != 0) {
            config.sequence.length = length;
            config.history = history;
        }
        if (status == HSART_OK && saved.dim != o->tracker.memory.dim) {
            fprintf(stderr, "hsart: --load %s: the memory holds descriptors of length %u, these options make %u\n",
                    o->load, (unsigned)saved.dim, (unsigned)o->tracker.memory.dim);
            free(blob);
            return EXIT_MEMORY_FILE;
        }
        if (status != HSART_OK) {
            fprintf(stderr, "hsart: --load %s: not a valid memory: %s\n", o->load, hsart_status_str(status));
            free(blob);
            return EXIT_MEMORY_FILE;
        }
        if (weight_bits_conflict(o, "--load", o->load, &saved)) {
            free(blob);
            return EXIT_MEMORY_FILE;
        }
        if (o->capacity_set) {
            saved.capacity = o->tracker.memory.capacity;
        }
        if (!cells_fit("--load", o->load, count, saved.capacity)) {
            free(blob);
            return EXIT_MEMORY_FILE;
        }
        config.memory = saved;
    }
    status = hsart_tracker_arena_words(&config, &words);
    if (status == HSART_OK && (*arena = malloc((words ? words : 1) * sizeof **arena)) == NULL) {
        const int from_file = blob != NULL && !o->capacity_set;
        free(blob);
        return out_of_memory(words, &config, from_file);
    }
    if (status == HSART_OK) {
        status = hsart_tracker_init(t, &config, *arena, words);
    }
    if (status == HSART_OK && blob != NULL) {
        status = hsart_snapshot_load(t, blob, blob_size);
        if (status != HSART_OK) {
            fprintf(stderr, "hsart: --load %s: %s (%u cells, capacity %u)\n", o->load, hsart_status_str(status),
                    (unsigned)count, (unsigned)config.memory.capacity);
            free(blob);
            return EXIT_MEMORY_FILE;
        }
    }
    free(blob);
    return status == HSART_OK ? EXIT_OK : library_error("tracker", NULL, status);
}

static int save_snapshot(const cli_options_t *o, const hsart_tracker_t *t)
{
    size_t size = 0;
    uint8_t *blob;
    hsart_status_t status = hsart_snapshot_size(t, &size);
    if (status != HSART_OK || (blob = malloc(size)) == NULL) {
        fprintf(stderr, "hsart: --save %s: %s\n", o->save, status != HSART_OK ? hsart_status_str(status) : "out of memory");
        return EXIT_MEMORY_FILE;
    }
    status = hsart_snapshot_save(t, blob, size, &size);
    if (status != HSART_OK) {
        fprintf(stderr, "hsart: --save %s: %s\n", o->save, hsart_status_str(status));
        free(blob);
        return EXIT_MEMORY_FILE;
    }
    errno = 0;
    if (!write_file_atomically(o->save, blob, size)) {
        fprintf(stderr, "hsart: --save %s: cannot write the file: %s\n", o->save, strerror(errno));
        free(blob);
        return EXIT_MEMORY_FILE;
    }
    free(blob);
    return EXIT_OK;
}

/* --- run ---------------------------------------------------------------------- */

static long frame_or_none(uint32_t frame)
{
    return frame == HSART_LOOP_NO_FRAME ? -1L : (long)frame;
}

/* The filter's verdict for one frame, whichever filter runs. */
typedef struct verdict {
    bool loop;
    long matched_frame;
    double score; /* sequence: mean absolute deviations above the candidates (Q8 / 256); chain: unorm16 / 65535 */
    long best_frame;         /* sequence: the best candidate, a loop or not; chain: its matched frame */
    double trajectory_match; /* sequence: unorm16 / 65535; chain: 0 */
    unsigned recognised;     /* sequence: of the last `length` frames; chain: 0 */
    double follow_match;     /* sequence: unorm16 / 65535; chain: 0 */
    bool followed;           /* sequence: a loop only on an earlier loop's path; chain: false */
    bool taken_back;         /* sequence: a loop only because a later loop took it back; chain: false */
} verdict_t;

static verdict_t verdict_of(const cli_options_t *o, const hsart_tracker_decision_t *d)
{
    verdict_t v;
    v.taken_back = false;
    if (o->chain) {
        v.loop = d->candidate.loop;
        v.matched_frame = frame_or_none(d->candidate.matched_frame);
        v.score = d->candidate.score / 65535.0;
        v.best_frame = v.matched_frame;
        v.trajectory_match = 0.0;
        v.recognised = 0;
        v.follow_match = 0.0;
        v.followed = false;
    } else {
        v.loop = d->sequence.loop;
        v.matched_frame = frame_or_none(d->sequence.matched_frame);
        v.score = d->sequence.best_frame == HSART_SEQ_NO_FRAME ? 0.0 : d->sequence.best_score / (double)HSART_SEQ_ONE;
        v.best_frame = frame_or_none(d->sequence.best_frame);
        v.trajectory_match = d->trajectory_match / 65535.0;
        v.recognised = (unsigned)d->recognised;
        v.follow_match = d->follow_match / 65535.0;
        v.followed = d->followed != 0;
    }
    return v;
}

static void print_decision(const cli_options_t *o, const char *name, const hsart_tracker_decision_t *d,
                           const verdict_t *verdict)
{
    const verdict_t v = *verdict;
    if (o->format == CLI_CSV) {
        printf("%u,%d,%d,%d,%ld,%.6f,%ld,%.6f,%ld,%.6f,%u,%.6f,%d,%d,%d\n", (unsigned)d->frame, (int)d->cell,
               (int)d->is_new, (int)v.loop, v.matched_frame, v.score, frame_or_none(d->candidate.candidate_frame),
               d->candidate.candidate_score / 65535.0, v.best_frame, v.trajectory_match, v.recognised,
               v.follow_match, (int)v.followed, (int)(d->held != 0), (int)v.taken_back);
        return;
    }
    printf("{\"frame\": %u, \"name\": ", (unsigned)d->frame);
    print_json_string(name);
    printf(", \"cell\": %d, \"new\": %s, \"loop\": %s, \"matched_frame\": %ld, \"score\": %.6f, "
           "\"candidate_frame\": %ld, \"candidate_score\": %.6f, \"best_frame\": %ld, \"trajectory_match\": %.6f, "
           "\"recognised\": %u, \"follow_match\": %.6f, \"followed\": %s, \"held\": %s, \"taken_back\": %s}\n",
           (int)d->cell, d->is_new ? "true" : "false", v.loop ? "true" : "false", v.matched_frame, v.score,
           frame_or_none(d->candidate.candidate_frame), d->candidate.candidate_score / 65535.0, v.best_frame,
           v.trajectory_match, v.recognised, v.follow_match, v.followed ? "true" : "false",
           d->held ? "true" : "false", v.taken_back ? "true" : "false");
}

/* A line that waits for the frames after it: a later loop may take its frame back (--backfill). */
typedef struct waiting_line {
    hsart_tracker_decision_t d;
    verdict_t v;
    char *name; /* the frame's name, which JSON lines print; owned */
} waiting_line_t;

/* The lines not printed yet: a ring of `capacity` (the tracker's backfill; 0 prints each line at once), the
 * oldest at `head`. */
typedef struct waiting_lines {
    waiting_line_t *lines;
    size_t capacity, head, count;
    unsigned long loops; /* loops printed */
} waiting_lines_t;

/* A frame's line, final: printed, and its loop counted. */
static void print_line(const cli_options_t *o, waiting_lines_t *w, const char *name, const hsart_tracker_decision_t *d,
                       const verdict_t *v)
{
    print_decision(o, name, d, v);
    w->loops += v->loop;
}

/* Print the oldest waiting line and let it go. */
static void print_oldest(const cli_options_t *o, waiting_lines_t *w)
{
    waiting_line_t *line = &w->lines[w->head];
    print_line(o, w, line->name, &line->d, &line->v);
    free(line->name);
    line->name = NULL;
    w->head = (w->head + 1u) % w->capacity;
    w->count--;
}

/* The frames the last decision's loop took back (hsart_tracker_backfill), among the waiting lines, become loops
 * matched as it says, unless they are loops already. */
static void take_back(waiting_lines_t *w, const hsart_tracker_t *tracker)
{
    uint32_t frames[HSART_SEQ_MAX_LENGTH], matched[HSART_SEQ_MAX_LENGTH];
    size_t count = 0, i, j;
    if (hsart_tracker_backfill(tracker, frames, matched, HSART_SEQ_MAX_LENGTH, &count) != HSART_OK) {
        return; /* cannot happen: an initialized tracker, and room for any count */
    }
    for (i = 0; i < count; i++) {
        for (j = 0; j < w->count; j++) {
            waiting_line_t *line = &w->lines[(w->head + j) % w->capacity];
            if (line->d.frame == frames[i] && !line->v.loop) {
                line->v.loop = line->v.taken_back = true;
                line->v.matched_frame = (long)matched[i];
            }
        }
    }
}

/* A frame's line: printed at once without backfill, else waiting, the oldest printed when the ring is full.
 * False when its name cannot be copied (out of memory). */
static bool add_line(const cli_options_t *o, waiting_lines_t *w, const hsart_tracker_t *tracker, const char *name,
                     const hsart_tracker_decision_t *d)
{
    waiting_line_t *line;
    const verdict_t v = verdict_of(o, d);
    const size_t size = strlen(name) + 1u;
    if (w->capacity == 0) {
        print_line(o, w, name, d, &v);
        return true;
    }
    take_back(w, tracker);
    if (w->count == w->capacity) {
        print_oldest(o, w);
    }
    line = &w->lines[(w->head + w->count) % w->capacity];
    line->name = malloc(size);
    if (line->name == NULL) {
        return false;
    }
    memcpy(line->name, name, size);
    line->d = *d;
    line->v = v;
    w->count++;
    return true;
}

/*
 * Without --history, a folder of more frames than the default history takes its frame count (up to
 * CLI_MAX_HISTORY), so that a loop reaches back to its first frame, as in hsart.eval; a video or a camera
 * keeps the default. Returns o, or *copy with that history. A --load'ed snapshot's history still wins.
 */
static const cli_options_t *with_folder_history(const cli_options_t *o, const hsart_cv_source_t *source,
                                                cli_options_t *copy)
{
    const size_t frames = hsart_cv_kind(source) == HSART_CV_FOLDER ? hsart_cv_count(source) : 0;
    if (o->history_set || frames <= o->tracker.history) {
        return o;
    }
    *copy = *o;
    copy->tracker.history = frames < CLI_MAX_HISTORY ? (uint32_t)frames : (uint32_t)CLI_MAX_HISTORY;
    return copy;
}

static int command_run(const cli_options_t *o)
{
    hsart_cv_status_t cv;
    hsart_cv_source_t *source;
    hsart_cv_frame_t frame;
    hsart_tracker_t tracker;
    uint32_t *arena = NULL;
    uint8_t *map_blob = NULL; /* --map: read in place by the tracker, freed after it */
    char error[600];
    unsigned long frames = 0, skipped = 0;
    waiting_lines_t waiting = {NULL, 0, 0, 0, 0};
    double decode_s = 0, pipeline_s = 0, t0;
    bool full_reported = false;
    cli_options_t folder; /* the options with a folder's history (with_folder_history) */
    int result;

    if (o->save != NULL && !save_path_usable(o->save)) {
        return EXIT_MEMORY_FILE;
    }
    source = hsart_cv_open(o->inputs[0], &cv, error, sizeof error);
    if (source == NULL) {
        fprintf(stderr, "hsart: %s\n", error);
        return cv == HSART_CV_ERR_EMPTY ? EXIT_EMPTY : cv == HSART_CV_ERR_OPEN ? EXIT_OPEN : EXIT_LIBRARY;
    }
    if ((result = tracker_setup(with_folder_history(o, source, &folder), &tracker, &arena, &map_blob)) != EXIT_OK) {
        hsart_cv_close(source);
        free(arena);
        free(map_blob);
        return result;
    }
    waiting.capacity = o->chain ? 0 : tracker.config.backfill;
    if (waiting.capacity > 0 && (waiting.lines = calloc(waiting.capacity, sizeof *waiting.lines)) == NULL) {
        fprintf(stderr, "hsart: out of memory for the %u lines --backfill keeps\n", (unsigned)waiting.capacity);
        hsart_cv_close(source);
        free(arena);
        free(map_blob);
        return EXIT_LIBRARY;
    }
    for (;;) {
        hsart_tracker_decision_t d;
        hsart_image_t image;
        hsart_status_t status;

        t0 = now_seconds();
        cv = hsart_cv_read(source, &frame);
        decode_s += now_seconds() - t0;
        if (cv == HSART_CV_END) {
            break;
        }
        if (cv != HSART_CV_OK) {
            fprintf(stderr, "hsart: %s: cannot be decoded, %s\n", frame.name,
                    o->stop_on_error ? "stopping (--on-error stop)" : "skipped");
            skipped++;
            if (o->stop_on_error) {
                result = EXIT_DECODE;
                break;
            }
            continue;
        }
        t0 = now_seconds();
        image = rgb_image(frame.rgb, frame.width, frame.height, frame.stride);
        status = hsart_tracker_frame(&tracker, &image, &d);
        pipeline_s += now_seconds() - t0;
        if (status != HSART_OK) {
            result = image_error("frame", frame.name, status, frame.width, frame.height);
            break;
        }
        if (!d.learned && !d.held && !full_reported) { /* a held frame learns nothing: the memory may have room */
            fprintf(stderr, "hsart: %s: the memory is full (%u cells): from here on a frame that resonates "
                    "with no cell is filed under its best cell without learning, and is no evidence of a "
                    "revisit (raise --capacity)\n", frame.name,
                    (unsigned)tracker.memory.count);
            full_reported = true;
        }
        if (frames == 0 && o->format == CLI_CSV) {
            printf("%s\n", CLI_RUN_COLUMNS); /* with the first row: an input with no frame prints nothing */
        }
        if (!add_line(o, &waiting, &tracker, frame.name, &d)) {
            fprintf(stderr, "hsart: %s: out of memory for the frame's name\n", frame.name);
            result = EXIT_LIBRARY;
            break;
        }
        frames++;
    }
    while (waiting.count > 0) { /* the last frames: no later loop will take them back */
        print_oldest(o, &waiting);
    }
    free(waiting.lines);
    hsart_cv_close(source);
    if (result == EXIT_OK && frames == 0) {
        fprintf(stderr, "hsart: %s: no frame could be read\n", o->inputs[0]);
        result = skipped ? EXIT_DECODE : EXIT_EMPTY;
    }
    if (o->save != NULL && (result == EXIT_OK || frames > 0)) {
        int saved = save_snapshot(o, &tracker);
        if (result != EXIT_OK && saved == EXIT_OK) { /* the run stopped early: say what the file now holds */
            fprintf(stderr, "hsart: --save %s: saved the state after %lu frames\n", o->save, frames);
        }
        result = result == EXIT_OK ? saved : result;
    }
    if (o->stats) {
        fprintf(stderr, "hsart: %lu frames (%lu skipped), %u cells, %lu loops; decoding %.3f s, pipeline %.3f s: "
                "%.0f frames/s with decoding, %.0f without\n", frames, skipped, (unsigned)tracker.memory.count, waiting.loops,
                decode_s, pipeline_s, (double)frames / (decode_s + pipeline_s + 1e-12),
                (double)frames / (pipeline_s + 1e-12));
    }
    free(arena);
    free(map_blob);
    return result;
}

/* A dataset folder's dataset.json, refused when bad as hsart.eval refuses it; without --exclusion, its
 * exclusion_frames, as hsart.eval takes it. */
static int dataset_exclusion(cli_options_t *o)
{
    char error[4096 + 400]; /* a path, and its fault */
    uint32_t frames = 0;
    const cli_meta_status_t found = cli_dataset_exclusion(o->inputs[0], &frames, error, sizeof error);
    if (found == CLI_META_BAD) {
        fprintf(stderr, "hsart: %s\n", error);
        return EXIT_OPEN;
    }
    if (found == CLI_META_FOUND && !o->exclusion_set) {
        o->tracker.candidate.exclusion_frames = o->tracker.sequence.exclusion_frames = frames;
    }
    return EXIT_OK;
}

int main(int argc, char **argv)
{
    cli_options_t options;
    int status = cli_parse(argc, argv, &options);
    if (status != 0) {
        return status < 0 ? EXIT_OK : status;
    }
    if (options.tracker.memory.dim == 0) {
        fprintf(stderr, "hsart: the descriptor options give no valid length\n");
        return EXIT_USAGE;
    }
    if (options.command == CLI_RUN && (status = dataset_exclusion(&options)) != EXIT_OK) {
        return status;
    }
    status = options.command == CLI_DESCRIBE ? command_describe(&options) : command_run(&options);
    if (fflush(stdout) != 0) {
        fprintf(stderr, "hsart: cannot write the output\n");
        return EXIT_LIBRARY;
    }
    return status;
}
