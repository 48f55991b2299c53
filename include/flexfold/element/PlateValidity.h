#pragma once
/** @file
 * PlateValidityMonitor: is a FlexiblePlate's state inside the range of the
 * second-order (small deflection, moderate rotation) theory it implements?
 *
 * The limits are accuracy limits of the theory, not deflection limits of the
 * plate (docs/reference-models.md 5.1): the second-order foreshortening's
 * peak deflection departs from the geometrically exact one by about
 * a (|w|/L)² with a = 1.03, i.e. 1 % at a tip deflection of 9.8 % of the span
 * and 10 % at 31 % (README, compare-references limits). Measures:
 *  - deflection: r_w = max |w(x, y)| / L over the planform (L = span);
 *  - strain energy V = ½ ηᵀ K η, as the deflection ratio r_V of the first
 *    mode holding the same energy: r_V = sqrt(2 V / ω₁²) max|φ₁| / L (equal
 *    to r_w for a first-mode deflection, larger when the higher modes,
 *    stiffer and more curved, carry the energy: typically energy an
 *    integrator at too loose an accuracy put there);
 *  - foreshortening constraint error e (nonlinear fidelity): against U_ref,
 *    the largest in-plane foreshortening displacement of the first mode at
 *    the valid limit, i.e. the effect the theory adds over the linear one;
 *  - linear fidelity only, the stiffening it misses (docs/theory.md 1.5):
 *    with ω = (ω_x, ω_y, ω_z) the angular velocity of F in F and the first
 *    mode alone, ω₁²(ω) = ω₀² + [K_Ω]₁₁ with
 *    [K_Ω]₁₁ = −2(ω_y²+ω_z²)F₂ − 2(ω_x²+ω_z²)F₅ + 2ω_xω_y(F₃+F₄) − (ω_x²+ω_y²)
 *    for the nonlinear theory and −(ω_x²+ω_y²) (the centrifugal softening
 *    alone) for the linear fidelity; written ω₁² + k Ω² with Ω = |ω|, the
 *    slopes k_nl and k_lin (hinge-line spin: +0.193 and −1 for a beam). The
 *    measure is the relative error |ω₁,lin − ω₁,nl| / ω₁,nl (1 when the
 *    linear stiffness is gone). Needs the state at Velocity stage (else not
 *    computed); frame acceleration, ω̇ and gravity are not included.
 *
 * Verdict, with r = max(r_w, r_V): Invalid when a value is not finite,
 * r > invalidDeflectionRatio, e > invalidConstraintRatio · U_ref or the
 * linear frequency error > invalidLinearFrequencyError; else Degraded when
 * r > validDeflectionRatio, e > degradedConstraintRatio · U_ref or the
 * linear frequency error > degradedLinearFrequencyError; else Valid. Rigid
 * fidelity is always Valid.
 *
 * Given the previous check of the same plate, check() also tells whether
 * the modal coordinates jumped between the two checks without the dynamics:
 * for each mode i resolved by the interval Δt (ω_i Δt ≤ 0.5), the residual
 * of the trapezoidal rule |η_i − η_i,prev − ½(η̇_i + η̇_i,prev) Δt| against
 * the mode's amplitude sqrt(η_i² + (η̇_i/ω_i)²) (larger of the two checks);
 * above 0.25 (the rule's own error is below 1 % of the amplitude at
 * ω_i Δt = 0.5) the coordinates were written, not integrated. Only then does
 * an Invalid message suggest that the plate's q were set directly.
 *
 * Call check() from any loop (it allocates its message and η, η̇). Units SI.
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
    /** Linear fidelity: the relative error of its first frequency against
     * the nonlinear theory's in the rotating frame above which the state is
     * Degraded (1 %), Invalid (10 %). */
    double degradedLinearFrequencyError = 0.01;
    double invalidLinearFrequencyError = 0.1;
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

    double time_s = 0;                ///< the state's time
    std::vector<double> eta, etaDot;  ///< modal amplitudes and rates (for the next check)

    /** Stiffening the linear fidelity misses (computed for every elastic
     * fidelity when the state is at Velocity stage; judged for linear only). */
    bool spinChecked = false;
    SimTK::Vec3 w_FF = SimTK::Vec3(0);  ///< angular velocity of F in F [rad/s]
    double spinRate_rad_s = 0;          ///< Ω = |w_FF|
    double firstFrequency_rad_s = 0;    ///< ω₀ of the first mode at rest
    double spinSlopeLinear = 0;         ///< k_lin in ω₁² + k Ω² (0 at Ω = 0)
    double spinSlopeNonlinear = 0;      ///< k_nl
    double linearFrequencyError = 0;    ///< |ω₁,lin − ω₁,nl| / ω₁,nl

    /** Share of V in modes 2..n. */
    double higherModeEnergyFraction = 0;

    /** With a previous check: did η jump without the dynamics? jumpRatio is
     * the largest trapezoidal residual / amplitude over the resolved modes. */
    bool coordinatesJumped = false;
    double jumpRatio = 0;
    double previousTime_s = 0;
};

class PlateValidityMonitor {
public:
    /** Watches `plate` (which must outlive the monitor). Throws
     * std::invalid_argument for bad limits. */
    explicit PlateValidityMonitor(const FlexiblePlate& plate,
                                  const PlateValidityLimits& limits = PlateValidityLimits());
    /** The plate's validity in `state` (realised to at least Position
     * stage; the linear-fidelity stiffening check needs Velocity).
     * `previous`, a check of the same plate at an earlier time, enables the
     * test for coordinates written between the checks (throws
     * std::invalid_argument if it holds another number of modes). */
    /** Throws std::logic_error for a State realized below Model. */
    PlateValidity check(const SimTK::State& state, const PlateValidity* previous = nullptr) const;

    /** The verdict and message of measured values (a check's) against the
     * limits multiplied by `limitScale` (> 0; 0.8 gives the release limits
     * of a hysteresis, PlateWatch.h). The measures are copied unchanged. */
    PlateValidity classify(const PlateValidity& measured, double limitScale = 1.0) const;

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
    // First mode's integrals for the rotating-frame stiffness (F₂, F₃+F₄, F₅, M, K).
    double f2_ = 0, f34_ = 0, f5_ = 0, m11_ = 1, k11_ = 0;
    std::vector<double> omega_;   // ω_i
    std::vector<double> maxPhi_;  // max |φ_i| over the grid
};

}  // namespace flexfold
