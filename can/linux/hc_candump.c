/* hc_candump.c: candump log writer and parser (see hc_candump.h). */
#define _GNU_SOURCE
#include "hc_candump.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <unistd.h>

static const char hexd[] = "0123456789ABCDEF";

static int name_ok(const char *s)
{
    size_t n;
    if (!s) {
        return 0;
    }
    n = strlen(s);
    if (n == 0 || n > 16) {
        return 0;
    }
    for (; *s; ++s) {
        if (*s <= ' ' || *s == '(' || *s == ')' || *s == '#' || (unsigned char)*s >= 0x7F) {
            return 0;
        }
    }
    return 1;
}

int hc_candump_format(char *buf, size_t n, int64_t t_ns, const char *ifname,
                      const hc_can_frame *f)
{
    char tmp[HC_CANDUMP_LINE_MAX];
    int64_t sec, usec;
    int len, i;
    if (!buf || !f || t_ns < 0 || !name_ok(ifname) || f->id > 0x7FFu || f->len > 8u) {
        return -EINVAL;
    }
    sec = t_ns / 1000000000;
    usec = (t_ns % 1000000000) / 1000;
    len = snprintf(tmp, sizeof tmp, "(%010lld.%06lld) %s %03X#", (long long)sec,
                   (long long)usec, ifname, (unsigned)f->id);
    if (len < 0 || (size_t)len + 2u * f->len + 2u > sizeof tmp) {
        return -EINVAL;
    }
    for (i = 0; i < f->len; ++i) {
        tmp[len++] = hexd[f->data[i] >> 4];
        tmp[len++] = hexd[f->data[i] & 0xF];
    }
    tmp[len++] = '\n';
    tmp[len] = '\0';
    if ((size_t)len + 1u > n) {
        return -ENOSPC;
    }
    memcpy(buf, tmp, (size_t)len + 1u);
    return len;
}

static int hexval(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    return -1;
}

static int is_blank(char c) { return c == ' ' || c == '\t'; }

/* What may follow the frame: blanks, then at most candump -x's direction " R" / " T". */
static int tail_ok(const char *line, size_t i, size_t len)
{
    size_t j = i;
    while (j < len && is_blank(line[j])) {
        ++j;
    }
    if (j < len && j > i && (line[j] == 'R' || line[j] == 'T')) {
        ++j;
        while (j < len && is_blank(line[j])) {
            ++j;
        }
    }
    return j == len;
}

const char *hc_candump_strerror(int rc)
{
    switch (rc) {
    case -EINVAL:
        return "malformed candump line";
    case -ENOTSUP:
        return "a frame this bus does not carry (extended ID, RTR or error frame)";
    case -EPROTONOSUPPORT:
        return "a CAN FD frame (\"##\"): only classic CAN is supported";
    case -EIO:
        return "read error";
    default:
        return "unexpected error";
    }
}

