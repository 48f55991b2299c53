// PlateWatch and the checks it runs: hysteresis (counted changes of verdict
// with and without it on a signal that hovers at a limit), the stop policy
// through SystemStepper and Simbody's TimeStepper, the linear fidelity's
// missing spin stiffening against the beam's published slopes, the
// "q set directly" hint only for coordinates written by hand, the user's
// loose-integrator case, and bad inputs.
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/PlateModel.h"
#include "flexfold/element/PlateValidity.h"
#include "flexfold/element/PlateWatch.h"
#include "flexfold/integration/SystemStepper.h"

#include "SimTKsimbody.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>

using namespace SimTK;
using flexfold::Fidelity;
using flexfold::FlexiblePlate;
using flexfold::FlexiblePlateOptions;
using flexfold::PlateModel;
using flexfold::PlateValidity;
using flexfold::PlateValidityMonitor;
using flexfold::PlateValidityVerdict;
using flexfold::PlateWatch;
using flexfold::PlateWatchEvent;
using flexfold::PlateWatchOptions;
using flexfold::PlateWatchPolicy;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

std::shared_ptr<const PlateModel> makePlate(double span, double chord, int ns = 5, int nc = 3) {
    flexfold::PlateModelOptions opt;
    opt.spanwiseFunctions = ns;
    opt.chordwiseFunctions = nc;
    return std::make_shared<PlateModel>(flexfold::Planform::rectangle(span, chord),
                                        flexfold::Material(), opt);
}

FlexiblePlateOptions options(Fidelity f, int n, double damping = 0) {
    FlexiblePlateOptions o;
    o.fidelity = f;
    o.numModes = n;
    if (damping > 0) o.dampingRatio = {damping};
    return o;
}

// max |φ₁| over the planform, from a monitor's check of η = e₁.
double maxPhi1(const FlexiblePlate& plate, MultibodySystem& system, State s) {
    Vector eta(plate.getNumModes(), 0.0);
    eta[0] = 1;
    plate.setModalAmplitudes(s, eta);
    system.realize(s, Stage::Position);
    return PlateValidityMonitor(plate).check(s).maxDeflection_m;
}

// A plate welded to Ground, its first mode driven quasi-statically (heavy
// damping) so that its deflection ratio follows r(t).
struct DrivenPlate {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Weld base{matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1)))};
    std::shared_ptr<const PlateModel> model = makePlate(0.4, 0.2);
    FlexiblePlate plate{forces, base, model, options(Fidelity::Linear, 4, 1.0)};
    double phi1 = 0;
    explicit DrivenPlate(std::function<double(double)> ratio) {
        // φ₁ of the model at the tip corner (the first mode's largest |w|).
        State s0;
        {
            MultibodySystem probe;
            SimbodyMatterSubsystem m(probe);
            GeneralForceSubsystem f(probe);
            MobilizedBody::Weld b(m.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
            FlexiblePlate p(f, b, model, options(Fidelity::Linear, 4));
            State s = probe.realizeTopology();
            probe.realize(s, Stage::Model);
            phi1 = maxPhi1(p, probe, s);
        }
        const double w0 = model->getNaturalFrequency_rad_s(0), L = 0.4, ph = phi1;
        plate.addModalForce(0, [=](double t) { return w0 * w0 * ratio(t) * L / ph; });
    }
};

// The ramp through the valid limit 0.098 with a fast ripple of ±8 %.
double hoveringRatio(double t) {
    return 0.098 * (0.9 + 0.2 * t / 2.0) + 0.008 * std::sin(2 * Pi * 7 * t);
}

