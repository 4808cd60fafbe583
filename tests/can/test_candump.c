/* test_candump.c: the candump logger and parser against lines written out by hand in the
 * format can-utils' candump -L prints (lib.c: "(%010llu.%06llu) %s %03X#..."). */
#define _GNU_SOURCE
#include <errno.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "hc_candump.h"

static void test_format(void **st)
{
    char buf[HC_CANDUMP_LINE_MAX];
    hc_can_frame f = { 0x123, 4, { 0x11, 0x22, 0x33, 0x44 } };
    hc_can_frame e = { 0x7FF, 0, { 0 } };
    hc_can_frame full = { 0x010, 8, { 0x19, 0x05, 0x6A, 0x18, 0x0C, 0xFE, 0xD2, 0x04 } };
    (void)st;
    assert_int_equal(hc_candump_format(buf, sizeof buf, 1700000000123456789ll, "vcan0", &f), 39);
    assert_string_equal(buf, "(1700000000.123456) vcan0 123#11223344\n");
    assert_true(hc_candump_format(buf, sizeof buf, 5000001000ll, "can1", &e) > 0);
    assert_string_equal(buf, "(0000000005.000001) can1 7FF#\n");
    assert_true(hc_candump_format(buf, sizeof buf, 0, "vcan0", &full) > 0);
    assert_string_equal(buf, "(0000000000.000000) vcan0 010#19056A180CFED204\n");
    assert_int_equal(hc_candump_format(buf, 10, 0, "vcan0", &f), -ENOSPC);
    f.id = 0x800;
    assert_int_equal(hc_candump_format(buf, sizeof buf, 0, "vcan0", &f), -EINVAL);
    f.id = 0x123;
    f.len = 9;
    assert_int_equal(hc_candump_format(buf, sizeof buf, 0, "vcan0", &f), -EINVAL);
    f.len = 1;
    assert_int_equal(hc_candump_format(buf, sizeof buf, 0, "v can", &f), -EINVAL);
    assert_int_equal(hc_candump_format(buf, sizeof buf, -1, "vcan0", &f), -EINVAL);
}

static int P(const char *s, hc_candump_rec *r)
{
    return hc_candump_parse(s, strlen(s), r);
}

static void test_parse_good(void **st)
{
    hc_candump_rec r;
    (void)st;
    assert_int_equal(P("(1700000000.123456) vcan0 123#11223344\n", &r), 0);
    assert_int_equal(r.t_ns, 1700000000123456000ll);
    assert_string_equal(r.ifname, "vcan0");
    assert_int_equal(r.frame.id, 0x123);
    assert_int_equal(r.frame.len, 4);
    assert_int_equal(r.frame.data[0], 0x11);
    assert_int_equal(r.frame.data[3], 0x44);
    assert_int_equal(P("(0.000001) can0 7ff#aBcD\r\n", &r), 0); /* either case, CRLF */
    assert_int_equal(r.t_ns, 1000);
    assert_int_equal(r.frame.id, 0x7FF);
    assert_int_equal(r.frame.data[0], 0xAB);
    assert_int_equal(r.frame.data[1], 0xCD);
    assert_int_equal(P("(1.000000) x 000#", &r), 0);
    assert_int_equal(r.frame.len, 0);
    assert_int_equal(P("\n", &r), 1);
    assert_int_equal(P("   \r\n", &r), 1);
}

