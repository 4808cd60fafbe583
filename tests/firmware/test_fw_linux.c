/* test_fw_linux.c: fw-linux end to end, without a CAN kernel: the real program (built over a
 * registry with one test design) is given one end of an AF_UNIX SOCK_SEQPACKET pair carrying
 * struct can_frame records (--fd, hc_can_link_adopt_fd); this test is the plant on the other
 * end (RK4 arm + 1e5 N/m wall, fw_test_plant.h) in lockstep: sensor frames of step k, wait for
 * the torque frame echoing k, apply it from step k + 1. Also: the CLI's errors (a missing
 * interface is a clear message and exit 1, not a crash), and SIGTERM printing counters. */
#define _GNU_SOURCE
#include "fw_test_util.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "fw_test_plant.h"
#include "hc_can_link.h"
#include "hc_can_msgs.h"

static char prog[4096];

/* Run fw-linux with args, stdout+stderr into *out; returns the exit status (or -1). */
static int run_capture(char *const argv[], int keep_fd, char *out, size_t n, pid_t *pid_out,
                       int *outfd_out)
{
    char path[] = "/tmp/fw_linux_test_XXXXXX";
    const int ofd = mkstemp(path);
    assert_true(ofd >= 0);
    unlink(path);
    const pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        dup2(ofd, 1);
        dup2(ofd, 2);
        (void)keep_fd;
        execv(prog, argv);
        _exit(127);
    }
    if (pid_out != NULL) {   /* caller waits */
        *pid_out = pid;
        *outfd_out = ofd;
        return 0;
    }
    int st;
    waitpid(pid, &st, 0);
    const ssize_t r = pread(ofd, out, n - 1, 0);
    out[r > 0 ? r : 0] = '\0';
    close(ofd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void test_missing_interface(void **state)
{
    (void)state;
    char out[4096];
    char *argv[] = {prog, "--if", "hcnosuch0", "--design", "test_gain", NULL};
    const int rc = run_capture(argv, -1, out, sizeof out, NULL, NULL);
    print_message("%s", out);
    EXPECT_EQ(1, rc);
    assert_non_null(strstr(out, "no CAN interface hcnosuch0"));
}

static void test_cli_errors(void **state)
{
    (void)state;
    char out[4096];
    char *a1[] = {prog, "--if", "vcan0", "--design", "nonesuch", NULL};
    EXPECT_EQ(2, run_capture(a1, -1, out, sizeof out, NULL, NULL));
    assert_non_null(strstr(out, "no design 'nonesuch'"));
    assert_non_null(strstr(out, "test_gain"));
    char *a2[] = {prog, "--if", "vcan0", "--design", "test_gain", "--period-us", "2000", NULL};
    EXPECT_EQ(2, run_capture(a2, -1, out, sizeof out, NULL, NULL));
    assert_non_null(strstr(out, "does not match"));
    char *a3[] = {prog, "--lockstep", NULL};
    EXPECT_EQ(2, run_capture(a3, -1, out, sizeof out, NULL, NULL));
    assert_non_null(strstr(out, "--if IFNAME is required"));
    char *a4[] = {prog, "--if", "x", "--period-us", "abc", NULL};
    EXPECT_EQ(2, run_capture(a4, -1, out, sizeof out, NULL, NULL));
    char *a5[] = {prog, "--if", "x", "--lockstep", "--realtime", NULL};
    EXPECT_EQ(2, run_capture(a5, -1, out, sizeof out, NULL, NULL));
}

/* Wait (2 s at most) for a frame with the given ID; 1 on success. */
static int recv_id(hc_can_link *l, uint32_t id, hc_can_frame *f)
{
    for (;;) {
        int64_t t_ns;
        const int rc = hc_can_link_recv(l, f, &t_ns, 2000);
        if (rc != 1)
            return 0;
        if (f->id == id)
            return 1;
    }
}

/* The plant against fw-linux over a fake socket pair (test_hil.sh runs fw-linux over a real
 * vcan0 against hostsim). */
static void closed_loop(void)
{
    int sv[2] = {-1, -1};
    hc_can_link plink;
    char fdarg[16];
    char *argv[16];
    int na = 0;
    argv[na++] = prog;
    assert_int_equal(0, socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv));
    snprintf(fdarg, sizeof fdarg, "%d", sv[1]);
    argv[na++] = "--fd";
    argv[na++] = fdarg;
    assert_int_equal(0, hc_can_link_adopt_fd(&plink, sv[0], "plant"));
    char *rest[] = {"--lockstep", "--auto-run", "--design", "test_gain",
                    "--target", "2.2,-0.101,0,-10", "--ramp-s", "1.0", NULL};
    for (int i = 0; rest[i] != NULL; ++i)
        argv[na++] = rest[i];
    argv[na] = NULL;
    pid_t pid;
    int ofd;
    run_capture(argv, sv[1], NULL, 0, &pid, &ofd);
    close(sv[1]);
    const double e_wall = 1e5, z_wall = -0.1, kp = 400, h = 0.01;
    fw_plant p = {{60 * 3.14159265358979 / 180, -120 * 3.14159265358979 / 180}, {0, 0},
                  e_wall, z_wall};
    double tau[2];
    fw_plant_gravity(p.q, tau);
    int lost_contact = 0, touched = 0, modes_running = 0;
    const int n = 3000;
    for (int k = 0; k < n; ++k) {
        double f[2];
        fw_plant_force(&p, f);
        hc_msg_sensor_a a = {(uint8_t)(k & 15), {(float)p.q[0], (float)p.q[1]},
                             {(float)f[0], (float)f[1]}};
        hc_msg_sensor_b b = {(uint8_t)(k & 15), {(float)p.qd[0], (float)p.qd[1]}};
        hc_can_frame fr[2];
        assert_int_equal(2, hc_can_pack_sensor(&a, &b, fr));
        assert_int_equal(0, hc_can_link_send(&plink, &fr[0]));
        assert_int_equal(0, hc_can_link_send(&plink, &fr[1]));
        hc_can_frame tf;
        if (!recv_id(&plink, HC_CAN_ID_TORQUE, &tf))
            fail_msg("no torque frame for step %d", k);
        hc_msg_torque t;
        assert_int_equal(0, hc_can_unpack_torque(&tf, &t));
        EXPECT_EQ(k & 15, t.echo_seq);
        assert_int_equal(0, t.fault);
        modes_running += t.mode == HC_MODE_RUNNING;
        fw_plant_advance(&p, tau, 0.001, 10);   /* this step runs on the previous command */
        tau[0] = t.tau_nm[0];
        tau[1] = t.tau_nm[1];
        if (f[1] < 0)
            touched = 1;
        else if (touched)
            lost_contact++;
    }
    double f[2], x[2];
    fw_plant_force(&p, f);
    fw_plant_fk(p.q, x);
    const double zd = -0.101, fd = -10;
    const double z_pred = (kp * zd + h * e_wall * z_wall + h * fd) / (kp + h * e_wall);
    const double f_pred = e_wall * (z_pred - z_wall);
    print_message("fw-linux over %s: force %.3f N (DC prediction %.3f N), x %.5f m, "
                  "running steps %d, out of contact after touching %d\n",
                  "a fake socket", f[1], f_pred, x[0], modes_running, lost_contact);
    /* torque frames carry 0.005 N m steps: allow 3 % */
    EXPECT_NEAR(f_pred, f[1], 0.03 * fabs(f_pred));
    EXPECT_NEAR(2.2, x[0], 1e-3);
    EXPECT_EQ(0, lost_contact);
    EXPECT_EQ(n - 2, modes_running);   /* ARM after step 0, RUN after step 1 */

    kill(pid, SIGTERM);
    int st;
    waitpid(pid, &st, 0);
    char out[8192];
    const ssize_t r = pread(ofd, out, sizeof out - 1, 0);
    out[r > 0 ? r : 0] = '\0';
    close(ofd);
    hc_can_link_close(&plink);
    print_message("%s", out);
    assert_true(WIFEXITED(st));
    EXPECT_EQ(0, WEXITSTATUS(st));
    assert_non_null(strstr(out, "fw-linux: steps 3000 samples 3000 missed 0"));
}

