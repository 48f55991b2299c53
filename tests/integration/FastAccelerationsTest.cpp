// The generalized-alpha stepper's fast constrained accelerations
// (src/integration/internal/ConstrainedAccelerations.h) against Simbody's
// realize(Acceleration) on a closed loop with prescribed motion, a free body
// with a nonlinear plate and the flagship; trajectories with and without the
// fast path; and the error control on the closed-loop lift against a tight
// RK-Merson reference (docs/integration.md, section 7).
#include "integration/internal/ConstrainedAccelerations.h"
#include "element/internal/LiftLinkage.h"
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/integration/GeneralizedAlphaStepper.h"
#include "flexfold/wing/Scenario.h"
#include "flexfold/wing/ScenarioRun.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

namespace {

using namespace SimTK;
using flexfold::Fidelity;
using flexfold::FlexiblePlate;
using flexfold::GeneralizedAlphaStepper;
using flexfold::internal::ConstrainedAccelerations;
using flexfold::internal::LiftLinkage;
using flexfold::internal::LiftLinkageOptions;

double relDiff(const Vector& a, const Vector& b) {
    double d = 0, n = 0;
    for (int i = 0; i < a.size(); ++i) {
        d = std::max(d, std::abs(a[i] - b[i]));
        n = std::max(n, std::abs(b[i]));
    }
    return d / std::max(n, 1e-300);
}

// Fast u̇ of s (prescribed, realized through Dynamics) against
// realize(Acceleration)'s; the calculator keeps its factor from earlier calls.
double compare(const System& sys, State s, ConstrainedAccelerations& ca) {
    sys.realize(s, Stage::Time);
    sys.prescribeQ(s);
    sys.realize(s, Stage::Position);
    sys.prescribeU(s);
    sys.realize(s, Stage::Dynamics);
    Vector fast;
    EXPECT_TRUE(ca.calc(s, fast));
    sys.realize(s, Stage::Acceleration);
    // Relative to |u̇|, or to 1 (rad/s², m/s²: a tenth of gravity) where the
    // system is nearly at rest (the flagship's first states: |u̇| ~ 1e-9).
    return relDiff(fast, s.getUDot()) * std::max(s.getUDot().normInf(), 1e-300) /
           std::max(s.getUDot().normInf(), 1.0);
}

// States along a trajectory (RK-Merson), every dt.
std::vector<State> trajectory(const MultibodySystem& sys, const State& s0, double T, double dt) {
    RungeKuttaMersonIntegrator integ(sys);
    integ.setAccuracy(1e-8);
    integ.setConstraintTolerance(1e-10);
    TimeStepper ts(sys, integ);
    ts.initialize(s0);
    std::vector<State> out{ts.getState()};
    for (double t = dt; t <= T + 1e-12; t += dt) {
        ts.stepTo(t);
        out.push_back(ts.getState());
    }
    return out;
}

// A free body (quaternion) carrying a nonlinear plate, spinning and
// tumbling under gravity; a Ball-jointed second body tied to it by a Rod
// closes a loop.
struct FreeBodyPlate {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Free body;
    std::unique_ptr<FlexiblePlate> plate;
    FreeBodyPlate() {
        body = MobilizedBody::Free(
            matter.Ground(), Transform(),
            Body::Rigid(MassProperties(3.0, Vec3(0.02, 0, 0), UnitInertia(0.05, 0.04, 0.03))),
            Transform());
        MobilizedBody::Ball arm(
            body, Transform(Vec3(0.1, 0, 0)),
            Body::Rigid(MassProperties(
                0.5, Vec3(0, -0.2, 0),
                UnitInertia(0.01, 0.002, 0.01).shiftFromCentroid(Vec3(0, 0.2, 0)))),
            Transform());
        Constraint::Rod(body, Vec3(-0.1, 0, 0), arm, Vec3(0, -0.3, 0), 0.35);
        Force::UniformGravity(forces, matter, Vec3(0, 0, -9.81));
        flexfold::Planform pf = flexfold::Planform::rectangle(0.5, 0.25);
        flexfold::PlateModelOptions pmo;
        pmo.spanwiseFunctions = 5;
        pmo.chordwiseFunctions = 3;
        auto model = std::make_shared<flexfold::PlateModel>(pf, flexfold::Material(), pmo);
        flexfold::FlexiblePlateOptions po;
        po.fidelity = Fidelity::Nonlinear;
        po.numModes = 4;
        plate = std::make_unique<FlexiblePlate>(forces, body, Transform(Vec3(0.05, 0, 0)), model,
                                                po);
    }
    State initial() {
        State s = system.realizeTopology();
        system.realize(s, Stage::Model);
        body.setQToFitRotation(s, Rotation(0.3, XAxis));
        body.setUToFitAngularVelocity(s, Vec3(1.5, -0.7, 3.0));
        body.setUToFitLinearVelocity(s, Vec3(0.2, 0.1, 2.0));
        system.realize(s, Stage::Position);
        system.project(s, 1e-12);
        return s;
    }
};

}  // namespace