int countChanges(double releaseFactor, std::vector<double>* times = nullptr) {
    DrivenPlate d(hoveringRatio);
    int calls = 0;
    PlateWatchOptions o;
    o.interval_s = 0.005;
    o.releaseFactor = releaseFactor;
    o.onChange = [&](const PlateWatchEvent& e) {
        ++calls;
        if (times) times->push_back(e.time_s);
    };
    PlateWatch& watch = flexfold::watchPlates(d.system, d.plate, o);
    State s = d.system.realizeTopology();
    d.system.realize(s, Stage::Model);
    Vector eta(4, 0.0);
    eta[0] = hoveringRatio(0) * 0.4 / d.phi1;
    d.plate.setModalAmplitudes(s, eta);
    flexfold::IntegrationOptions io;
    io.accuracy = 1e-7;
    flexfold::SystemStepper stepper(d.system, io);
    stepper.initialize(s);
    while (stepper.getTime() < 2.0 - 1e-12 && !stepper.isSimulationOver()) stepper.stepTo(2.0);
    EXPECT_EQ(watch.getNumReports(), calls);
    return calls;
}

}  // namespace

TEST(PlateWatch, WarnsOncePerChangeOfVerdictWithHysteresis) {
    std::vector<double> times;
    const int plain = countChanges(1.0);
    const int hysteresis = countChanges(0.8, &times);
    std::printf(
        "changes of verdict over the hovering ramp: %d with a plain threshold, %d with "
        "release at 0.8 x the limits\n",
        plain, hysteresis);
    EXPECT_GE(plain, 6);
    EXPECT_GE(hysteresis, 1);
    EXPECT_LE(hysteresis, 2);
    ASSERT_FALSE(times.empty());
    // The first crossing: where 0.098 (0.9 + 0.1 t) + ripple first exceeds 0.098.
    EXPECT_LT(times[0], 1.0);
}

TEST(PlateWatch, WarningsGoToTheStreamOncePerChange) {
    DrivenPlate d([](double t) { return t < 0.5 ? 0.05 : 0.2; });  // valid, then degraded
    std::ostringstream os;
    PlateWatchOptions o;
    o.interval_s = 0.01;
    o.warnings = &os;
    flexfold::watchPlates(d.system, d.plate, o);
    State s = d.system.realizeTopology();
    flexfold::IntegrationOptions io;
    io.accuracy = 1e-7;
    flexfold::SystemStepper stepper(d.system, io);
    stepper.initialize(s);
    stepper.stepTo(1.0);
    while (stepper.getTime() < 1.0 - 1e-12) stepper.stepTo(1.0);
    const std::string text = os.str();
    std::printf("%s", text.c_str());
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1);
    EXPECT_THAT(text, HasSubstr("valid -> degraded"));
    EXPECT_THAT(text, HasSubstr("not a deflection limit of the plate"));
}

TEST(PlateWatch, StopPolicyStopsTheRunWithItsMessage) {
    for (const char* how : {"rk-merson", "generalized-alpha", "TimeStepper"}) {
        const bool viaTimeStepper = std::string(how) == "TimeStepper";
        DrivenPlate d([](double t) { return 0.2 * t; });  // invalid above 0.31: t > 1.55 s
        PlateWatchOptions o;
        o.interval_s = 0.01;
        o.policy = PlateWatchPolicy::Stop;
        o.silent = true;
        PlateWatch& watch = flexfold::watchPlates(d.system, d.plate, o);
        State s = d.system.realizeTopology();
        double tEnd = 0;
        bool over = false;
        if (viaTimeStepper) {
            RungeKuttaMersonIntegrator integ(d.system);
            integ.setAccuracy(1e-7);
            TimeStepper ts(d.system, integ);
            ts.initialize(s);
            ts.stepTo(3.0);
            tEnd = integ.getTime();
            over = integ.isSimulationOver();
            EXPECT_EQ(integ.getTerminationReason(), Integrator::EventHandlerRequestedTermination);
        } else {
            flexfold::IntegrationOptions io = flexfold::IntegrationOptions::forMethod(how);
            io.accuracy = 1e-7;
            flexfold::SystemStepper stepper(d.system, io);
            stepper.initialize(s);
            while (stepper.getTime() < 3.0 - 1e-12 && !stepper.isSimulationOver())
                stepper.stepTo(3.0);
            EXPECT_THAT(stepper.getTerminationReason(), HasSubstr("vent"))
                << how;  // "event handler"
            tEnd = stepper.getTime();
            over = stepper.isSimulationOver();
        }
        std::printf("%s: stopped at t = %.4f s: %s\n", how, tEnd, watch.getStopMessage().c_str());
        EXPECT_TRUE(over);
        EXPECT_TRUE(watch.hasStopped());
        EXPECT_NEAR(watch.getStopTime(), tEnd, 1e-9);
        EXPECT_GT(tEnd, 1.45);
        EXPECT_LT(tEnd, 1.75);
        EXPECT_THAT(watch.getStopMessage(), HasSubstr("plate 0 is invalid"));
        EXPECT_THAT(watch.getStopMessage(), HasSubstr("far outside"));
    }
}

