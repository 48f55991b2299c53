#pragma once
// The parts of a Kane-Ryan-Banerjee spin-up run that every model shares
// (FlexiblePlate in SpinStudies.cpp, the direct model, the rigid-segment
// plate): the hub schedule θ(t) as a Simbody Motion, the report times, and
// the loop that steps to each report, records the tip deflection and stops
// on divergence. Internal to the library.
#include "flexfold/integration/SystemStepper.h"
#include "flexfold/references/KaneSpinup.h"

#include "SimTKsimbody.h"

#include <functional>
#include <string>
#include <vector>

namespace flexfold {
namespace internal {

/** The hub angle θ(t) of a SpinupProfile, prescribed exactly at position,
 * rate and acceleration (Motion::Custom). */
class PrescribedSpinupMotion : public SimTK::Motion::Custom::Implementation {
public:
    explicit PrescribedSpinupMotion(const SpinupProfile& profile) : profile_(profile) {}
    Implementation* clone() const override { return new PrescribedSpinupMotion(*this); }
    SimTK::Motion::Level getLevel(const SimTK::State&) const override {
        return SimTK::Motion::Position;
    }
    void calcPrescribedPosition(const SimTK::State& s, int nq, SimTK::Real* q) const override {
        if (nq > 0) q[0] = profile_.angle(s.getTime());
    }
    void calcPrescribedPositionDot(const SimTK::State& s, int nq, SimTK::Real* qd) const override {
        if (nq > 0) qd[0] = profile_.rate(s.getTime());
    }
    void calcPrescribedPositionDotDot(const SimTK::State& s, int nq,
                                      SimTK::Real* qdd) const override {
        if (nq > 0) qdd[0] = profile_.acceleration(s.getTime());
    }

private:
    SpinupProfile profile_;
};

/** The report times of a spin-up: the regular grid of options.reportInterval_s
 * up to the duration, plus the end of the spin-up T_s when it falls inside. */
std::vector<double> makeSpinupReportTimes(const SpinupOptions& options);

/** What a model supplies to runSpinupLoop. */
struct SpinupStepper {
    /** Advance the model to time t [s]; throw std::exception on failure. */
    std::function<void(double t)> advanceTo;
    /** The model's current time [s]. */
    std::function<double()> time;
    /** The sample at the current time (t, tip deflection, hub angle, rate). */
    std::function<SpinupSample()> sample;
    /** Steps taken so far. */
    std::function<int()> numSteps;
};

/** Steps to every report time, records the history and the extremes, and
 * stops (result.diverged, with the reason) when the integrator fails, the tip
 * deflection is not finite or |w| exceeds the beam length. Calls
 * options.progress after each report. */
SpinupResult runSpinupLoop(const SpinupOptions& options, double firstFrequency_rad_s,
                           const SpinupStepper& stepper);

/** Advances an initialized SystemStepper to t [s] (SystemStepper::stepTo may
 * return earlier); throws std::runtime_error, prefixed by `what`, when the
 * simulation ends before t. */
void advanceSystemTo(SystemStepper& stepper, double t_s, const std::string& what);

/** Calls record(state) at each of the given report times (ascending, > the
 * initial time), on the states the stepper interpolates there, so that
 * reports do not cut the steps. Add it to the System before its topology is
 * realized. */
class ReportTimesReporter : public SimTK::ScheduledEventReporter {
public:
    ReportTimesReporter(std::vector<double> times_s,
                        std::function<void(const SimTK::State&)> record);
    SimTK::Real getNextEventTime(const SimTK::State& state, bool includeCurrentTime) const override;
    void handleEvent(const SimTK::State& state) const override { record_(state); }

private:
    std::vector<double> times_;
    std::function<void(const SimTK::State&)> record_;
};

/** The sample of a Simbody spin-up: the tip deflection of `plate` (any
 * model with calcDeflection(state, x, y)) at (x_m, y_m), the tip (L, c/2), and the hub's
 * angle and rate. The plate and hub must outlive the returned function. */
template <class Plate>
std::function<SpinupSample(const SimTK::State&)> makeSpinupSample(
    const Plate& plate, const SimTK::MobilizedBody::Pin& hub, double x_m, double y_m) {
    return [&plate, &hub, x_m, y_m](const SimTK::State& st) {
        SpinupSample smp;
        smp.t_s = st.getTime();
        smp.tipDeflection_m = plate.calcDeflection(st, x_m, y_m);
        smp.hubAngle_rad = hub.getAngle(st);
        smp.hubRate_rad_s = hub.getRate(st);
        return smp;
    };
}

/** The spin-up of a Simbody model on `system` (its topology not yet
 * realized): records sample(state) at the report times, integrates with a
 * SystemStepper of options.integration from the default state, and stops as
 * runSpinupLoop does. firstFrequency(initial state) gives the result's ω1. */
SpinupResult runSystemSpinup(const SpinupOptions& options, SimTK::MultibodySystem& system,
                             const std::function<SpinupSample(const SimTK::State&)>& sample,
                             const std::function<double(const SimTK::State&)>& firstFrequency);

}  // namespace internal
}  // namespace flexfold
