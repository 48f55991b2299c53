#pragma once
/** @file
 * SystemStepper: one interface over the ways this project advances a Simbody
 * System in time: Simbody's integrators driven by a SimTK::TimeStepper
 * (RungeKuttaMerson, RungeKutta3, RungeKuttaFeldberg, CPodes BDF/Newton,
 * Verlet) and the project's GeneralizedAlphaStepper (implicit, second order,
 * spectral radius rho_inf; see GeneralizedAlphaStepper.h). Both handle the
 * System's scheduled reports and events, prescribed motion and constraint
 * projection; the choice is a run setting (the scenario's [integrator]
 * table, docs/file-formats.md).
 *
 * Every method carries the whole State from step to step (discrete
 * variables set by event handlers, auto-update variables of Measures), except
 * that Simbody's CPodes integrator swaps auto-update discrete variables only
 * between its calls, not at its internal steps, so a Measure::Delay or
 * Maximum comes out wrong: initialize() refuses "cpodes" for a System that has
 * any (std::invalid_argument naming how many and the methods that can).
 *
 * "auto", the default, chooses between RK-Merson (explicit, fourth order:
 * cheap where the step is held by the accuracy of a large smooth motion) and
 * generalized-alpha (implicit: cheap where the step of an explicit method is
 * held by the stability of stiff, barely excited plate modes) by measuring
 * both on the run itself: RK-Merson starts; after a short probe of each
 * (RK-Merson 8 steps' warm-up and 16 measured, generalized-alpha 24 and 24,
 * since it restarts with short steps) the one with the lower cost per
 * simulated second continues; once it has spent 16 times what the other's
 * probe cost (32, 64, ... up to 256 times while the probes confirm it, so the
 * probes cost at most 1/16 of a run), or has covered 8 times the simulated
 * time of the other's probe and spent 16 times its cost, the other is probed
 * again and takes over if it is 1.2x cheaper, so the choice follows the
 * motion. RK-Merson's steps are capped at 0.9 of its stability limit
 * (h |λ| = 3.46) for the stiffest |λ| of the linearized dynamics, measured
 * from generalized-alpha's Jacobian before the first step and at every
 * hand-over from generalized-alpha, so a loose accuracy cannot take it past
 * stability (its RMS error estimate lets a few stiff plate states grow
 * unseen). Cost is counted, not timed: evaluations of
 * the accelerations (realizations, Newton-matrix factorizations, 0.6 per
 * fast-path evaluation), so a run is reproducible on any machine load.
 * Generalized-alpha runs at accuracy / 100: at equal accuracy its error is
 * 13-2000x RK-Merson's on the models measured, at accuracy / 100 3-21x
 * (docs/integration.md section 9), so the accuracy keeps about the meaning
 * it has for RK-Merson, Simbody's default. A hand-over
 * continues from the last step's State (GeneralizedAlphaStepper::resume, or
 * Simbody's Integrator::reinitialize), never at an interpolated state or at a
 * report or event due at that instant that the holding method has not
 * given yet, so no report or event is repeated or
 * lost and the whole State (discrete variables, Measures) carries over. A
 * System with event triggers runs RK-Merson only; if generalized-alpha fails,
 * RK-Merson takes over for good (getAutomaticChoiceNote() says why).
 * getMethodHistory() lists what ran when.
 *
 * The accuracy means what each method means by it: Simbody's integrators
 * control a local error estimate of every state variable per step;
 * generalized-alpha controls the local position error
 * h² |β − 1/6| |Δa| (GeneralizedAlphaStepper.h). Equal accuracies are
 * therefore not equal errors: bench/IntegrationBench.cpp measures error
 * against cost for each method.
 */
#include "SimTKcommon.h"

#include <memory>
#include <string>
#include <vector>

