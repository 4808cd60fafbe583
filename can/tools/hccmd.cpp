// hccmd: the operator's command tool. Sends one authenticated command (can/proto/hc_can_secoc.h:
// AES-128-CMAC truncated to 24 bits over ID, payload and the per-ID freshness value) on a CAN
// interface, signed with the key file the firmware was built with (HC_KEY_FILE, default
// build/keys/hc_cmac.key, make's link to ~/.config/hinfcontact/hc_cmac.key); or re-sends
// captured frames, for testing the firmware's rejection.
//
//   hccmd --if vcan0 --key-file K arm | disarm | run | clear
//   hccmd --if vcan0 --key-file K setpoint x|z|fx|fz VALUE [--ramp-s S]    (m or N, ramp 0.1 s steps)
//   hccmd --if vcan0 status                       the controller's heartbeat, CMD_FV and SECURITY reports
//   hccmd --if vcan0 --replay FILE                re-send the command frames of a candump log as is
// Freshness: the MAC covers the controller's boot epoch and the FV. By default both come from its
// CMD_FV reports (one per heartbeat, the epoch and each ID every 6 heartbeats: up to 0.6 s at
// 10 Hz; --wait-s): the epoch, and the ID's last accepted FV + 1. --fv N uses N and --epoch E
// uses E instead (an N not above the last accepted one is refused as stale, a wrong E as
// forged: tests). With --key-file (also for status) only CMD_FV reports whose MAC verifies are
// used (hc_can_secoc_verify_report); status says how many were ignored, or that it could not
// verify without a key.
// --forge signs with a wrong key (the key with every byte inverted): refused as forged.
// --bus-log FILE writes every sent frame in candump format (a capture for --replay; the same
// option as hostsim's). --replay reads a regular file or stdin ("-").
// Prints what it sent, never the key. Exit 0 when sent, 1 on an error (message on stderr), 2 on
// a usage error; --help, --version (can/tools/hc_cli11.hpp).
#include "hc_cli11.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hc_key_file.hpp"

extern "C" {
#include "hc_can_e2e.h"
#include "hc_can_link.h"
#include "hc_can_msgs.h"
#include "hc_can_secoc.h"
#include "hc_candump.h"
}

