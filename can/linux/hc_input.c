/* hc_input.c: see hc_input.h. */
#define _GNU_SOURCE
#include "hc_input.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* An open descriptor on a regular file, blocking again; -errno otherwise. */
static int open_regular(const char *path, struct stat *st)
{
    int fd, fl;
    if (!path || !*path) {
        return -ENOENT;
    }
    fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) {
        return -errno;
    }
    if (fstat(fd, st) != 0) {
        int e = errno;
        close(fd);
        return -e;
    }
    if (!S_ISREG(st->st_mode)) {
        close(fd);
        return -ESPIPE;
    }
    fl = fcntl(fd, F_GETFL);
    if (fl < 0 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) < 0) {
        int e = errno;
        close(fd);
        return -e;
    }
    return fd;
}

int hc_input_fopen(const char *path, FILE **fp)
{
    struct stat st;
    int fd;
    if (!fp) {
        return -EINVAL;
    }
    *fp = NULL;
    fd = open_regular(path, &st);
    if (fd < 0) {
        return fd;
    }
    *fp = fdopen(fd, "rb");
    if (!*fp) {
        int e = errno;
        close(fd);
        return -e;
    }
    return 0;
}

int hc_input_read(const char *path, size_t max_bytes, char **text, size_t *len)
{
    struct stat st;
    size_t n = 0;
    char *buf;
    int fd;
    if (!text || !len) {
        return -EINVAL;
    }
    *text = NULL;
    *len = 0;
    fd = open_regular(path, &st);
    if (fd < 0) {
        return fd;
    }
    if ((unsigned long long)st.st_size > max_bytes) {
        close(fd);
        return -EFBIG;
    }
    buf = malloc((size_t)st.st_size + 1u);
    if (!buf) {
        close(fd);
        return -ENOMEM;
    }
    /* read to the end, never past max_bytes: the file may grow while it is read */
    for (;;) {
        ssize_t r;
        if (n == (size_t)st.st_size) {
            char probe;
            r = read(fd, &probe, 1);
            if (r == 0) {
                break;
            }
            if (r < 0 && errno == EINTR) {
                continue;
            }
            free(buf);
            close(fd);
            return r < 0 ? -errno : -EFBIG; /* grew while read: refuse, never a partial file */
        }
        r = read(fd, buf + n, (size_t)st.st_size - n);
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r <= 0) {
            int e = r < 0 ? errno : EIO; /* shrank while read */
            free(buf);
            close(fd);
            return -e;
        }
        n += (size_t)r;
    }
    close(fd);
    buf[n] = '\0';
    *text = buf;
    *len = n;
    return 0;
}

const char *hc_input_strerror(int rc)
{
    if (rc == -ESPIPE) {
        return "not a regular file";
    }
    if (rc == -EFBIG) {
        return "larger than the input bound";
    }
    return strerror(rc < 0 ? -rc : rc);
}
