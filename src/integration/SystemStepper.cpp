#include "flexfold/integration/SystemStepper.h"

#include "flexfold/integration/GeneralizedAlphaStepper.h"

#include "integration/internal/DiscreteState.h"

#include "SimTKsimbody.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace flexfold {

namespace {

std::string num(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}

}  // namespace

const std::vector<std::string>& integrationMethodNames() {
    static const std::vector<std::string> names = {
        "auto", "rk-merson", "rk3", "rk-feldberg", "cpodes", "verlet", "generalized-alpha"};
    return names;
}

void IntegrationOptions::validate() const {
    bool known = false;
    std::string list;
    for (const std::string& n : integrationMethodNames()) {
        known = known || n == method;
        list += (list.empty() ? "" : ", ") + n;
    }
    if (!known)
        throw std::invalid_argument("integration method '" + method + "' is not one of " + list);
    if (!(accuracy >= 1e-14 && accuracy <= 1))
        throw std::invalid_argument("integration accuracy " + num(accuracy) +
                                    " is outside [1e-14, 1]");
    if (!(constraintTolerance >= 0 && constraintTolerance <= 1))
        throw std::invalid_argument("constraint tolerance " + num(constraintTolerance) +
                                    " is outside [0, 1] (0: the accuracy)");
    if (!(maxStep_s >= 0 && std::isfinite(maxStep_s)))
        throw std::invalid_argument("maximum step " + num(maxStep_s) +
                                    " s must be finite and >= 0 (0: unlimited)");
    if (!(spectralRadius >= 0 && spectralRadius <= 1))
        throw std::invalid_argument("spectral radius rho_inf = " + num(spectralRadius) +
                                    " is outside [0, 1]");
}

std::string IntegrationOptions::describe() const {
    return method +
           (method == "generalized-alpha" ? " (rho_inf " + num(spectralRadius) + ")" : "") +
           (method == "auto" ? " (rk-merson or generalized-alpha, rho_inf " +
                                   num(spectralRadius) + ", chosen by measured cost)"
                             : "") +
           " at accuracy " + num(accuracy) +
           (interpolateReports ? "" : ", steps ended at the reports");
}

IntegrationOptions IntegrationOptions::forMethod(const std::string& method) {
    IntegrationOptions o;
    o.method = method;
    o.validate();
    return o;
}

namespace {

// The automatic choice (method "auto"; docs/integration.md, "The automatic
// choice"). Its cost unit is one evaluation of the accelerations:
// a realize(Acceleration), a factorization of generalized-alpha's Newton
// matrix, or 0.6 of a fast-path evaluation (its measured cost relative to a
// realization, docs/integration.md section 7). Counting, not timing, keeps a
// run's trajectory independent of the machine's load.
// Steps after a hand-over, not measured: generalized-alpha restarts with
// short steps for about 20; RK-Merson reaches its step in a few.
constexpr int kWarmupSteps[2] = {8, 24};  // [RK-Merson, generalized-alpha]
// Measured steps of a probe: RK-Merson's cost per step is fixed (six
// realizations, plus its rejected attempts), generalized-alpha's varies with
// Newton's iterations and Jacobians.
constexpr int kProbeSteps[2] = {16, 24};  // [RK-Merson, generalized-alpha]
// A stay lasts until the method staying has spent kStayCost times what the
// last probe of the other cost (so probes cost at most 1/kStayCost of a run),
// doubled each time a probe confirms the choice, up to 2^kMaxStayDoublings.
constexpr double kStayCost = 16;
constexpr int kMaxStayDoublings = 4;
// A stay also ends once it has covered kStayTime times the simulated time of
// the other's last probe and spent kStayCostMin times that probe's cost (the
// doublings notwithstanding, so probes still cost at most 1/16 of a run): what
// makes the other method the cheaper is the motion, which changes with
// simulated time (a fold that ends, a plate ringing down).
constexpr double kStayTime = 8;
constexpr double kStayCostMin = 16;
constexpr double kSwitchRatio = 1.2;    // hysteresis: the other must be this much cheaper
constexpr double kFastEvaluationCost = 0.6;
// Generalized-alpha runs at accuracy / kGaAccuracyFactor: at equal accuracy
// its error is 13-2000x RK-Merson's on the models measured (its estimate is
// a local position error of a second-order method), at accuracy / 100 3-21x
// (docs/integration.md section 9): with the factor the two choices deliver
// errors within about an order of magnitude of each other.
constexpr double kGaAccuracyFactor = 100;
// RK-Merson's propagated fourth-order solution (5 stages) is stable for
// h |λ| up to 3.46 on the imaginary axis (3.55 on the negative real axis):
// once generalized-alpha's Jacobian has measured the stiffest |λ|, RK-Merson's
// step is capped at this fraction of that limit, so a loose accuracy cannot
// take it past stability (its error estimate, an RMS over every state, lets a
// few stiff plate states grow unseen: docs/integration.md section 9).
constexpr double kMersonStabilityLimit = 3.46;
constexpr double kStabilitySafety = 0.9;

enum Method { kRK = 0, kGA = 1 };
const char* const kNames[2] = {"rk-merson", "generalized-alpha"};

}  // namespace

