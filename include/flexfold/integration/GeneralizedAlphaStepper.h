#pragma once
/** @file
 * GeneralizedAlphaStepper: an implicit, second-order time stepper with
 * controllable high-frequency dissipation for any Simbody System, built on
 * the System API only (realize, prescribe, projectQ/projectU, the scheduled
 * event and report calls), so it works for a user's own MultibodySystem.
 *
 * The scheme (Chung & Hulbert, J. Appl. Mech. 60 (1993) 371; in the form of
 * Arnold & Bruls, Multibody Syst. Dyn. 18 (2007) 185, with the constraints
 * kept by Simbody's index-1 accelerations and a projection after each step).
 * With u̇ = f(t, q, u) the constrained accelerations of realize(Acceleration)
 * and an auxiliary acceleration a, one step of size h solves for u̇ₙ₊₁:
 *
 *     (1 − αm) aₙ₊₁ + αm aₙ = (1 − αf) u̇ₙ₊₁ + αf u̇ₙ
 *     uₙ₊₁ = uₙ + h (1 − γ) aₙ + h γ aₙ₊₁
 *     qₙ₊₁ = qₙ + h N(qₙ) [uₙ + h (½ − β) aₙ + h β aₙ₊₁] + ½ h² Ṅ(qₙ) uₙ
 *     u̇ₙ₊₁ = f(tₙ₊₁, qₙ₊₁, uₙ₊₁)
 *
 * with αm = (2ρ∞ − 1)/(ρ∞ + 1), αf = ρ∞/(ρ∞ + 1), γ = ½ + αf − αm,
 * β = ¼ (γ + ½)², ρ∞ ∈ [0, 1] the spectral radius at infinite frequency
 * (ρ∞ = 1: the trapezoidal rule, no numerical dissipation; ρ∞ = 0: the
 * largest dissipation of the family, asymptotic annihilation). Second order
 * for every ρ∞. Auxiliary z variables (ż = g) use the velocity-level update.
 *
 * Newton: modified Newton with the iteration matrix
 * I − h γ′ ∂f/∂u − h² β′ (∂f/∂q) N, γ′ = γ (1 − αf)/(1 − αm),
 * β′ = β (1 − αf)/(1 − αm); ∂f/∂u and (∂f/∂q) N are forward differences of
 * f (one realization per u and per q direction), kept over many steps and
 * refreshed only when the iteration converges slowly or fails; a change of
 * h only refactors (LU). Prescribed q and u (Motion) are applied before every
 * evaluation.
 *
 * Error control: the local error of the positions is estimated as
 * h² |β − 1/6| |aₙ₊₁ − aₙ| (Zienkiewicz & Xie), in u units weighted by the
 * State's u weights, max norm over the free u; a step is accepted when the
 * estimate is at most the accuracy, and the next h follows from it (local
 * order 3). After each accepted step q and u are projected onto the
 * constraint manifold (System::projectQ/projectU, local, to the constraint
 * tolerance), as Simbody's own integrators do.
 *
 * Evaluations: by default (setUseFastAccelerations) Newton's and the
 * Jacobian's evaluations of f realize only Dynamics and take u̇ from
 * Simbody's operators with a factor of G M⁻¹ Gᵀ kept across iterations and
 * steps, the multipliers refined until G u̇ = b holds to round-off (every
 * constraint of the System; prescribed u̇ kept); the accepted state is
 * realized through Acceleration only where something reads it (reports at
 * its time, event handlers, the return of stepTo()). A System with z (whose
 * ż Simbody computes at realize(Acceleration)), with auto-update discrete
 * variables, with redundant constraints, or not a MultibodySystem keeps a
 * realize(Acceleration) per evaluation.
 *
 * Stops: a stepTo() ends exactly at its final time and at every scheduled
 * event (System::handleEvents); scheduled reports (EventReporter, e.g.
 * PeriodicEventReporter) are given an interpolated state (cubic Hermite in
 * q and u, prescribed, projected, realized through Velocity: a reporter
 * that needs accelerations realizes them) unless interpolation
 * is switched off, then the step ends exactly at each report. Triggered
 * events (witness functions) are not localized: a System that has event
 * triggers is refused by initialize().
 *
 * State: every step starts from the whole accepted State, not only its t, q,
 * u and z: discrete variables that event handlers change (a sample-and-hold
 * controller, a parameter switched mid-run, a force disabled, a lock), the
 * auto-update discrete variables of Simbody's Measures (Delay, Minimum,
 * Maximum: swapped with their update values at the start of each step, as
 * Simbody's integrators do) and the cache entries that go with them. An
 * interpolated report sees the discrete state in force during its step.
 *
 * Units: time in the System's units (s); the accuracy and tolerances are
 * dimensionless in the State's weights (as Simbody's Integrator). Every
 * setter throws std::invalid_argument naming the value when it is out of
 * range; the steppers's queries before initialize() throw std::logic_error.
 */
#include "SimTKcommon.h"

#include <memory>
#include <string>

namespace flexfold {

class GeneralizedAlphaStepper {
public:
    /** How a stepTo() ended. */
    enum class Status { ReachedFinalTime, ReachedStepLimit, Terminated };

    /** The System must outlive the stepper (it is not copied). */
    explicit GeneralizedAlphaStepper(const SimTK::System& system);
    ~GeneralizedAlphaStepper();
    GeneralizedAlphaStepper(const GeneralizedAlphaStepper&) = delete;
    GeneralizedAlphaStepper& operator=(const GeneralizedAlphaStepper&) = delete;

