// can_port.cpp: see can_port.hpp.
#include "can_port.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace hc::io {
namespace {

int64_t mono_ns() {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

void check_pack(int rc, const char *what) {
    if (rc < 0) {
        std::ostringstream os;
        os << "can_port: packing " << what << " failed (" << rc << ")";
        throw std::runtime_error(os.str());
    }
}

}  // namespace

CanPort::CanPort(hc_can_link *link, const std::array<uint8_t, 16> &key) : link_(link) {
    hc_can_e2e_init(&rx_);
    hc_cmac_init(&key_, key.data());
}

CanPort::~CanPort() {
    hc_cmac_wipe(&key_);
}

uint32_t CanPort::take_fv(uint32_t id) {
    if (!epoch_known_ && !wait_controller(epoch_wait_s_)) {
        std::ostringstream os;
        os << "can_port: no boot epoch report (CMD_FV) from the controller within " << epoch_wait_s_
           << " s: a command cannot be signed without it";
        throw std::runtime_error(os.str());
    }
    uint32_t &fv = next_fv_[id - HC_CAN_ID_CMD_MODE];
    if (fv == 0) throw std::runtime_error("can_port: the 32-bit freshness counter is exhausted: rekey");
    return fv++;
}

void CanPort::sign_and_send(uint32_t fv, hc_can_frame &f) {
    check_pack(hc_can_secoc_sign(&key_, epoch_, fv, &f), "the MAC of a command");
    if (inj_) inj_->note_command(f);   // genuine commands, for replay/stale/forged faults
    send(f);
}

void CanPort::send(const hc_can_frame &f) {
    const int rc = hc_can_link_send(link_, &f);
    if (rc < 0) {
        ++st_.send_errors;
        if (rc == -ENETDOWN) throw std::runtime_error("can_port: CAN interface is down (ENETDOWN)");
        return;  // queue full: counted by the link, the loop is never blocked
    }
    ++st_.frames_sent;
}

void CanPort::send_mode(uint8_t cmd) {
    const uint32_t fv = take_fv(HC_CAN_ID_CMD_MODE);
    hc_msg_cmd_mode m{static_cast<uint8_t>(fv & 15), cmd};
    hc_can_frame f;
    check_pack(hc_can_pack_cmd_mode(&m, &f), "a mode command");
    sign_and_send(fv, f);
}

void CanPort::send_command(const hc::sim::SetpointCmd &c) {
    // The command frames carry ramp times in 0.1 s steps up to 25.5 s; anything else would be
    // silently rounded on the wire, so it is refused here.
    const double tenths = c.ramp_s * 10.0;
    if (std::fabs(tenths - std::round(tenths)) > 1e-6 || c.ramp_s > 25.5) {
        std::ostringstream os;
        os << "can_port: setpoint at t = " << c.t_s << " s: ramp_s = " << c.ramp_s
           << " is not a multiple of 0.1 s in [0, 25.5] (the command frames' resolution)";
        throw std::runtime_error(os.str());
    }
    const float ramp = static_cast<float>(std::round(tenths) / 10.0);
    hc_can_frame f;
    const struct { uint32_t id; double v; bool pos; } items[] = {
        {HC_CAN_ID_CMD_X_D, c.x_m, true}, {HC_CAN_ID_CMD_Z_D, c.z_m, true},
        {HC_CAN_ID_CMD_FX_D, c.fx_n, false}, {HC_CAN_ID_CMD_FZ_D, c.fz_n, false}};
    for (const auto &it : items) {
        const uint32_t fv = take_fv(it.id);
        const auto seq = static_cast<uint8_t>(fv & 15);
        if (it.pos) {
            hc_msg_cmd_pos m{seq, static_cast<float>(it.v), ramp};
            check_pack(hc_can_pack_cmd_pos(it.id, &m, &f), "a position command");
        } else {
            hc_msg_cmd_force m{seq, static_cast<float>(it.v), ramp};
            check_pack(hc_can_pack_cmd_force(it.id, &m, &f), "a force command");
        }
        sign_and_send(fv, f);
    }
}

hc::sim::SensorSample CanPort::as_received(const hc::sim::SensorSample &s) const {
    hc_msg_sensor_a a{};
    hc_msg_sensor_b b{};
    for (int i = 0; i < 2; ++i) {
        a.q_rad[i] = static_cast<float>(s.q_rad[i]);
        a.f_n[i] = static_cast<float>(s.f_n[i]);
        b.qd_rad_s[i] = static_cast<float>(s.qd_rad_s[i]);
    }
    hc_can_frame f[2];
    hc::sim::SensorSample r = s;
    if (hc_can_pack_sensor(&a, &b, f) > 0 && hc_can_unpack_sensor(&f[0], &f[1], &a, &b) == 0) {
        for (int i = 0; i < 2; ++i) {
            r.q_rad[i] = a.q_rad[i];
            r.f_n[i] = a.f_n[i];
            r.qd_rad_s[i] = b.qd_rad_s[i];
        }
    }
    return r;
}

void CanPort::send_sensors(uint8_t seq, const hc::sim::SensorSample &s0) {
    hc_msg_sensor_a a{};
    hc_msg_sensor_b b{};
    a.seq = b.seq = seq;
    hc::sim::SensorSample v = s0;
    if (inj_) inj_->apply_values(k_, &v);
    const hc::sim::SensorSample &s = v;
    for (int i = 0; i < 2; ++i) {
        a.q_rad[i] = static_cast<float>(s.q_rad[i]);
        a.f_n[i] = static_cast<float>(s.f_n[i]);
        b.qd_rad_s[i] = static_cast<float>(s.qd_rad_s[i]);
    }
    hc_can_frame f[2];
    check_pack(hc_can_pack_sensor(&a, &b, f), "the sensor step");
    if (!inj_) {
        send(f[0]);
        send(f[1]);
        return;
    }
    for (const hc_can_frame &g : inj_->sensor_frames(k_, f)) send(g);
}

void CanPort::begin_step(long k) {
    k_ = k;
    if (!inj_) return;
    const FaultActions a = inj_->begin_step(k);
    for (uint8_t c : a.mode_cmds) send_mode(c);
    if (restart_pending_ && st_.epoch_changes > restart_epochs_) {
        std::fprintf(stderr, "hostsim: restart_replay: new boot epoch %u at step %ld\n", epoch_, k);
        restart_pending_ = false;
        inj_->controller_restarted(k);
    }
    if (a.restart_controller) {
        if (controller_pid_ <= 0) throw std::runtime_error("can_port: a restart_replay fault needs --controller-pid");
        std::fprintf(stderr, "hostsim: restart_replay fault at step %ld: SIGKILL to the controller (pid %d)\n",
                     k, controller_pid_);
        if (::kill(controller_pid_, SIGKILL) != 0)
            throw std::runtime_error(std::string("can_port: killing the controller failed: ") + std::strerror(errno));
        restart_pending_ = true;
        restart_epochs_ = st_.epoch_changes;
    }
    if (a.kill_controller) {
        if (controller_pid_ <= 0) throw std::runtime_error("can_port: a kill_controller fault needs --controller-pid");
        if (::kill(controller_pid_, SIGKILL) != 0)
            throw std::runtime_error(std::string("can_port: killing the controller failed: ") + std::strerror(errno));
    }
    if (a.kill_plant) {
        std::fprintf(stderr, "hostsim: kill_plant fault at step %ld: SIGKILL to myself\n", k);
        std::raise(SIGKILL);   // nothing is flushed on purpose: the logs must survive this
    }
}

bool CanPort::handle(const hc_can_frame &f, uint8_t seq, hc::sim::TorqueAnswer *out) {
    if (inj_ && f.id == HC_CAN_ID_TORQUE && inj_->drop_torque(k_)) {
        ++st_.torque_injected_lost;   // lost on the way: never seen by the plant
        return false;
    }
    ++st_.frames_received;
    if (hc_can_e2e_check(&rx_, &f) < 0) {
        ++st_.dropped;
        return false;
    }
    switch (f.id) {
    case HC_CAN_ID_TORQUE: {
        hc_msg_torque m;
        if (hc_can_unpack_torque(&f, &m) != 0) {
            ++st_.dropped;
            return false;
        }
        st_.last_torque_mode = m.mode;
        st_.last_torque_fault = m.fault;
        if (m.fault && st_.first_fault_frame_step < 0) st_.first_fault_frame_step = k_;
        if (m.echo_seq != seq) {
            ++st_.torque_stale;
            return false;
        }
        out->tau_nm = {m.tau_nm[0], m.tau_nm[1]};
        out->mode = m.mode;
        out->saturated = m.saturated;
        out->fault = m.fault;
        ++st_.torque_ok;
        return true;
    }
    case HC_CAN_ID_HEARTBEAT: {
        hc_msg_heartbeat m;
        if (hc_can_unpack_heartbeat(&f, &m) == 0) {
            tm_.mode = m.mode;
            tm_.fault_code = m.fault_code;
        }
        return false;
    }
    case HC_CAN_ID_CMD_FV: {
        hc_msg_cmd_fv m;
        if (hc_can_secoc_verify_report(&key_, &f) != 0) {
            ++st_.cmd_fv_forged;   // not the controller's: never used
            return false;
        }
        if (hc_can_unpack_cmd_fv(&f, &m) == 0) {
            ++tm_.cmd_fv_frames;
            if (m.cmd_index == HC_CMD_FV_REJECTIONS) {
                tm_.cmds_forged = m.forged;
                tm_.cmds_stale = m.stale;
                return false;
            }
            if (m.cmd_index == HC_CMD_FV_EPOCH) {
                // A new boot of the controller: its FVs start again from the floor.
                if (!epoch_known_ || m.last_fv != epoch_) {
                    if (epoch_known_) ++st_.epoch_changes;
                    epoch_ = m.last_fv;
                    epoch_known_ = true;
                    for (uint32_t &n : next_fv_) n = 1;
                }
                tm_.boot_epoch = m.last_fv;
                return false;
            }
            uint32_t &next = next_fv_[m.cmd_index];
            if (m.last_fv != UINT32_MAX && (next <= m.last_fv || next - m.last_fv > 16u)) {
                next = m.last_fv + 1u;
                ++st_.fv_resyncs;
            }
        }
        return false;
    }
    case HC_CAN_ID_TELEM_POS: {
        hc_msg_telem_pos m;
        if (hc_can_unpack_telem_pos(&f, &m) == 0) {
            tm_.x_e_m[0] = m.x_e_m[0];
            tm_.x_e_m[1] = m.x_e_m[1];
            tm_.valid = true;
        }
        return false;
    }
    case HC_CAN_ID_TELEM_FORCE: {
        hc_msg_telem_force m;
        if (hc_can_unpack_telem_force(&f, &m) == 0) {
            tm_.f_e_n[0] = m.f_e_n[0];
            tm_.f_e_n[1] = m.f_e_n[1];
            tm_.loop_time_us = m.loop_time_us;
        }
        return false;
    }
    case HC_CAN_ID_TELEM_COMP: {
        hc_msg_telem_comp m;
        if (hc_can_unpack_telem_comp(&f, &m) == 0) {
            tm_.h_out_m_s2[0] = m.h_out_m_s2[0];
            tm_.h_out_m_s2[1] = m.h_out_m_s2[1];
        }
        return false;
    }
    default:
        return false;
    }
}

hc::sim::TorqueWait CanPort::wait_torque(uint8_t seq, bool lockstep, double timeout_s,
                                         int64_t deadline_ns, hc::sim::TorqueAnswer *out) {
    if (lockstep && inj_ && !inj_->answer_expected(k_)) timeout_s = std::min(timeout_s, fault_wait_s_);
    const int64_t end = lockstep ? mono_ns() + static_cast<int64_t>(timeout_s * 1e9) : deadline_ns;
    for (;;) {
        const int64_t left = end - mono_ns();
        if (left <= 0) return hc::sim::TorqueWait::kMissed;
        hc_can_frame f;
        int64_t t_ns = 0;
        const int rc = hc_can_link_recv(link_, &f, &t_ns, static_cast<int>((left + 999999) / 1000000));
        if (rc == 0) continue;  // timeout: loop re-checks the deadline
        if (rc == -ENETDOWN) throw std::runtime_error("can_port: CAN interface is down (ENETDOWN)");
        if (rc < 0) {
            if (rc == -EINTR || rc == -EAGAIN) continue;
            std::ostringstream os;
            os << "can_port: receive failed (" << rc << ")";
            throw std::runtime_error(os.str());
        }
        if (handle(f, seq, out)) return hc::sim::TorqueWait::kGot;
    }
}

bool CanPort::wait_controller(double timeout_s) {
    const int64_t end = mono_ns() + static_cast<int64_t>(timeout_s * 1e9);
    hc::sim::TorqueAnswer dummy;
    const uint64_t before = st_.epoch_changes;
    const bool known = epoch_known_;
    while (mono_ns() < end) {
        hc_can_frame f;
        int64_t t_ns = 0;
        const int rc = hc_can_link_recv(link_, &f, &t_ns, 50);
        if (rc == 1) {
            handle(f, 0xff, &dummy);
            if (epoch_known_ && (!known || st_.epoch_changes > before)) return true;
        } else if (rc < 0 && rc != -EINTR && rc != -EAGAIN) {
            std::ostringstream os;
            os << "can_port: receive failed while waiting for the controller (" << rc << ")";
            throw std::runtime_error(os.str());
        }
    }
    return false;
}

}  // namespace hc::io
