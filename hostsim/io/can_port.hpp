// can_port.hpp: the plant loop's ControllerPort over CAN: packs sensors and operator commands
// with can/proto, sends and receives through can/linux's SocketCAN link, checks every received
// frame with the E2E checker (counter gaps = lost frames, CRC failures) and keeps the latest
// controller telemetry for the time series.
#pragma once

#include <cstdint>

extern "C" {
#include "hc_can_e2e.h"
#include "hc_can_link.h"
#include "hc_can_msgs.h"
#include "hc_can_secoc.h"
}

#include <array>

#include "fault_injector.hpp"
#include "plant_loop.hpp"

namespace hc::io {

struct PortStats {
    uint64_t frames_sent = 0;       // every frame hostsim put on the bus
    uint64_t send_errors = 0;       // link refused (queue full, interface down)
    uint64_t frames_received = 0;   // every frame that reached hostsim
    uint64_t torque_ok = 0;         // torque frames that answered their step in time
    uint64_t torque_stale = 0;      // valid torque frames echoing another step (late)
    uint64_t dropped = 0;           // frames the E2E checker refused
    uint64_t fv_resyncs = 0;        // command FVs moved to a CMD_FV report's last_fv + 1
    uint64_t epoch_changes = 0;     // CMD_FV epoch reports of a new controller boot
    uint64_t cmd_fv_forged = 0;     // CMD_FV reports whose MAC failed: ignored
    uint64_t torque_injected_lost = 0;  // torque frames the fault injector took off the bus
    long first_fault_frame_step = -1;   // step during which the first torque frame flagged FAULT came
    int last_torque_mode = -1;          // mode in the last valid torque frame (any echo)
    int last_torque_fault = 0;
};

// Latest controller telemetry (CAN telemetry frames, divided rate).
struct ControllerTelemetry {
    bool valid = false;
    double x_e_m[2] = {0, 0};
    double f_e_n[2] = {0, 0};
    double h_out_m_s2[2] = {0, 0};
    uint16_t loop_time_us = 0;
    uint8_t mode = 0, fault_code = 0;
    uint64_t cmd_fv_frames = 0;     // CMD_FV reports seen
    uint16_t cmds_forged = 0, cmds_stale = 0;  // the firmware's SecOC rejections (saturating)
    uint32_t boot_epoch = 0;        // the controller's boot epoch (CMD_FV), 0 before the report
};

class CanPort : public hc::sim::ControllerPort {
  public:
    // key: the operator-command key (HC_KEY_FILE); every command frame is signed with it
    // (hc_can_secoc_sign) for the controller's boot epoch, with per-ID freshness values starting
    // at 1. The epoch comes from the controller's CMD_FV epoch report: the first command waits
    // for it (wait_controller, up to set_epoch_wait's time, default 30 s; then it throws), and a
    // report of another epoch (the controller restarted)
    // moves every next FV back to 1. Resynchronisation: a
    // CMD_FV report whose last_fv is not behind us, or is more than the controller's window of
    // 16 behind our next FV (a controller that restarted), moves our next FV to last_fv + 1.
    CanPort(hc_can_link *link, const std::array<uint8_t, 16> &key);
    ~CanPort();
    CanPort(const CanPort &) = delete;
    CanPort &operator=(const CanPort &) = delete;
    void send_command(const hc::sim::SetpointCmd &cmd) override;
    void send_sensors(uint8_t seq, const hc::sim::SensorSample &s) override;
    hc::sim::TorqueWait wait_torque(uint8_t seq, bool lockstep, double timeout_s,
                                    int64_t deadline_ns, hc::sim::TorqueAnswer *out) override;
    // Waits up to timeout_s for the controller's boot epoch (its CMD_FV epoch report, the first
    // after its start; once one is known, for a report of another epoch: a restarted
    // controller). Returns true when it came. Only reports whose MAC verifies are used
    // (hc_can_secoc_verify_report); the others are counted in cmd_fv_forged.
    bool wait_controller(double timeout_s);
    // Packs and unpacks the sample: what the controller receives.
    hc::sim::SensorSample as_received(const hc::sim::SensorSample &s) const override;
    // Sends a mode command (hc_mode_cmd).
    void send_mode(uint8_t cmd);
    // Fault injection (optional, not owned): every sensor frame and received torque frame goes
    // through it, every genuine command frame is noted for its stale_cmd / replayed_cmd /
    // forged_cmd faults (the only source of those attacks); controller_pid is killed by a
    // kill_controller fault (0: none given).
    // fault_wait_s: lockstep wait for a step the injector made unanswerable (answer_expected).
    void set_injector(FaultInjector *inj, int controller_pid, double fault_wait_s) {
        inj_ = inj;
        controller_pid_ = controller_pid;
        fault_wait_s_ = fault_wait_s;
    }
    void begin_step(long k) override;
    void set_epoch_wait(double s) { epoch_wait_s_ = s; }
    double surface_drop_m(long k) const override { return inj_ ? inj_->surface_drop_m(k) : 0.0; }

    const PortStats &stats() const { return st_; }
    const hc_can_e2e_rx &e2e() const { return rx_; }
    const ControllerTelemetry &telemetry() const { return tm_; }

  private:
    hc_can_link *link_;
    hc_can_e2e_rx rx_;
    PortStats st_;
    ControllerTelemetry tm_;
    FaultInjector *inj_ = nullptr;
    int controller_pid_ = 0;
    double fault_wait_s_ = 0.25;
    long k_ = 0;
    hc_cmac_key key_;
    uint32_t next_fv_[HC_SECOC_N_IDS] = {1, 1, 1, 1, 1};  // mode, x, z, fx, fz
    uint32_t epoch_ = 0;            // the controller's boot epoch, from CMD_FV
    bool epoch_known_ = false;
    double epoch_wait_s_ = 30.0;
    bool restart_pending_ = false;   // restart_replay: killed, waiting for the new epoch
    uint64_t restart_epochs_ = 0;
    void send(const hc_can_frame &f);
    // The next FV of a command ID, advanced; its low 4 bits are the frame counter.
    uint32_t take_fv(uint32_t id);
    void sign_and_send(uint32_t fv, hc_can_frame &f);
    // Handles one received frame; returns true (and fills out) for the torque answering seq.
    bool handle(const hc_can_frame &f, uint8_t seq, hc::sim::TorqueAnswer *out);
};

}  // namespace hc::io
