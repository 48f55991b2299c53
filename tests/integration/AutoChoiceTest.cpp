// The automatic choice of SystemStepper ("auto"): on models whose step an
// explicit method's accuracy holds (a tall driven closed-loop lift moving
// metres, its damped free swing) it runs RK-Merson, on one whose stiff plate
// modes hold it (a plate pitched slowly) generalized-alpha, and on one whose
// cheaper method changes with the motion (pitched fast, then ringing) it
// follows; its cost in evaluations stays within 1.3x of the cheaper fixed
// method at the same accuracy (RK-Merson at the accuracy, generalized-alpha at
// accuracy / 100, as auto runs them), its error against a tight RK-Merson
// reference no worse than theirs. Hand-overs lose and repeat no report or
// event, and a System with an event trigger keeps RK-Merson, saying why.
#include "element/internal/LiftLinkage.h"
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/PlateModel.h"
#include "flexfold/integration/GeneralizedAlphaStepper.h"
#include "flexfold/integration/SystemStepper.h"

#include "SimTKsimbody.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace flexfold_test {
using namespace SimTK;
using flexfold::IntegrationOptions;
using flexfold::SystemStepper;
using flexfold::internal::LiftLinkage;
using flexfold::internal::LiftLinkageOptions;

namespace {

struct Outcome {
    std::vector<double> tip;  // plate tip deflection at every report
    double evaluations = 0;
    long steps = 0;
    std::vector<SystemStepper::MethodSegment> history;
    std::string summary;
};

// Integrates model m (its system, plate and tip point) from s to tEnd with
// reports every dt: the tip deflection at each, and the stepper's counts.
template <class Model>
Outcome record(Model& m, const State& s, const IntegrationOptions& o, double tEnd, double dt) {
    SystemStepper st(m.system, o);
    st.initialize(s);
    Outcome out;
    for (int k = 1; double(k) * dt <= tEnd * (1 + 1e-12); ++k) {
        const double t = k * dt;
        while (st.getTime() < t * (1 - 1e-14) && !st.isSimulationOver()) st.stepTo(t);
        const State& c = st.getState();
        m.system.realize(c, Stage::Position);
        out.tip.push_back(m.plate->calcDeflection(c, m.tipX, m.tipY));
    }
    out.evaluations = double(st.getNumRealizations());
    out.steps = st.getNumStepsTaken();
    out.history = st.getMethodHistory();
    out.summary = st.describeMethodHistory();
    return out;
}

// The lift of LiftLinkage.h (optionally damped at its driven bar) to tEnd.
Outcome runLift(const LiftLinkageOptions& lo, const IntegrationOptions& o, double tEnd,
                double dt, double damping = 0) {
    LiftLinkage m(lo);
    if (damping > 0) Force::MobilityLinearDamper(m.forces, m.barA, MobilizerUIndex(0), damping);
    State s = m.initial();
    return record(m, s, o, tEnd, dt);
}

double rmsRel(const std::vector<double>& a, const std::vector<double>& ref) {
    double e = 0, peak = 0;
    for (size_t i = 0; i < ref.size(); ++i) {
        e += (a[i] - ref[i]) * (a[i] - ref[i]);
        peak = std::max(peak, std::abs(ref[i]));
    }
    return std::sqrt(e / double(ref.size())) / peak;
}

IntegrationOptions method(const std::string& name, double acc) {
    IntegrationOptions o = IntegrationOptions::forMethod(name);
    o.accuracy = acc;
    return o;
}

// A plate cantilevered on a hub pitched through A rad by a smooth prescribed
// angle, A (1 - cos(pi t / T)) / 2 for t < T, then held: a large smooth
// motion, then a plate at rest (its modes ringing down, ζ = 0.02). The plate
// (0.4 m x 0.2 m, 4 mm, 8 modes) deflects 1.4 mm (A = 1, T = 1 s) to 21 mm
// (T = 0.25 s) at its tip.
class PitchThenHold : public Motion::Custom::Implementation {
public:
    PitchThenHold(double A, double T) : A_(A), T_(T) {}
    Motion::Level getLevel(const State&) const override { return Motion::Position; }
    void calcPrescribedPosition(const State& s, int, Real* q) const override {
        const double t = std::min(s.getTime(), T_);
        *q = 0.5 * A_ * (1 - std::cos(Pi * t / T_));
    }
    void calcPrescribedPositionDot(const State& s, int, Real* qd) const override {
        const double t = s.getTime();
        *qd = t < T_ ? 0.5 * A_ * Pi / T_ * std::sin(Pi * t / T_) : 0;
    }
    void calcPrescribedPositionDotDot(const State& s, int, Real* qdd) const override {
        const double t = s.getTime();
        *qdd = t < T_ ? 0.5 * A_ * (Pi / T_) * (Pi / T_) * std::cos(Pi * t / T_) : 0;
    }

private:
    double A_, T_;
};

struct PitchedPlate {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Pin hub;
    std::unique_ptr<flexfold::FlexiblePlate> plate;
    std::shared_ptr<flexfold::PlateModel> model;
    double tipX = 0.4, tipY = 0.1;
    explicit PitchedPlate(double T, double A = 1.0) {
        const Rotation R(Pi / 2, XAxis);  // the Pin's z along Ground's y: the plate pitches
        hub = MobilizedBody::Pin(matter.Ground(), Transform(R),
                                 Body::Rigid(MassProperties(5.0, Vec3(0), Inertia(0.1))),
                                 Transform(R));
        Motion::Custom(hub, new PitchThenHold(A, T));
        flexfold::PlateModelOptions pmo;
        pmo.spanwiseFunctions = 6;
        pmo.chordwiseFunctions = 3;
        flexfold::Material mat;
        mat.thickness_m = 0.004;  // first mode about 12 Hz
        model = std::make_shared<flexfold::PlateModel>(
            flexfold::Planform::rectangle(0.4, 0.2), mat, pmo);
        flexfold::FlexiblePlateOptions po;
        po.fidelity = flexfold::Fidelity::Nonlinear;
        po.numModes = 8;
        po.dampingRatio = {0.02};
        plate = std::make_unique<flexfold::FlexiblePlate>(forces, hub, Transform(Vec3(0.1, 0, 0)),
                                                          model, po);
    }
};

Outcome runPitched(const IntegrationOptions& o, double T, double tEnd, double dt,
                   double A = 1.0) {
    PitchedPlate m(T, A);
    State s = m.system.realizeTopology();
    return record(m, s, o, tEnd, dt);
}

// Simulated time the stretches of method `m` cover.
double timeOf(const Outcome& r, const std::string& m) {
    double t = 0;
    for (const auto& g : r.history)
        if (g.method == m) t += g.end_s - g.start_s;
    return t;
}

struct Model {
    std::string name;
    std::function<Outcome(const IntegrationOptions&)> run;
    double accuracy;
    const char* dominant;  // the method auto must run most of the time ("" : either)
};

std::vector<Model> models() {
    std::vector<Model> m;
    // The tall driven lift: metres of smooth motion, RK-Merson 2.8x cheaper.
    m.push_back({"driven lift", [](const IntegrationOptions& o) {
                     return runLift(LiftLinkageOptions(), o, 1.0, 0.01);
                 },
                 1e-5, "rk-merson"});
    // The lift swinging free on a spring, damped.
    m.push_back({"damped swing", [](const IntegrationOptions& o) {
                     LiftLinkageOptions lo;
                     lo.springStiffness_N_m_rad = 400;
                     return runLift(lo, o, 2.0, 0.01, 80);
                 },
                 1e-5, "rk-merson"});
    // A stiff plate (first mode 12 Hz) pitched through 1 rad in 1 s: RK-Merson
    // is held by the stability of its top modes, generalized-alpha 4.5x cheaper.
    m.push_back({"pitched plate", [](const IntegrationOptions& o) {
                     return runPitched(o, 1.0, 3.0, 0.01, 1.0);
                 },
                 1e-5, "generalized-alpha"});
    // Pitched in 0.25 s at 1e-6: the two cost about the same, and which is
    // cheaper changes as the plate rings down.
    m.push_back({"pitched fast", [](const IntegrationOptions& o) {
                     return runPitched(o, 0.25, 3.0, 0.01, 1.0);
                 },
                 1e-6, ""});
    return m;
}

}  // namespace

