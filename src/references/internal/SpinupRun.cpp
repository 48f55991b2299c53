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

SpinupResult runSpinupLoop(const SpinupOptions& o, double firstFrequency_rad_s,
                           const SpinupStepper& m) {
    const double L = o.beam.length_m, Ts = o.profile.spinupTime_s;
    const std::vector<double> times = makeSpinupReportTimes(o);
    SpinupResult r;
    r.firstFrequency_rad_s = firstFrequency_rad_s;
    r.history.reserve(times.size() + 1);
    r.history.push_back(m.sample());
    r.minTipDeflection_m = r.maxTipDeflection_m = r.history[0].tipDeflection_m;
    int nextProgress = 1;  // reports at every 5% of the duration
    for (double t : times) {
        if (o.control.stopRequested()) {
            r.interrupted = true;
            r.stopReason = o.control.stopReason() + " at t = " + num(m.time()) + " s";
            break;
        }
        try {
            m.advanceTo(t);
        } catch (const std::exception& e) {
            r.diverged = true;
            r.stopReason = "integrator failure at t = " + num(m.time()) + " s: " + e.what();
            break;
        }
        const SpinupSample smp = m.sample();
        const double w = smp.tipDeflection_m, tt = smp.t_s;
        if (!std::isfinite(w)) {
            r.diverged = true;
            r.stopReason = "the tip deflection is not finite at t = " + num(tt) + " s";
            break;
        }
        r.history.push_back(smp);
        if (std::abs(tt - Ts) <= 1e-9 * o.duration_s) r.tipDeflectionAtSpinupEnd_m = w;
        if (w < r.minTipDeflection_m) {
            r.minTipDeflection_m = w;
            r.timeOfMin_s = tt;
        }
        if (w > r.maxTipDeflection_m) {
            r.maxTipDeflection_m = w;
            r.timeOfMax_s = tt;
        }
        while (nextProgress <= 20 && tt >= o.duration_s * nextProgress / 20.0 * (1 - 1e-12)) {
            char b[64];
            std::snprintf(b, sizeof b, "t = %.2f s of %g s", tt, o.duration_s);
            o.control.progress("spinup", o.duration_s * nextProgress / 20.0, o.duration_s, b);
            ++nextProgress;
        }
        if (std::abs(w) > L) {
            r.diverged = true;
            r.stopReason = "|tip deflection| = " + num(std::abs(w)) +
                           " m exceeds the beam length " + num(L) + " m at t = " + num(tt) + " s";
            break;
        }
    }
    r.endTime_s = r.history.back().t_s;
    r.numSteps = m.numSteps();
    return r;
}

}  // namespace internal
}  // namespace flexfold