/* Realtime mode without a plant: 200 steps at 1 ms deadlines, each without data (DISABLED, so
 * nothing latches), the SCHED_FIFO/mlockall outcome stated, counters printed, exit 0. */
static void test_realtime_runs(void **state)
{
    (void)state;
    int sv[2];
    assert_int_equal(0, socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv));
    char fdarg[16];
    snprintf(fdarg, sizeof fdarg, "%d", sv[1]);
    char *argv[] = {prog, "--fd", fdarg, "--realtime", "--design", "test_gain", "--max-steps", "200",
                    NULL};
    pid_t pid;
    int ofd;
    run_capture(argv, sv[1], NULL, 0, &pid, &ofd);
    close(sv[1]);
    int st;
    waitpid(pid, &st, 0);
    char out[8192];
    const ssize_t r = pread(ofd, out, sizeof out - 1, 0);
    out[r > 0 ? r : 0] = '\0';
    close(ofd);
    close(sv[0]);
    print_message("%s", out);
    assert_true(WIFEXITED(st));
    EXPECT_EQ(0, WEXITSTATUS(st));
    assert_non_null(strstr(out, "SCHED_FIFO"));
    assert_non_null(strstr(out, "mlockall"));   /* "memory locked (mlockall)" or "not permitted" */
    assert_non_null(strstr(out, "fw-linux: steps 200 samples 0 missed 200"));
    assert_non_null(strstr(out, "fw-linux: mode 0 fault 0 (NONE)"));
    /* the timing line: 199 period samples (steps 1..199), p50 <= p99 <= max for each figure,
     * and 200 steps paced at 1 ms cannot have a median period error of a whole period */
    const char *t = strstr(out, "fw-linux: timing ");
    assert_non_null(t);
    double v[9];
    unsigned long n = 0;
    EXPECT_EQ(10, sscanf(t, "fw-linux: timing period_err_us p50 %lf p99 %lf max %lf wake_late_us "
                            "p50 %lf p99 %lf max %lf compute_us p50 %lf p99 %lf max %lf n %lu",
                         &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7], &v[8], &n));
    EXPECT_EQ(199, n);
    for (int i = 0; i < 9; i += 3) assert_true(v[i] <= v[i + 1] && v[i + 1] <= v[i + 2]);
    assert_true(v[0] < 1000.0);
}