TEST(AutoChoice, NeverFarFromTheCheaperMethodAndAsAccurate) {
    for (const Model& mod : models()) {
        const Outcome ref = mod.run(method("rk-merson", 1e-10));
        const Outcome rk = mod.run(method("rk-merson", mod.accuracy));
        const Outcome ga = mod.run(method("generalized-alpha", mod.accuracy / 100));
        const Outcome au = mod.run(method("auto", mod.accuracy));
        const double eRk = rmsRel(rk.tip, ref.tip), eGa = rmsRel(ga.tip, ref.tip),
                     eAu = rmsRel(au.tip, ref.tip);
        std::printf("[ auto ] %-14s evaluations: rk-merson %6.0f, generalized-alpha %6.0f, auto "
                    "%6.0f (%.2fx the cheaper); tip error %.2g / %.2g / %.2g of the peak\n"
                    "         %s\n",
                    mod.name.c_str(), rk.evaluations, ga.evaluations, au.evaluations,
                    au.evaluations / std::min(rk.evaluations, ga.evaluations), eRk, eGa, eAu,
                    au.summary.c_str());
        EXPECT_LE(au.evaluations, 1.3 * std::min(rk.evaluations, ga.evaluations)) << mod.name;
        // It integrates with one or the other: its error is no worse than the
        // worse of theirs, and the reference is independent of all three.
        EXPECT_LE(eAu, 1.2 * std::max(eRk, eGa)) << mod.name;
        const double total = au.history.back().end_s - au.history.front().start_s;
        if (*mod.dominant) EXPECT_GT(timeOf(au, mod.dominant), 0.75 * total) << mod.name;
        // Both were tried: the probes at the start.
        EXPECT_GT(timeOf(au, "rk-merson"), 0) << mod.name;
        EXPECT_GT(timeOf(au, "generalized-alpha"), 0) << mod.name;
    }
}

