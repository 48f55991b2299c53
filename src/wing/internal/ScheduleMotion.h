#pragma once
// Private: a hinge (1-q mobilizer) that follows an AngleSchedule exactly
// (θ, θ̇, θ̈ prescribed at the position level), used by the folding wing's
// prescribed actuation and by the reference comparisons' segment chains.
#include "flexfold/wing/FoldingWing.h"

#include "SimTKsimbody.h"

#include <utility>

namespace flexfold {
namespace internal {

class ScheduleMotion : public SimTK::Motion::Custom::Implementation {
public:
    explicit ScheduleMotion(AngleSchedule s) : sched_(std::move(s)) {}
    Implementation* clone() const override { return new ScheduleMotion(*this); }
    SimTK::Motion::Level getLevel(const SimTK::State&) const override {
        return SimTK::Motion::Position;
    }
    void calcPrescribedPosition(const SimTK::State& s, int nq, SimTK::Real* q) const override {
        if (nq == 1) q[0] = sched_.getAngle(s.getTime());
    }
    void calcPrescribedPositionDot(const SimTK::State& s, int nq, SimTK::Real* qd) const override {
        if (nq == 1) qd[0] = sched_.getRate(s.getTime());
    }
    void calcPrescribedPositionDotDot(const SimTK::State& s, int nq,
                                      SimTK::Real* qdd) const override {
        if (nq == 1) qdd[0] = sched_.getAcceleration(s.getTime());
    }

private:
    AngleSchedule sched_;
};

}  // namespace internal
}  // namespace flexfold