static void test_parse_bad(void **st)
{
    static const char *bad[] = {
        "1700000000.123456 vcan0 123#11",     /* no parentheses */
        "(1700000000.12345) vcan0 123#11",    /* 5-digit fraction */
        "(1700000000.1234567) vcan0 123#11",  /* 7-digit fraction */
        "(17000000000.123456) vcan0 123#11",  /* 11-digit seconds */
        "(.123456) vcan0 123#11",
        "(1700000000.123456)vcan0 123#11",
        "(1700000000.123456) vcan0 12#11",    /* 2-digit ID */
        "(1700000000.123456) vcan0 1234#11",  /* 4-digit ID */
        "(1700000000.123456) vcan0 800#11",   /* 3 digits but > 0x7FF */
        "(1700000000.123456) vcan0 123#1",    /* odd nibbles */
        "(1700000000.123456) vcan0 123#112",
        "(1700000000.123456) vcan0 123#11223344556677889",
        "(1700000000.123456) vcan0 123#112233445566778899", /* 9 bytes */
        "(1700000000.123456) vcan0 123#11 X", /* trailing text */
        "(1700000000.123456) vcan0 123#11R",  /* a direction needs its blank */
        "(1700000000.123456) vcan0 123#11 R T",
        "(1700000000.123456) vcan0 123#1122_9", /* _<dlc> only after 8 bytes */
        "(1700000000.123456) vcan0 123#1122334455667788_8", /* ... and only for 9..F */
        "(1700000000.123456) vcan0 123#1122334455667788_",
        "(1700000000.123456) vcan0 123#1G",
        "(1700000000.123456) vcan0 123",
        "(1700000000.123456) vcan0",
        "(1700000000.123456)  123#11",        /* empty interface */
        "(1700000000.123456) abcdefghijklmnopq 123#11", /* 17-char interface */
        "(1700000000.123456) vcan0 123#R5x",
        "garbage",
        "(",
    };
    hc_candump_rec r, canary;
    size_t i;
    (void)st;
    memset(&canary, 0x77, sizeof canary);
    for (i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        int got;
        r = canary;
        got = P(bad[i], &r);
        if (got != -EINVAL) {
            printf("line \"%s\": expected %d, got %d\n", bad[i], -EINVAL, got);
        }
        assert_int_equal(got, -EINVAL);
        assert_memory_equal(&r, &canary, sizeof r);
    }
    assert_int_equal(hc_candump_parse("(1.000000) a 1\0002#11", 19, &r), -EINVAL); /* NUL */
    /* well-formed, not ours */
    assert_int_equal(P("(1700000000.123456) vcan0 12345678#11", &r), -ENOTSUP);
    assert_int_equal(P("(1700000000.123456) vcan0 20000004#0000000000000000", &r), -ENOTSUP);
    assert_int_equal(P("(1700000000.123456) vcan0 123#R", &r), -ENOTSUP);
    assert_int_equal(P("(1700000000.123456) vcan0 123#R5", &r), -ENOTSUP);
    assert_int_equal(P("(1700000000.123456) vcan0 123##311223344", &r), -EPROTONOSUPPORT);
    assert_non_null(strstr(hc_candump_strerror(-EPROTONOSUPPORT), "CAN FD"));
}

/* What canplayer accepts (can-utils lib.c / canplayer.c): padded interface names (candump pads
 * them when it logs several interfaces), candump -x's " R" / " T", the "_<dlc>" suffix of newer
 * can-utils, tabs and trailing blanks. Each line gives the same frame as the plain one. */
static void test_parse_canplayer_variants(void **st)
{
    static const char *const ok[] = {
        "(1700000000.123456)   vcan0 123#1122334455667788",
        "(1700000000.123456) vcan0  123#1122334455667788",
        "(1700000000.123456) vcan0 123#1122334455667788 R",
        "(1700000000.123456) vcan0 123#1122334455667788 T\r\n",
        "(1700000000.123456) vcan0 123#1122334455667788_C",
        "(1700000000.123456) vcan0 123#1122334455667788_F T",
        "(1700000000.123456)\tvcan0\t123#1122334455667788 \n",
    };
    hc_candump_rec r;
    size_t i;
    (void)st;
    for (i = 0; i < sizeof ok / sizeof ok[0]; ++i) {
        int got = P(ok[i], &r);
        if (got != 0) {
            printf("line \"%s\": expected 0, got %d\n", ok[i], got);
        }
        assert_int_equal(got, 0);
        assert_string_equal(r.ifname, "vcan0");
        assert_int_equal(r.frame.id, 0x123);
        assert_int_equal(r.frame.len, 8);
        assert_int_equal(r.frame.data[7], 0x88);
        assert_int_equal(r.t_ns, 1700000000123456000ll);
    }
    assert_int_equal(P("(1700000000.123456) vcan0 123#R R", &r), -ENOTSUP);
}