namespace {

// --replay re-sends at most this many command frames (a minute of the 4 command IDs at 1 kHz)
constexpr size_t kMaxReplayFrames = 240000;

int64_t mono_ns() {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

int64_t real_ns() {
    timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

const char *cmd_name(uint32_t id) {
    switch (id) {
    case HC_CAN_ID_CMD_MODE: return "CMD_MODE";
    case HC_CAN_ID_CMD_X_D: return "CMD_X_D";
    case HC_CAN_ID_CMD_Z_D: return "CMD_Z_D";
    case HC_CAN_ID_CMD_FX_D: return "CMD_FX_D";
    case HC_CAN_ID_CMD_FZ_D: return "CMD_FZ_D";
    default: return "?";
    }
}

class Bus {
  public:
    explicit Bus(const std::string &ifname) : ifname_(ifname) {
        const uint32_t ids[] = {HC_CAN_ID_HEARTBEAT, HC_CAN_ID_CMD_FV, HC_CAN_ID_SECURITY};
        const int rc = hc_can_link_open(&link_, ifname.c_str(), ids, 3);
        if (rc == -ENODEV) throw std::runtime_error("no CAN interface " + ifname);
        if (rc == -EAFNOSUPPORT)
            throw std::runtime_error("this kernel has no CAN support (run inside tests/vm/with-vcan)");
        if (rc < 0) throw std::runtime_error("opening CAN interface " + ifname + ": " + std::strerror(-rc));
    }
    ~Bus() {
        hc_can_link_close(&link_);
        hc_cmac_wipe(&report_key_);
    }
    // From now on only CMD_FV reports whose MAC verifies with key are used; the others are
    // counted in forged_reports.
    void verify_reports(const std::array<uint8_t, 16> &key) {
        hc_cmac_init(&report_key_, key.data());
        verify_ = true;
    }
    bool verifying() const { return verify_; }
    unsigned forged_reports = 0;
    Bus(const Bus &) = delete;
    Bus &operator=(const Bus &) = delete;

    void send(const hc_can_frame &f, hc_candump_log *log) {
        const int rc = hc_can_link_send(&link_, &f);
        if (rc < 0) throw std::runtime_error("sending on " + ifname_ + ": " + std::strerror(-rc));
        if (log && hc_candump_write(log, real_ns(), &f) < 0)
            throw std::runtime_error("writing the --bus-log file failed");
    }

    // Next valid CMD_FV (and the heartbeats seen meanwhile) within timeout_s; false on timeout.
    bool next_report(double timeout_s, hc_msg_cmd_fv *fv, hc_msg_heartbeat *hb, bool *have_hb) {
        const int64_t end = mono_ns() + static_cast<int64_t>(timeout_s * 1e9);
        for (;;) {
            const int64_t left = end - mono_ns();
            if (left <= 0) return false;
            hc_can_frame f;
            int64_t t_ns;
            const int rc = hc_can_link_recv(&link_, &f, &t_ns, static_cast<int>((left + 999999) / 1000000));
            if (rc == 0 || rc == -EINTR) continue;
            if (rc < 0) throw std::runtime_error("receiving on " + ifname_ + ": " + std::strerror(-rc));
            if (f.id == HC_CAN_ID_HEARTBEAT && hc_can_unpack_heartbeat(&f, hb) == 0) *have_hb = true;
            if (f.id == HC_CAN_ID_SECURITY && hc_can_unpack_security(&f, &security) == 0) have_security = true;
            if (f.id != HC_CAN_ID_CMD_FV) continue;
            if (verify_ && hc_can_secoc_verify_report(&report_key_, &f) != 0) {
                ++forged_reports;
                continue;
            }
            if (hc_can_unpack_cmd_fv(&f, fv) == 0) return true;
        }
    }

    hc_msg_security security{};   // the last SECURITY report seen by next_report
    bool have_security = false;

  private:
    std::string ifname_;
    hc_can_link link_;
    hc_cmac_key report_key_{};
    bool verify_ = false;
};

// From the controller's CMD_FV reports: its boot epoch (when *epoch < 0) and the last accepted
// FV of a command ID (when *last < 0), whichever are wanted.
void freshness_of(Bus &bus, uint32_t id, double wait_s, long long *epoch, long long *last) {
    const int64_t end = mono_ns() + static_cast<int64_t>(wait_s * 1e9);
    hc_msg_cmd_fv v;
    hc_msg_heartbeat hb;
    bool have_hb = false;
    while ((*epoch < 0 || *last < 0) && mono_ns() < end) {
        if (!bus.next_report(static_cast<double>(end - mono_ns()) * 1e-9, &v, &hb, &have_hb)) break;
        if (v.cmd_index == HC_CMD_FV_EPOCH && *epoch < 0) *epoch = v.last_fv;
        if (v.cmd_index < HC_SECOC_N_IDS && HC_CAN_ID_CMD_MODE + v.cmd_index == id && *last < 0)
            *last = v.last_fv;
    }
    if (*epoch >= 0 && *last >= 0) return;
    std::ostringstream os;
    os << "no CMD_FV report of " << (*epoch < 0 ? std::string("the boot epoch") : cmd_name(id))
       << " within " << wait_s << " s ("
       << (have_hb ? "heartbeats seen: the controller speaks protocol " + std::to_string(hb.protocol_version)
                   : std::string("no heartbeat either: is the controller running?"))
       << "); pass " << (*epoch < 0 ? "--epoch E" : "--fv N");
    throw std::runtime_error(os.str());
}

struct Opts {
    std::string ifname = "vcan0", key_file, log, replay;
    long long fv = 0, epoch = -1;
    double wait_s = 1.5, ramp_s = 0.0, value = 0.0;
    bool forge = false;
    std::string axis;
};

int do_status(Bus &bus, double wait_s) {
    // Every ID's report, the epoch's and the rejections', comes once per 7 heartbeats.
    uint32_t last[HC_CMD_FV_N_REPORTS] = {0};
    bool seen[HC_CMD_FV_N_REPORTS] = {false};
    unsigned n_seen = 0;
    hc_msg_cmd_fv v{};
    hc_msg_heartbeat hb{};
    bool have_hb = false;
    const int64_t end = mono_ns() + static_cast<int64_t>(wait_s * 1e9);
    while (n_seen < HC_CMD_FV_N_REPORTS && mono_ns() < end) {
        if (!bus.next_report(static_cast<double>(end - mono_ns()) * 1e-9, &v, &hb, &have_hb)) break;
        if (!seen[v.cmd_index]) ++n_seen;
        seen[v.cmd_index] = true;
        last[v.cmd_index] = v.cmd_index == HC_CMD_FV_REJECTIONS
                                ? static_cast<uint32_t>(v.forged) | static_cast<uint32_t>(v.stale) << 16
                                : v.last_fv;
    }
    if (!have_hb && n_seen == 0) throw std::runtime_error("no heartbeat or CMD_FV report within " + std::to_string(wait_s) + " s");
    if (have_hb)
        std::printf("heartbeat: mode %u fault %u protocol %u uptime %.1f s\n", hb.mode, hb.fault_code,
                    hb.protocol_version, hb.uptime_ms * 1e-3);
    for (unsigned i = 0; i < HC_SECOC_N_IDS; ++i) {
        if (seen[i])
            std::printf("%s last_fv %u\n", cmd_name(HC_CAN_ID_CMD_MODE + i), last[i]);
        else
            std::printf("%s last_fv ? (no report)\n", cmd_name(HC_CAN_ID_CMD_MODE + i));
    }
    if (seen[HC_CMD_FV_EPOCH])
        std::printf("boot epoch %u\n", last[HC_CMD_FV_EPOCH]);
    else
        std::printf("boot epoch ? (no report)\n");
    if (seen[HC_CMD_FV_REJECTIONS])
        std::printf("rejected: forged %u stale %u\n", last[HC_CMD_FV_REJECTIONS] & 0xFFFFu,
                    last[HC_CMD_FV_REJECTIONS] >> 16);
    if (bus.verifying())
        std::printf("reports: %u with a wrong MAC ignored\n", bus.forged_reports);
    else
        std::printf("reports: not verified (no --key-file)\n");
    if (bus.have_security)
        std::printf("security: event %u locked 0x%02x lockouts %u locked_out %u\n", bus.security.event,
                    bus.security.locked, bus.security.lockouts, bus.security.locked_out);
    return 0;
}

// The command frames of a candump log (a regular file or "-"), read whole before the bus is
// opened: a bad file is refused without a frame on the bus.
std::vector<hc_can_frame> read_replay(const std::string &path) {
    std::FILE *fp = stdin;
    if (path != "-") {
        const int orc = hc_input_fopen(path.c_str(), &fp);
        if (orc < 0) throw std::runtime_error(path + ": cannot open: " + hc_input_strerror(orc));
    }
    hc_candump_reader r;
    hc_candump_reader_init(&r, fp);
    hc_candump_rec rec;
    std::vector<hc_can_frame> frames;
    int rc;
    while ((rc = hc_candump_next(&r, &rec)) != 0) {
        if (rc < 0 || frames.size() >= kMaxReplayFrames) {
            if (fp != stdin) std::fclose(fp);
            throw std::runtime_error(path + ":" + std::to_string(r.line_no) + ": " +
                                     (rc < 0 ? hc_candump_strerror(rc) : "more than the replay bound of frames"));
        }
        if (rec.frame.id >= HC_CAN_ID_CMD_MODE && rec.frame.id <= HC_CAN_ID_CMD_FZ_D) frames.push_back(rec.frame);
    }
    if (fp != stdin) std::fclose(fp);
    if (frames.empty()) throw std::runtime_error(path + ": no command frames to replay");
    return frames;
}

int do_replay(Bus &bus, const std::vector<hc_can_frame> &frames, hc_candump_log *log) {
    for (const hc_can_frame &f : frames) {
        bus.send(f, log);
        std::printf("replayed %s counter %u\n", cmd_name(f.id), f.data[1] & 15u);
    }
    return 0;
}

// Signs f (counter = fv's low bits) with the key, or with the inverted key for --forge.
void sign(const Opts &o, std::array<uint8_t, 16> key, uint32_t epoch, uint32_t fv, hc_can_frame *f) {
    if (o.forge)
        for (auto &b : key) b = static_cast<uint8_t>(~b);
    hc_cmac_key k;
    hc_cmac_init(&k, key.data());
    key.fill(0);
    f->data[1] = static_cast<uint8_t>((f->data[1] & 0xF0u) | (fv & 15u));
    const int rc = hc_can_secoc_sign(&k, epoch, fv, f);
    hc_cmac_wipe(&k);
    if (rc < 0) throw std::runtime_error("signing the command failed");
}

int do_command(Bus &bus, const Opts &o, std::array<uint8_t, 16> key, const std::string &what,
               hc_candump_log *log) {
    hc_can_frame f;
    uint32_t id;
    std::ostringstream desc;
    if (what == "setpoint") {
        static const struct { const char *name; uint32_t id; bool pos; } axes[] = {
            {"x", HC_CAN_ID_CMD_X_D, true}, {"z", HC_CAN_ID_CMD_Z_D, true},
            {"fx", HC_CAN_ID_CMD_FX_D, false}, {"fz", HC_CAN_ID_CMD_FZ_D, false}};
        const auto *ax = std::find_if(std::begin(axes), std::end(axes),
                                      [&](const auto &a) { return o.axis == a.name; });
        if (ax == std::end(axes)) throw std::runtime_error("setpoint axis '" + o.axis + "': x, z, fx or fz");
        const double tenths = o.ramp_s * 10.0;
        if (!(o.ramp_s >= 0.0 && o.ramp_s <= 25.5) || std::fabs(tenths - std::round(tenths)) > 1e-6)
            throw std::runtime_error("--ramp-s must be a multiple of 0.1 s in [0, 25.5]");
        if (!std::isfinite(o.value)) throw std::runtime_error("setpoint value must be finite");
        id = ax->id;
        const float ramp = static_cast<float>(std::round(tenths) / 10.0);
        int rc;
        if (ax->pos) {
            hc_msg_cmd_pos m{0, static_cast<float>(o.value), ramp};
            rc = hc_can_pack_cmd_pos(id, &m, &f);
        } else {
            hc_msg_cmd_force m{0, static_cast<float>(o.value), ramp};
            rc = hc_can_pack_cmd_force(id, &m, &f);
        }
        if (rc < 0) throw std::runtime_error("setpoint " + o.axis + " " + std::to_string(o.value) + ": cannot be packed");
        desc << cmd_name(id) << " " << o.value << (ax->pos ? " m" : " N") << " ramp " << ramp << " s";
    } else {
        static const struct { const char *name; uint8_t cmd; } modes[] = {
            {"disarm", HC_CMD_DISARM}, {"arm", HC_CMD_ARM}, {"run", HC_CMD_RUN}, {"clear", HC_CMD_CLEAR_FAULT}};
        const auto *md = std::find_if(std::begin(modes), std::end(modes),
                                      [&](const auto &m) { return what == m.name; });
        id = HC_CAN_ID_CMD_MODE;
        hc_msg_cmd_mode m{0, md->cmd};
        if (hc_can_pack_cmd_mode(&m, &f) < 0) throw std::runtime_error("cannot pack the mode command");
        desc << "CMD_MODE " << what;
    }
    long long epoch = o.epoch, last = o.fv > 0 ? o.fv - 1 : -1;
    freshness_of(bus, id, o.wait_s, &epoch, &last);
    if (epoch == HC_CMD_FV_NO_EPOCH)
        throw std::runtime_error("the controller has no trusted boot epoch (its epoch store is corrupt "
                                 "or used up): it refuses every command");
    if (last >= UINT32_MAX) throw std::runtime_error("the controller's freshness counter is exhausted: rekey");
    const auto fv = static_cast<uint32_t>(last + 1);
    sign(o, key, static_cast<uint32_t>(epoch), fv, &f);
    key.fill(0);
    bus.send(f, log);
    std::printf("sent %s epoch %lld fv %u%s\n", desc.str().c_str(), epoch, fv,
                o.forge ? " (forged: wrong key)" : "");
    return 0;
}

}  // namespace

int main(int argc, char **argv) {
    CLI::App app{"hccmd: authenticated operator commands for the hinfcontact controller"};
    Opts o;
    app.add_option("--if", o.ifname, "CAN interface")->capture_default_str();
    app.add_option("--key-file", o.key_file, "the 16-byte command key (HC_KEY_FILE; make links build/keys/hc_cmac.key to it)");
    app.add_option("--epoch", o.epoch, "boot epoch to sign for (default: the controller's CMD_FV report)")
        ->check(CLI::Range(0LL, 0xFFFFFFFFLL));
    app.add_option("--fv", o.fv, "freshness value to use (default: the controller's CMD_FV report + 1)")
        ->check(CLI::Range(1LL, 4294967295LL));
    app.add_option("--wait-s", o.wait_s, "how long to wait for the controller's reports")->capture_default_str()
        ->check(CLI::Range(0.0, 60.0));
    app.add_flag("--forge", o.forge, "sign with a wrong key (testing: the firmware refuses it)");
    app.add_option("--bus-log", o.log, "write every sent frame to this candump log");
    app.add_option("--replay", o.replay, "re-send the command frames of this candump log unchanged (testing)");
    std::string what;
    app.fallthrough();   // the tool's options may also follow the subcommand (inherited)
    for (const char *m : {"arm", "disarm", "run", "clear"})
        app.add_subcommand(m, std::string("mode command ") + m)->callback([&what, m] { what = m; });
    auto *sp = app.add_subcommand("setpoint", "a position (m) or force (N) setpoint");
    sp->add_option("axis", o.axis, "x, z, fx or fz")->required();
    sp->add_option("value", o.value, "m for x, z; N for fx, fz (force applied to the environment)")->required();
    sp->add_option("--ramp-s", o.ramp_s, "ramp time, 0.1 s steps up to 25.5 s")->capture_default_str();
    sp->callback([&what] { what = "setpoint"; });
    app.add_subcommand("status", "print the controller's heartbeat and freshness reports")
        ->callback([&what] { what = "status"; });
    app.require_subcommand(0, 1);
    if (const int rc = hc::cli::parse(app, "hccmd", argc, argv); rc >= 0) return rc;
    if (what.empty() == o.replay.empty()) {
        std::fprintf(stderr, "hccmd: give one of arm, disarm, run, clear, setpoint, status, or --replay FILE\n");
        return 2;
    }
    if (what != "status" && o.replay.empty() && o.key_file.empty()) {
        std::fprintf(stderr, "hccmd: --key-file is required to sign a command\n");
        return 2;
    }
    try {
        std::array<uint8_t, 16> key{};
        if (o.replay.empty() && !o.key_file.empty()) key = hc::can::read_key_file(o.key_file);
        const std::vector<hc_can_frame> replay = o.replay.empty() ? std::vector<hc_can_frame>() : read_replay(o.replay);
        Bus bus(o.ifname);
        if (o.replay.empty() && !o.key_file.empty()) bus.verify_reports(key);   // the real key, also with --forge
        hc_candump_log log{};
        hc_candump_log *lg = nullptr;
        if (!o.log.empty()) {
            const int rc = hc_candump_open(&log, o.log.c_str(), o.ifname.c_str());
            if (rc < 0) throw std::runtime_error(o.log + ": cannot write: " + std::strerror(-rc));
            lg = &log;
        }
        int rc;
        if (what == "status")
            rc = do_status(bus, o.wait_s);
        else if (!o.replay.empty())
            rc = do_replay(bus, replay, lg);
        else
            rc = do_command(bus, o, key, what, lg);
        key.fill(0);
        if (lg && hc_candump_close(lg) < 0) throw std::runtime_error(o.log + ": write failed");
        return rc;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "hccmd: error: %s\n", e.what());
        return 1;
    }
}