/* One realtime run of 20 steps with --epoch-file path; its output in out. */
static int run_with_epoch_file(const char *path, char *out, size_t n)
{
    int sv[2];
    assert_int_equal(0, socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv));
    char fdarg[16], parg[256];
    snprintf(fdarg, sizeof fdarg, "%d", sv[1]);
    snprintf(parg, sizeof parg, "%s", path);
    char *argv[] = {prog, "--fd", fdarg, "--realtime", "--design", "test_gain", "--max-steps", "20",
                    "--epoch-file", parg, NULL};
    pid_t pid;
    int ofd;
    run_capture(argv, sv[1], NULL, 0, &pid, &ofd);
    close(sv[1]);
    int st;
    waitpid(pid, &st, 0);
    const ssize_t r = pread(ofd, out, n - 1, 0);
    out[r > 0 ? r : 0] = '\0';
    close(ofd);
    close(sv[0]);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* The boot epoch across starts (--epoch-file): 1, then 2; a corrupt file is reported by name,
 * the run goes on refusing every command (epoch 0xFFFFFFFF), and the file is left as it was. */
static void test_boot_epoch_across_starts(void **state)
{
    (void)state;
    char dir[] = "/tmp/fw_linux_epoch_XXXXXX", path[128], out[8192];
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/boot_epoch", dir);
    EXPECT_EQ(0, run_with_epoch_file(path, out, sizeof out));
    assert_non_null(strstr(out, "fw-linux: boot epoch 1 (first start)"));
    assert_non_null(strstr(out, "fw-linux: boot_epoch 1\n"));
    EXPECT_EQ(0, run_with_epoch_file(path, out, sizeof out));
    assert_non_null(strstr(out, "fw-linux: boot_epoch 2\n"));
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs("HCBE!", f);
    fclose(f);
    EXPECT_EQ(0, run_with_epoch_file(path, out, sizeof out));
    print_message("%s", out);
    assert_non_null(strstr(out, "is corrupt (no valid record): every command is refused"));
    assert_non_null(strstr(out, "fw-linux: boot_epoch 4294967295\n"));
    struct stat sb;
    assert_int_equal(0, stat(path, &sb));
    EXPECT_EQ(5, sb.st_size);
    unlink(path);
    rmdir(dir);
}

/* The lockstep plant watchdog (--lockstep-miss-ms): the plant sends 200 steps with the arm at
 * rest at q0, then goes silent. After 3 periods of 50 ms (max_missed_steps + 1) without a
 * sensor step, and not before, fw-linux latches SENSOR_TIMEOUT and sends one torque frame with
 * FAULT and the hold output, the gravity torque g(q0) (closed form in fw_test_plant.c), within
 * the frame's 0.005 N m resolution; then one such frame each further period. */
