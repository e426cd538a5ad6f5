/* A dataset folder's dataset.json, as far as `hsart run` needs it (dataset_meta.h). */
#define _POSIX_C_SOURCE 200809L /* stat, open, fstat, fdopen */
#include "dataset_meta.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

enum { MAX_DEPTH = 64, MAX_INTEGER_DIGITS = 4300 };

/* The top-level members read: their keys, and what each value was. */
enum { EXCLUSION, RADIUS, KEYS };
static const char *const KEY[KEYS] = {"exclusion_frames", "gt_radius_m"};

typedef enum kind { ABSENT, INTEGER, NUMBER, OTHER } kind_t; /* NUMBER: with a fraction or exponent, or a word */

typedef struct member {
    kind_t kind;
    const char *value; /* its bytes in the file */
    size_t len;
} member_t;

/* A cursor over the file's bytes, and what the scan found. */
typedef struct scan {
    const char *start, *p, *end;
    const char *fault; /* the first fault, or NULL */
    const char *at;    /* where it was found */
    member_t member[KEYS];
} scan_t;

static bool fail(scan_t *s, const char *fault)
{
    if (s->fault == NULL) {
        s->fault = fault;
        s->at = s->p;
    }
    return false;
}

static void skip_space(scan_t *s)
{
    while (s->p < s->end && (*s->p == ' ' || *s->p == '\t' || *s->p == '\n' || *s->p == '\r')) {
        s->p++;
    }
}

static bool literal(scan_t *s, const char *word)
{
    const size_t n = strlen(word);
    if ((size_t)(s->end - s->p) < n || memcmp(s->p, word, n) != 0) {
        return fail(s, "an unknown word");
    }
    s->p += n;
    return true;
}

static bool is_digit(char c)
{
    return c >= '0' && c <= '9';
}

static bool is_hex(char c)
{
    return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
}

/* A string; *key set to the KEY it reads as (escapes of ASCII decoded), KEYS for none. */
static bool string(scan_t *s, int *key)
{
    size_t k = 0;
    bool same[KEYS] = {true, true};
    int j;
    if (s->p >= s->end || *s->p != '"') {
        return fail(s, "a string expected");
    }
    s->p++;
    for (;;) {
        unsigned c;
        if (s->p >= s->end) {
            return fail(s, "a string that does not end");
        }
        c = (unsigned char)*s->p++;
        if (c == '"') {
            break;
        }
        if (c < 0x20) {
            s->p--;
            return fail(s, "a control character in a string");
        }
        if (c == '\\') {
            if (s->p >= s->end) {
                return fail(s, "a string that does not end");
            }
            c = (unsigned char)*s->p++;
            if (c == 'u') {
                unsigned v = 0, i;
                if (s->end - s->p < 4) {
                    return fail(s, "a bad \\u escape");
                }
                for (i = 0; i < 4; i++) {
                    const char h = s->p[i];
                    if (!is_hex(h)) {
                        return fail(s, "a bad \\u escape");
                    }
                    v = v * 16u + (unsigned)(is_digit(h) ? h - '0' : (h | 0x20) - 'a' + 10);
                }
                s->p += 4;
                c = v < 0x80 ? v : 0x100; /* beyond ASCII: not a character of a KEY */
            } else if (strchr("\"\\/bfnrt", (int)c) == NULL) {
                s->p -= 2;
                return fail(s, "a bad escape");
            }
        }
        for (j = 0; j < KEYS; j++) {
            same[j] = same[j] && k < strlen(KEY[j]) && c == (unsigned char)KEY[j][k];
        }
        k++;
    }
    if (key != NULL) {
        *key = KEYS;
        for (j = 0; j < KEYS; j++) {
            if (same[j] && k == strlen(KEY[j])) {
                *key = j;
            }
        }
    }
    return true;
}

static void digits(scan_t *s)
{
    while (s->p < s->end && is_digit(*s->p)) {
        s->p++;
    }
}