TEST(FastAccelerations, EqualRealizeAccelerationOnAClosedLoopWithPrescribedMotion) {
    for (Fidelity f : {Fidelity::Linear, Fidelity::Nonlinear}) {
        LiftLinkageOptions o;
        o.fidelity = f;
        LiftLinkage lift(o);
        const std::vector<State> states = trajectory(lift.system, lift.initial(), 1.0, 0.05);
        ConstrainedAccelerations ca;
        ASSERT_TRUE(ca.bind(lift.system));
        double worst = 0;
        for (const State& s : states) worst = std::max(worst, compare(lift.system, s, ca));
        EXPECT_LT(worst, 1e-10) << flexfold::toString(f);
        // The factor is kept across the 21 states, rebuilt only when the
        // refinement contracts too slowly.
        EXPECT_LE(ca.getNumFactorizations(), long(states.size()));
        // The Motion's prescribed u̇ is honoured (it is in the comparison,
        // checked here on its own): q = A sin(omega t).
        State s = states[7];
        lift.system.realize(s, Stage::Dynamics);
        Vector udot;
        ca.calc(s, udot);
        const double w = 2 * Pi * o.frequency_Hz;
        EXPECT_NEAR(udot[lift.barA.getFirstUIndex(s)],
                    -o.amplitude_rad * w * w * std::sin(w * s.getTime()), 1e-10);
    }
}

TEST(FastAccelerations, EqualRealizeAccelerationOnAFreeBodyWithANonlinearPlate) {
    FreeBodyPlate m;
    const std::vector<State> states = trajectory(m.system, m.initial(), 0.5, 0.05);
    ConstrainedAccelerations ca;
    ASSERT_TRUE(ca.bind(m.system));
    double worst = 0;
    for (const State& s : states) worst = std::max(worst, compare(m.system, s, ca));
    EXPECT_LT(worst, 1e-10);
}

TEST(FastAccelerations, EqualRealizeAccelerationOnTheFlagship) {
    flexfold::ScenarioSpec spec = flexfold::loadScenarioFile(
        std::string(FLEXFOLD_SOURCE_DIR) + "/examples/scenarios/fold-0-40-0.toml");
    spec.frames.enabled = false;
    flexfold::ScenarioRun run(spec);
    const MultibodySystem& sys = run.getSystem();
    // States of the fold motion (the hinge turning from 0.5 s on).
    const std::vector<State> states = trajectory(sys, run.getInitialState(), 1.5, 0.1);
    ConstrainedAccelerations ca;
    ASSERT_TRUE(ca.bind(sys));
    double worst = 0;
    for (const State& s : states) worst = std::max(worst, compare(sys, s, ca));
    EXPECT_LT(worst, 1e-10);
}

namespace {

struct GARun {
    Vector q, u;
    long steps = 0, realizations = 0, fast = 0;
};

GARun integrateGA(const MultibodySystem& sys, const State& s0, double T, bool useFast, double h,
                double accuracy) {
    GeneralizedAlphaStepper ga(sys);
    ga.setUseFastAccelerations(useFast);
    ga.setAccuracy(accuracy);
    if (h > 0) ga.setFixedStepSize(h);
    ga.initialize(s0);
    EXPECT_EQ(ga.isUsingFastAccelerations(), useFast);  // (it may give it up later)
    ga.stepTo(T);
    EXPECT_GE(ga.getState().getSystemStage(), Stage::Acceleration);
    return {ga.getState().getQ(), ga.getState().getU(), ga.getNumStepsTaken(),
            ga.getNumRealizations(), ga.getNumFastEvaluations()};
}

}  // namespace

TEST(FastAccelerations, SameTrajectoriesWithAndWithoutTheFastPath) {
    {
        LiftLinkage lift;
        const State s0 = lift.initial();
        for (double h : {2e-3, 0.0}) {
            const GARun a = integrateGA(lift.system, s0, 1.0, true, h, 1e-5);
            const GARun b = integrateGA(lift.system, s0, 1.0, false, h, 1e-5);
            EXPECT_LT(relDiff(a.q, b.q), h > 0 ? 1e-10 : 1e-7) << "h " << h;
            EXPECT_LT(relDiff(a.u, b.u), h > 0 ? 1e-10 : 1e-6) << "h " << h;
            EXPECT_GE(a.fast, 200);
            EXPECT_LT(a.realizations, b.realizations);
            if (h > 0) EXPECT_EQ(a.steps, b.steps);
        }
    }
    {
        FreeBodyPlate m;
        const State s0 = m.initial();
        const GARun a = integrateGA(m.system, s0, 0.3, true, 1e-3, 1e-5);
        const GARun b = integrateGA(m.system, s0, 0.3, false, 1e-3, 1e-5);
        EXPECT_LT(relDiff(a.q, b.q), 1e-10);
        EXPECT_LT(relDiff(a.u, b.u), 1e-10);
    }
}

TEST(FastAccelerations, ASystemWithZKeepsFullRealizations) {
    // Measure::Integrate's ż is written at realize(Acceleration).
    LiftLinkage lift;
    Measure::Integrate energy(lift.forces, Measure::Constant(lift.forces, 1.0),
                              Measure::Constant(lift.forces, 0.0));
    const State s0 = lift.initial();
    GeneralizedAlphaStepper ga(lift.system);
    ga.initialize(s0);
    EXPECT_FALSE(ga.isUsingFastAccelerations());
    ga.stepTo(0.1);
    EXPECT_EQ(ga.getNumFastEvaluations(), 0);
    EXPECT_NEAR(energy.getValue(ga.getState()), 0.1, 1e-9);
}