struct SystemStepper::Impl {
    explicit Impl(const SimTK::System& s) : system(s) {}
    const SimTK::System& system;
    IntegrationOptions options;
    std::unique_ptr<SimTK::Integrator> integ;
    std::unique_ptr<SimTK::TimeStepper> ts;
    std::unique_ptr<GeneralizedAlphaStepper> ga;
    int stepLimit = 0;
    bool initialized = false;

    // ---- the automatic choice
    bool isAuto = false;
    bool gaUsable = true;     // false: the System has what generalized-alpha cannot take
    std::string gaUnusable;   // why
    Method active = kRK;
    bool gaStarted = false;   // resumed at least once
    double gaNextStep = 0;    // its predicted step when it was last handed over
    enum class Phase { ProbeFirst, ProbeSecond, Stay, Reprobe } phase = Phase::ProbeFirst;
    long windowSteps = 0;     // steps taken in this window (warm-up included)
    double windowT0 = 0, windowCost0 = 0;
    double windowStartCost = 0;  // cost at the window's start (warm-up included)
    double probeCost[2] = {0, 0};  // what the last probe of each method cost
    double probeTime[2] = {0, 0};  // the simulated time it covered (warm-up included)
    double windowStartT = 0;
    double rate[2] = {0, 0};  // cost per simulated second, last measured
    int stayDoublings = 0;
    std::vector<MethodSegment> segments;

    void check(const char* what) const {
        if (!initialized)
            throw std::logic_error(std::string("SystemStepper::") + what +
                                   ": call initialize() first");
    }
    bool gaActive() const { return ga && (!isAuto || active == kGA); }

    long stepsOf(Method m) const {
        return m == kGA ? (gaStarted || !isAuto ? ga->getNumStepsTaken() : 0)
                        : long(integ->getNumStepsTaken());
    }
    double costOf(Method m) const {
        if (m == kGA)
            return gaStarted ? double(ga->getNumRealizations() + ga->getNumFactorizations()) +
                                   kFastEvaluationCost * double(ga->getNumFastEvaluations())
                             : 0.0;
        return double(integ->getNumRealizations());
    }
    double time() const { return gaActive() ? ga->getTime() : integ->getTime(); }
    const SimTK::State& state() const { return gaActive() ? ga->getState() : integ->getState(); }

    void startWindow(Phase p) {
        phase = p;
        windowSteps = 0;
        windowT0 = windowStartT = time();
        windowCost0 = windowStartCost = costOf(active);
    }
    // After the warm-up: the window's measured part starts here.
    void restartMeasure() {
        windowT0 = time();
        windowCost0 = costOf(active);
    }
    // Steps still to take before the window can end (at least 1 once it
    // may end: a stay is ended by its cost).
    long windowStepsLeft() const {
        const int warmup = kWarmupSteps[active];
        if (windowSteps < warmup) return warmup - windowSteps;  // then measure
        const long left = long(warmup + kProbeSteps[active]) - windowSteps;
        if (phase != Phase::Stay) return std::max(0L, left);
        if (left > 0) return left;
        const Method other = active == kRK ? kGA : kRK;
        const double budget = kStayCost * double(1 << stayDoublings) * probeCost[other];
        const double spent = costOf(active) - windowStartCost;
        if (spent >= budget) return 0;
        if (time() - windowStartT >= kStayTime * probeTime[other] &&
            spent >= kStayCostMin * probeCost[other])
            return 0;
        // The method staying has become dearer than the other's last
        // measured rate (the motion changed, or its probe was optimistic):
        // look at the other now rather than at the end of the budget.
        const double dt = time() - windowT0;
        if (dt > 0 && (costOf(active) - windowCost0) / dt > kSwitchRatio * rate[other]) return 0;
        return 16;  // look again after these
    }
    void openSegment(const std::string& role) {
        MethodSegment g;
        g.method = kNames[active];
        g.role = role;
        g.start_s = g.end_s = time();
        g.steps0_ = stepsOf(active);
        g.cost0_ = costOf(active);
        segments.push_back(g);
    }
    void closeSegment() {
        if (segments.empty()) return;
        MethodSegment& g = segments.back();
        g.end_s = time();
        g.steps = stepsOf(active) - g.steps0_;
        g.evaluations = costOf(active) - g.cost0_;
    }

