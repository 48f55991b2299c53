#pragma once
/** @file
 * PlateWatch: checks every plate of a System during a run, without the user
 * asking, and warns or stops when a plate leaves the range of its theory.
 *
 * One call, before realizeTopology():
 *
 *     flexfold::PlateWatch& watch = flexfold::watchPlates(system, {&wing, &fin});
 *
 * adds a SimTK::PeriodicEventHandler (owned by the System) that every
 * `interval_s` seconds realizes the state to Velocity and checks each plate
 * with a PlateValidityMonitor (PlateValidity.h: deflection, strain energy,
 * foreshortening constraint error, the linear fidelity's missing spin
 * stiffening, coordinates written between checks). The verdict goes through
 * a hysteresis (PlateValidityTracker): it becomes worse as soon as a measure
 * exceeds its limit, and better again only when the measures are below
 * releaseFactor × the limits (0.8 by default), so a signal that hovers at a
 * limit changes the verdict once, not at every check.
 *
 * Policies:
 *  - Warn: at every change of a plate's verdict (once per change, back to
 *    valid included) calls `onChange` if set, else writes one line to
 *    `warnings` (std::cerr by default; nullptr: silent);
 *  - Stop: the same reports, and when a plate's verdict reaches `stopAt`
 *    (Invalid by default) the handler sets shouldTerminate: Simbody's
 *    TimeStepper and flexfold::SystemStepper end the simulation
 *    (isSimulationOver(), termination reason "event handler") and
 *    getStopMessage() says which plate, when and why. Nothing is thrown
 *    through the integrator.
 *
 * A run that starts again at an earlier time (a new initialize) starts the
 * verdicts afresh. Cost per check: one realize to Velocity and, per plate,
 * O(169 n) for the deflection grid plus the strain energy and constraint
 * error (no allocation beyond the check's message and η, η̇).
 *
 * Throws std::invalid_argument (naming the value) for an interval that is not
 * finite and > 0, a releaseFactor outside (0, 1], an empty plate list, a null
 * plate, a plate of another System, bad limits, and a System whose topology
 * is already realized (a handler cannot be added then).
 */
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/PlateValidity.h"

#include "SimTKsimbody.h"

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace flexfold {

/** One plate's verdict with hysteresis, its previous check and its worst:
 * the core that PlateWatch and the scenario runner share. */
class PlateValidityTracker {
public:
    /** releaseFactor in (0, 1]: 1 is a plain threshold. Throws
     * std::invalid_argument for bad limits or releaseFactor. */
    PlateValidityTracker(const FlexiblePlate& plate, const PlateValidityLimits& limits,
                         double releaseFactor = 0.8);
    /** Checks `state` (at least Position stage; Velocity for the spin and
     * jump tests) against the previous check; returns true when the
     * verdict changed. The verdict is worse than the held one when a
     * measure exceeds its limit, better only when the measures are below
     * releaseFactor × the limits. */
    bool update(const SimTK::State& state);
    /** The held verdict and its message (measures of the last check). */
    const PlateValidity& getCurrent() const { return current_; }
    /** The worst check so far (PlateValidityMonitor::worse) and when. */
    const PlateValidity& getWorst() const { return worst_; }
    double getTimeOfWorst() const { return tWorst_; }
    int getNumChanges() const { return changes_; }
    int getNumChecks() const { return checks_; }
    /** Forgets every check (a new run). */
    void reset();
    const PlateValidityMonitor& getMonitor() const { return monitor_; }
    const FlexiblePlate& getPlate() const { return *plate_; }
    double getReleaseFactor() const { return release_; }

private:
    const FlexiblePlate* plate_;
    PlateValidityMonitor monitor_;
    double release_;
    PlateValidity current_, worst_;
    double tWorst_ = 0;
    int changes_ = 0, checks_ = 0;
};

enum class PlateWatchPolicy { Warn, Stop };

/** What a change of verdict reports. */
struct PlateWatchEvent {
    const FlexiblePlate* plate = nullptr;
    int plateIndex = 0;  ///< in the list given to watchPlates
    double time_s = 0;
    PlateValidityVerdict previous = PlateValidityVerdict::Valid;
    PlateValidityVerdict verdict = PlateValidityVerdict::Valid;
    std::string message;
    const PlateValidity* validity = nullptr;  ///< the check (valid during the call)
};

struct PlateWatchOptions {
    double interval_s = 0.01;  ///< time between checks [s], finite and > 0
    PlateWatchPolicy policy = PlateWatchPolicy::Warn;
    /** Stop policy: the verdict that stops the run (Degraded or Invalid). */
    PlateValidityVerdict stopAt = PlateValidityVerdict::Invalid;
    PlateValidityLimits limits;
    /** Hysteresis: a verdict improves only below releaseFactor × the limits;
     * (0, 1], 1 = plain threshold. */
    double releaseFactor = 0.8;
    /** Called at each change of a plate's verdict (both policies); when
     * empty, one line goes to `warnings`. */
    std::function<void(const PlateWatchEvent&)> onChange;
    std::ostream* warnings = nullptr;  ///< nullptr: std::cerr (set `silent` for none)
    bool silent = false;
};

class PlateWatch : public SimTK::PeriodicEventHandler {
public:
    /** Use watchPlates(); validates as documented there. */
    PlateWatch(const SimTK::MultibodySystem& system,
               const std::vector<const FlexiblePlate*>& plates, const PlateWatchOptions& options);
    void handleEvent(SimTK::State& state, SimTK::Real accuracy,
                     bool& shouldTerminate) const override;

    int getNumPlates() const { return int(trackers_.size()); }
    const PlateValidityTracker& getTracker(int plate) const;
    /** Changes of verdict reported so far (all plates). */
    int getNumReports() const { return reports_; }
    /** Stop policy: did the watch stop the run, when and why. */
    bool hasStopped() const { return stopped_; }
    double getStopTime() const { return stopTime_; }
    const std::string& getStopMessage() const { return stopMessage_; }
    const PlateWatchOptions& getOptions() const { return options_; }

private:
    const SimTK::MultibodySystem* system_;
    PlateWatchOptions options_;
    // The handler's handleEvent is const: the record of the run is mutable.
    mutable std::vector<PlateValidityTracker> trackers_;
    mutable int reports_ = 0;
    mutable bool stopped_ = false;
    mutable double stopTime_ = 0, lastTime_ = -SimTK::Infinity;
    mutable std::string stopMessage_;
};

/** Adds a PlateWatch over `plates` to `system` (which owns it) and returns
 * it; call before realizeTopology(). */
PlateWatch& watchPlates(SimTK::MultibodySystem& system,
                        const std::vector<const FlexiblePlate*>& plates,
                        const PlateWatchOptions& options = PlateWatchOptions());
PlateWatch& watchPlates(SimTK::MultibodySystem& system, const FlexiblePlate& plate,
                        const PlateWatchOptions& options = PlateWatchOptions());

}  // namespace flexfold