TEST(PlateWatch, BadInputsAreRefusedNamingTheValue) {
    DrivenPlate d([](double) { return 0.0; });
    auto refused = [&](PlateWatchOptions o, const std::vector<const FlexiblePlate*>& plates,
                       const std::string& what) {
        try {
            flexfold::watchPlates(d.system, plates, o);
            ADD_FAILURE() << "accepted: " << what;
        } catch (const std::invalid_argument& e) {
            EXPECT_THAT(e.what(), HasSubstr(what));
        }
    };
    PlateWatchOptions o;
    for (double bad : {0.0, -0.01, std::numeric_limits<double>::infinity(),
                       std::numeric_limits<double>::quiet_NaN()}) {
        o.interval_s = bad;
        refused(o, {&d.plate}, "interval_s = ");
    }
    o = PlateWatchOptions();
    o.interval_s = -0.5;
    refused(o, {&d.plate}, "interval_s = -0.5 s");
    refused(PlateWatchOptions(), {}, "empty");
    refused(PlateWatchOptions(), {nullptr}, "plate 0 is null");
    o = PlateWatchOptions();
    o.releaseFactor = 1.5;
    refused(o, {&d.plate}, "releaseFactor = 1.5");
    DrivenPlate other([](double) { return 0.0; });
    refused(PlateWatchOptions(), {&d.plate, &other.plate}, "plate 1 belongs to another System");
    d.system.realizeTopology();
    refused(PlateWatchOptions(), {&d.plate}, "already realized");
}

namespace {
// A Pin about F's y axis (the hinge line) turned at a steady rate.
struct SpunPlate {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Pin hinge;
    std::unique_ptr<FlexiblePlate> plate;
    SpunPlate(std::shared_ptr<const PlateModel> model, Fidelity f, const Vec3& axis) {
        const Rotation R(UnitVec3(axis), ZAxis);
        hinge =
            MobilizedBody::Pin(matter.Ground(), Transform(R),
                               Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))), Transform(R));
        plate = std::make_unique<FlexiblePlate>(forces, hinge, model, options(f, 4));
    }
    PlateValidity checkAt(double rate) {
        State s = system.realizeTopology();
        system.realize(s, Stage::Model);
        hinge.setRate(s, rate);
        system.realize(s, Stage::Velocity);
        return PlateValidityMonitor(*plate).check(s);
    }
};
}  // namespace

