/* epoch_file.c: the boot epoch file of fw-linux (see epoch_file.h). */
#define _GNU_SOURCE
#include "epoch_file.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hc_boot_epoch.h"

#define FILE_LEN (2u * HC_BOOT_EPOCH_REC_LEN)

int epoch_file_default_path(char *out, size_t n)
{
    const char *dir = getenv("HC_STATE_DIR");
    const char *home = getenv("HOME");
    int w;
    if (dir && *dir)
        w = snprintf(out, n, "%s/boot_epoch", dir);
    else if (home && *home)
        w = snprintf(out, n, "%s/.local/state/hinfcontact/boot_epoch", home);
    else
        return -ENOENT;
    return w < 0 || (size_t)w >= n ? -ENAMETOOLONG : 0;
}

/* mkdir -p with mode 0700 for the components that are missing */
static int make_dirs(const char *dir)
{
    char buf[4096];
    if (snprintf(buf, sizeof buf, "%s", dir) >= (int)sizeof buf)
        return -ENAMETOOLONG;
    for (char *p = buf + 1; *p; ++p) {
        if (*p != '/')
            continue;
        *p = '\0';
        if (mkdir(buf, 0700) < 0 && errno != EEXIST)
            return -errno;
        *p = '/';
    }
    if (mkdir(buf, 0700) < 0 && errno != EEXIST)
        return -errno;
    return 0;
}

/* 0 with the file's bytes in buf (two blank slots when missing or empty), or -errno */
static int read_slots(const char *path, uint8_t buf[FILE_LEN])
{
    memset(buf, 0, FILE_LEN);
    const int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return errno == ENOENT ? 0 : -errno;
    uint8_t tmp[FILE_LEN + 1];
    size_t got = 0;
    for (;;) {
        const ssize_t r = read(fd, tmp + got, sizeof tmp - got);
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0) {
            const int e = -errno;
            close(fd);
            return e;
        }
        if (r == 0 || (got += (size_t)r) == sizeof tmp)
            break;
    }
    close(fd);
    if (got == FILE_LEN)
        memcpy(buf, tmp, FILE_LEN);
    else if (got != 0)   /* any other size: both slots corrupt (not blank) */
        memset(buf, 0xA5, FILE_LEN);
    return 0;
}

static int write_all(int fd, const uint8_t *p, size_t n)
{
    while (n > 0) {
        const ssize_t w = write(fd, p, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w < 0)
            return -errno;
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

/* write PATH.tmp.PID, fsync, rename over path, fsync the folder */
static int replace_file(const char *path, int dir_fd, const uint8_t buf[FILE_LEN])
{
    char tmp[4096];
    /* per process: a controller in another VM over the same 9p folder does not share the lock */
    if (snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid()) >= (int)sizeof tmp)
        return -ENAMETOOLONG;
    const int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    if (fd < 0)
        return -errno;
    int rc = write_all(fd, buf, FILE_LEN);
    if (rc == 0 && fsync(fd) < 0)
        rc = -errno;
    if (close(fd) < 0 && rc == 0)
        rc = -errno;
    if (rc == 0 && rename(tmp, path) < 0)
        rc = -errno;
    if (rc == 0 && fsync(dir_fd) < 0)
        rc = -errno;
    if (rc < 0)
        unlink(tmp);
    return rc;
}

int epoch_file_start(const char *path, uint32_t *epoch, int *status, char *why, size_t n)
{
    *epoch = HC_BOOT_EPOCH_NONE;
    *status = -1;
    char dbuf[4096];
    if (snprintf(dbuf, sizeof dbuf, "%s", path) >= (int)sizeof dbuf) {
        snprintf(why, n, "boot epoch file path too long");
        return -ENAMETOOLONG;
    }
    const char *dir = dirname(dbuf);
    int rc = make_dirs(dir);
    const int dir_fd = rc < 0 ? -1 : open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (rc < 0 || dir_fd < 0) {
        rc = rc < 0 ? rc : -errno;
        snprintf(why, n, "boot epoch folder %s: %s", dir, strerror(-rc));
        return rc;
    }
    while (flock(dir_fd, LOCK_EX) < 0) {
        if (errno != EINTR) {
            rc = -errno;
            snprintf(why, n, "locking the boot epoch folder %s: %s", dir, strerror(-rc));
            close(dir_fd);
            return rc;
        }
    }
    uint8_t buf[FILE_LEN];
    rc = read_slots(path, buf);
    if (rc < 0) {
        snprintf(why, n, "reading the boot epoch file %s: %s", path, strerror(-rc));
        close(dir_fd);
        return rc;
    }
    hc_boot_epoch_start_result r;
    rc = hc_boot_epoch_start(buf, buf + HC_BOOT_EPOCH_REC_LEN, &r);
    if (rc == -EBADMSG)
        snprintf(why, n, "boot epoch file %s is corrupt (no valid record): every command is "
                         "refused; remove the file to start again at epoch 1", path);
    else if (rc == -ERANGE)
        snprintf(why, n, "boot epoch file %s: the epochs are used up: make a new key "
                         "(make key-new) and remove the file", path);
    if (rc == 0) {
        memcpy(buf + r.write_slot * HC_BOOT_EPOCH_REC_LEN, r.record, HC_BOOT_EPOCH_REC_LEN);
        rc = replace_file(path, dir_fd, buf);
        if (rc < 0)
            snprintf(why, n, "writing the boot epoch file %s: %s", path, strerror(-rc));
    }
    close(dir_fd);   /* releases the lock */
    if (rc < 0)
        return rc;
    *epoch = r.epoch;
    *status = r.status;
    snprintf(why, n, "boot epoch %lu (%s)", (unsigned long)r.epoch,
             r.status == HC_BOOT_EPOCH_FIRST      ? "first start"
             : r.status == HC_BOOT_EPOCH_REPAIRED ? "a corrupt record was replaced"
                                                  : "stored");
    return 0;
}