    /** Spectral radius at infinite frequency ρ∞, in [0, 1]; default 0.8. */
    void setSpectralRadius(double rhoInf);
    /** Local error allowed per step (in the State's weights), in
     * (0, 1]; default 1e-4. */
    void setAccuracy(double accuracy);
    /** Constraint projection tolerance, in [0, 1]; 0 (default): = accuracy. */
    void setConstraintTolerance(double tolerance);
    /** Every step of size h > 0 [s] (no error control; a step before a stop
     * may be shorter). Without this call steps are error-controlled. */
    void setFixedStepSize(double h_s);
    /** First step [s] (> 0); without this call 1e-4 s, grown by the error
     * control. */
    void setInitialStepSize(double h_s);
    /** Largest step [s] (> 0); without this call unlimited. */
    void setMaximumStepSize(double h_s);
    /** Smallest step [s] (≥ 0; default 1e-12) below which a failed step
     * ends the run with an exception. */
    void setMinimumStepSize(double h_s);
    /** Newton stops when the state change of an iteration is below this
     * fraction of the accuracy (weighted, max norm); in (0, 1], default 0.1. */
    void setNewtonTolerance(double fractionOfAccuracy);
    /** Newton iterations per step attempt, 1..100; default 6. */
    void setMaxNewtonIterations(int n);
    /** Steps per stepTo() call before it returns ReachedStepLimit
     * (so a caller can check for interrupts); 0 (default): no limit. */
    void setInternalStepLimit(int n);
    /** Reports from interpolated states (default true), or end a step at
     * each report time. */
    void setAllowInterpolation(bool allow);
    /** Constrained accelerations of Newton's and the Jacobian's evaluations
     * from Simbody's operators (the accelerations ignoring constraints, G,
     * Gᵀ, M⁻¹ and a factor of G M⁻¹ Gᵀ kept across iterations and steps,
     * the multipliers refined to round-off) instead of realize(Acceleration),
     * where the System allows it (see docs/integration.md, section 7);
     * default true. false: every evaluation realizes Acceleration. */
    void setUseFastAccelerations(bool use);

    double getSpectralRadius() const;
    double getAccuracy() const;

    /** Copies the State (realized to Model at least), applies prescribed
     * motion, projects it onto the constraints, realizes Acceleration,
     * handles Initialization events and the reports due at its time. Resets
     * the statistics. Throws std::invalid_argument for a System with
     * triggered events or a State whose constraints cannot be satisfied. */
    void initialize(const SimTK::State& initial);
    /** Continues a run from a State another method's step ended with (the
     * automatic choice of SystemStepper hands a run over this way): as
     * initialize(), but no Initialization events, no reports at its time
     * (both were the other method's), no first swap of the auto-update
     * discrete variables, and the statistics keep counting. The first step
     * tries the size given to setInitialStepSize(). */
    void resume(const SimTK::State& state);

    /** Advances to tFinal [s] (≥ getTime()), ending exactly there. Throws
     * std::runtime_error when a step fails at the minimum step size. */
    Status stepTo(double tFinal);

    /** The current State (realized through Acceleration). */
    const SimTK::State& getState() const;
    double getTime() const;
    /** The step size the next step will try [s]. */
    double getPredictedNextStepSize() const;
    bool isSimulationOver() const;

    long getNumStepsTaken() const;      ///< accepted steps
    long getNumStepsAttempted() const;  ///< accepted + rejected
    long getNumErrorTestFailures() const;
    long getNumConvergenceFailures() const;
    long getNumNewtonIterations() const;  ///< over all attempts
    long getNumJacobianEvaluations() const;
    long getNumFactorizations() const;
    /** realize(Acceleration) calls by the stepper (Newton, Jacobians,
     * projections, the accepted state where it is read); the fast path's
     * evaluations are counted by getNumFastEvaluations(). */
    long getNumRealizations() const;
    /** Reports given an interpolated state. */
    long getNumInterpolatedReports() const;
    long getNumProjections() const;  ///< projectQ/projectU calls that changed the state
    /** Evaluations of the accelerations by the fast path (not counted in
     * getNumRealizations()). */
    long getNumFastEvaluations() const;
    /** Factorizations of G M⁻¹ Gᵀ by the fast path. */
    long getNumConstraintFactorizations() const;
    /** Whether the fast path is in use for the System given to
     * initialize() (it needs a MultibodySystem, no z, no auto-update
     * discrete variables, and a G M⁻¹ Gᵀ of full rank). */
    bool isUsingFastAccelerations() const;
    /** The largest |λ| [1/s] of the linearized dynamics at the state of the
     * last Jacobian (the eigenvalues of ∂(q̇, u̇, ż)/∂(q, u, z) built from the
     * Jacobian Newton uses, up to 400 states; power iteration beyond): the
     * stiffness that bounds an explicit method's stable step. A mode of
     * natural circular frequency ω, damped or not, gives ω. 0 before the
     * first Jacobian. */
    double estimateLargestEigenvalueMagnitude() const;
    /** estimateLargestEigenvalueMagnitude() at the current State: computes
     * the Jacobian there first if the stepper has none since initialize() or
     * resume() (m + nu evaluations, counted; the step that follows uses it). */
    double measureStiffness();

private:
    void start(const SimTK::State& state, bool fresh);
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace flexfold
