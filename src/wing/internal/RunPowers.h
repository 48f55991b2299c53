#pragma once
// The rates of a scenario's energy balance, as a Simbody Measure: actuator
// power P_act = Σ τ θ̇ over the hinges, the power of the plate's loads
// P_load, and the modal damping dissipation rate D = Σ 2ζω η̇² [W]. The
// runner integrates them with Measure::Integrate, so that the work integrals
// are three continuous z states integrated by the same integrator as the
// motion, to its accuracy, at no realization of their own (they are
// evaluated inside the realizations the integrator makes anyway).
#include "flexfold/wing/FoldingWing.h"
#include "flexfold/wing/ScenarioSpec.h"

#include "SimTKcommon.h"

#include <vector>

namespace flexfold {
namespace internal {

/** (P_act, P_load, D) [W] at `s` (realized through Dynamics; through
 * Acceleration if a hinge is prescribed, whose torque is the motion's
 * generalized force). loadPoint: the point load's point made by the outer
 * plate (or null: evaluated from spec). */
SimTK::Vec3 calcRunPowers(const ScenarioSpec& spec, const FoldingWing& wing,
                          const std::vector<double>& omega_rad_s,
                          const FlexiblePlate::Point* loadPoint, const SimTK::State& s);

/** The Measure of calcRunPowers, for Measure_<Vec3>::Integrate. Its value
 * depends on Stage::Acceleration; the spec and wing must outlive it. */
class RunPowerMeasure : public SimTK::Measure_<SimTK::Vec3> {
public:
    class Implementation;
    RunPowerMeasure(SimTK::Subsystem& subsystem, const ScenarioSpec& spec, const FoldingWing& wing);
};

}  // namespace internal
}  // namespace flexfold
