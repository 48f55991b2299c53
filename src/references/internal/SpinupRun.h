#pragma once
// The parts of a Kane-Ryan-Banerjee spin-up run that every model shares
// (FlexiblePlate in SpinStudies.cpp, the direct model, the rigid-segment
// plate): the hub schedule θ(t) as a Simbody Motion, the report times, and
// the loop that steps to each report, records the tip deflection and stops
// on divergence. Internal to the library.
#include "flexfold/references/KaneSpinup.h"

#include "SimTKsimbody.h"

#include <functional>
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

}  // namespace internal
}  // namespace flexfold