/* A number (RFC 8259, or NaN, Infinity, -Infinity, as Python reads them); its kind. */
static bool number(scan_t *s, kind_t *kind)
{
    const char *first;
    *kind = NUMBER;
    if (s->p < s->end && *s->p == '-') {
        s->p++;
    }
    if (s->p < s->end && *s->p == 'I') {
        return literal(s, "Infinity");
    }
    first = s->p;
    if (s->p < s->end && *s->p == '0') {
        s->p++;
    } else if (s->p < s->end && is_digit(*s->p)) {
        digits(s);
    } else {
        return fail(s, "a value expected");
    }
    *kind = INTEGER;
    if (s->p < s->end && *s->p == '.') {
        *kind = NUMBER;
        s->p++;
        if (s->p >= s->end || !is_digit(*s->p)) {
            return fail(s, "a bad number");
        }
        digits(s);
    }
    if (s->p < s->end && (*s->p == 'e' || *s->p == 'E')) {
        *kind = NUMBER;
        s->p++;
        if (s->p < s->end && (*s->p == '+' || *s->p == '-')) {
            s->p++;
        }
        if (s->p >= s->end || !is_digit(*s->p)) {
            return fail(s, "a bad number");
        }
        digits(s);
    }
    if (*kind == INTEGER && s->p - first > MAX_INTEGER_DIGITS) {
        s->p = first;
        return fail(s, "an integer of more than 4300 digits");
    }
    return true;
}

static bool value(scan_t *s, int depth, int key);

/* An object or an array at `depth` (the top object's is 0): the top object's members of a KEY are kept. */
static bool container(scan_t *s, int depth)
{
    const char close = *s->p == '{' ? '}' : ']';
    if (depth >= MAX_DEPTH) {
        return fail(s, "nested more than 64 deep");
    }
    s->p++;
    skip_space(s);
    if (s->p < s->end && *s->p == close) {
        s->p++;
        return true;
    }
    for (;;) {
        int key = KEYS;
        skip_space(s);
        if (close == '}') {
            if (!string(s, &key)) {
                return false;
            }
            skip_space(s);
            if (s->p >= s->end || *s->p != ':') {
                return fail(s, "':' expected");
            }
            s->p++;
        }
        if (!value(s, depth + 1, depth == 0 ? key : KEYS)) {
            return false;
        }
        skip_space(s);
        if (s->p < s->end && *s->p == ',') {
            s->p++;
            continue;
        }
        if (s->p < s->end && *s->p == close) {
            s->p++;
            return true;
        }
        return fail(s, close == '}' ? "',' or '}' expected" : "',' or ']' expected");
    }
}

/* Any value, at `depth`; key: the top-level KEY it is the value of (KEYS for none), whose value is kept. */
static bool value(scan_t *s, int depth, int key)
{
    const char *start;
    kind_t kind = OTHER;
    bool ok;
    skip_space(s);
    if (s->p >= s->end) {
        return fail(s, "a value expected");
    }
    start = s->p;
    switch (*s->p) {
    case '{':
    case '[':
        ok = container(s, depth);
        break;
    case '"':
        ok = string(s, NULL);
        break;
    case 't':
        ok = literal(s, "true");
        break;
    case 'f':
        ok = literal(s, "false");
        break;
    case 'n':
        ok = literal(s, "null");
        break;
    case 'N':
        kind = NUMBER;
        ok = literal(s, "NaN");
        break;
    default:
        ok = number(s, &kind);
        break;
    }
    if (ok && key < KEYS) { /* a repeated key: the last one counts, as in Python */
        s->member[key].kind = kind;
        s->member[key].value = start;
        s->member[key].len = (size_t)(s->p - start);
    }
    return ok;
}

/* Whether the bytes are UTF-8 (RFC 3629: no overlong form, no surrogate, nothing above U+10FFFF), as
 * Python decodes the file before its json module reads it. */