int hc_candump_parse(const char *line, size_t len, hc_candump_rec *rec)
{
    hc_candump_rec r;
    size_t i = 0, k, ndig;
    int64_t sec = 0, usec = 0;
    uint32_t id = 0;
    if (!line || !rec) {
        return -EINVAL;
    }
    if (memchr(line, '\0', len)) {
        return -EINVAL;
    }
    /* strip the line end */
    if (len && line[len - 1] == '\n') {
        --len;
        if (len && line[len - 1] == '\r') {
            --len;
        }
    }
    {
        size_t j;
        int blank = 1;
        for (j = 0; j < len; ++j) {
            if (line[j] != ' ' && line[j] != '\t' && line[j] != '\r') {
                blank = 0;
                break;
            }
        }
        if (blank) {
            return 1;
        }
    }
    memset(&r, 0, sizeof r);
    if (line[i++] != '(') {
        return -EINVAL;
    }
    for (ndig = 0; i < len && line[i] >= '0' && line[i] <= '9'; ++i, ++ndig) {
        if (ndig >= 10) {
            return -EINVAL; /* candump writes 10 digits; more would overflow int64 ns */
        }
        sec = sec * 10 + (line[i] - '0');
    }
    if (ndig == 0 || sec > 9000000000ll || i >= len || line[i++] != '.') {
        return -EINVAL;
    }
    for (ndig = 0; i < len && line[i] >= '0' && line[i] <= '9'; ++i, ++ndig) {
        if (ndig >= 6) {
            return -EINVAL;
        }
        usec = usec * 10 + (line[i] - '0');
    }
    if (ndig != 6 || i + 1 >= len || line[i++] != ')' || !is_blank(line[i])) {
        return -EINVAL;
    }
    /* one or more blanks: candump pads the names when it logs several interfaces */
    while (i < len && is_blank(line[i])) {
        ++i;
    }
    for (k = 0; i < len && !is_blank(line[i]); ++i, ++k) {
        char c = line[i];
        if (k >= 16 || c <= ' ' || c == '#' || c == '(' || c == ')' || (unsigned char)c >= 0x7F) {
            return -EINVAL;
        }
        r.ifname[k] = c;
    }
    r.ifname[k] = '\0';
    if (k == 0 || i >= len || !is_blank(line[i])) {
        return -EINVAL;
    }
    while (i < len && is_blank(line[i])) {
        ++i;
    }
    for (ndig = 0; i < len && hexval(line[i]) >= 0; ++i, ++ndig) {
        if (ndig >= 8) {
            return -EINVAL;
        }
        id = (id << 4) | (uint32_t)hexval(line[i]);
    }
    if (i >= len || line[i] != '#' || (ndig != 3 && ndig != 8)) {
        return -EINVAL;
    }
    ++i;
    if (ndig == 3 && id > 0x7FFu) {
        return -EINVAL;
    }
    if (i < len && line[i] == '#') {
        return -EPROTONOSUPPORT; /* CAN FD: ID##<flags><data> */
    }
    if (i < len && (line[i] == 'R' || line[i] == 'r')) {
        size_t j = i + 1;
        if (j < len && line[j] >= '0' && line[j] <= '8') {
            ++j;
        }
        return tail_ok(line, j, len) ? -ENOTSUP : -EINVAL; /* RTR */
    }
    for (k = 0; i < len && !is_blank(line[i]) && line[i] != '_'; ++k) {
        int hi = hexval(line[i]), lo = i + 1 < len ? hexval(line[i + 1]) : -1;
        if (hi < 0 || lo < 0 || k >= 8) {
            return -EINVAL;
        }
        r.frame.data[k] = (uint8_t)(hi << 4 | lo);
        i += 2;
    }
    /* newer can-utils: "_<dlc>" after 8 bytes when the DLC is 9..F (still 8 data bytes) */
    if (i < len && line[i] == '_') {
        int dlc = i + 1 < len ? hexval(line[i + 1]) : -1;
        if (k != 8 || dlc < 9) {
            return -EINVAL;
        }
        i += 2;
    }
    if (!tail_ok(line, i, len)) {
        return -EINVAL;
    }
    if (ndig == 8) {
        return -ENOTSUP; /* extended (or error) frame: well-formed but not ours */
    }
    r.frame.id = id;
    r.frame.len = (uint8_t)k;
    r.t_ns = sec * 1000000000 + usec * 1000;
    *rec = r;
    return 0;
}

int hc_candump_open(hc_candump_log *lg, const char *path, const char *ifname)
{
    int fd;
    if (!lg) {
        return -EINVAL;
    }
    memset(lg, 0, sizeof *lg);
    lg->fd = -1;
    if (!path || !name_ok(ifname)) {
        return -EINVAL;
    }
    if (strcmp(path, "-") == 0) {
        fd = STDOUT_FILENO;
    } else {
        fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (fd < 0) {
            return -errno;
        }
        lg->own_fd = 1;
    }
    lg->fd = fd;
    strcpy(lg->ifname, ifname);
    return 0;
}

int hc_candump_write(hc_candump_log *lg, int64_t t_ns, const hc_can_frame *f)
{
    char line[HC_CANDUMP_LINE_MAX];
    int n;
    size_t done = 0;
    if (!lg || lg->fd < 0) {
        return -EINVAL;
    }
    n = hc_candump_format(line, sizeof line, t_ns, lg->ifname, f);
    if (n < 0) {
        lg->write_errors++;
        return n;
    }
    /* one write(2) per line: a killed process leaves only whole lines */
    while (done < (size_t)n) {
        ssize_t w = write(lg->fd, line + done, (size_t)n - done);
        if (w < 0) {
            if (errno == EINTR) {
                continue;
            }
            lg->write_errors++;
            return -errno;
        }
        done += (size_t)w;
    }
    lg->lines++;
    return 0;
}

int hc_candump_close(hc_candump_log *lg)
{
    int r = 0;
    if (!lg) {
        return -EINVAL;
    }
    if (lg->fd >= 0 && lg->own_fd) {
        if (close(lg->fd) < 0) {
            r = -errno;
        }
    }
    lg->fd = -1;
    return r;
}

void hc_candump_reader_init(hc_candump_reader *r, FILE *fp)
{
    memset(r, 0, sizeof *r);
    r->fp = fp;
}

int hc_candump_next(hc_candump_reader *r, hc_candump_rec *rec)
{
    for (;;) {
        size_t n = 0;
        int c, too_long = 0, res;
        while ((c = getc(r->fp)) != EOF) {
            if (n < sizeof r->buf - 1u) {
                r->buf[n++] = (char)c;
            } else {
                too_long = 1;
            }
            if (c == '\n') {
                break;
            }
        }
        if (c == EOF && ferror(r->fp)) {
            return -EIO;
        }
        if (n == 0 && c == EOF) {
            return 0;
        }
        r->line_no++;
        r->buf[n] = '\0';
        if (too_long) {
            return -EINVAL;
        }
        res = hc_candump_parse(r->buf, n, rec);
        if (res == 1) {
            continue;
        }
        return res == 0 ? 1 : res;
    }
}