    // What RK-Merson's TimeStepper last returned (handOver reads it).
    SimTK::Integrator::SuccessfulStepStatus lastRkStatus =
        SimTK::Integrator::InvalidSuccessfulStepStatus;
    // RK-Merson's largest step: the user's maximum, and its stability limit
    // for the stiffest |λ| generalized-alpha's last Jacobian measured.
    double stiffestEigenvalue = 0;  // 0: none measured yet
    double mersonStepCap() const {
        return stiffestEigenvalue > 0 ? kStabilitySafety * kMersonStabilityLimit / stiffestEigenvalue
                                      : 0;
    }
    void capMersonStep() { capMersonStep(ga->estimateLargestEigenvalueMagnitude()); }
    void capMersonStep(double lam) {
        if (!(lam > 0) || !std::isfinite(lam)) return;
        stiffestEigenvalue = lam;
        const double cap = options.maxStep_s > 0 ? std::min(options.maxStep_s, mersonStepCap())
                                                 : mersonStepCap();
        integ->setMaximumStepSize(cap);
    }

    // Hands the run to `to` at the current State; false: not at a point where
    // it can be handed over (an interpolated state, or a report or event due
    // now, which the receiving method would repeat), so try after a step.
    bool handOver(Method to, const std::string& role) {
        if (to == active) return true;
        // An interpolated state is not a step end: the steps end at the
        // report times until one does (then interpolation resumes).
        if (active == kRK && integ->isStateInterpolated()) {
            integ->setAllowInterpolation(false);
            return false;
        }
        // Nor a State with a report or event due at its time that the method
        // holding it has not given yet: the receiving method takes what is
        // due at its start as given.
        {
            const SimTK::State& s = state();
            system.realize(s, SimTK::Stage::Time);  // (an event handler may have lowered it)
            double tr = SimTK::Infinity, te = SimTK::Infinity;
            SimTK::Array_<SimTK::EventId> ids;
            system.calcTimeOfNextScheduledEvent(s, te, ids, true);
            if (active == kRK) {
                // Simbody's TimeStepper gives a report at a step's end first
                // (ReachedReportTime) and returns; an event due at the same
                // time is handled by its next call, which returns
                // ReachedScheduledEvent without advancing. So an event due now
                // has been handled only if that was the last return.
                if (te <= s.getTime() && lastRkStatus != SimTK::Integrator::ReachedScheduledEvent)
                    return false;
            } else {
                system.calcTimeOfNextScheduledReport(s, tr, ids, true);
                if (tr <= s.getTime() || te <= s.getTime()) return false;
            }
        }
        closeSegment();
        if (to == kGA) {
            const SimTK::State s = integ->getState();
            const double h = gaStarted && gaNextStep > 0 ? gaNextStep
                                                         : integ->getPreviousStepSizeTaken();
            if (h > 0) ga->setInitialStepSize(options.maxStep_s > 0 ? std::min(h, options.maxStep_s) : h);
            ga->resume(s);
            gaStarted = true;
            integ->setAllowInterpolation(options.interpolateReports);
        } else {
            gaNextStep = ga->getPredictedNextStepSize();
            capMersonStep();
            integ->updAdvancedState() = ga->getState();
            integ->reinitialize(SimTK::Stage::Time, false);
        }
        active = to;
        openSegment(role);
        return true;
    }