static void test_lockstep_plant_watchdog(void **state)
{
    (void)state;
    int sv[2];
    assert_int_equal(0, socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv));
    hc_can_link plink;
    assert_int_equal(0, hc_can_link_adopt_fd(&plink, sv[0], "plant"));
    char fdarg[16];
    snprintf(fdarg, sizeof fdarg, "%d", sv[1]);
    char *argv[] = {prog, "--fd", fdarg, "--lockstep", "--auto-run", "--design", "test_gain",
                    "--target", "2.0,0.0,0,0", "--lockstep-miss-ms", "50", NULL};
    pid_t pid;
    int ofd;
    run_capture(argv, sv[1], NULL, 0, &pid, &ofd);
    close(sv[1]);
    const double q0[2] = {60 * 3.14159265358979 / 180, -120 * 3.14159265358979 / 180};
    for (int k = 0; k < 200; ++k) {
        hc_msg_sensor_a a = {(uint8_t)(k & 15), {(float)q0[0], (float)q0[1]}, {0.0f, 0.0f}};
        hc_msg_sensor_b b = {(uint8_t)(k & 15), {0.0f, 0.0f}};
        hc_can_frame fr[2], tf;
        assert_int_equal(2, hc_can_pack_sensor(&a, &b, fr));
        assert_int_equal(0, hc_can_link_send(&plink, &fr[0]));
        assert_int_equal(0, hc_can_link_send(&plink, &fr[1]));
        if (!recv_id(&plink, HC_CAN_ID_TORQUE, &tf))
            fail_msg("no torque frame for step %d", k);
    }
    /* silent plant: nothing for 3 periods, then the FAULT frames */
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    hc_msg_torque t[2];
    for (int i = 0; i < 2; ++i) {
        hc_can_frame tf;
        if (!recv_id(&plink, HC_CAN_ID_TORQUE, &tf))
            fail_msg("no torque frame from the watchdog (%d)", i + 1);
        if (i == 0)
            clock_gettime(CLOCK_MONOTONIC, &t1);
        assert_int_equal(0, hc_can_unpack_torque(&tf, &t[i]));
        EXPECT_EQ(199 & 15, t[i].echo_seq);   /* it answers no new step */
        EXPECT_EQ(1, t[i].fault);
        EXPECT_EQ(HC_MODE_FAULT, t[i].mode);
    }
    const double waited_s = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    print_message("first FAULT frame %.3f s after the last step\n", waited_s);
    assert_true(waited_s >= 0.140 && waited_s < 2.0);   /* 3 x 50 ms, less the last step's time */
    double g[2];
    fw_plant_gravity(q0, g);
    print_message("hold torque %.4f %.4f N m, g(q0) %.4f %.4f N m\n", (double)t[0].tau_nm[0],
                  (double)t[0].tau_nm[1], g[0], g[1]);
    EXPECT_NEAR(g[0], t[0].tau_nm[0], 0.005);
    EXPECT_NEAR(g[1], t[0].tau_nm[1], 0.005);
    kill(pid, SIGTERM);
    int st;
    waitpid(pid, &st, 0);
    char out[8192];
    const ssize_t r = pread(ofd, out, sizeof out - 1, 0);
    out[r > 0 ? r : 0] = '\0';
    close(ofd);
    hc_can_link_close(&plink);
    print_message("%s", out);
    assert_true(WIFEXITED(st));
    EXPECT_EQ(0, WEXITSTATUS(st));
    assert_non_null(strstr(out, "fw-linux: FAULT SENSOR_TIMEOUT latched at step 201 after 3 missed step(s)"));
    assert_non_null(strstr(out, "fw-linux: mode 3 fault 5 (SENSOR_TIMEOUT)"));
}

static void test_lockstep_closed_loop(void **state)
{
    (void)state;
    closed_loop();
}

int main(int argc, char **argv)
{
    (void)argc;
    /* the program sits beside this test binary */
    snprintf(prog, sizeof prog, "%s", argv[0]);
    char *slash = strrchr(prog, '/');
    snprintf(slash ? slash + 1 : prog, sizeof prog - (size_t)(slash ? slash + 1 - prog : 0),
             "fw-linux-testdesign");
    signal(SIGPIPE, SIG_IGN);
    /* the programs' boot epoch file in a folder of this run, not the user's state */
    char state[] = "/tmp/test_fw_linux.XXXXXX";
    if (mkdtemp(state) == NULL || setenv("HC_STATE_DIR", state, 1) != 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_missing_interface),
        cmocka_unit_test(test_cli_errors),
        cmocka_unit_test(test_realtime_runs),
        cmocka_unit_test(test_boot_epoch_across_starts),
        cmocka_unit_test(test_lockstep_closed_loop),
        cmocka_unit_test(test_lockstep_plant_watchdog),
    };
    const int failed = cmocka_run_group_tests(tests, NULL, NULL);
    char f[64];
    snprintf(f, sizeof f, "%s/boot_epoch", state);
    unlink(f);
    rmdir(state);
    return failed;
}