static void test_log_and_read_back(void **st)
{
    char path[] = "/tmp/hc_candump_testXXXXXX";
    int fd = mkstemp(path);
    hc_candump_log lg;
    hc_candump_reader rd;
    hc_candump_rec r;
    hc_can_frame f = { 0x020, 7, { 0x93, 0x53, 0x2C, 0x01, 0x60, 0xF0, 0x12 } };
    FILE *fp;
    char text[512];
    size_t n;
    (void)st;
    assert_true(fd >= 0);
    close(fd);
    assert_int_equal(hc_candump_open(&lg, path, "vcan0"), 0);
    assert_int_equal(hc_candump_write(&lg, 1700000000000001000ll, &f), 0);
    f.id = 0x100;
    f.len = 0;
    assert_int_equal(hc_candump_write(&lg, 1700000000500000000ll, &f), 0);
    /* lines are on disk before close (no stdio buffering): a killed process keeps them */
    fp = fopen(path, "r");
    assert_non_null(fp);
    n = fread(text, 1, sizeof text - 1, fp);
    text[n] = '\0';
    fclose(fp);
    assert_string_equal(text, "(1700000000.000001) vcan0 020#93532C0160F012\n"
                              "(1700000000.500000) vcan0 100#\n");
    assert_int_equal(lg.lines, 2);
    assert_int_equal(hc_candump_close(&lg), 0);

    fp = fopen(path, "w");
    fputs("(1700000000.000001) vcan0 020#93532C0160F012\n\nbad line\n", fp);
    fputs("(1700000000.000002) vcan0 12345678#00\n(1700000000.000003) vcan0 011#00", fp);
    fclose(fp);
    fp = fopen(path, "r");
    hc_candump_reader_init(&rd, fp);
    assert_int_equal(hc_candump_next(&rd, &r), 1);
    assert_int_equal(rd.line_no, 1);
    assert_int_equal(r.frame.id, 0x020);
    assert_int_equal(hc_candump_next(&rd, &r), -EINVAL);
    assert_int_equal(rd.line_no, 3); /* blank line 2 skipped but counted */
    assert_int_equal(hc_candump_next(&rd, &r), -ENOTSUP);
    assert_int_equal(rd.line_no, 4);
    assert_int_equal(hc_candump_next(&rd, &r), 1); /* last line without newline */
    assert_int_equal(rd.line_no, 5);
    assert_int_equal(r.frame.id, 0x011);
    assert_int_equal(hc_candump_next(&rd, &r), 0);
    fclose(fp);

    /* a line longer than the buffer is one bad line, and reading goes on after it */
    fp = fopen(path, "w");
    for (n = 0; n < 400; ++n) {
        fputc('A', fp);
    }
    fputs("\n(1.000000) v 001#01\n", fp);
    fclose(fp);
    fp = fopen(path, "r");
    hc_candump_reader_init(&rd, fp);
    assert_int_equal(hc_candump_next(&rd, &r), -EINVAL);
    assert_int_equal(rd.line_no, 1);
    assert_int_equal(hc_candump_next(&rd, &r), 1);
    assert_int_equal(rd.line_no, 2);
    assert_int_equal(r.frame.id, 1);
    fclose(fp);
    unlink(path);
    assert_int_equal(hc_candump_open(&lg, "/nonexistent-dir/x.log", "vcan0"), -ENOENT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_format),
        cmocka_unit_test(test_parse_good),
        cmocka_unit_test(test_parse_bad),
        cmocka_unit_test(test_parse_canplayer_variants),
        cmocka_unit_test(test_log_and_read_back),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
