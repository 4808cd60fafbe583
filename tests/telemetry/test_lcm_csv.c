/* test_lcm_csv.c: the LCM-log-to-CSV converter (hostsim/telemetry/lcm_csv.c and the lcm2csv
 * tool) against a log this test writes itself with LCM's eventlog API: every value written
 * comes back from the CSV bit for bit, the columns are the fields counted by hand from the .lcm
 * files, unknown channels are reported and skipped, and an event that is not its channel's type
 * is an error naming the event, with a non-zero exit of the tool. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>
#include <lcm/eventlog.h>

#include "hc_telem.h"
#include "hc_spawn.h"
#include "lcm_csv.h"

static char log_path[64];

static void write_event(lcm_eventlog_t *log, int64_t ts, const char *channel, void *data, int len)
{
    static int64_t num;
    lcm_eventlog_event_t ev;
    ev.eventnum = num++;
    ev.timestamp = ts;
    ev.channellen = (int32_t)strlen(channel);
    ev.datalen = len;
    ev.channel = (char *)channel;
    ev.data = data;
    assert_int_equal(lcm_eventlog_write_event(log, &ev), 0);
}

/* Log: 3 truth, 1 controller, 2 bus, 2 events on an unknown channel; optionally one bus-typed
 * event on HC_TRUTH (event number 8). */
static void make_log(int with_bad_event)
{
    strcpy(log_path, "/tmp/hc_lcm_csv_XXXXXX");
    int fd = mkstemp(log_path);
    assert_true(fd >= 0);
    close(fd);
    lcm_eventlog_t *log = lcm_eventlog_create(log_path, "w");
    assert_non_null(log);
    uint8_t buf[1024];
    for (int k = 0; k < 3; k++) {
        hinfcontact_truth_t m;
        memset(&m, 0, sizeof m);
        m.utime = 1700000000000000LL + 1000 * k;
        m.seq = k;
        m.step = k;
        m.t_s = 0.001 * k;
        m.q_rad[0] = 1.0471975511965976; /* 60 deg */
        m.q_rad[1] = -2.0943951023931953;
        m.f_contact_n[1] = -10.0 / 3.0 * k; /* not exactly representable in decimal */
        m.in_contact = (int8_t)(k == 2);
        m.f_d_n[1] = -10.0;
        m.fz_peak_n = 10.0 / 7.0 * k;
        int n = hinfcontact_truth_t_encode(buf, 0, sizeof buf, &m);
        assert_true(n > 0);
        write_event(log, m.utime + 7, HC_TELEM_CHANNEL_TRUTH, buf, n);
    }
    hinfcontact_controller_t c;
    memset(&c, 0, sizeof c);
    c.utime = 1700000000000500LL;
    c.echo_seq = 15;
    c.mode = 3;
    c.fault_code = 42;
    c.x_e_m[1] = 1e-300;
    c.comp_y_m_s2[0] = -0.1;
    int n = hinfcontact_controller_t_encode(buf, 0, sizeof buf, &c);
    write_event(log, c.utime, HC_TELEM_CHANNEL_CONTROLLER, buf, n);
    for (int k = 0; k < 2; k++) {
        hinfcontact_bus_t b;
        memset(&b, 0, sizeof b);
        b.seq = k;
        b.n_ids = 2;
        b.id[0] = 0x010; b.id[1] = 0x012;
        b.frames[15] = 123456789012LL;
        b.bus_load = 0.2964;
        b.bitrate_bps = 1000000;
        n = hinfcontact_bus_t_encode(buf, 0, sizeof buf, &b);
        write_event(log, 1700000000002000LL + k, HC_TELEM_CHANNEL_BUS, buf, n);
    }
    char junk[] = "not an lcm type";
    write_event(log, 1, "OTHER", junk, (int)sizeof junk);
    write_event(log, 2, "OTHER", junk, (int)sizeof junk);
    if (with_bad_event) { /* a bus message on the truth channel */
        hinfcontact_bus_t b;
        memset(&b, 0, sizeof b);
        n = hinfcontact_bus_t_encode(buf, 0, sizeof buf, &b);
        write_event(log, 3, HC_TELEM_CHANNEL_TRUTH, buf, n);
    }
    lcm_eventlog_destroy(log);
}