namespace {

// Records every report time, and counts scheduled events in a discrete
// variable (so a repeated or lost event shows in the State handed back).
class Times : public PeriodicEventReporter {
public:
    Times(double dt, std::vector<double>& t) : PeriodicEventReporter(dt), t_(t) {}
    void handleEvent(const State& s) const override { t_.push_back(s.getTime()); }

private:
    std::vector<double>& t_;
};

class Counter : public PeriodicEventHandler {
public:
    Counter(double dt, std::vector<double>& t) : PeriodicEventHandler(dt), t_(t) {}
    void handleEvent(State& s, Real, bool&) const override { t_.push_back(s.getTime()); }

private:
    std::vector<double>& t_;
};

}  // namespace

TEST(AutoChoice, HandOversLoseAndRepeatNoReportOrEvent) {
    // The fast pitch hands over 3 times or more; the reports come every
    // 0.01 s and the events every 0.05, 0.02 or 0.01 s, so hand-overs fall
    // between, next to and (deferred) at them. (An event at the very time a
    // step of RK-Merson ended on its step limit was once lost this way.)
    struct Case {
        double accuracy, eventPeriod;
    };
    for (const Case c : {Case{1e-6, 0.05}, Case{1e-5, 0.02}, Case{1e-6, 0.01}}) {
        std::vector<double> eventsRk;
        for (const char* name : {"rk-merson", "auto"}) {
            PitchedPlate m(0.25, 1.0);
            std::vector<double> times, events;
            m.system.addEventReporter(new Times(0.01, times));
            m.system.addEventHandler(new Counter(c.eventPeriod, events));
            State s = m.system.realizeTopology();
            SystemStepper st(m.system, method(name, c.accuracy));
            st.initialize(s);
            while (st.getTime() < 3.0 * (1 - 1e-14)) st.stepTo(3.0);
            const std::string what = std::string(name) + " at " + std::to_string(c.accuracy) +
                                     ", events every " + std::to_string(c.eventPeriod) + " s";
            if (std::string(name) == "auto") EXPECT_GE(st.getNumMethodSwitches(), 3) << what;
            ASSERT_EQ(times.size(), 301u) << what;  // t = 0, 0.01, ..., 3
            for (size_t k = 0; k < times.size(); ++k)
                ASSERT_NEAR(times[k], 0.01 * double(k), 1e-12) << what << " report " << k;
            // Events at each period up to 3.0, each once (and at 0 if
            // Simbody's handler fires there: the fixed method is the reference).
            ASSERT_GE(double(events.size()), 3.0 / c.eventPeriod - 0.5) << what;
            for (size_t k = 1; k < events.size(); ++k)
                EXPECT_NEAR(events[k] - events[k - 1], c.eventPeriod, 1e-12)
                    << what << " event " << k;
            // One at the final time is the method's to handle or leave
            // (Simbody's TimeStepper returns there first, generalized-alpha
            // handles it); before it the two lists are the same.
            if (!events.empty() && events.back() > 3.0 - 1e-9) events.pop_back();
            if (std::string(name) == "rk-merson")
                eventsRk = events;
            else
                EXPECT_EQ(events, eventsRk) << what;
        }
    }
}

