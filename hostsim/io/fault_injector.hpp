// fault_injector.hpp: the scenario's [[fault]] entries (hc::sim::FaultSpec) applied on the
// plant's side of the bus, between hostsim's packer and the CAN link (hostsim/faults/README.md).
// Deterministic: each entry draws from its own mt19937_64 seeded with its `seed`, once per step
// of its window, so a run is reproducible and one entry's draws do not depend on another's.
//
// Per control step k the port calls, in order:
//   begin_step(k)            -> operator commands due (recover) and process actions (kills)
//   apply_values(k, sample)  -> value faults on the physical sample: range, spike, frozen
//   sensor_frames(k, pair)   -> the frames to put on the bus now, in order (losses, delays,
//                               reordering, duplicates, extra corrupt/stale/unknown/junk frames,
//                               raw NaN/inf patterns, counter jumps, released delayed frames)
//   drop_torque(k)           -> for each torque frame received: true to lose it (torque_loss)
// Every frame the injector removed, altered or added is counted in injected(i) of its entry.
// No OS calls here: kills are returned as actions for the caller to carry out.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

extern "C" {
#include "hc_can_msgs.h"
}

#include "scenario.hpp"
#include "sensors.hpp"

namespace hc::io {

struct FaultActions {
    bool kill_controller = false;
    bool restart_controller = false;  // restart_replay: SIGKILL, the runner starts a new one
    bool kill_plant = false;
    std::vector<uint8_t> mode_cmds;   // hc_mode_cmd values to send before the sensors
};

class FaultInjector {
  public:
    // ts: control step [s]. Throws std::invalid_argument on a spec it cannot apply.
    FaultInjector(const std::vector<hc::sim::FaultSpec> &specs, double ts);

    FaultActions begin_step(long k);
    void apply_values(long k, hc::sim::SensorSample *s);
    std::vector<hc_can_frame> sensor_frames(long k, const hc_can_frame pair[2]);
    bool drop_torque(long k);
    // False when the injector made step k's answer impossible or late: a genuine sensor frame
    // of k removed, held or altered, its torque frame to be lost, or the controller killed.
    // Lockstep waits only briefly for such a step (hostsim --fault-wait-s); call it after
    // sensor_frames(k).
    bool answer_expected(long k);
    // Every genuine (signed) operator command frame hostsim sends, for the command faults:
    // stale_cmd re-sends the first of each ID, replayed_cmd the latest, forged_cmd the first
    // with the next counter and a wrong MAC (AUTOSAR SecOC: the receiver rebuilds the FV from
    // the counter, so only the key could make that MAC).
    void note_command(const hc_can_frame &f);
    // restart_replay, once the restarted controller reported its new boot epoch: the
    // controller answers again, and every genuine command recorded before the restart is
    // replayed byte for byte, one per step from the next step on (sensor_frames adds them).
    void controller_restarted(long k);
    // surface_drop: the surface is `value` m below its height from the entry's step on.
    double surface_drop_m(long k) const;

    size_t size() const { return e_.size(); }
    const hc::sim::FaultSpec &spec(size_t i) const { return e_[i].spec; }
    long injected(size_t i) const { return e_[i].injected; }
    long first_step(size_t i) const { return e_[i].k0; }
    long window_steps(size_t i) const { return e_[i].n; }
    long hit_steps(size_t i) const { return e_[i].hits; }   // steps in the window it acted on
    long total_injected() const;
    // First step of the earliest entry (-1 without entries).
    long onset_step() const;

  private:
    struct Entry {
        hc::sim::FaultSpec spec;
        long k0 = 0, n = 1;
        std::mt19937_64 rng;
        long injected = 0, hits = 0;
        long last_drawn = -1;
        bool hit_now = false;
        bool have_frozen = false;
        hc::sim::SensorSample frozen{};
    };
    struct Held {
        long release;      // step whose frames it follows
        hc_can_frame f;
    };
    std::vector<Entry> e_;
    std::vector<Held> held_;
    hc_can_frame history_[16][2]{};   // the genuine pairs of the last 16 steps, by k mod 16
    long have_history_ = 0;           // steps recorded
    std::vector<hc_can_frame> cmd_first_, cmd_last_;   // per command ID, in first-seen order
    std::vector<hc_can_frame> cmd_all_;   // every genuine command, in order (restart_replay)
    long replay_from_k_ = -1;             // restart_replay: first step of the replay
    size_t replayed_ = 0;
    long pair_touched_k_ = -1;        // last step whose genuine pair was removed/held/altered
    bool controller_dead_ = false;

    bool active(const Entry &x, long k) const { return k >= x.k0 && k < x.k0 + x.n; }
    // The entry's draw for step k (one per step, cached): true when it hits this step.
    bool hit(Entry &x, long k);
    bool frame_selected(const Entry &x, int which) const;
};

// Sets the frame's CRC byte (data[0]) to the CRC of its ID and payload.
void fix_crc(hc_can_frame *f);
// Replaces the sensor frame's counter (low 4 bits of data[1]) and fixes the CRC.
void set_counter(hc_can_frame *f, uint8_t seq);

}  // namespace hc::io