/* Splits a CSV text into lines and fields (modifies text). */
typedef struct table {
    int nrows, ncols;
    char *cell[8][512];
} table;

static void parse(char *text, table *t)
{
    memset(t, 0, sizeof *t);
    char *save = NULL;
    for (char *line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        assert_true(t->nrows < 8);
        int c = 0;
        char *s2 = NULL;
        for (char *f = strtok_r(line, ",", &s2); f; f = strtok_r(NULL, ",", &s2)) {
            assert_true(c < 512);
            t->cell[t->nrows][c++] = f;
        }
        if (t->nrows == 0) t->ncols = c;
        assert_int_equal(c, t->ncols); /* every row as wide as the header */
        t->nrows++;
    }
}

static const char *get(const table *t, int row, const char *col)
{
    for (int c = 0; c < t->ncols; c++)
        if (strcmp(t->cell[0][c], col) == 0) return t->cell[row][c];
    fail_msg("no column %s", col);
    return NULL;
}

static double getd(const table *t, int row, const char *col) { return strtod(get(t, row, col), NULL); }

static char *convert(const char *channel, int want_rc, char **err_text)
{
    char *text = NULL, *etext = NULL;
    size_t len = 0, elen = 0;
    FILE *out = open_memstream(&text, &len);
    FILE *err = open_memstream(&etext, &elen);
    assert_int_equal(hc_lcm_csv_convert(log_path, channel, out, NULL, err), want_rc);
    fclose(out);
    fclose(err);
    *err_text = etext;
    return text;
}

static void truth_values_come_back_exactly(void **state)
{
    (void)state;
    make_log(0);
    char *err;
    char *text = convert(HC_TELEM_CHANNEL_TRUTH, 0, &err);
    table t;
    parse(text, &t);
    /* log_utime + the 24 columns of truth_t.lcm (3 int64, t_s, q qd tau x2, x z, f_c f_s x2,
     * penetration, in_contact, z_surface, x_d z_d, f_d x2, fz_peak). */
    assert_int_equal(t.ncols, 25);
    assert_int_equal(t.nrows, 4);
    assert_string_equal(t.cell[0][0], "log_utime");
    assert_string_equal(t.cell[0][5], "q_rad_0");
    for (int k = 0; k < 3; k++) {
        int r = k + 1;
        assert_int_equal(strtoll(get(&t, r, "log_utime"), NULL, 10), 1700000000000007LL + 1000 * k);
        assert_int_equal(strtoll(get(&t, r, "utime"), NULL, 10), 1700000000000000LL + 1000 * k);
        assert_int_equal(strtoll(get(&t, r, "seq"), NULL, 10), k);
        assert_true(getd(&t, r, "t_s") == 0.001 * k);
        assert_true(getd(&t, r, "q_rad_0") == 1.0471975511965976);
        assert_true(getd(&t, r, "q_rad_1") == -2.0943951023931953);
        assert_true(getd(&t, r, "f_contact_n_1") == -10.0 / 3.0 * k);
        assert_string_equal(get(&t, r, "in_contact"), k == 2 ? "1" : "0");
        assert_true(getd(&t, r, "f_d_n_1") == -10.0);
        assert_true(getd(&t, r, "fz_peak_n") == 10.0 / 7.0 * k);
    }
    assert_non_null(strstr(err, "lcm2csv: HC_TRUTH: 3 rows"));
    assert_non_null(strstr(err, "skipped 2 events on OTHER (no known type)"));
    free(text);
    free(err);
    unlink(log_path);
}