TEST(AutoChoice, AnEventTriggerKeepsRungeKuttaMersonAndSaysSo) {
    // x'' = -w² x from x = 1: a witness on x counts the zero crossings,
    // which happen at w t = pi/2 + k pi.
    class Crossings : public TriggeredEventHandler {
    public:
        Crossings(const MobilizedBody::Slider& b, int& n)
            : TriggeredEventHandler(Stage::Position), b_(b), n_(n) {}
        Real getValue(const State& s) const override { return b_.getQ(s); }
        void handleEvent(State&, Real, bool&) const override { ++n_; }

    private:
        MobilizedBody::Slider b_;
        int& n_;
    };
    MultibodySystem sys;
    SimbodyMatterSubsystem matter(sys);
    GeneralForceSubsystem forces(sys);
    MobilizedBody::Slider sl(matter.Ground(), Transform(),
                             Body::Rigid(MassProperties(1.0, Vec3(0), Inertia(1))), Transform());
    const double w = 2 * Pi;
    Force::MobilityLinearSpring(forces, sl, MobilizerQIndex(0), w * w, 0);
    int n = 0;
    sys.addEventHandler(new Crossings(sl, n));
    State s = sys.realizeTopology();
    sl.setQ(s, 1.0);
    SystemStepper st(sys, method("auto", 1e-8));
    st.initialize(s);
    const double tEnd = 3.1;  // crossings at 0.25, 0.75, ..., 2.75: 6
    while (st.getTime() < tEnd * (1 - 1e-14)) st.stepTo(tEnd);
    EXPECT_EQ(n, 6);
    EXPECT_NEAR(sl.getQ(st.getState()), std::cos(w * tEnd), 1e-6);
    const auto h = st.getMethodHistory();
    ASSERT_EQ(h.size(), 1u);
    EXPECT_EQ(h[0].method, "rk-merson");
    EXPECT_EQ(h[0].role, "only");
    EXPECT_NE(st.getAutomaticChoiceNote().find("1 event trigger"), std::string::npos)
        << st.getAutomaticChoiceNote();
    EXPECT_EQ(st.getNumMethodSwitches(), 0);
}

// generalized-alpha's estimate of the stiffest |λ| (the eigenvalues of the
// linearization its Newton Jacobian gives, which cap auto's RK-Merson steps;
// the flagship at a loose accuracy is ScenarioTest's) against the plate's
// own top natural frequency, from the Ritz model's eigenproblem: the hub held
// still, the plate at rest, so the linearization is the modal one and the
// damped pair's |λ| is ω exactly.
TEST(AutoChoice, TheStiffnessEstimateIsThePlatesTopNaturalFrequency) {
    PitchedPlate m(1.0, 0.0);  // a pitch of 0 rad: the hub held at 0
    State s = m.system.realizeTopology();
    flexfold::GeneralizedAlphaStepper ga(m.system);
    ga.initialize(s);
    EXPECT_EQ(ga.estimateLargestEigenvalueMagnitude(), 0.0);  // no Jacobian yet
    const double lam = ga.measureStiffness();
    const int n = m.plate->getNumModes();
    const double wTop = m.model->getNaturalFrequency_rad_s(n - 1);
    std::printf("[ auto ] stiffest |lambda| %.6g 1/s, the plate's mode %d %.6g rad/s (%.2e)\n",
                lam, n, wTop, lam / wTop - 1);
    EXPECT_NEAR(lam / wTop, 1.0, 1e-6);
    EXPECT_GT(ga.getNumJacobianEvaluations(), 0);
    EXPECT_EQ(ga.estimateLargestEigenvalueMagnitude(), lam);  // the same Jacobian
}

}  // namespace flexfold_test
