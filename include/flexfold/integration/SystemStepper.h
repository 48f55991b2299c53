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
    /** "rk-merson", "rk3", "rk-feldberg", "cpodes", "verlet",
     * "generalized-alpha". */
    std::string method = "rk-merson";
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

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace flexfold