    // The decision at the end of a window.
    void endOfWindow() {
        const double dt = time() - windowT0;
        if (dt > 0) rate[active] = (costOf(active) - windowCost0) / dt;
        if (phase != Phase::Stay) {
            probeCost[active] = costOf(active) - windowStartCost;
            probeTime[active] = time() - windowStartT;
        }
        const Method other = active == kRK ? kGA : kRK;
        switch (phase) {
        case Phase::ProbeFirst:  // RK measured; now generalized-alpha
            if (handOver(kGA, "probe")) startWindow(Phase::ProbeSecond);
            break;
        case Phase::ProbeSecond: {  // both measured: the cheaper stays
            const Method best = rate[kGA] < rate[kRK] ? kGA : kRK;
            if (handOver(best, "chosen")) {
                if (best == kGA && !segments.empty()) segments.back().role = "chosen";
                stayDoublings = 0;
                startWindow(Phase::Stay);
            }
            break;
        }
        case Phase::Stay:  // look at the other again
            if (handOver(other, "probe")) startWindow(Phase::Reprobe);
            break;
        case Phase::Reprobe: {  // active is the probed one; `other` had stayed
            const bool cheaper = rate[active] * kSwitchRatio < rate[other];
            if (cheaper) {
                if (!segments.empty()) segments.back().role = "chosen";
                stayDoublings = 0;
                startWindow(Phase::Stay);
            } else if (handOver(other, "chosen")) {
                stayDoublings = std::min(stayDoublings + 1, kMaxStayDoublings);
                startWindow(Phase::Stay);
            }
            break;
        }
        }
    }

    // One chunk of the active method towards t, at most `maxSteps` steps.
    void advanceActive(double t, int maxSteps) {
        if (active == kGA) {
            ga->setInternalStepLimit(maxSteps);
            try {
                ga->stepTo(t);
            } catch (const std::runtime_error& e) {
                // generalized-alpha failed (its step fell below the minimum):
                // RK-Merson takes over from its last accepted State for good.
                gaUsable = false;
                gaUnusable = std::string("generalized-alpha failed at t = ") +
                             num(ga->getTime()) + " s (" + e.what() + ")";
                closeSegment();
                gaNextStep = 0;
                capMersonStep();
                integ->updAdvancedState() = ga->getState();
                integ->reinitialize(SimTK::Stage::Time, false);
                active = kRK;
                openSegment("fallback");
            }
        } else {
            integ->setInternalStepLimit(maxSteps);
            lastRkStatus = ts->stepTo(t);
        }
    }

    void autoStepTo(double t) {
        long stepsHere = 0;
        while (time() < t && !over()) {
            const long before = stepsOf(active);
            int chunk = 1 << 20;
            if (gaUsable) chunk = int(std::max(1L, windowStepsLeft()));
            if (stepLimit > 0) chunk = int(std::min<long>(chunk, stepLimit - stepsHere));
            const Method was = active;
            advanceActive(t, chunk);
            if (active != was) {  // a fallback
                continue;
            }
            const long took = stepsOf(active) - before;
            stepsHere += took;
            if (gaUsable) {
                const long w0 = windowSteps;
                windowSteps += took;
                const int warmup = kWarmupSteps[active];
                if (w0 < warmup && windowSteps >= warmup) restartMeasure();
                if (windowStepsLeft() == 0) endOfWindow();
            }
            if (stepLimit > 0 && stepsHere >= stepLimit) return;
            if (took == 0 && !gaActive()) return;  // a report or event: let the caller see it
        }
    }
    bool over() const { return gaActive() ? ga->isSimulationOver() : integ->isSimulationOver(); }
};

SystemStepper::SystemStepper(const SimTK::System& system, const IntegrationOptions& options)
    : impl_(std::make_unique<Impl>(system)) {
    options.validate();
    Impl& d = *impl_;
    d.options = options;
    const double ctol =
        options.constraintTolerance > 0 ? options.constraintTolerance : options.accuracy;
    d.isAuto = options.method == "auto";
    if (options.method == "generalized-alpha" || d.isAuto) {
        d.ga = std::make_unique<GeneralizedAlphaStepper>(system);
        d.ga->setSpectralRadius(options.spectralRadius);
        d.ga->setAccuracy(d.isAuto ? options.accuracy / kGaAccuracyFactor : options.accuracy);
        d.ga->setConstraintTolerance(ctol);
        if (options.maxStep_s > 0) d.ga->setMaximumStepSize(options.maxStep_s);
        d.ga->setAllowInterpolation(options.interpolateReports);
        d.ga->setUseFastAccelerations(options.fastAccelerations);
        if (!d.isAuto) return;
    }
    using namespace SimTK;
    if (options.method == "rk-merson" || d.isAuto)
        d.integ = std::make_unique<RungeKuttaMersonIntegrator>(system);
    else if (options.method == "rk3")
        d.integ = std::make_unique<RungeKutta3Integrator>(system);
    else if (options.method == "rk-feldberg")
        d.integ = std::make_unique<RungeKuttaFeldbergIntegrator>(system);
    else if (options.method == "cpodes")
        d.integ = std::make_unique<CPodesIntegrator>(system, CPodes::BDF, CPodes::Newton);
    else
        d.integ = std::make_unique<VerletIntegrator>(system);
    d.integ->setAccuracy(options.accuracy);
    d.integ->setConstraintTolerance(ctol);
    if (options.maxStep_s > 0) d.integ->setMaximumStepSize(options.maxStep_s);
    d.integ->setAllowInterpolation(options.interpolateReports);
    d.ts = std::make_unique<TimeStepper>(system, *d.integ);
    d.ts->setReportAllSignificantStates(true);
}

