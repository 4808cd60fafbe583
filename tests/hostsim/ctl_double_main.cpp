// ctl_double: TEST DOUBLE controller on a real CAN interface (double_node.hpp), for testing the
// HIL scripts before/without the firmware. The real HIL runs build/bin/fw-linux.
//   ctl_double --if vcan0 [--steps N] [--key-file K]   (exits after N answered steps, or on
//   SIGTERM/SIGINT; K: the key its CMD_FV reports are signed with, the one hostsim is given)
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "double_node.hpp"
#include "hc_key_file.hpp"

namespace {
std::atomic<bool> *g_stop = nullptr;
void on_signal(int) {
    if (g_stop) *g_stop = true;
}
}  // namespace

int main(int argc, char **argv) {
    const char *ifname = "vcan0";
    long steps = -1;
    const char *key_file = nullptr;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--if") && i + 1 < argc) ifname = argv[++i];
        else if (!std::strcmp(argv[i], "--steps") && i + 1 < argc) steps = std::atol(argv[++i]);
        else if (!std::strcmp(argv[i], "--key-file") && i + 1 < argc) key_file = argv[++i];
        else {
            std::fprintf(stderr, "usage: ctl_double --if IFNAME [--steps N] [--key-file K]\n");
            return 2;
        }
    }
    hc::test::DoubleNode node;
    node.record = false;
    if (key_file) {
        try {
            node.key = hc::can::read_key_file(key_file);
        } catch (const std::exception &e) {
            std::fprintf(stderr, "ctl_double: %s\n", e.what());
            return 1;
        }
    }
    const uint32_t ids[] = {HC_CAN_ID_SENSOR_1, HC_CAN_ID_SENSOR_2, HC_CAN_ID_CMD_X_D,
                            HC_CAN_ID_CMD_Z_D, HC_CAN_ID_CMD_FX_D, HC_CAN_ID_CMD_FZ_D};
    const int rc = hc_can_link_open(&node.link, ifname, ids, sizeof ids / sizeof ids[0]);
    if (rc < 0) {
        std::fprintf(stderr, "ctl_double: cannot open %s: %s\n", ifname, std::strerror(-rc));
        return 1;
    }
    g_stop = &node.stop;
    std::signal(SIGTERM, on_signal);
    std::signal(SIGINT, on_signal);
    std::thread watch([&] {
        while (!node.stop) {
            if (steps >= 0 && node.steps >= steps) node.stop = true;
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
    });
    std::fprintf(stderr, "ctl_double: TEST DOUBLE controller listening on %s\n", ifname);
    node.run();
    watch.join();
    std::fprintf(stderr, "ctl_double: %ld steps answered, %ld bad frames\n", node.steps.load(), node.bad);
    hc_can_link_close(&node.link);
    return 0;
}