static bool is_utf8(const unsigned char *p, size_t n)
{
    size_t i = 0;
    while (i < n) {
        const unsigned c = p[i];
        size_t more, k;
        unsigned v, least;
        if (c < 0x80) {
            i++;
            continue;
        }
        if (c >= 0xC2 && c <= 0xDF) {
            more = 1, v = c & 0x1Fu, least = 0x80;
        } else if (c >= 0xE0 && c <= 0xEF) {
            more = 2, v = c & 0x0Fu, least = 0x800;
        } else if (c >= 0xF0 && c <= 0xF4) {
            more = 3, v = c & 0x07u, least = 0x10000;
        } else {
            return false;
        }
        if (n - i <= more) {
            return false;
        }
        for (k = 1; k <= more; k++) {
            if ((p[i + k] & 0xC0u) != 0x80u) {
                return false;
            }
            v = (v << 6) | (p[i + k] & 0x3Fu);
        }
        if (v < least || v > 0x10FFFFu || (v >= 0xD800u && v <= 0xDFFFu)) {
            return false;
        }
        i += more + 1;
    }
    return true;
}

static cli_meta_status_t bad(char *fault, size_t fault_len, const char *what)
{
    if (fault != NULL && fault_len > 0) {
        snprintf(fault, fault_len, "%s", what);
    }
    return CLI_META_BAD;
}

/* "NAME must be ..., got VALUE": the value's first 40 bytes, up to its first line break. */
static cli_meta_status_t bad_member(char *fault, size_t fault_len, const char *must, const member_t *m)
{
    size_t shown = 0;
    while (shown < m->len && shown < 40 && m->value[shown] != '\n' && m->value[shown] != '\r') {
        shown++;
    }
    if (fault != NULL && fault_len > 0) {
        snprintf(fault, fault_len, "%s, got %.*s%s", must, (int)shown, m->value, shown < m->len ? "..." : "");
    }
    return CLI_META_BAD;
}

/* The member's number as Python's float() reads it (strtod rounds correctly too); NAN when it is none. */
static double member_number(const member_t *m)
{
    char *copy;
    double v;
    if (m->kind != INTEGER && m->kind != NUMBER) {
        return NAN;
    }
    if ((copy = malloc(m->len + 1)) == NULL) {
        return NAN;
    }
    memcpy(copy, m->value, m->len);
    copy[m->len] = '\0';
    v = strtod(copy, NULL); /* "NaN" and "Infinity" are strtod's NaN and infinity */
    free(copy);
    return v;
}

cli_meta_status_t cli_meta_exclusion(const char *data, size_t len, uint32_t *exclusion_frames, char *fault,
                                     size_t fault_len)
{
    char where[240];
    const member_t *ex, *radius;
    unsigned long v = 0;
    scan_t s;
    if (!is_utf8((const unsigned char *)data, len)) {
        return bad(fault, fault_len, "not UTF-8");
    }
    memset(&s, 0, sizeof s);
    s.start = s.p = data;
    s.end = data + len;
    if (len >= 3 && memcmp(data, "\xEF\xBB\xBF", 3) == 0) {
        return bad(fault, fault_len, "not valid JSON: it starts with a byte order mark");
    }
    skip_space(&s);
    if (s.p >= s.end) {
        return bad(fault, fault_len, "empty: a JSON object expected");
    }
    if (*s.p != '{') {
        return bad(fault, fault_len, "must hold a JSON object");
    }
    if (value(&s, 0, KEYS)) {
        skip_space(&s);
        if (s.p != s.end) {
            (void)fail(&s, "more after the object");
        }
    }
    if (s.fault != NULL) {
        /* line and column of the fault, as Python's json module counts them (from 1) */
        unsigned long line = 1, column = 1;
        const char *q;
        for (q = s.start; q < s.at; q++) {
            if (*q == '\n') {
                line++, column = 1;
            } else {
                column++;
            }
        }
        snprintf(where, sizeof where, "not valid JSON: %s at line %lu column %lu", s.fault, line, column);
        return bad(fault, fault_len, where);
    }
    ex = &s.member[EXCLUSION];
    radius = &s.member[RADIUS];
    if (ex->kind == INTEGER) {
        const bool negative = ex->value[0] == '-';
        size_t i;
        for (i = negative; i < ex->len && v <= CLI_MAX_EXCLUSION; i++) {
            v = v * 10u + (unsigned long)(ex->value[i] - '0');
        }
        if (negative && v != 0) {
            v = CLI_MAX_EXCLUSION + 1u; /* -0 is 0, as Python reads it; any other is out of range */
        }
    }
    if (ex->kind != ABSENT && (ex->kind != INTEGER || v > CLI_MAX_EXCLUSION)) {
        snprintf(where, sizeof where, "exclusion_frames must be an integer in [0, %lu]", CLI_MAX_EXCLUSION);
        return bad_member(fault, fault_len, where, ex);
    }
    if (radius->kind != ABSENT) {
        const double r = member_number(radius);
        if (!isfinite(r) || r < 0) {
            return bad_member(fault, fault_len, "gt_radius_m must be a finite number of metres >= 0", radius);
        }
    }
    if (ex->kind == ABSENT) {
        return CLI_META_ABSENT;
    }
    *exclusion_frames = (uint32_t)v;
    return CLI_META_FOUND;
}

