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
    static const std::vector<std::string> names = {"rk-merson", "rk3",    "rk-feldberg",
                                                   "cpodes",    "verlet", "generalized-alpha"};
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
           " at accuracy " + num(accuracy) +
           (interpolateReports ? "" : ", steps ended at the reports");
}

IntegrationOptions IntegrationOptions::forMethod(const std::string& method) {
    IntegrationOptions o;
    o.method = method;
    o.validate();
    return o;
}

struct SystemStepper::Impl {
    explicit Impl(const SimTK::System& s) : system(s) {}
    const SimTK::System& system;
    IntegrationOptions options;
    std::unique_ptr<SimTK::Integrator> integ;
    std::unique_ptr<SimTK::TimeStepper> ts;
    std::unique_ptr<GeneralizedAlphaStepper> ga;
    int stepLimit = 0;
    bool initialized = false;

    void check(const char* what) const {
        if (!initialized)
            throw std::logic_error(std::string("SystemStepper::") + what +
                                   ": call initialize() first");
    }
};

SystemStepper::SystemStepper(const SimTK::System& system, const IntegrationOptions& options)
    : impl_(std::make_unique<Impl>(system)) {
    options.validate();
    Impl& d = *impl_;
    d.options = options;
    const double ctol =
        options.constraintTolerance > 0 ? options.constraintTolerance : options.accuracy;
    if (options.method == "generalized-alpha") {
        d.ga = std::make_unique<GeneralizedAlphaStepper>(system);
        d.ga->setSpectralRadius(options.spectralRadius);
        d.ga->setAccuracy(options.accuracy);
        d.ga->setConstraintTolerance(ctol);
        if (options.maxStep_s > 0) d.ga->setMaximumStepSize(options.maxStep_s);
        d.ga->setAllowInterpolation(options.interpolateReports);
        d.ga->setUseFastAccelerations(options.fastAccelerations);
        return;
    }
    using namespace SimTK;
    if (options.method == "rk-merson")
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
    if (d.ga)
        d.ga->initialize(initial);
    else
        d.ts->initialize(initial);
    d.initialized = true;
}

void SystemStepper::stepTo(double t_s) {
    impl_->check("stepTo");
    if (impl_->ga)
        impl_->ga->stepTo(t_s);
    else
        impl_->ts->stepTo(t_s);
}

double SystemStepper::getTime() const {
    impl_->check("getTime");
    return impl_->ga ? impl_->ga->getTime() : impl_->integ->getTime();
}

const SimTK::State& SystemStepper::getState() const {
    impl_->check("getState");
    return impl_->ga ? impl_->ga->getState() : impl_->integ->getState();
}

bool SystemStepper::isSimulationOver() const {
    if (!impl_->initialized) return false;
    return impl_->ga ? impl_->ga->isSimulationOver() : impl_->integ->isSimulationOver();
}

std::string SystemStepper::getTerminationReason() const {
    if (!isSimulationOver()) return "";
    if (impl_->ga) return "an event handler asked to terminate";
    return SimTK::Integrator::getTerminationReasonString(impl_->integ->getTerminationReason());
}

long SystemStepper::getNumStepsTaken() const {
    if (!impl_->initialized) return 0;
    return impl_->ga ? impl_->ga->getNumStepsTaken() : long(impl_->integ->getNumStepsTaken());
}

long SystemStepper::getNumRealizations() const {
    if (!impl_->initialized) return 0;
    return impl_->ga ? impl_->ga->getNumRealizations() + impl_->ga->getNumFastEvaluations()
                     : long(impl_->integ->getNumRealizations());
}

long SystemStepper::getNumProjections() const {
    if (!impl_->initialized) return 0;
    return impl_->ga ? impl_->ga->getNumProjections() : long(impl_->integ->getNumProjections());
}

const IntegrationOptions& SystemStepper::getOptions() const {
    return impl_->options;
}

}  // namespace flexfold
