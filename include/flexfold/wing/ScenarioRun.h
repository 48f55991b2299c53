#pragma once
/** @file
 * The scenario run: a Simbody System with a FoldingWing on Ground, gravity,
 * loads, advanced by a SystemStepper (the scenario's [integrator]:
 * "auto" by default: RK-Merson or generalized-alpha by measured cost; or a
 * fixed method), and a
 * sampler that records the time series at the report times, keeps the
 * energy balance (its work integrals are z states integrated with the
 * motion), checks the state's health and reports progress
 * (src/wing/internal/RunSampler.h).
 *
 * Run outputs (all written atomically: temporary name, then rename):
 * OUT/timeseries.csv and OUT/summary.json. A run that fails (integrator
 * failure, constraints that cannot be satisfied, a non-finite state, energy
 * growing without bound, a stop request) writes what it has, marked: the
 * CSV's first line is `# partial: <reason> at t = <t> s` and the summary has
 * "complete": false and "failure": <reason>. No row holds a non-finite value
 * (docs/robustness.md). The model, the actuation and the outputs:
 * docs/folding-wing.md.
 */
#include "flexfold/element/PlatePointSupport.h"
#include "flexfold/util/RunControl.h"
#include "flexfold/wing/FoldingWing.h"
#include "flexfold/wing/ScenarioResult.h"
#include "flexfold/wing/ScenarioSpec.h"

#include "SimTKsimbody.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace flexfold {

struct ScenarioRunOptions {
    std::string outDir;  ///< "" writes no files
    /** Stop requests (polled at every sample) and progress (every 5% of the
     * simulated time, task "run"). The worst plate validity is in the result
     * (ScenarioResult::plateValidity) for the caller to report. */
    RunControl control;
    /** Called once the run has ended (complete or not) and its CSV is
     * written, before summary.json: what a caller made of the run (the
     * video and contact sheet of its frames) goes into result.render and so
     * into the summary, written once. If it throws, the summary is written
     * as it stands and the exception goes on to the caller. */
    std::function<void(ScenarioResult&)> onFinished;
};

/** A scenario's System, built at construction (not yet realised), so that a
 * caller can add reporters (frames) before run(). */
class ScenarioRun {
public:
    /** Builds the system. Throws std::invalid_argument (with the scenario file
     * name) if the wing cannot be built with these settings. */
    explicit ScenarioRun(const ScenarioSpec& spec);
    ~ScenarioRun();
    ScenarioRun(const ScenarioRun&) = delete;
    ScenarioRun& operator=(const ScenarioRun&) = delete;

    const ScenarioSpec& getSpec() const;
    SimTK::MultibodySystem& updSystem();
    const SimTK::MultibodySystem& getSystem() const;
    const SimTK::SimbodyMatterSubsystem& getMatter() const;
    const FoldingWing& getWing() const;
    /** The scenario's [[supports]], in file order (query their errors and
     * reaction forces). */
    const std::vector<PlatePointSupport>& getSupports() const;

    /** The initial state (realises the topology on first use; call after
     * adding reporters). */
    const SimTK::State& getInitialState();

    /** Runs from t = 0 to the duration. Never throws for a failure during
     * the integration: the result says complete = false and why, and the
     * files are written marked as partial. */
    ScenarioResult run(const ScenarioRunOptions& options);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace flexfold