/* The file's bytes (malloc'ed, *len of them); NULL with errno, EFBIG when it is too large. */
static char *read_file(FILE *f, size_t *len)
{
    char *data = malloc(CLI_MAX_META_BYTES + 1);
    if (data == NULL) {
        return NULL;
    }
    *len = fread(data, 1, CLI_MAX_META_BYTES + 1, f);
    if (ferror(f)) {
        const int e = errno;
        free(data);
        errno = e != 0 ? e : EIO;
        return NULL;
    }
    if (*len > CLI_MAX_META_BYTES) {
        free(data);
        errno = EFBIG;
        return NULL;
    }
    return data;
}

/* folder/name into path; false when it does not fit. */
static bool join(char *path, size_t size, const char *folder, const char *name)
{
    const size_t n = strlen(folder);
    const int w = snprintf(path, size, "%s%s%s", folder, n > 0 && folder[n - 1] == '/' ? "" : "/", name);
    return w >= 0 && (size_t)w < size;
}

FILE *cli_open_regular(const char *path)
{
    struct stat st;
    FILE *f;
    int fault;
    const int fd = open(path, O_RDONLY | O_NONBLOCK);
    if (fd < 0) {
        return NULL;
    }
    if (fstat(fd, &st) != 0) {
        fault = errno;
    } else if (!S_ISREG(st.st_mode)) {
        fault = 0;
    } else if ((f = fdopen(fd, "rb")) == NULL) {
        fault = errno;
    } else {
        return f;
    }
    close(fd);
    errno = fault;
    return NULL;
}

cli_meta_status_t cli_dataset_exclusion(const char *folder, uint32_t *exclusion_frames, char *error,
                                        size_t error_len)
{
    char path[4096], fault[300], *data;
    size_t len;
    cli_meta_status_t status;
    struct stat st;
    FILE *f;
    if (!join(path, sizeof path, folder, "images") || stat(path, &st) != 0 || !S_ISDIR(st.st_mode)) {
        return CLI_META_ABSENT; /* not a dataset folder */
    }
    if (!join(path, sizeof path, folder, "dataset.json")) {
        snprintf(error, error_len, "%s: path too long", folder);
        return CLI_META_BAD;
    }
    if ((f = cli_open_regular(path)) == NULL) {
        if (errno == ENOENT || errno == ENOTDIR) {
            return CLI_META_ABSENT;
        }
        /* errno 0: a folder, a FIFO (which would block a read), a device */
        snprintf(error, error_len, "%s: %s", path, errno == 0 ? "not a regular file" : strerror(errno));
        return CLI_META_BAD;
    }
    data = read_file(f, &len);
    fclose(f);
    if (data == NULL) {
        snprintf(error, error_len, "%s: %s", path, errno == EFBIG ? "larger than 1 MiB" : strerror(errno));
        return CLI_META_BAD;
    }
    status = cli_meta_exclusion(data, len, exclusion_frames, fault, sizeof fault);
    free(data);
    if (status == CLI_META_BAD) {
        snprintf(error, error_len, "%s: %s", path, fault);
    }
    return status;
}
