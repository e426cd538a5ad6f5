/* A dataset folder's dataset.json, as far as `hsart run` needs it (dataset_meta.h). */
#include "dataset_meta.h"

#include <errno.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_DEPTH = 64 };

static const char KEY[] = "exclusion_frames";

/* A cursor over the file's bytes, and what the scan found. */
typedef struct scan {
    const char *p, *end;
    const char *fault;    /* the first fault, or NULL */
    const char *number;   /* the last top-level exclusion_frames' value, NULL if none */
    size_t number_len;
    bool number_is_integer;
} scan_t;

static bool fail(scan_t *s, const char *fault)
{
    if (s->fault == NULL) {
        s->fault = fault;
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
        return fail(s, "not valid JSON");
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

/* A string; *is_key set when it reads as KEY (escapes of ASCII decoded). */
static bool string(scan_t *s, bool *is_key)
{
    size_t k = 0;
    bool same = true;
    if (s->p >= s->end || *s->p != '"') {
        return fail(s, "not valid JSON");
    }
    s->p++;
    for (;;) {
        unsigned c;
        if (s->p >= s->end) {
            return fail(s, "not valid JSON (a string does not end)");
        }
        c = (unsigned char)*s->p++;
        if (c == '"') {
            break;
        }
        if (c < 0x20) {
            return fail(s, "not valid JSON (a control character in a string)");
        }
        if (c == '\\') {
            if (s->p >= s->end) {
                return fail(s, "not valid JSON (a string does not end)");
            }
            c = (unsigned char)*s->p++;
            if (c == 'u') {
                unsigned v = 0, i;
                if (s->end - s->p < 4) {
                    return fail(s, "not valid JSON (a bad \\u escape)");
                }
                for (i = 0; i < 4; i++) {
                    const char h = s->p[i];
                    if (!is_hex(h)) {
                        return fail(s, "not valid JSON (a bad \\u escape)");
                    }
                    v = v * 16u + (unsigned)(is_digit(h) ? h - '0' : (h | 0x20) - 'a' + 10);
                }
                s->p += 4;
                c = v < 0x80 ? v : 0x100; /* beyond ASCII: not a character of KEY */
            } else if (strchr("\"\\/bfnrt", (int)c) == NULL) {
                return fail(s, "not valid JSON (a bad escape)");
            }
        }
        same = same && k < sizeof KEY - 1 && c == (unsigned char)KEY[k];
        k++;
    }
    if (is_key != NULL) {
        *is_key = same && k == sizeof KEY - 1;
    }
    return true;
}

/* A number (RFC 8259, or NaN, Infinity, -Infinity); *integer when it has no fraction, exponent or word. */
static bool number(scan_t *s, bool *integer)
{
    *integer = false;
    if (s->p < s->end && *s->p == '-') {
        s->p++;
    }
    if (s->p < s->end && *s->p == 'I') {
        return literal(s, "Infinity");
    }
    if (s->p < s->end && *s->p == '0') {
        s->p++;
    } else if (s->p < s->end && is_digit(*s->p)) {
        while (s->p < s->end && is_digit(*s->p)) {
            s->p++;
        }
    } else {
        return fail(s, "not valid JSON (a bad number)");
    }
    *integer = true;
    if (s->p < s->end && *s->p == '.') {
        *integer = false;
        s->p++;
        if (s->p >= s->end || !is_digit(*s->p)) {
            return fail(s, "not valid JSON (a bad number)");
        }
        while (s->p < s->end && is_digit(*s->p)) {
            s->p++;
        }
    }
    if (s->p < s->end && (*s->p == 'e' || *s->p == 'E')) {
        *integer = false;
        s->p++;
        if (s->p < s->end && (*s->p == '+' || *s->p == '-')) {
            s->p++;
        }
        if (s->p >= s->end || !is_digit(*s->p)) {
            return fail(s, "not valid JSON (a bad number)");
        }
        while (s->p < s->end && is_digit(*s->p)) {
            s->p++;
        }
    }
    return true;
}

static bool value(scan_t *s, int depth, bool wanted);

/* An object or an array; at depth 0, the object's KEY member is kept. */
static bool container(scan_t *s, int depth)
{
    const char close = *s->p == '{' ? '}' : ']';
    if (depth >= MAX_DEPTH) {
        return fail(s, "nested too deep");
    }
    s->p++;
    skip_space(s);
    if (s->p < s->end && *s->p == close) {
        s->p++;
        return true;
    }
    for (;;) {
        bool is_key = false;
        skip_space(s);
        if (close == '}') {
            if (!string(s, &is_key)) {
                return false;
            }
            skip_space(s);
            if (s->p >= s->end || *s->p != ':') {
                return fail(s, "not valid JSON (a member without ':')");
            }
            s->p++;
        }
        if (!value(s, depth + 1, depth == 0 && is_key)) {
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
        return fail(s, "not valid JSON");
    }
}

/* Any value; wanted: it is the top-level KEY's, so it is kept. */
static bool value(scan_t *s, int depth, bool wanted)
{
    const char *start;
    bool integer = false, ok;
    skip_space(s);
    if (s->p >= s->end) {
        return fail(s, "not valid JSON (it ends early)");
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
        ok = literal(s, "NaN");
        break;
    default:
        ok = number(s, &integer);
        break;
    }
    if (ok && wanted) {
        s->number = start;
        s->number_len = (size_t)(s->p - start);
        s->number_is_integer = integer;
    }
    return ok;
}

/* Whether the bytes are UTF-8 (RFC 3629: no overlong form, no surrogate, nothing above U+10FFFF), as
 * Python reads the file before its json module does. */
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

/* The file's bytes (malloc'ed, *len of them); NULL with errno, or with EFBIG when it is too large. */
static char *read_file(FILE *f, size_t *len)
{
    char *data = malloc(CLI_MAX_META_BYTES + 1);
    if (data == NULL) {
        return NULL;
    }
    *len = fread(data, 1, CLI_MAX_META_BYTES + 1, f);
    if (ferror(f)) {
        free(data);
        errno = EIO;
        return NULL;
    }
    if (*len > CLI_MAX_META_BYTES) {
        free(data);
        errno = EFBIG;
        return NULL;
    }
    return data;
}

cli_meta_status_t cli_meta_exclusion(const char *data, size_t len, uint32_t *exclusion_frames, char *fault,
                                     size_t fault_len)
{
    unsigned long v = 0;
    scan_t s;
    if (!is_utf8((const unsigned char *)data, len)) {
        return bad(fault, fault_len, "not UTF-8");
    }
    memset(&s, 0, sizeof s);
    s.p = data;
    s.end = data + len;
    skip_space(&s);
    if (s.p >= s.end || *s.p != '{') {
        return bad(fault, fault_len, "must hold a JSON object");
    }
    if (value(&s, 0, false)) {
        skip_space(&s);
        if (s.p != s.end) {
            (void)fail(&s, "not valid JSON (more after the object)");
        }
    }
    if (s.fault != NULL) {
        return bad(fault, fault_len, s.fault);
    }
    if (s.number == NULL) {
        return CLI_META_ABSENT;
    }
    if (s.number_is_integer) {
        const bool negative = s.number[0] == '-';
        size_t i;
        for (i = negative; i < s.number_len && v <= CLI_MAX_EXCLUSION; i++) {
            v = v * 10u + (unsigned long)(s.number[i] - '0');
        }
        s.number_is_integer = !negative || v == 0; /* -0 is 0, as Python reads it */
    }
    if (!s.number_is_integer || v > CLI_MAX_EXCLUSION) {
        size_t shown = 0;
        while (shown < s.number_len && shown < 40 && s.number[shown] != '\n' && s.number[shown] != '\r') {
            shown++;
        }
        if (fault != NULL && fault_len > 0) {
            snprintf(fault, fault_len, "exclusion_frames must be an integer in [0, %lu], got %.*s%s",
                     CLI_MAX_EXCLUSION, (int)shown, s.number, shown < s.number_len ? "..." : "");
        }
        return CLI_META_BAD;
    }
    *exclusion_frames = (uint32_t)v;
    return CLI_META_FOUND;
}

cli_meta_status_t cli_dataset_exclusion(const char *folder, uint32_t *exclusion_frames, char *error,
                                        size_t error_len)
{
    char path[4096], fault[200], *data;
    size_t len;
    cli_meta_status_t status;
    FILE *f;
    const int n = snprintf(path, sizeof path, "%s/dataset.json", folder);
    if (n < 0 || (size_t)n >= sizeof path) {
        snprintf(error, error_len, "%s: path too long", folder);
        return CLI_META_BAD;
    }
    f = fopen(path, "rb");
    if (f == NULL) {
        if (errno == ENOENT || errno == ENOTDIR) {
            return CLI_META_ABSENT;
        }
        snprintf(error, error_len, "%s: %s", path, strerror(errno));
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