SystemStepper::~SystemStepper() = default;

void SystemStepper::setInternalStepLimit(int steps) {
    if (steps < 0)
        throw std::invalid_argument("internal step limit " + std::to_string(steps) +
                                    " must be >= 0");
    impl_->stepLimit = steps;
    if (impl_->isAuto) return;  // autoStepTo counts them
    if (impl_->ga)
        impl_->ga->setInternalStepLimit(steps);
    else
        impl_->integ->setInternalStepLimit(steps);
}

void SystemStepper::initialize(const SimTK::State& initial) {
    Impl& d = *impl_;
    d.initialized = false;
    if (d.options.method == "cpodes") {
        // Simbody's CPodesIntegrator takes several internal steps per call
        // and swaps the auto-update variables only between calls, so their
        // values (a Measure::Delay's history, a Measure::Maximum) come out
        // wrong without a word (tests/integration/StepperDiscreteStateTest.cpp).
        SimTK::State s = initial;
        d.system.realizeModel(s);
        const int n = internal::countAutoUpdateDiscreteVariables(s);
        if (n > 0)
            throw std::invalid_argument(
                "integration method 'cpodes' cannot integrate this System: it has " +
                std::to_string(n) +
                " auto-update discrete variable(s) (Measure::Delay, Minimum, Maximum, "
                "...), which Simbody's CPodes integrator does not update at its internal "
                "steps; use rk-merson, rk-feldberg, rk3, verlet or generalized-alpha");
    }
    d.segments.clear();
    if (d.isAuto) {
        // RK-Merson starts every run (Initialization events and the reports at
        // the initial time are its); generalized-alpha joins by resume().
        d.active = kRK;
        d.gaStarted = false;
        d.gaNextStep = 0;
        d.rate[0] = d.rate[1] = 0;
        d.stayDoublings = 0;
        d.probeCost[0] = d.probeCost[1] = 0;
        d.probeTime[0] = d.probeTime[1] = 0;
        // A new run measures its own stiffness: no cap from an earlier one.
        d.stiffestEigenvalue = 0;
        d.lastRkStatus = SimTK::Integrator::InvalidSuccessfulStepStatus;
        d.integ->setMaximumStepSize(d.options.maxStep_s > 0 ? d.options.maxStep_s
                                                            : SimTK::Infinity);
        d.ts->initialize(initial);
        const int triggers = d.integ->getState().getNEventTriggers();
        d.gaUsable = triggers == 0;
        d.gaUnusable = d.gaUsable ? ""
                                  : "the System has " + std::to_string(triggers) +
                                        " event trigger(s) (witness functions), which "
                                        "generalized-alpha does not localize";
        if (d.gaUsable) {
            // The stiffest |λ| at the start, from generalized-alpha's Jacobian
            // there (its evaluations count as auto's), so that RK-Merson's
            // first probe is capped at its stability limit too.
            // (A System whose Jacobian cannot be evaluated here, a force
            // that throws at a perturbed state, runs on without the cap.)
            try {
                d.ga->resume(d.integ->getState());
                d.gaStarted = true;
                d.capMersonStep(d.ga->measureStiffness());
                d.integ->reinitialize(SimTK::Stage::Time, false);
            } catch (const std::exception&) {
            }
        }
        d.openSegment(d.gaUsable ? "probe" : "only");
        d.startWindow(Impl::Phase::ProbeFirst);
    } else if (d.ga) {
        d.ga->initialize(initial);
    } else {
        d.ts->initialize(initial);
    }
    d.initialized = true;
    if (!d.isAuto) {
        MethodSegment g;
        g.method = d.options.method;
        g.role = "only";
        g.start_s = g.end_s = getTime();
        d.segments.push_back(g);
    }
}

void SystemStepper::stepTo(double t_s) {
    impl_->check("stepTo");
    if (impl_->isAuto)
        impl_->autoStepTo(t_s);
    else if (impl_->ga)
        impl_->ga->stepTo(t_s);
    else
        impl_->ts->stepTo(t_s);
}

