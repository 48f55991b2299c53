#include "flexfold/element/PlateWatch.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>

namespace flexfold {

namespace {
std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}

double checkedInterval(double interval_s) {
    if (!(std::isfinite(interval_s) && interval_s > 0))
        throw std::invalid_argument("watchPlates: interval_s = " + num(interval_s) +
                                    " s must be finite and > 0");
    return interval_s;
}

double checkedRelease(double f) {
    if (!(std::isfinite(f) && f > 0 && f <= 1))
        throw std::invalid_argument("PlateValidityTracker: releaseFactor = " + num(f) +
                                    " must be in (0, 1] (1: no hysteresis)");
    return f;
}
}  // namespace

// -------------------------------------------------------------- tracker ----

PlateValidityTracker::PlateValidityTracker(const FlexiblePlate& plate,
                                           const PlateValidityLimits& limits, double releaseFactor)
    : plate_(&plate), monitor_(plate, limits), release_(checkedRelease(releaseFactor)) {}

void PlateValidityTracker::reset() {
    current_ = worst_ = PlateValidity();
    tWorst_ = 0;
    changes_ = checks_ = 0;
}

bool PlateValidityTracker::update(const SimTK::State& state) {
    const PlateValidity raw = monitor_.check(state, checks_ > 0 ? &current_ : nullptr);
    const PlateValidityVerdict held = current_.verdict;
    PlateValidity next = raw;
    if (int(raw.verdict) < int(held)) {
        // Better at the limits: improve only as far as the release limits allow.
        PlateValidity released = monitor_.classify(raw, release_);
        if (int(released.verdict) > int(raw.verdict)) {
            const PlateValidityVerdict v =
                int(released.verdict) < int(held) ? released.verdict : held;
            released.verdict = v;
            released.message += " (kept " + std::string(toString(v)) +
                                " until the measures fall below " + num(release_) +
                                " x the limits)";
            next = std::move(released);
        }
    }
    if (checks_ == 0 || &PlateValidityMonitor::worse(worst_, raw) == &raw) {
        worst_ = raw;
        tWorst_ = raw.time_s;
    }
    const bool changed = next.verdict != held;
    current_ = std::move(next);
    ++checks_;
    if (changed) ++changes_;
    return changed;
}

// ---------------------------------------------------------------- watch ----

PlateWatch::PlateWatch(const SimTK::MultibodySystem& system,
                       const std::vector<const FlexiblePlate*>& plates,
                       const PlateWatchOptions& options)
    : SimTK::PeriodicEventHandler(checkedInterval(options.interval_s)),
      system_(&system),
      options_(options) {
    if (plates.empty()) throw std::invalid_argument("watchPlates: the list of plates is empty");
    if (options.stopAt == PlateValidityVerdict::Valid)
        throw std::invalid_argument(
            "watchPlates: stopAt = valid would stop every run; use degraded or invalid");
    for (size_t i = 0; i < plates.size(); ++i) {
        if (!plates[i])
            throw std::invalid_argument("watchPlates: plate " + std::to_string(i) + " is null");
        if (!plates[i]->getFrame().getMatterSubsystem().getSystem().isSameSystem(system))
            throw std::invalid_argument("watchPlates: plate " + std::to_string(i) +
                                        " belongs to another System");
        trackers_.emplace_back(*plates[i], options.limits, options.releaseFactor);
    }
}

const PlateValidityTracker& PlateWatch::getTracker(int plate) const {
    if (plate < 0 || plate >= getNumPlates())
        throw std::invalid_argument("PlateWatch::getTracker: plate " + std::to_string(plate) +
                                    " is outside [0, " + std::to_string(getNumPlates()) + ")");
    return trackers_[size_t(plate)];
}

void PlateWatch::handleEvent(SimTK::State& state, SimTK::Real, bool& shouldTerminate) const {
    const double t = state.getTime();
    if (t < lastTime_) {  // a new run from an earlier time
        for (PlateValidityTracker& k : trackers_) k.reset();
        reports_ = 0;
        stopped_ = false;
        stopMessage_.clear();
    }
    lastTime_ = t;
    system_->realize(state, SimTK::Stage::Velocity);
    for (size_t i = 0; i < trackers_.size(); ++i) {
        PlateValidityTracker& k = trackers_[i];
        const PlateValidityVerdict before = k.getCurrent().verdict;
        if (!k.update(state)) continue;
        const PlateValidity& v = k.getCurrent();
        ++reports_;
        if (options_.onChange) {
            PlateWatchEvent e;
            e.plate = &k.getPlate();
            e.plateIndex = int(i);
            e.time_s = t;
            e.previous = before;
            e.verdict = v.verdict;
            e.message = v.message;
            e.validity = &v;
            options_.onChange(e);
        } else if (!options_.silent) {
            std::ostream& os = options_.warnings ? *options_.warnings : std::cerr;
            os << "flexfold::PlateWatch: plate " << i << " at t = " << num(t)
               << " s: " << toString(before) << " -> " << toString(v.verdict) << ": " << v.message
               << '\n';
        }
        if (options_.policy == PlateWatchPolicy::Stop && !stopped_ &&
            int(v.verdict) >= int(options_.stopAt)) {
            stopped_ = true;
            stopTime_ = t;
            stopMessage_ = "flexfold::PlateWatch stopped the run at t = " + num(t) + " s: plate " +
                           std::to_string(i) + " is " + toString(v.verdict) + ": " + v.message;
        }
    }
    if (stopped_) shouldTerminate = true;
}

PlateWatch& watchPlates(SimTK::MultibodySystem& system,
                        const std::vector<const FlexiblePlate*>& plates,
                        const PlateWatchOptions& options) {
    if (system.systemTopologyHasBeenRealized())
        throw std::invalid_argument(
            "watchPlates: the System's topology is already realized; add the watch before "
            "realizeTopology() (Simbody adds no event handler after it)");
    auto* watch = new PlateWatch(system, plates, options);  // the System adopts it
    system.addEventHandler(watch);
    return *watch;
}

PlateWatch& watchPlates(SimTK::MultibodySystem& system, const FlexiblePlate& plate,
                        const PlateWatchOptions& options) {
    return watchPlates(system, std::vector<const FlexiblePlate*>{&plate}, options);
}

}  // namespace flexfold