static void controller_and_bus_columns(void **state)
{
    (void)state;
    make_log(0);
    char *err;
    char *text = convert(HC_TELEM_CHANNEL_CONTROLLER, 0, &err);
    table t;
    parse(text, &t);
    /* log_utime + 27: utime seq torque_frames torque_seq echo_seq tau x2 mode saturated fault
     * telemetry_frames x_e f_e comp_y x2 loop_time rx_errors overruns heartbeat_frames
     * fault_code protocol_version uptime cmd_fv_frames cmds_forged cmds_stale */
    assert_int_equal(t.ncols, 28);
    assert_int_equal(t.nrows, 2);
    assert_string_equal(get(&t, 1, "echo_seq"), "15");
    assert_string_equal(get(&t, 1, "mode"), "3");
    assert_string_equal(get(&t, 1, "fault_code"), "42");
    assert_true(getd(&t, 1, "x_e_m_1") == 1e-300);
    assert_true(getd(&t, 1, "comp_y_m_s2_0") == -0.1);
    free(text);
    free(err);

    text = convert(HC_TELEM_CHANNEL_BUS, 0, &err);
    parse(text, &t);
    /* log_utime + utime seq window n_ids + 5 x 16 + bad late ovfl load bitrate */
    assert_int_equal(t.ncols, 1 + 4 + 5 * 16 + 5);
    assert_int_equal(t.nrows, 3);
    assert_string_equal(get(&t, 2, "seq"), "1");
    assert_string_equal(get(&t, 2, "id_1"), "18");
    assert_string_equal(get(&t, 2, "frames_15"), "123456789012");
    assert_true(getd(&t, 2, "bus_load") == 0.2964);
    assert_string_equal(get(&t, 2, "bitrate_bps"), "1000000");
    free(text);
    free(err);
    unlink(log_path);
}

static void wrong_type_is_an_error(void **state)
{
    (void)state;
    make_log(1);
    char *err;
    char *text = convert(HC_TELEM_CHANNEL_TRUTH, 1, &err);
    table t;
    parse(text, &t);
    assert_int_equal(t.nrows, 4); /* the good rows are kept */
    char want[160];
    snprintf(want, sizeof want, "lcm2csv: %s: event 8 on HC_TRUTH:", log_path);
    if (strstr(err, want) == NULL) fail_msg("expected '%s' in:\n%s", want, err);
    assert_non_null(strstr(err, "do not decode as hinfcontact_truth_t"));
    free(text);
    free(err);
    unlink(log_path);
}

static void bad_arguments(void **state)
{
    (void)state;
    char *text = NULL, *etext = NULL;
    size_t len = 0, elen = 0;
    FILE *out = open_memstream(&text, &len);
    FILE *err = open_memstream(&etext, &elen);
    assert_int_equal(hc_lcm_csv_convert("/nonexistent.lcm", "HC_TRUTH", out, NULL, err), -ENOENT);
    assert_int_equal(hc_lcm_csv_convert("/nonexistent.lcm", "NOPE", out, NULL, err), -EINVAL);
    assert_int_equal(hc_lcm_csv_convert("/x", NULL, NULL, NULL, err), -EINVAL);
    assert_int_equal(hc_lcm_csv_header("NOPE", out), -EINVAL);
    fclose(out);
    fclose(err);
    assert_non_null(strstr(etext, "/nonexistent.lcm: cannot open as an LCM log"));
    assert_non_null(strstr(etext, "unknown channel 'NOPE'"));
    free(text);
    free(etext);
}

/* The tool through can/linux's hc_spawn (argv, no shell), output discarded: its exit status. */
static int run(const char *const argv[])
{
    return hc_spawn_wait(argv, "/dev/null", "/dev/null");
}

static long lines_of(const char *path)
{
    FILE *f = fopen(path, "r");
    long n = 0;
    int c;
    if (f == NULL) return -1;
    while ((c = fgetc(f)) != EOF) n += c == '\n';
    fclose(f);
    return n;
}