double SystemStepper::getTime() const {
    impl_->check("getTime");
    return impl_->time();
}

const SimTK::State& SystemStepper::getState() const {
    impl_->check("getState");
    return impl_->state();
}

bool SystemStepper::isSimulationOver() const {
    if (!impl_->initialized) return false;
    return impl_->over();
}

std::string SystemStepper::getTerminationReason() const {
    if (!isSimulationOver()) return "";
    if (impl_->gaActive()) return "an event handler asked to terminate";
    return SimTK::Integrator::getTerminationReasonString(impl_->integ->getTerminationReason());
}

long SystemStepper::getNumStepsTaken() const {
    const Impl& d = *impl_;
    if (!d.initialized) return 0;
    if (d.isAuto) return d.stepsOf(kRK) + d.stepsOf(kGA);
    return d.ga ? d.ga->getNumStepsTaken() : long(d.integ->getNumStepsTaken());
}

long SystemStepper::getNumRealizations() const {
    const Impl& d = *impl_;
    if (!d.initialized) return 0;
    long n = 0;
    if (d.ga && (!d.isAuto || d.gaStarted))
        n += d.ga->getNumRealizations() + d.ga->getNumFastEvaluations();
    if (d.integ) n += long(d.integ->getNumRealizations());
    return n;
}

long SystemStepper::getNumProjections() const {
    const Impl& d = *impl_;
    if (!d.initialized) return 0;
    long n = 0;
    if (d.ga && (!d.isAuto || d.gaStarted)) n += d.ga->getNumProjections();
    if (d.integ) n += long(d.integ->getNumProjections());
    return n;
}

const IntegrationOptions& SystemStepper::getOptions() const {
    return impl_->options;
}

std::string SystemStepper::getMethodInUse() const {
    const Impl& d = *impl_;
    if (!d.isAuto) return d.options.method;
    return kNames[d.active];
}

std::vector<SystemStepper::MethodSegment> SystemStepper::getMethodHistory() const {
    const Impl& d = *impl_;
    std::vector<MethodSegment> out = d.segments;
    if (!d.initialized || out.empty()) return out;
    MethodSegment& g = out.back();  // the open one, up to now
    g.end_s = getTime();
    if (d.isAuto) {
        g.steps = d.stepsOf(d.active) - g.steps0_;
        g.evaluations = d.costOf(d.active) - g.cost0_;
    } else {
        g.steps = getNumStepsTaken();
        g.evaluations = double(getNumRealizations());
    }
    return out;
}

int SystemStepper::getNumMethodSwitches() const {
    const std::vector<MethodSegment>& g = impl_->segments;
    int n = 0;
    for (size_t k = 1; k < g.size(); ++k) n += g[k].method != g[k - 1].method;
    return n;
}

std::string SystemStepper::getAutomaticChoiceNote() const {
    const Impl& d = *impl_;
    if (!d.isAuto || d.gaUsable) return "";
    return "auto: rk-merson only from here: " + d.gaUnusable;
}

std::string SystemStepper::describeMethodHistory() const {
    const std::vector<MethodSegment> h = getMethodHistory();
    if (!impl_->isAuto) return impl_->options.method;
    // Time per method, and the chosen stretches (probes folded in).
    double tGa = 0, tRk = 0;
    for (const MethodSegment& g : h) (g.method == kNames[kGA] ? tGa : tRk) += g.end_s - g.start_s;
    std::string out = "auto: rk-merson " + num(tRk) + " s, generalized-alpha " + num(tGa) +
                      " s of simulated time; " + std::to_string(getNumMethodSwitches()) +
                      " hand-over(s)";
    std::string chosen;
    std::string last;
    for (const MethodSegment& g : h) {
        if (g.role == "probe") continue;
        if (g.method == last) continue;
        chosen += (chosen.empty() ? "" : ", ") + g.method + " from " + num(g.start_s) + " s";
        last = g.method;
    }
    if (!chosen.empty()) out += "; chosen: " + chosen;
    if (impl_->mersonStepCap() > 0)
        out += "; rk-merson steps <= " + num(impl_->mersonStepCap()) +
               " s (its stability limit for the stiffest |lambda|, " +
               num(impl_->stiffestEigenvalue) + " 1/s, times " + num(kStabilitySafety) + ")";
    const std::string note = getAutomaticChoiceNote();
    if (!note.empty()) out += "; " + note;
    return out;
}

}  // namespace flexfold