TEST(PlateValidity, LinearFidelityIsFlaggedWhenSpinStiffeningMatters) {
    // The narrow strip of docs/theory.md 6: slopes +0.193 (hinge line,
    // nonlinear), -1 (linear), +1.193 (normal, Southwell).
    auto model = makePlate(1.0, 0.05, 6, 1);
    const double w0 = model->getNaturalFrequency_rad_s(0);
    struct Case {
        Vec3 axis;
        double kNl, kLin;
    };
    for (const Case& c : {Case{Vec3(0, 1, 0), 0.193, -1.0}, Case{Vec3(0, 0, 1), 1.193, 0.0}}) {
        SpunPlate lin(model, Fidelity::Linear, c.axis), nl(model, Fidelity::Nonlinear, c.axis);
        const PlateValidity fast = lin.checkAt(0.7 * w0);
        const PlateValidity slow = lin.checkAt(0.05 * w0);
        const PlateValidity nonlinear = nl.checkAt(0.7 * w0);
        const double expected =
            std::abs(std::sqrt(1 + c.kLin * 0.49) - std::sqrt(1 + c.kNl * 0.49)) /
            std::sqrt(1 + c.kNl * 0.49);
        std::printf(
            "spin about (%g, %g, %g) at 0.7 w1 = %.4g rad/s: k_lin %.4f, k_nl %.4f, linear "
            "frequency error %.4f (beam %.4f), verdict %s; at 0.05 w1: error %.5f, %s; "
            "nonlinear at 0.7 w1: %s\n",
            c.axis[0], c.axis[1], c.axis[2], 0.7 * w0, fast.spinSlopeLinear,
            fast.spinSlopeNonlinear, fast.linearFrequencyError, expected, toString(fast.verdict),
            slow.linearFrequencyError, toString(slow.verdict), toString(nonlinear.verdict));
        EXPECT_TRUE(fast.spinChecked);
        EXPECT_NEAR(fast.spinRate_rad_s, 0.7 * w0, 1e-9 * w0);
        EXPECT_NEAR(fast.spinSlopeLinear, c.kLin, 1e-9);
        EXPECT_NEAR(fast.spinSlopeNonlinear, c.kNl, 0.02 * std::abs(c.kNl));
        EXPECT_NEAR(fast.linearFrequencyError, expected, 0.03 * expected);
        EXPECT_NE(fast.verdict, PlateValidityVerdict::Valid) << fast.message;
        EXPECT_THAT(fast.message, HasSubstr("k_lin"));
        EXPECT_THAT(fast.message, HasSubstr("k_nl"));
        EXPECT_THAT(fast.message, HasSubstr("Ω = "));
        EXPECT_THAT(fast.message, HasSubstr("ω₁ = "));
        EXPECT_EQ(slow.verdict, PlateValidityVerdict::Valid) << slow.message;
        EXPECT_LT(slow.linearFrequencyError, 0.01);
        EXPECT_EQ(nonlinear.verdict, PlateValidityVerdict::Valid) << nonlinear.message;
    }
}

namespace {
// Writes the plate's first q by hand once, at t_write (a user's handler).
class WriteQ : public ScheduledEventHandler {
public:
    WriteQ(const FlexiblePlate& p, double t, double dq) : plate_(p), t_(t), dq_(dq) {}
    Real getNextEventTime(const State& s, bool includeCurrentTime) const override {
        return s.getTime() < t_ || (includeCurrentTime && s.getTime() == t_) ? t_ : Infinity;
    }
    void handleEvent(State& s, Real, bool&) const override {
        s.updQ()[plate_.getFirstQIndex(s)] += dq_;
    }

private:
    const FlexiblePlate& plate_;
    double t_, dq_;
};

// A pendulum link under gravity with a linear fin (the composing example's
// kind of model), released from 1 rad.
struct FinPendulum {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    Force::UniformGravity gravity{forces, matter, Vec3(0, -9.81, 0)};
    MobilizedBody::Pin link{
        matter.Ground(), Transform(),
        Body::Rigid(MassProperties(2, Vec3(0, -0.5, 0), UnitInertia(0.3, 0.001, 0.3))),
        Transform(Vec3(0, 0.5, 0))};
    std::shared_ptr<const PlateModel> model = makePlate(0.6, 0.3, 5, 3);
    FlexiblePlate fin;
    explicit FinPendulum(Fidelity f)
        : fin(forces, link, Transform(Rotation(-Pi / 2, ZAxis), Vec3(0, -0.5, 0)), model,
              options(f, 8)) {}
};
}  // namespace