/* The tool: a directory of one CSV per channel, exit 0; exit 1 on a bad event; 2 on usage. */
static void tool_exit_codes(void **state)
{
    (void)state;
    make_log(0);
    char dir[] = "/tmp/hc_lcm_csv_dir_XXXXXX";
    assert_non_null(mkdtemp(dir));
    const char *convert[] = {LCM2CSV, log_path, dir, NULL};
    assert_int_equal(run(convert), 0);
    char p[600];
    const char *const chans[] = {"HC_TRUTH", "HC_BUS", "HC_CONTROLLER"};
    const long want[] = {4, 3, 2};
    for (int i = 0; i < 3; i++) {
        snprintf(p, sizeof p, "%s/%s.csv", dir, chans[i]);
        assert_int_equal(lines_of(p), want[i]);
        assert_int_equal(unlink(p), 0);
    }
    assert_int_equal(rmdir(dir), 0);
    unlink(log_path);
    make_log(1);
    const char *one[] = {LCM2CSV, "-c", "HC_TRUTH", log_path, NULL};
    assert_int_equal(run(one), 1);
    const char *usage[] = {LCM2CSV, NULL};
    assert_int_equal(run(usage), 2);
    unlink(log_path);
}

/* --stats: seq numbers absent before the first event (seq starts at 0) and between events are
 * counted as missing; seq going backwards is a restart; unknown channels have no seq. */
static void stats_count_missing_messages(void **state)
{
    (void)state;
    strcpy(log_path, "/tmp/hc_lcm_csv_XXXXXX");
    int fd = mkstemp(log_path);
    assert_true(fd >= 0);
    close(fd);
    lcm_eventlog_t *log = lcm_eventlog_create(log_path, "w");
    assert_non_null(log);
    uint8_t buf[1024];
    /* HC_TRUTH seq 2, 3, 7, 8, then 0, 1 (a restart): missing 2 (0, 1) + 3 (4, 5, 6) = 5 */
    const int64_t seqs[] = {2, 3, 7, 8, 0, 1};
    for (int i = 0; i < 6; i++) {
        hinfcontact_truth_t m;
        memset(&m, 0, sizeof m);
        m.seq = seqs[i];
        int n = hinfcontact_truth_t_encode(buf, 0, sizeof buf, &m);
        write_event(log, 1000000 + 1000 * i, HC_TELEM_CHANNEL_TRUTH, buf, n);
    }
    hinfcontact_bus_t b;
    memset(&b, 0, sizeof b);
    int n = hinfcontact_bus_t_encode(buf, 0, sizeof buf, &b);
    write_event(log, 1000000, HC_TELEM_CHANNEL_BUS, buf, n);
    char junk[] = "x";
    write_event(log, 1000000, "OTHER", junk, 1);
    write_event(log, 1500000, "OTHER", junk, 1);
    lcm_eventlog_destroy(log);

    char *text = NULL, *etext = NULL;
    size_t len = 0, elen = 0;
    FILE *out = open_memstream(&text, &len);
    FILE *err = open_memstream(&etext, &elen);
    assert_int_equal(hc_lcm_csv_stats(log_path, out, err), 5);
    fclose(out);
    fclose(err);
    /* 6 events over 5 ms: (6 - 1) / 0.005 s = 1000 Hz; OTHER: 1 / 0.5 s = 2 Hz */
    const char *want[] = {
        "channel            events  missing  restarts  rate_hz\n",
        "HC_TRUTH                6        5         1   1000.0\n",
        "HC_BUS                  1        0         0      0.0\n",
        "OTHER                   2        -         -      2.0\n",
    };
    for (int i = 0; i < 4; i++)
        if (strstr(text, want[i]) == NULL) fail_msg("expected line\n%sin\n%s", want[i], text);
    free(text);
    free(etext);
    unlink(log_path);
}

