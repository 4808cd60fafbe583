/* json_check.c: json_check FILE KEY...: exit 0 when FILE is one well-formed JSON object
 * (RFC 8259 grammar, checked by a recursive-descent reader written for this test, independent
 * of the awk that writes results.json) and every KEY is a top-level member whose value is a
 * number or null. Otherwise prints FILE:OFFSET and what was wrong, exit 1. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    const char *s;
    size_t i, n;
    const char *err;
} rd;

static void ws(rd *r)
{
    while (r->i < r->n && strchr(" \t\r\n", r->s[r->i]) && r->s[r->i]) r->i++;
}

static int fail(rd *r, const char *what)
{
    if (!r->err) r->err = what;
    return 0;
}

static int lit(rd *r, const char *w)
{
    size_t k = strlen(w);
    if (r->n - r->i < k || strncmp(r->s + r->i, w, k) != 0) return fail(r, "bad literal");
    r->i += k;
    return 1;
}

static int str(rd *r, size_t *b, size_t *e)
{
    if (r->s[r->i] != '"') return fail(r, "expected a string");
    *b = ++r->i;
    while (r->i < r->n && r->s[r->i] != '"') {
        unsigned char c = (unsigned char)r->s[r->i];
        if (c < 0x20) return fail(r, "control character in a string");
        if (c == '\\') {
            r->i++;
            if (r->i >= r->n || !strchr("\"\\/bfnrtu", r->s[r->i])) return fail(r, "bad escape");
        }
        r->i++;
    }
    if (r->i >= r->n) return fail(r, "unterminated string");
    *e = r->i++;
    return 1;
}

static int num(rd *r)
{
    size_t b = r->i;
    if (r->s[r->i] == '-') r->i++;
    if (r->i < r->n && r->s[r->i] == '0') r->i++;
    else if (r->i < r->n && r->s[r->i] >= '1' && r->s[r->i] <= '9')
        while (r->i < r->n && r->s[r->i] >= '0' && r->s[r->i] <= '9') r->i++;
    else return fail(r, "bad number");
    if (r->i < r->n && r->s[r->i] == '.') {
        size_t d = ++r->i;
        while (r->i < r->n && r->s[r->i] >= '0' && r->s[r->i] <= '9') r->i++;
        if (r->i == d) return fail(r, "bad fraction");
    }
    if (r->i < r->n && (r->s[r->i] == 'e' || r->s[r->i] == 'E')) {
        r->i++;
        if (r->i < r->n && (r->s[r->i] == '+' || r->s[r->i] == '-')) r->i++;
        size_t d = r->i;
        while (r->i < r->n && r->s[r->i] >= '0' && r->s[r->i] <= '9') r->i++;
        if (r->i == d) return fail(r, "bad exponent");
    }
    return r->i > b;
}

/* kind of the value just read: 'n' number, 'z' null, 'o' other */
static int value(rd *r, int depth, char *kind);

static int members(rd *r, int depth, int top, int nkeys, char **keys, int *found)
{
    r->i++; /* { */
    ws(r);
    if (r->i < r->n && r->s[r->i] == '}') { r->i++; return 1; }
    for (;;) {
        size_t b, e;
        char kind;
        ws(r);
        if (!str(r, &b, &e)) return 0;
        ws(r);
        if (r->i >= r->n || r->s[r->i] != ':') return fail(r, "expected ':'");
        r->i++;
        if (!value(r, depth + 1, &kind)) return 0;
        if (top) {
            for (int k = 0; k < nkeys; ++k) {
                if (strlen(keys[k]) == e - b && strncmp(keys[k], r->s + b, e - b) == 0) {
                    if (kind == 'o') return fail(r, "a required key is not a number or null");
                    found[k]++;
                }
            }
        }
        ws(r);
        if (r->i < r->n && r->s[r->i] == ',') { r->i++; continue; }
        if (r->i < r->n && r->s[r->i] == '}') { r->i++; return 1; }
        return fail(r, "expected ',' or '}'");
    }
}

static int value(rd *r, int depth, char *kind)
{
    size_t b, e;
    char k2;
    *kind = 'o';
    ws(r);
    if (depth > 64) return fail(r, "nesting too deep");
    if (r->i >= r->n) return fail(r, "unexpected end");
    switch (r->s[r->i]) {
    case '{': return members(r, depth, 0, 0, NULL, NULL);
    case '[':
        r->i++;
        ws(r);
        if (r->i < r->n && r->s[r->i] == ']') { r->i++; return 1; }
        for (;;) {
            if (!value(r, depth + 1, &k2)) return 0;
            ws(r);
            if (r->i < r->n && r->s[r->i] == ',') { r->i++; continue; }
            if (r->i < r->n && r->s[r->i] == ']') { r->i++; return 1; }
            return fail(r, "expected ',' or ']'");
        }
    case '"': return str(r, &b, &e);
    case 't': return lit(r, "true");
    case 'f': return lit(r, "false");
    case 'n': *kind = 'z'; return lit(r, "null");
    default: *kind = 'n'; return num(r);
    }
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s FILE KEY...\n", argv[0]);
        return 2;
    }
    FILE *f = fopen(argv[1], "rb");
    if (!f) {
        fprintf(stderr, "%s: cannot open\n", argv[1]);
        return 1;
    }
    static char buf[1 << 20];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    int nkeys = argc - 2;
    int *found = calloc((size_t)nkeys + 1u, sizeof(int));
    rd r = {buf, 0, n, NULL};
    ws(&r);
    int ok = r.i < n && buf[r.i] == '{' && members(&r, 0, 1, nkeys, argv + 2, found);
    if (ok) {
        ws(&r);
        if (r.i != n) ok = fail(&r, "trailing characters after the object");
    } else if (!r.err) {
        r.err = "not a JSON object";
    }
    if (!ok) {
        fprintf(stderr, "%s:%zu: %s\n", argv[1], r.i, r.err);
        return 1;
    }
    int missing = 0;
    for (int k = 0; k < nkeys; ++k) {
        if (found[k] != 1) {
            fprintf(stderr, "%s: key %s %s\n", argv[1], argv[k + 2], found[k] ? "repeated" : "missing");
            missing++;
        }
    }
    free(found);
    return missing ? 1 : 0;
}