namespace flexfold {

struct IntegrationOptions {
    /** "auto" (the default: RK-Merson or generalized-alpha, whichever the
     * run's measured cost favours, switching as the motion changes; see
     * SystemStepper), or a fixed method: "rk-merson", "rk3", "rk-feldberg",
     * "cpodes", "verlet", "generalized-alpha". */
    std::string method = "auto";
    double accuracy = 1e-6;          ///< (0, 1]
    double constraintTolerance = 0;  ///< [0, 1]; 0: = accuracy
    double maxStep_s = 0;            ///< largest step [s], ≥ 0; 0: unlimited
    double spectralRadius = 0.8;     ///< generalized-alpha only: rho_inf in [0, 1]
    /** true: a scheduled report between two steps gets an interpolated State
     * (the steps ignore the report times); false: every step that reaches a
     * report time ends there, so a report sees a state the method computed
     * (realized through Acceleration, at the cost of shorter steps). */
    bool interpolateReports = true;
    /** generalized-alpha only: Newton's and the Jacobian's evaluations take
     * the constrained accelerations from Simbody's operators with a kept
     * factor of G M⁻¹ Gᵀ instead of realize(Acceleration) where the System
     * allows it (GeneralizedAlphaStepper::setUseFastAccelerations); false:
     * every evaluation realizes Acceleration (for comparison). */
    bool fastAccelerations = true;
    /** Throws std::invalid_argument naming the bad value and its range. */
    void validate() const;
    /** For reports: "rk-merson at accuracy 1e-06", "generalized-alpha
     * (rho_inf 0.8) at accuracy 1e-06". */
    std::string describe() const;
    /** Default options of `method` (the accuracy 1e-6 of every method);
     * throws std::invalid_argument naming an unknown method and the known
     * ones. */
    static IntegrationOptions forMethod(const std::string& method);
};

/** The method names IntegrationOptions::method accepts, in a fixed order. */
const std::vector<std::string>& integrationMethodNames();

class SystemStepper {
public:
    /** Validates the options (std::invalid_argument). The System must
     * outlive the stepper. */
    SystemStepper(const SimTK::System& system, const IntegrationOptions& options);
    ~SystemStepper();
    SystemStepper(const SystemStepper&) = delete;
    SystemStepper& operator=(const SystemStepper&) = delete;

    /** Steps per stepTo() call before it returns (so that a caller can
     * check for interrupts); 0: none. */
    void setInternalStepLimit(int steps);

    /** Prepares the initial state (prescribed motion, constraint
     * projection, initialization events, reports at its time). */
    void initialize(const SimTK::State& initial);
    /** Advances towards t [s]; may return earlier (a step limit, a
     * significant report), so call it until getTime() reaches t or
     * isSimulationOver(). */
    void stepTo(double t_s);

    double getTime() const;
    const SimTK::State& getState() const;
    bool isSimulationOver() const;
    /** Why the simulation ended early ("" while it has not). */
    std::string getTerminationReason() const;

    long getNumStepsTaken() const;
    /** Evaluations of the accelerations by the integration:
     * realize(Acceleration) calls, plus generalized-alpha's fast-path
     * evaluations (not counting a caller's own realizations). */
    long getNumRealizations() const;
    /** Constraint projections that changed the state. */
    long getNumProjections() const;
    const IntegrationOptions& getOptions() const;

    /** A stretch of the run integrated by one method. */
    struct MethodSegment {
        std::string method;  ///< "rk-merson", "generalized-alpha", ...
        /** "only" (a fixed method, or auto without generalized-alpha),
         * "probe" (auto measuring a method's cost), "chosen" (auto running
         * the cheaper one), "fallback" (after generalized-alpha failed). */
        std::string role;
        double start_s = 0, end_s = 0;
        long steps = 0;
        /** Cost in evaluations of the accelerations (auto's unit: a
         * realization, a Newton-matrix factorization, or 0.6 of a fast-path
         * evaluation; a fixed method: its realizations). */
        double evaluations = 0;
        long steps0_ = 0;       ///< internal: counters at the start
        double cost0_ = 0;
    };
    /** The method that takes the next step ("auto" resolves to the one in use). */
    std::string getMethodInUse() const;
    /** Every stretch since initialize(), the last one up to getTime(). */
    std::vector<MethodSegment> getMethodHistory() const;
    /** Hand-overs from one method to another (auto only; 0 otherwise). */
    int getNumMethodSwitches() const;
    /** auto: "" or why generalized-alpha is not used (event triggers in the
     * System, or it failed and RK-Merson took over). */
    std::string getAutomaticChoiceNote() const;
    /** One line for a run's output: the time each method integrated, the
     * hand-overs, the chosen stretches and the cap on RK-Merson's steps (its
     * stability limit for the stiffest |λ| measured, times 0.9); a fixed
     * method: its name. */
    std::string describeMethodHistory() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace flexfold