/* A corrupt header claiming a 2 GB event (found by tests/telemetry/fuzz_lcm_log.c: LCM's own
 * reader callocs it) is an error naming its byte offset; the events before it convert, nothing
 * of that size is allocated; a truncated last event (a killed run) is an error too, after the
 * events before it; so are bytes that are not events (not an LCM log, a corrupted sync word). */
static void corrupt_and_truncated_logs(void **state)
{
    (void)state;
    char p[] = "/tmp/hc_lcm_csv_bad_XXXXXX";
    int fd = mkstemp(p);
    assert_true(fd >= 0);
    close(fd);
    lcm_eventlog_t *log = lcm_eventlog_create(p, "w");
    assert_non_null(log);
    hinfcontact_truth_t t;
    memset(&t, 0, sizeof t);
    unsigned char buf[2048];
    int n = hinfcontact_truth_t_encode(buf, 0, sizeof buf, &t);
    assert_true(n > 0);
    write_event(log, 1700000000000000LL, HC_TELEM_CHANNEL_TRUTH, buf, n);
    lcm_eventlog_destroy(log);
    long good = 0;
    FILE *f = fopen(p, "ab");
    assert_non_null(f);
    good = ftell(f);
    /* sync, event number, timestamp, channel length 8, data length 0x7F000000 */
    static const unsigned char hdr[] = { 0xED, 0xA1, 0xDA, 0x01, 0, 0, 0, 0, 0, 0, 0, 9, 0, 0, 0, 0, 0, 0, 0, 0,
                                         0, 0, 0, 8, 0x7F, 0, 0, 0 };
    assert_int_equal(fwrite(hdr, 1, sizeof hdr, f), sizeof hdr);
    fputs("HC_TRUTH", f);
    fclose(f);
    char *out = NULL, *msg = NULL;
    size_t on = 0, mn = 0;
    FILE *o = open_memstream(&out, &on), *e = open_memstream(&msg, &mn);
    assert_int_equal(hc_lcm_csv_convert(p, HC_TELEM_CHANNEL_TRUTH, o, NULL, e), 1);
    fclose(o);
    fclose(e);
    char want[64];
    snprintf(want, sizeof want, "byte %ld: event header", good);
    assert_non_null(strstr(msg, want));
    assert_non_null(strstr(msg, "data length 2130706432"));
    assert_non_null(strstr(msg, "HC_TRUTH: 1 rows"));
    free(out);
    free(msg);
    /* the same log cut inside its only event: no row, one error naming the cut */
    assert_int_equal(truncate(p, good - 3), 0);
    o = open_memstream(&out, &on);
    e = open_memstream(&msg, &mn);
    assert_int_equal(hc_lcm_csv_convert(p, HC_TELEM_CHANNEL_TRUTH, o, NULL, e), 1);
    fclose(o);
    fclose(e);
    assert_null(strstr(msg, "rows"));
    assert_non_null(strstr(msg, "byte 0: the last event is cut short (truncated log)"));
    free(out);
    free(msg);
    /* text that is not an LCM log: one error, no row; --stats refuses it too */
    f = fopen(p, "wb");
    assert_non_null(f);
    fputs("this is not an LCM log\n", f);
    fclose(f);
    o = open_memstream(&out, &on);
    e = open_memstream(&msg, &mn);
    assert_int_equal(hc_lcm_csv_convert(p, HC_TELEM_CHANNEL_TRUTH, o, NULL, e), 1);
    assert_int_equal(hc_lcm_csv_stats(p, o, e), -EBADMSG);
    fclose(o);
    fclose(e);
    assert_non_null(strstr(msg, "23 bytes that are not an LCM event"));
    free(out);
    free(msg);
    unlink(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(truth_values_come_back_exactly),
        cmocka_unit_test(controller_and_bus_columns),
        cmocka_unit_test(wrong_type_is_an_error),
        cmocka_unit_test(bad_arguments),
        cmocka_unit_test(tool_exit_codes),
        cmocka_unit_test(stats_count_missing_messages),
        cmocka_unit_test(corrupt_and_truncated_logs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
