#include "references/internal/SpinupRun.h"

#include "util/Require.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace flexfold {
namespace internal {

std::vector<double> makeSpinupReportTimes(const SpinupOptions& o) {
    std::vector<double> times;
    const long nrep = long(std::ceil(o.duration_s / o.reportInterval_s - 1e-9));
    times.reserve(size_t(nrep) + 1);
    for (long k = 1; k <= nrep; ++k)
        times.push_back(std::min(o.duration_s, k * o.reportInterval_s));
    const double Ts = o.profile.spinupTime_s;
    if (Ts < o.duration_s) times.push_back(Ts);
    std::sort(times.begin(), times.end());
    times.erase(
        std::unique(times.begin(), times.end(),
                    [&](double a, double b) { return std::abs(a - b) <= 1e-9 * o.duration_s; }),
        times.end());
    return times;
}

namespace {

// The history, extremes and stop criteria of a spin-up, sample by sample.
class SpinupRecorder {
public:
    SpinupRecorder(const SpinupOptions& o, double firstFrequency_rad_s) : o_(o) {
        r_.firstFrequency_rad_s = firstFrequency_rad_s;
        r_.history.reserve(makeSpinupReportTimes(o).size() + 1);
    }
    void addInitial(const SpinupSample& smp) {
        r_.history.push_back(smp);
        r_.minTipDeflection_m = r_.maxTipDeflection_m = smp.tipDeflection_m;
    }
    // Records a report; false (with the reason) when the run must stop.
    bool add(const SpinupSample& smp) {
        const double L = o_.beam.length_m, Ts = o_.profile.spinupTime_s;
        const double w = smp.tipDeflection_m, tt = smp.t_s;
        if (!std::isfinite(w)) {
            r_.diverged = true;
            r_.stopReason = "the tip deflection is not finite at t = " + num(tt) + " s";
            return false;
        }
        r_.history.push_back(smp);
        if (std::abs(tt - Ts) <= 1e-9 * o_.duration_s) r_.tipDeflectionAtSpinupEnd_m = w;
        if (w < r_.minTipDeflection_m) {
            r_.minTipDeflection_m = w;
            r_.timeOfMin_s = tt;
        }
        if (w > r_.maxTipDeflection_m) {
            r_.maxTipDeflection_m = w;
            r_.timeOfMax_s = tt;
        }
        while (nextProgress_ <= 20 && tt >= o_.duration_s * nextProgress_ / 20.0 * (1 - 1e-12)) {
            char b[64];
            std::snprintf(b, sizeof b, "t = %.2f s of %g s", tt, o_.duration_s);
            o_.control.progress("spinup", o_.duration_s * nextProgress_ / 20.0, o_.duration_s, b);
            ++nextProgress_;
        }
        if (std::abs(w) > L) {
            r_.diverged = true;
            r_.stopReason = "|tip deflection| = " + num(std::abs(w)) +
                            " m exceeds the beam length " + num(L) + " m at t = " + num(tt) + " s";
            return false;
        }
        return true;
    }
    // Stops the run when a stop is requested; false then.
    bool checkStop(double t) {
        if (!o_.control.stopRequested()) return true;
        r_.interrupted = true;
        r_.stopReason = o_.control.stopReason() + " at t = " + num(t) + " s";
        return false;
    }
    void fail(double t, const std::exception& e) {
        r_.diverged = true;
        r_.stopReason = "integrator failure at t = " + num(t) + " s: " + e.what();
    }
    double lastTime() const { return r_.history.back().t_s; }
    SpinupResult finish(int numSteps) {
        r_.endTime_s = r_.history.back().t_s;
        r_.numSteps = numSteps;
        return std::move(r_);
    }

private:
    const SpinupOptions& o_;
    SpinupResult r_;
    int nextProgress_ = 1;  // reports at every 5% of the duration
};

}  // namespace

SpinupResult runSpinupLoop(const SpinupOptions& o, double firstFrequency_rad_s,
                           const SpinupStepper& m) {
    SpinupRecorder rec(o, firstFrequency_rad_s);
    rec.addInitial(m.sample());
    for (double t : makeSpinupReportTimes(o)) {
        if (!rec.checkStop(m.time())) break;
        try {
            m.advanceTo(t);
        } catch (const std::exception& e) {
            rec.fail(m.time(), e);
            break;
        }
        if (!rec.add(m.sample())) break;
    }
    return rec.finish(m.numSteps());
}

void advanceSystemTo(SystemStepper& stepper, double t, const std::string& what) {
    while (stepper.getTime() < t * (1 - 1e-14)) {
        stepper.stepTo(t);
        if (stepper.isSimulationOver() && stepper.getTime() < t * (1 - 1e-14))
            throw std::runtime_error(what +
                                     "the integrator stopped: " + stepper.getTerminationReason());
    }
}

ReportTimesReporter::ReportTimesReporter(std::vector<double> times_s,
                                         std::function<void(const SimTK::State&)> record)
    : times_(std::move(times_s)), record_(std::move(record)) {}

SimTK::Real ReportTimesReporter::getNextEventTime(const SimTK::State& state,
                                                  bool includeCurrentTime) const {
    // A report that ended a step within rounding of its time is not repeated.
    const double t = state.getTime(), tol = 1e-12 * std::max(1.0, std::abs(t));
    const auto next = includeCurrentTime ? std::lower_bound(times_.begin(), times_.end(), t - tol)
                                         : std::upper_bound(times_.begin(), times_.end(), t + tol);
    return next == times_.end() ? SimTK::Infinity : *next;
}

SpinupResult runSystemSpinup(const SpinupOptions& o, SimTK::MultibodySystem& system,
                             const std::function<SpinupSample(const SimTK::State&)>& sample,
                             const std::function<double(const SimTK::State&)>& firstFrequency) {
    std::vector<SpinupSample> reported;  // by the reporter, not yet recorded
    system.addEventReporter(new ReportTimesReporter(
        makeSpinupReportTimes(o), [&](const SimTK::State& s) { reported.push_back(sample(s)); }));
    const SimTK::State s = system.realizeTopology();
    SystemStepper stepper(system, o.integration);
    stepper.initialize(s);
    SpinupRecorder rec(o, firstFrequency(stepper.getState()));
    rec.addInitial(sample(stepper.getState()));
    // Return every few steps: the reports are checked for divergence (and
    // a stop request is seen) soon after they are made.
    stepper.setInternalStepLimit(20);
    const double T = o.duration_s;
    auto record = [&] {
        bool go = true;
        for (const SpinupSample& smp : reported)
            if (go) go = rec.add(smp);
        reported.clear();
        return go;
    };
    bool go = true;
    while (go && stepper.getTime() < T * (1 - 1e-14)) {
        go = rec.checkStop(stepper.getTime());
        if (!go) break;
        try {
            stepper.stepTo(T);
            if (stepper.isSimulationOver() && stepper.getTime() < T * (1 - 1e-14))
                throw std::runtime_error("the integrator stopped: " +
                                         stepper.getTerminationReason());
        } catch (const std::exception& e) {
            if (record()) rec.fail(stepper.getTime(), e);
            go = false;
            break;
        }
        go = record();
    }
    // The end, when the stepper did not report there.
    if (go && rec.lastTime() < T * (1 - 1e-12)) rec.add(sample(stepper.getState()));
    return rec.finish(int(stepper.getNumStepsTaken()));
}

}  // namespace internal
}  // namespace flexfold