TEST(PlateValidity, HintAtDirectlySetCoordinatesOnlyWhenTheyJumped) {
    // q written by a handler between two checks: hinted.
    {
        FinPendulum p(Fidelity::Linear);
        p.system.addEventHandler(new WriteQ(p.fin, 0.2025, 2.0));
        std::vector<std::string> messages;
        PlateWatchOptions o;
        o.interval_s = 0.005;
        o.onChange = [&](const PlateWatchEvent& e) { messages.push_back(e.message); };
        flexfold::watchPlates(p.system, p.fin, o);
        State s = p.system.realizeTopology();
        p.system.realize(s, Stage::Model);
        p.link.setAngle(s, 1.0);
        flexfold::IntegrationOptions io;
        io.accuracy = 1e-7;
        flexfold::SystemStepper stepper(p.system, io);
        stepper.initialize(s);
        while (stepper.getTime() < 0.25 - 1e-12) stepper.stepTo(0.25);
        ASSERT_FALSE(messages.empty());
        std::printf("q written at t = 0.2025 s: %s\n", messages[0].c_str());
        EXPECT_THAT(messages[0], HasSubstr("set directly"));
    }
    // A blow-up from a too-loose integrator (explicit Euler at a fixed step
    // beyond the stability limit of the high modes): Invalid, no hint.
    {
        FinPendulum p(Fidelity::Linear);
        std::vector<std::string> messages;
        std::vector<PlateValidity> checks;
        PlateWatchOptions o;
        o.interval_s = 0.005;
        o.onChange = [&](const PlateWatchEvent& e) {
            messages.push_back(e.message);
            checks.push_back(*e.validity);
        };
        flexfold::watchPlates(p.system, p.fin, o);
        State s = p.system.realizeTopology();
        p.system.realize(s, Stage::Model);
        p.link.setAngle(s, 1.0);
        ExplicitEulerIntegrator integ(p.system);
        integ.setFixedStepSize(1e-3);
        TimeStepper ts(p.system, integ);
        ts.initialize(s);
        try {
            ts.stepTo(1.0);
        } catch (const std::exception&) {
            // the integration may fail once the state is not finite
        }
        bool invalid = false;
        for (size_t i = 0; i < messages.size(); ++i) {
            std::printf("euler blow-up, t = %.4g s: %s (jump ratio %.3g)\n", checks[i].time_s,
                        messages[i].substr(0, 160).c_str(), checks[i].jumpRatio);
            invalid = invalid || checks[i].verdict == PlateValidityVerdict::Invalid;
            EXPECT_THAT(messages[i], Not(HasSubstr("set directly")));
        }
        EXPECT_TRUE(invalid);
    }
}

