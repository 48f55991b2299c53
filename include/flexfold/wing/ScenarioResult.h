#pragma once
/** @file
 * What a scenario run returns and writes as OUT/summary.json.
 */
#include "flexfold/element/PlateValidity.h"
#include "flexfold/wing/ScenarioSpec.h"

#include <string>
#include <vector>

namespace flexfold {

struct ScenarioResult {
    bool complete = false;
    std::string failure;   ///< why it stopped early ("" if complete)
    double endTime_s = 0;  ///< last recorded time
    double wallTime_s = 0;
    int steps = 0;  ///< integrator steps taken
    /** realize(Acceleration) calls of the integration (SystemStepper), not
     * counting the sampler's one per report. */
    long realizations = 0;
    int rows = 0;  ///< CSV rows
    double maxAbsTipDeflection_m = 0, timeOfMaxTipDeflection_s = 0;
    double finalTipDeflection_m = 0;
    std::vector<double> finalAngles_deg;
    double initialEnergy_J = 0, finalEnergy_J = 0;
    double actuatorWork_J = 0;  ///< ∫ Σ τ θ̇ dt (hinge torques, servo, Motion)
    double loadWork_J = 0;      ///< ∫ power of the plate loads dt
    double dampingLoss_J = 0;   ///< ∫ Σ 2ζω η̇² dt
    /** E_final − E_0 − W_act − W_load + D_damp (0 up to the integrator
     * error: the work integrals are integrated with the motion; stops'
     * losses are in here too). */
    double energyResidual_J = 0;
    double energyScale_J = 0;  ///< for the relative residual: max(max |W(t)|, D, max KE + strain)
    /** The outer plate's worst validity over the samples (PlateValidity.h). */
    PlateValidity plateValidity;
    double timeOfWorstValidity_s = 0;
    /** The summary as JSON text. */
    std::string toJson(const ScenarioSpec& spec) const;
};

}  // namespace flexfold
