#pragma once
/** @file
 * The mode shapes of a frequencies-study case, posed for drawing: the
 * case's wing at its fold angle with the eigenvector of mode k (the plate's
 * Ritz amplitudes η and the hinge angles, signs kept, as the study wrote
 * them to case.json) applied at a displayed amplitude,
 *   q = q₀ + s v,  s = 0.12 a₂ / max(max_grid |Σᵢ φᵢ(x, y) vᵢ|, maxⱼ |v_θj| r),
 * with a₂ the outer span, φᵢ the Ritz modes on an 11 × 11 grid of the outer
 * plate and r the wing's whole span (the reach of a hinge rotation): the
 * largest displacement drawn is 12 % of the outer span. No GL: a renderer
 * draws getSystem() in the states this gives.
 *
 * Throws std::invalid_argument when the study is not a frequencies study,
 * the case's case.json is missing or unreadable, or a mode index is out of
 * range. Format of case.json: docs/studies.md.
 */
#include "flexfold/studies/Studies.h"

#include <memory>
#include <string>
#include <vector>

namespace flexfold {

class ModeShapePoses {
public:
    /** The modes of case `c` of `spec` from outDir/cases/<id>/case.json of
     * a finished run; builds the case's wing (a ScenarioRun). */
    ModeShapePoses(const StudySpec& spec, const StudyCase& c, const std::string& outDir);
    ~ModeShapePoses();
    ModeShapePoses(const ModeShapePoses&) = delete;
    ModeShapePoses& operator=(const ModeShapePoses&) = delete;

    /** Modes in case.json (0 for a case with no coordinates). */
    int getNumModes() const;
    /** Mode k's frequency [Hz] and λ (calcPlateLambda); 0 <= k < getNumModes(). */
    double getFrequency_Hz(int k) const;
    double getLambda(int k) const;
    /** The case's system and wing, to draw and to build plate surfaces on. */
    const SimTK::MultibodySystem& getSystem() const;
    const FoldingWing& getWing() const;

    /** The state of mode k posed as the file comment says (a copy of the
     * equilibrium state with the scaled shape), realized to Position. */
    SimTK::State calcPosedState(int k) const;

private:
    struct Mode {
        std::vector<double> eta, hinge_rad;
        double frequency_Hz = 0, lambda = 0;
    };
    const Mode& getMode(int k) const;

    std::unique_ptr<ScenarioRun> run_;
    SimTK::State equilibrium_;
    Fidelity fidelity_ = Fidelity::Nonlinear;
    double reach_m_ = 0;  // the wing's whole span
    std::vector<Mode> modes_;
};

}  // namespace flexfold