TEST(PlateWatch, WarnsDuringALooseIntegrationWithoutBeingAsked) {
    // The user's case: RK3 at accuracy 0.1, constraint tolerance 1e-3, a
    // linear fin on a pendulum. The energy balance is visibly off, and the
    // watch warns during the run that the strain energy sits in the higher
    // modes; at accuracy 1e-7 it does not.
    // The loose integrations' errors depend on their step sequences (at
    // accuracy 0.1 a roundoff-level change of the model moves them a lot), so
    // several loose accuracies are run: each one that goes visibly wrong must
    // have been warned of, and at least one must go wrong.
    int visiblyWrong = 0;
    for (const double accuracy : {0.1, 0.2, 0.3, 0.5, 1e-7}) {
        FinPendulum p(Fidelity::Linear);
        std::vector<std::string> messages;
        double worstV = 0;
        PlateWatchOptions o;
        o.interval_s = 0.005;
        o.onChange = [&](const PlateWatchEvent& e) { messages.push_back(e.message); };
        PlateWatch& watch = flexfold::watchPlates(p.system, p.fin, o);
        State s = p.system.realizeTopology();
        p.system.realize(s, Stage::Model);
        p.link.setAngle(s, 1.0);
        p.system.realize(s, Stage::Dynamics);
        const double E0 = p.system.calcEnergy(s);
        flexfold::IntegrationOptions io;
        io.method = "rk3";
        io.accuracy = accuracy;
        io.constraintTolerance = accuracy > 1e-3 ? 1e-3 : 1e-9;
        flexfold::SystemStepper stepper(p.system, io);
        stepper.initialize(s);
        while (stepper.getTime() < 2.0 - 1e-12 && !stepper.isSimulationOver()) stepper.stepTo(2.0);
        const State& e = stepper.getState();
        p.system.realize(e, Stage::Dynamics);
        const double dE = p.system.calcEnergy(e) - E0;
        worstV = watch.getTracker(0).getWorst().strainEnergy_J;
        std::printf(
            "rk3 at %g: energy balance E - E0 = %.4g J (largest plate strain energy at the "
            "worst check %.4g J), %zu changes of verdict\n",
            accuracy, dE, worstV, messages.size());
        bool highModes = false;
        for (const std::string& m : messages) {
            std::printf("  %s\n", m.c_str());
            highModes = highModes || m.find("modes above the first") != std::string::npos;
            EXPECT_THAT(m, Not(HasSubstr("set directly")));
        }
        if (accuracy > 1e-3) {
            if (std::abs(dE) > 0.01) {  // visibly wrong: 1e4 x the tight run's
                ++visiblyWrong;
                EXPECT_TRUE(highModes) << "accuracy " << accuracy;
            }
        } else {
            EXPECT_LT(std::abs(dE), 1e-4);
            EXPECT_FALSE(highModes);
        }
    }
    EXPECT_GE(visiblyWrong, 1);
}

TEST(PlateWatch, WarnsAboutTheConstraintErrorOfALooseNonlinearRun) {
    // The nonlinear fin at the user's settings (RK3, accuracy 0.1,
    // constraint tolerance 1e-3): the foreshortening constraint error is
    // reported during the run; at 1e-7 / 1e-9 it is not.
    for (const double accuracy : {0.1, 1e-7}) {
        FinPendulum p(Fidelity::Nonlinear);
        std::vector<std::string> messages;
        PlateWatchOptions o;
        o.interval_s = 0.005;
        o.onChange = [&](const PlateWatchEvent& e) { messages.push_back(e.message); };
        PlateWatch& watch = flexfold::watchPlates(p.system, p.fin, o);
        State s = p.system.realizeTopology();
        p.system.realize(s, Stage::Model);
        p.link.setAngle(s, 1.0);
        flexfold::IntegrationOptions io;
        io.method = "rk3";
        io.accuracy = accuracy;
        io.constraintTolerance = accuracy == 0.1 ? 1e-3 : 1e-9;
        flexfold::SystemStepper stepper(p.system, io);
        stepper.initialize(s);
        while (stepper.getTime() < 2.0 - 1e-12 && !stepper.isSimulationOver()) stepper.stepTo(2.0);
        const PlateValidity& worst = watch.getTracker(0).getWorst();
        bool constraint = false;
        for (const std::string& m : messages)
            constraint = constraint || m.find("constraint error") != std::string::npos;
        std::printf(
            "nonlinear, rk3 at %g: worst %s, constraint error %.3g m (%.3g of U_ref), %zu "
            "changes of verdict%s\n",
            accuracy, toString(worst.verdict), worst.constraintError_m, worst.constraintErrorRatio,
            messages.size(), constraint ? ", the constraint error among them" : "");
        for (const std::string& m : messages) std::printf("  %s\n", m.substr(0, 200).c_str());
        if (accuracy == 0.1) {
            EXPECT_NE(worst.verdict, PlateValidityVerdict::Valid);
            EXPECT_TRUE(constraint);
        } else
            EXPECT_FALSE(constraint);
    }
}
