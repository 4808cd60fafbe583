// fault_injector.cpp: see fault_injector.hpp.
#include "fault_injector.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

extern "C" {
#include "hc_can_e2e.h"
#include "hc_can_table.h"
}

namespace hc::io {
namespace {

// IDs outside the message table (checked at construction): a foreign node's traffic.
const uint32_t kUnknownIds[] = {0x015, 0x02A, 0x07F, 0x0FF, 0x1AB, 0x3FF, 0x555, 0x7FE};
// The flood: the highest-priority ID, 8 bytes, every bit time it can take.
constexpr uint32_t kFloodId = 0x000;

bool is(const hc::sim::FaultSpec &s, const char *k) { return s.kind == k; }

}  // namespace

void fix_crc(hc_can_frame *f) { f->data[0] = hc_can_frame_crc(f); }

void set_counter(hc_can_frame *f, uint8_t seq) {
    f->data[1] = static_cast<uint8_t>((f->data[1] & 0xF0u) | (seq & 0x0Fu));
    fix_crc(f);
}

FaultInjector::FaultInjector(const std::vector<hc::sim::FaultSpec> &specs, double ts) {
    if (!(ts > 0.0)) throw std::invalid_argument("fault_injector: control step must be > 0");
    for (uint32_t id : kUnknownIds)
        if (hc_can_find(id, nullptr))
            throw std::invalid_argument("fault_injector: 'unknown' ID is in the message table");
    for (const auto &s : specs) {
        Entry x;
        x.spec = s;
        x.k0 = std::lround(s.t_s / ts);
        x.n = s.duration_s > 0.0 ? std::max(1L, std::lround(s.duration_s / ts)) : std::max(1L, s.count);
        x.rng.seed(s.seed);
        e_.push_back(x);
    }
}

bool FaultInjector::hit(Entry &x, long k) {
    if (!active(x, k)) return false;
    if (x.last_drawn != k) {
        x.last_drawn = k;
        // One draw per step, always taken, so the sequence depends only on the seed and k.
        const double u = std::uniform_real_distribution<double>(0.0, 1.0)(x.rng);
        x.hit_now = u < x.spec.probability;
        if (x.hit_now) ++x.hits;
    }
    return x.hit_now;
}

bool FaultInjector::frame_selected(const Entry &x, int which) const {
    return x.spec.frame == "both" || (which == 0 && x.spec.frame == "s1") ||
           (which == 1 && x.spec.frame == "s2");
}

long FaultInjector::total_injected() const {
    long n = 0;
    for (const auto &x : e_) n += x.injected;
    return n;
}

long FaultInjector::onset_step() const {
    long k = -1;
    for (const auto &x : e_)
        if (k < 0 || x.k0 < k) k = x.k0;
    return k;
}

FaultActions FaultInjector::begin_step(long k) {
    FaultActions a;
    for (auto &x : e_) {
        if (is(x.spec, "kill_controller") && k == x.k0) {
            a.kill_controller = true;
            controller_dead_ = true;
            ++x.injected;
            ++x.hits;
        } else if (is(x.spec, "surface_drop") && k == x.k0) {
            ++x.injected;   // the surface moved (hostsim's world, surface_drop_m)
            ++x.hits;
        } else if (is(x.spec, "restart_replay") && k == x.k0) {
            a.restart_controller = true;   // counted by the frames it replays
            controller_dead_ = true;
            ++x.hits;
        } else if (is(x.spec, "kill_plant") && k == x.k0) {
            a.kill_plant = true;
            ++x.injected;
            ++x.hits;
        } else if (is(x.spec, "recover")) {
            // The operator's recovery: CLEAR_FAULT, then ARM once a sample is in, then RUN.
            if (k == x.k0) a.mode_cmds.push_back(HC_CMD_CLEAR_FAULT);
            else if (k == x.k0 + 1) a.mode_cmds.push_back(HC_CMD_ARM);
            else if (k == x.k0 + 2) a.mode_cmds.push_back(HC_CMD_RUN);
            else continue;
            ++x.injected;
            if (k == x.k0) ++x.hits;
        }
    }
    return a;
}

void FaultInjector::apply_values(long k, hc::sim::SensorSample *s) {
    for (auto &x : e_) {
        if (is(x.spec, "frozen")) {
            if (!active(x, k)) continue;
            if (!x.have_frozen) {   // the sensor sticks at the value of the window's first step
                x.frozen = *s;
                x.have_frozen = true;
            }
            if (!hit(x, k)) continue;
            *s = x.frozen;
            x.injected += 2;
        } else if (is(x.spec, "spike") && hit(x, k)) {
            s->f_n[1] += x.spec.value;   // f_z, the contact axis
            x.injected += 1;
        } else if (is(x.spec, "range") && hit(x, k)) {
            s->q_rad[1] = x.spec.value;  // q2 outside the controller's [-pi, pi]
            x.injected += 1;
        }
    }
}

std::vector<hc_can_frame> FaultInjector::sensor_frames(long k, const hc_can_frame pair[2]) {
    // History of the genuine pairs, for stale replays.
    history_[k & 15][0] = pair[0];
    history_[k & 15][1] = pair[1];
    ++have_history_;

    std::vector<hc_can_frame> before;        // extra frames ahead of the pair (priority junk)
    bool keep[2] = {true, true};
    hc_can_frame out[2] = {pair[0], pair[1]};
    std::vector<hc_can_frame> after;          // extras behind the pair
    for (auto &x : e_) {
        const auto &s = x.spec;
        if (is(s, "sensor_loss") || is(s, "sensor_burst")) {
            if (!hit(x, k)) continue;
            for (int i = 0; i < 2; ++i)
                if (frame_selected(x, i) && keep[i]) {
                    keep[i] = false;
                    ++x.injected;
                }
        } else if (is(s, "delay") || is(s, "jitter") || is(s, "reorder")) {
            // reorder swaps two steps: the step after a swapped one is never held itself (it
            // would carry the held frames along in order, late but not reordered)
            if (is(s, "reorder") && active(x, k - 1) && x.last_drawn == k - 1 && x.hit_now) {
                x.last_drawn = k;
                x.hit_now = false;
                continue;
            }
            if (!hit(x, k)) continue;
            long d = s.steps;
            if (is(s, "reorder")) d = 1;
            if (is(s, "jitter")) d = std::uniform_int_distribution<long>(1, s.steps)(x.rng);
            for (int i = 0; i < 2; ++i)
                if (frame_selected(x, i) && keep[i]) {
                    keep[i] = false;
                    held_.push_back({k + d, out[i]});
                    ++x.injected;
                }
        } else if (is(s, "duplicate")) {
            if (!hit(x, k)) continue;
            for (int i = 0; i < 2; ++i)
                if (frame_selected(x, i)) {
                    after.push_back(out[i]);
                    ++x.injected;
                }
        } else if (is(s, "crc") || is(s, "length")) {
            if (!hit(x, k)) continue;
            for (int i = 0; i < 2; ++i) {
                if (!frame_selected(x, i)) continue;
                hc_can_frame f = out[i];
                if (is(s, "crc")) f.data[4] ^= 0x10u;   // a payload bit: q_dot; CRC left stale
                else f.len = static_cast<uint8_t>(f.len - 1);  // short frame, CRC still right
                before.push_back(f);
                ++x.injected;
            }
        } else if (is(s, "stale_counter")) {
            if (!hit(x, k) || have_history_ <= s.steps) continue;
            for (int i = 0; i < 2; ++i)
                if (frame_selected(x, i)) {
                    after.push_back(history_[(k - s.steps) & 15][i]);   // an old, valid frame
                    ++x.injected;
                }
        } else if (is(s, "jump_counter")) {
            if (!hit(x, k)) continue;
            for (int i = 0; i < 2; ++i)
                if (frame_selected(x, i)) {
                    set_counter(&out[i], static_cast<uint8_t>((k + s.steps) & 15));
                    ++x.injected;
                }
        } else if (is(s, "unknown_id") || is(s, "flood")) {
            if (!hit(x, k)) continue;
            for (long j = 0; j < s.per_step; ++j) {
                hc_can_frame f{};
                f.id = is(s, "flood") ? kFloodId
                                      : kUnknownIds[static_cast<size_t>(x.injected) % (sizeof kUnknownIds / sizeof kUnknownIds[0])];
                f.len = 8;
                const uint64_t r = x.rng();
                for (int b = 0; b < 8; ++b) f.data[b] = static_cast<uint8_t>(r >> (8 * b));
                before.push_back(f);
                ++x.injected;
            }
        } else if (is(s, "stale_cmd") || is(s, "replayed_cmd") || is(s, "forged_cmd")) {
            if (!hit(x, k)) continue;
            for (size_t i = 0; i < cmd_first_.size(); ++i) {
                hc_can_frame f = is(s, "replayed_cmd") ? cmd_last_[i] : cmd_first_[i];
                if (is(s, "forged_cmd")) {
                    // the first command again (the start pose: it would lift the tool), with
                    // the counter the next genuine one will carry and a MAC made without key
                    set_counter(&f, static_cast<uint8_t>((cmd_last_[i].data[1] + 1u) & 15u));
                    const uint64_t r = x.rng() | 1u;
                    for (int b = 5; b < 8; ++b) f.data[b] ^= static_cast<uint8_t>(r >> (8 * (b - 5)));
                    if (f.data[5] == cmd_first_[i].data[5]) f.data[5] ^= 0x80u;
                    fix_crc(&f);
                }
                before.push_back(f);
                ++x.injected;
            }
        } else if (is(s, "forged_cmd_fv")) {
            if (!hit(x, k)) continue;
            // The controller's freshness reports, spoken by another node: a new boot epoch and
            // a CMD_MODE FV far ahead (what would make the operator's commands be refused),
            // each with a correct CRC and a MAC made without the key.
            const hc_msg_cmd_fv forged[2] = {
                {static_cast<uint8_t>(k & 15), HC_CMD_FV_EPOCH, 0xDEAD0001u, 0, 0, 0},
                {static_cast<uint8_t>(k & 15), 0, 0x7FFFFFF0u, 0, 0, 0}};
            for (const auto &v : forged) {
                hc_can_frame f;
                if (hc_can_pack_cmd_fv(&v, &f) < 0) throw std::logic_error("forged_cmd_fv: pack");
                const uint64_t r = x.rng();
                f.data[6] = static_cast<uint8_t>(r);
                f.data[7] = static_cast<uint8_t>(r >> 8);
                fix_crc(&f);
                before.push_back(f);
                ++x.injected;
            }
        } else if (is(s, "restart_replay")) {
            if (replay_from_k_ < 0 || k < replay_from_k_ || replayed_ >= cmd_all_.size()) continue;
            before.push_back(cmd_all_[replayed_++]);   // recorded in the previous boot
            ++x.injected;
        } else if (is(s, "nan") || is(s, "inf")) {
            if (!hit(x, k)) continue;
            // The wire's fixed-point force field (bits 48..63, 0.01 N, declared +-320 N) has no
            // NaN or infinity: a sensor node reporting one sends a raw value outside the
            // declared range, -32768 for NaN and +32767 for +inf, with a correct CRC.
            const uint16_t raw = is(s, "nan") ? 0x8000u : 0x7FFFu;
            for (int i = 0; i < 2; ++i)
                if (frame_selected(x, i)) {
                    out[i].data[6] = static_cast<uint8_t>(raw & 0xFFu);
                    out[i].data[7] = static_cast<uint8_t>(raw >> 8);
                    fix_crc(&out[i]);
                    ++x.injected;
                }
        }
    }
    std::vector<hc_can_frame> bus = before;
    for (int i = 0; i < 2; ++i) {
        if (keep[i]) bus.push_back(out[i]);
        if (!keep[i] || !(out[i].id == pair[i].id && out[i].len == pair[i].len &&
                          std::equal(out[i].data, out[i].data + 8, pair[i].data)))
            pair_touched_k_ = k;
    }
    bus.insert(bus.end(), after.begin(), after.end());
    // Delayed frames due now follow this step's frames (so they arrive out of order).
    for (auto it = held_.begin(); it != held_.end();) {
        if (it->release <= k) {
            bus.push_back(it->f);
            it = held_.erase(it);
        } else {
            ++it;
        }
    }
    return bus;
}

bool FaultInjector::answer_expected(long k) {
    if (controller_dead_ || pair_touched_k_ == k) return false;
    for (auto &x : e_)
        if (is(x.spec, "torque_loss") && hit(x, k)) return false;
    return true;
}

double FaultInjector::surface_drop_m(long k) const {
    double d = 0.0;
    for (const auto &x : e_)
        if (is(x.spec, "surface_drop") && k >= x.k0) d += x.spec.value;
    return d;
}

void FaultInjector::controller_restarted(long k) {
    controller_dead_ = false;
    replay_from_k_ = k + 1;
}

void FaultInjector::note_command(const hc_can_frame &f) {
    if (replay_from_k_ < 0) cmd_all_.push_back(f);
    for (size_t i = 0; i < cmd_last_.size(); ++i)
        if (cmd_last_[i].id == f.id) {
            cmd_last_[i] = f;
            return;
        }
    cmd_first_.push_back(f);
    cmd_last_.push_back(f);
}

bool FaultInjector::drop_torque(long k) {
    bool drop = false;
    for (auto &x : e_) {
        if (!is(x.spec, "torque_loss") || !hit(x, k)) continue;
        drop = true;
    }
    if (drop) {
        for (auto &x : e_)
            if (is(x.spec, "torque_loss") && hit(x, k)) {
                ++x.injected;
                break;
            }
    }
    return drop;
}

}  // namespace hc::io
