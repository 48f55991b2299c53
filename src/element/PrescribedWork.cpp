#include "flexfold/element/PrescribedWork.h"

#include "SimTKcommon/internal/MeasureImplementation.h"

#include <stdexcept>

namespace flexfold {

using namespace SimTK;

namespace {

// The power of the Motions (motion = true) or of the Constraints.
class PowerMeasure : public Measure_<Real> {
public:
    class Implementation : public Measure_<Real>::Implementation {
    public:
        Implementation(const SimbodyMatterSubsystem& matter, bool motion)
            : Measure_<Real>::Implementation(0.0, 1), matter_(matter), motion_(motion) {}
        Implementation* cloneVirtual() const override { return new Implementation(*this); }
        int getNumTimeDerivativesVirtual() const override { return 0; }
        Stage getDependsOnStageVirtual(int) const override { return Stage::Acceleration; }
        void calcCachedValueVirtual(const State& s, int, Real& value) const override {
            value = motion_ ? matter_.calcMotionPower(s) : matter_.calcConstraintPower(s);
        }

    private:
        const SimbodyMatterSubsystem& matter_;
        bool motion_;
    };
    PowerMeasure(Subsystem& sub, const SimbodyMatterSubsystem& matter, bool motion)
        : Measure_<Real>(sub, new Implementation(matter, motion), AbstractMeasure::SetHandle()) {}
};

}  // namespace

PrescribedWorkMeasures addPrescribedWorkMeasures(GeneralForceSubsystem& forces) {
    if (!forces.isInSystem())
        throw std::invalid_argument(
            "addPrescribedWorkMeasures: the force subsystem is not part of a MultibodySystem");
    const SimbodyMatterSubsystem& matter = forces.getMultibodySystem().getMatterSubsystem();
    PrescribedWorkMeasures m;
    m.motionPower = PowerMeasure(forces, matter, true);
    m.constraintPower = PowerMeasure(forces, matter, false);
    const Measure::Zero zero(forces);
    m.motionWork = Measure::Integrate(forces, m.motionPower, zero);
    m.constraintWork = Measure::Integrate(forces, m.constraintPower, zero);
    return m;
}

}  // namespace flexfold
