// timeline.cpp: see timeline.hpp.
#include "timeline.hpp"

#include <algorithm>
#include <cmath>

namespace hc::sim {

double quintic(double r) {
    if (r <= 0.0) return 0.0;
    if (r >= 1.0) return 1.0;
    return r * r * r * (10.0 + r * (-15.0 + 6.0 * r));
}

Targets Timeline::final_of(const SetpointCmd &c) {
    return Targets{{c.x_m, c.z_m}, {c.fx_n, c.fz_n}};
}

Timeline::Timeline(const std::vector<SetpointCmd> &cmds, double ts, const Vec2 &start, bool events_pending) {
    start_.x_m = start;
    start_.f_n = {0.0, 0.0};
    for (const SetpointCmd &c : cmds) {
        earliest_.push_back(static_cast<long>(std::ceil(c.t_s / ts - 1e-9)));
        pending_.push_back(events_pending && c.on_contact_n > 0.0);
        k_of_.push_back(pending_.back() ? kNever : earliest_.back());
        segs_.push_back(Seg{0, static_cast<long>(std::llround(c.ramp_s / ts)), start_, final_of(c)});
    }
    build();
}

void Timeline::build() {
    Targets cur = start_;
    for (size_t i = 0; i < segs_.size(); ++i) {
        if (i > 0) k_of_[i] = std::max(k_of_[i], k_of_[i - 1]);  // sent in order
        segs_[i].k0 = k_of_[i];
        // Value of the previous segments at k0: the new ramp starts from it.
        if (i > 0) {
            const std::vector<Seg> keep(segs_.begin() + static_cast<long>(i), segs_.end());
            segs_.resize(i);
            cur = at(k_of_[i]);
            segs_.insert(segs_.end(), keep.begin(), keep.end());
        }
        segs_[i].from = cur;
    }
}

void Timeline::retime(size_t i, long k0) {
    if (i >= k_of_.size() || !pending_[i] || k0 < earliest_[i]) return;
    pending_[i] = false;
    k_of_[i] = k0;
    // the commands after it get their own times back, up to the next pending event
    for (size_t j = i + 1; j < k_of_.size() && !pending_[j]; ++j) k_of_[j] = earliest_[j];
    build();  // and no command before the one ahead of it
}

long Timeline::step_of(size_t i) const { return k_of_.at(i); }

Targets Timeline::at(long k) const {
    const Seg *s = nullptr;
    for (const Seg &g : segs_)
        if (g.k0 <= k) s = &g;
    if (!s) return start_;
    const double r = s->n == 0 ? 1.0 : static_cast<double>(k - s->k0) / static_cast<double>(s->n);
    const double b = quintic(r);
    Targets t;
    for (int i = 0; i < 2; ++i) {
        t.x_m[i] = s->from.x_m[i] + (s->to.x_m[i] - s->from.x_m[i]) * b;
        t.f_n[i] = s->from.f_n[i] + (s->to.f_n[i] - s->from.f_n[i]) * b;
    }
    return t;
}

}  // namespace hc::sim
