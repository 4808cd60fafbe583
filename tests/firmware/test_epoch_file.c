/* test_epoch_file.c: fw-linux's boot epoch file (firmware/platform/linux/epoch_file.h) in a
 * fresh temporary folder: the folder made 0700, epochs 1, 2, 3 on three starts, the file 24
 * bytes and mode 0600 with the two records (their bytes checked by hc_boot_epoch_decode, whose
 * record format test_boot_epoch pins), no temporary left behind, a leftover temporary of a
 * crashed writer ignored, a file of any other size refused without being touched, and a file
 * with one bad record repaired with an epoch skipped. */
#define _GNU_SOURCE
#include <errno.h>
#include <ftw.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "epoch_file.h"
#include "hc_boot_epoch.h"

static char dir[64], path[128];

static int setup(void **s)
{
    (void)s;
    snprintf(dir, sizeof dir, "/tmp/test_epoch_file.XXXXXX");
    if (mkdtemp(dir) == NULL)
        return -1;
    snprintf(path, sizeof path, "%s/sub/boot_epoch", dir);
    return 0;
}

static int remove_entry(const char *p, const struct stat *st, int flag, struct FTW *f)
{
    (void)st;
    (void)flag;
    (void)f;
    return remove(p);
}

static int teardown(void **s)
{
    (void)s;
    return nftw(dir, remove_entry, 8, FTW_DEPTH | FTW_PHYS) == 0 ? 0 : -1;  /* rm -r, no shell */
}

static long file_size(const char *p, mode_t *mode)
{
    struct stat st;
    if (stat(p, &st) != 0)
        return -1;
    if (mode)
        *mode = st.st_mode & 0777;
    return (long)st.st_size;
}

static void read_file(uint8_t *buf, size_t n)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    assert_int_equal(n, fread(buf, 1, n, f));
    fclose(f);
}

static void write_file(const uint8_t *buf, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(n, fwrite(buf, 1, n, f));
    fclose(f);
}

static void test_starts_count_up(void **s)
{
    (void)s;
    char why[512];
    uint32_t e;
    int st;
    for (uint32_t k = 1; k <= 3; ++k) {
        assert_int_equal(0, epoch_file_start(path, &e, &st, why, sizeof why));
        assert_int_equal(k, e);
        assert_int_equal(k == 1 ? HC_BOOT_EPOCH_FIRST : HC_BOOT_EPOCH_OK, st);
    }
    mode_t mode;
    char sub[140];
    snprintf(sub, sizeof sub, "%s/sub", dir);
    assert_int_equal(24, file_size(path, &mode));
    assert_int_equal(0600, mode & 0777);
    assert_true(file_size(sub, &mode) >= 0);
    assert_int_equal(0700, mode);
    uint8_t buf[24];
    uint32_t a = 0, b = 0;
    read_file(buf, sizeof buf);
    assert_int_equal(HC_BOOT_EPOCH_VALID, hc_boot_epoch_decode(buf, &a));
    assert_int_equal(HC_BOOT_EPOCH_VALID, hc_boot_epoch_decode(buf + 12, &b));
    assert_int_equal(3, a);   /* slot 0: epochs 1, 3; slot 1: epoch 2 */
    assert_int_equal(2, b);
    char tmp[200];
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    assert_int_equal(-1, file_size(tmp, NULL));   /* renamed away */
    assert_non_null(strstr(why, "boot epoch 3"));
}

static void test_crashed_writer_and_damage(void **s)
{
    (void)s;
    char why[512];
    uint32_t e;
    int st;
    assert_int_equal(0, epoch_file_start(path, &e, &st, why, sizeof why));
    assert_int_equal(0, epoch_file_start(path, &e, &st, why, sizeof why));
    /* a writer that died before its rename left a half temporary: ignored */
    char tmp[200];
    snprintf(tmp, sizeof tmp, "%s.tmp.99999", path);
    FILE *f = fopen(tmp, "wb");
    assert_non_null(f);
    fputs("HCB", f);
    fclose(f);
    assert_int_equal(0, epoch_file_start(path, &e, &st, why, sizeof why));
    assert_int_equal(3, e);
    /* one record damaged: repaired, epoch 4 skipped */
    uint8_t buf[24];
    read_file(buf, sizeof buf);
    buf[12 + 5] ^= 0x10;   /* slot 1 (epoch 2) */
    write_file(buf, sizeof buf);
    assert_int_equal(0, epoch_file_start(path, &e, &st, why, sizeof why));
    assert_int_equal(5, e);
    assert_int_equal(HC_BOOT_EPOCH_REPAIRED, st);
    /* any other size: both slots corrupt, refused, the file left as it was */
    write_file(buf, 5);
    assert_int_equal(-EBADMSG, epoch_file_start(path, &e, &st, why, sizeof why));
    assert_int_equal(HC_BOOT_EPOCH_NONE, e);
    assert_int_equal(5, file_size(path, NULL));
    assert_non_null(strstr(why, "corrupt"));
    assert_non_null(strstr(why, path));
    /* an empty file is blank: the first start */
    write_file(buf, 0);
    assert_int_equal(0, epoch_file_start(path, &e, &st, why, sizeof why));
    assert_int_equal(1, e);
}

static void test_unusable_folder(void **s)
{
    (void)s;
    char why[512], p[200];
    uint32_t e;
    int st;
    snprintf(p, sizeof p, "%s/file", dir);
    FILE *f = fopen(p, "wb");   /* a file where the folder should be */
    assert_non_null(f);
    fclose(f);
    snprintf(p, sizeof p, "%s/file/boot_epoch", dir);
    const int rc = epoch_file_start(p, &e, &st, why, sizeof why);
    assert_true(rc < 0 && rc != -EBADMSG);
    assert_int_equal(HC_BOOT_EPOCH_NONE, e);
    assert_non_null(strstr(why, "folder"));
    unsetenv("HC_STATE_DIR");
    setenv("HOME", "/nonexistent-home", 1);
    assert_int_equal(0, epoch_file_default_path(p, sizeof p));
    assert_string_equal("/nonexistent-home/.local/state/hinfcontact/boot_epoch", p);
    setenv("HC_STATE_DIR", "/x", 1);
    assert_int_equal(0, epoch_file_default_path(p, sizeof p));
    assert_string_equal("/x/boot_epoch", p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_starts_count_up, setup, teardown),
        cmocka_unit_test_setup_teardown(test_crashed_writer_and_damage, setup, teardown),
        cmocka_unit_test_setup_teardown(test_unusable_folder, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
