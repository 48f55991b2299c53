#pragma once
/** @file
 * PlateValidityMonitor: is a FlexiblePlate's state inside the range of the
 * second-order (small deflection, moderate rotation) theory it implements?
 *
 * Three measures, each against a limit (docs/reference-models.md, 5.1:
 * FlexiblePlate's peak deflection departs from the geometrically exact one
 * by about a (|w|/L)² with a = 1.03, i.e. 1 % at |w|/L = 9.8 %, 10 % at 31 %):
 *  - deflection: r_w = max |w(x, y)| / L over the planform (L = span);
 *  - strain energy V = ½ ηᵀ K η, as the deflection ratio r_V of the first
 *    mode holding the same energy: r_V = sqrt(2 V / ω₁²) max|φ₁| / L (equal
 *    to r_w for a first-mode deflection, larger when the higher modes,
 *    stiffer and more curved, carry the energy);
 *  - foreshortening constraint error e (nonlinear fidelity): against U_ref,
 *    the largest in-plane foreshortening displacement of the first mode at
 *    the valid limit, i.e. the effect the theory adds over the linear one.
 *
 * Verdict: Valid when max(r_w, r_V) ≤ validDeflectionRatio and
 * e ≤ degradedConstraintRatio · U_ref; Invalid when max(r_w, r_V) >
 * invalidDeflectionRatio, e > invalidConstraintRatio · U_ref or a value is
 * not finite; Degraded otherwise. The linear fidelity has no foreshortening
 * at all (it misses the geometric stiffening at any amplitude); the same
 * deflection limits are applied to it. Rigid fidelity is always Valid.
 *
 * Call check() from any loop (it allocates only its message). Units SI.
 */
#include "flexfold/element/FlexiblePlate.h"

#include "SimTKsimbody.h"

#include <string>
#include <vector>

namespace flexfold {

enum class PlateValidityVerdict { Valid, Degraded, Invalid };
/** "valid", "degraded", "invalid". */
const char* toString(PlateValidityVerdict v);

struct PlateValidityLimits {
    /** max(r_w, r_V) up to which the state is Valid (1 % peak error). */
    double validDeflectionRatio = 0.098;
    /** max(r_w, r_V) above which it is Invalid (10 % peak error). */
    double invalidDeflectionRatio = 0.31;
    /** Constraint error / U_ref above which the state is Degraded, Invalid. */
    double degradedConstraintRatio = 0.01;
    double invalidConstraintRatio = 0.1;
    /** Throws std::invalid_argument naming a value that is not finite and
     * positive or out of order (valid < invalid, degraded < invalid). */
    void validate() const;
};

/** One check of a plate's state: plain values, a verdict and a message. */
struct PlateValidity {
    PlateValidityVerdict verdict = PlateValidityVerdict::Valid;
    /** One line naming the worst measure and what to do. */
    std::string message;
    double maxDeflection_m = 0;        ///< max |w| over the planform
    double deflectionRatio = 0;        ///< r_w = maxDeflection_m / span
    double strainEnergy_J = 0;         ///< V = ½ ηᵀ K η
    double energyDeflectionRatio = 0;  ///< r_V
    double constraintError_m = 0;      ///< largest foreshortening constraint error
    double constraintErrorRatio = 0;   ///< constraintError_m / U_ref
    /** a max(r_w, r_V)², the relative excess of the peak deflection over the
     * geometrically exact one measured in docs/reference-models.md 5.1
     * (nonlinear fidelity; 0 otherwise). */
    double estimatedPeakError = 0;
};

class PlateValidityMonitor {
public:
    /** Watches `plate` (which must outlive the monitor). Throws
     * std::invalid_argument for bad limits. */
    explicit PlateValidityMonitor(const FlexiblePlate& plate,
                                  const PlateValidityLimits& limits = PlateValidityLimits());
    /** The plate's validity in `state` (realised to at least Model stage). */
    PlateValidity check(const SimTK::State& state) const;

    const PlateValidityLimits& getLimits() const { return limits_; }
    /** U_ref [m] (0 unless nonlinear). */
    double getReferenceForeshortening_m() const { return uRef_; }

    /** Of two checks, the one with the worse verdict (ties: the larger
     * deflection measure), for keeping the worst over a run. */
    static const PlateValidity& worse(const PlateValidity& a, const PlateValidity& b);

private:
    const FlexiblePlate* plate_;
    PlateValidityLimits limits_;
    int n_ = 0, np_ = 0;
    double span_ = 0;
    std::vector<double> phi_;  // np × n, point-major
    double energyScale_ = 0;   // r_V = sqrt(V / energyScale_)
    double uRef_ = 0;
};

}  // namespace flexfold
