// A plate on a closed loop: assembling it deflected (SimTK::Assembler),
// projecting velocities set by hand (System::projectU), starting from the
// static equilibrium and closing the energy balance of a driven run, checked
// against the parallelogram's closed-form closure and velocities and against
// energy conservation (docs/composing.md, "Closed loops";
// examples/ExampleClosedLoopDeck.cpp is the narrated version).
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/PrescribedWork.h"
#include "flexfold/element/StaticEquilibrium.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

namespace flexfold_test {
using namespace SimTK;
using flexfold::FlexiblePlate;
using flexfold::FlexiblePlateOptions;
using testing::HasSubstr;

namespace {

Body::Rigid bar(double m, double L) {
    const Vec3 c(L / 2, 0, 0);
    return Body::Rigid(MassProperties(m, c, Inertia(c, m) + Inertia(0.002)));
}

// The example's parallelogram lift in the x-y plane (gravity −y): crank and
// rocker of L on ground pivots d apart, coupler d, closed by a Ball; the
// crank's q = 0 at theta0. Closed, rocker q = crank q and coupler q =
// −(theta0 + crank q), so rocker u = crank u = −coupler u. A nonlinear plate
// of 4 modes is cantilevered from the coupler out of the plane, normal up.
// The crank is driven by Motion::Sinusoid (A sin(w t)) unless `driven` is
// false.
struct Lift {
    static constexpr double kPi = 3.14159265358979323846;
    static constexpr double L = 0.3, d = 0.4, theta0 = kPi / 3, A = 0.4, w = 2 * kPi * 1.5;
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Pin crank, coupler, rocker;
    Constraint::Ball loop;
    std::unique_ptr<FlexiblePlate> deck;
    flexfold::PrescribedWorkMeasures work;
    explicit Lift(bool driven) {
        Force::UniformGravity(forces, matter, Vec3(0, -9.81, 0));
        const Rotation tilt(theta0, ZAxis);
        crank = MobilizedBody::Pin(matter.Ground(), Transform(tilt), bar(1, L), Transform());
        coupler = MobilizedBody::Pin(crank, Transform(Vec3(L, 0, 0)), bar(2, d), Transform());
        rocker = MobilizedBody::Pin(matter.Ground(), Transform(tilt, Vec3(d, 0, 0)), bar(1, L),
                                    Transform());
        loop = Constraint::Ball(coupler, Vec3(d, 0, 0), rocker, Vec3(L, 0, 0));
        if (driven) Motion::Sinusoid(crank, Motion::Position, A, w, 0);
        flexfold::Material mat;
        mat.thickness_m = 0.004;
        flexfold::PlateModelOptions basis;
        basis.spanwiseFunctions = 4;
        basis.chordwiseFunctions = 3;
        auto model = std::make_shared<flexfold::PlateModel>(flexfold::Planform::rectangle(0.3, 0.3),
                                                            mat, basis);
        FlexiblePlateOptions po;
        po.numModes = 4;
        Mat33 R;  // x_F = z_B, y_F = x_B, z_F = y_B
        R.col(0) = Vec3(0, 0, 1);
        R.col(1) = Vec3(1, 0, 0);
        R.col(2) = Vec3(0, 1, 0);
        deck = std::make_unique<FlexiblePlate>(forces, coupler,
                                               Transform(Rotation(R), Vec3(0.05, 0, 0)), model, po);
        work = flexfold::addPrescribedWorkMeasures(forces);
        system.realizeTopology();
    }
    // Open loop (coupler and rocker at 0), crank at q1, deck deflected by η0.
    State guess(double q1, const Vector& eta0) {
        State s = system.getDefaultState();
        system.realize(s, Stage::Model);
        crank.setQ(s, q1);
        deck->setModalAmplitudes(s, eta0);
        system.realize(s, Stage::Position);
        return s;
    }
    double loopError(const State& s) const {
        system.realize(s, Stage::Position);
        return max(abs(loop.getPositionErrorsAsVector(s)));
    }
    // Largest departure from the parallelogram's closed-form closure.
    double closureError(const State& s) const {
        return std::max(std::abs(rocker.getQ(s) - crank.getQ(s)),
                        std::abs(coupler.getQ(s) + theta0 + crank.getQ(s)));
    }
};

Vector deflection() {  // about 3 mm at the tip: 1st and 2nd modes
    Vector eta(4, 0.0);
    eta[0] = 1.3e-3;
    eta[1] = 2.6e-4;
    return eta;
}

double relativeChange(const Vector& a, const Vector& b) {
    return max(abs(a - b)) / max(abs(b));
}

}  // namespace

TEST(ClosedLoopAssembly, AssemblerKeepsASetDeflectionAndClosesTheLoopToItsTolerance) {
    Lift lift(true);
    const Vector eta0 = deflection();
    const State guess = lift.guess(0, eta0);
    ASSERT_GT(lift.loopError(guess), 0.1);  // far from closed

    State right = guess;
    Assembler tight(lift.system);
    tight.setErrorTolerance(1e-10);
    tight.assemble(right);
    State naive = guess;
    Assembler(lift.system).assemble(naive);
    std::printf(
        "tolerance 1e-10: loop error %.2e m, closure error %.2e rad, deflection changed "
        "by %.2e, foreshortening error %.2e m\n",
        lift.loopError(right), lift.closureError(right),
        relativeChange(lift.deck->getModalAmplitudes(right), eta0),
        lift.deck->calcConstraintError(right));
    std::printf(
        "default tolerance 1e-4: loop error %.2e m, closure error %.2e rad, deflection "
        "changed by %.2e\n",
        lift.loopError(naive), lift.closureError(naive),
        relativeChange(lift.deck->getModalAmplitudes(naive), eta0));
    // The deck's q are free in both, yet neither moves them: the loop's
    // equations do not involve them and their own constraint holds.
    EXPECT_LE(relativeChange(lift.deck->getModalAmplitudes(right), eta0), 1e-12);
    EXPECT_LE(relativeChange(lift.deck->getModalAmplitudes(naive), eta0), 1e-12);
    EXPECT_LE(lift.deck->calcConstraintError(right), 1e-12);
    EXPECT_LE(lift.loopError(right), 1e-10);
    EXPECT_LE(lift.closureError(right), 1e-9);
    EXPECT_NEAR(lift.crank.getQ(right), 0, 1e-15);  // held at the Motion's q(0)
    // System::projectQ from the same guess (the Motion's q prescribed first)
    // leaves the deck alone too.
    State projected = guess;
    lift.system.realize(projected, Stage::Time);
    lift.system.prescribeQ(projected);
    lift.system.realize(projected, Stage::Position);
    lift.system.projectQ(projected, 1e-12);
    std::printf("projectQ: loop error %.2e m, deflection changed by %.2e\n",
                lift.loopError(projected),
                relativeChange(lift.deck->getModalAmplitudes(projected), eta0));
    EXPECT_LE(lift.loopError(projected), 1e-12);
    EXPECT_LE(lift.closureError(projected), 1e-9);
    EXPECT_LE(relativeChange(lift.deck->getModalAmplitudes(projected), eta0), 1e-12);
    // The default tolerance leaves the loop open (2.5e-5 m measured).
    EXPECT_GT(lift.loopError(naive), 1e-6);
    EXPECT_LE(lift.loopError(naive), 1e-4);
}

TEST(ClosedLoopAssembly, LockingThePlateInTheAssemblerIsRefused) {
    // Ipopt keeps the deck's six foreshortening equations and counts more
    // equations (3 + 6) than free q (2).
    Lift lift(true);
    State s = lift.guess(0, deflection());
    Assembler assembler(lift.system);
    for (MobilizedBodyIndex b : lift.deck->getCarrierBodies()) assembler.lockMobilizer(b);
    EXPECT_THAT([&] { assembler.assemble(s); },
                testing::Throws<std::exception>(testing::Property(
                    &std::exception::what, HasSubstr("Not enough degrees of freedom"))));
}

TEST(ClosedLoopAssembly, AFreeDriverKeepsItsAngleOnlyWhenLocked) {
    Lift lift(false);
    const Vector eta0 = deflection();
    State guess = lift.guess(0.25, eta0);
    lift.coupler.setQ(guess, -(Lift::theta0 + 0.25) + 0.2);
    lift.rocker.setQ(guess, 0.05);
    State naive = guess, held = guess;
    Assembler(lift.system).assemble(naive);
    Assembler assembler(lift.system);
    assembler.lockMobilizer(lift.crank);
    assembler.setErrorTolerance(1e-10);
    assembler.assemble(held);
    std::printf("crank set to 0.25 rad: %.6f rad unlocked, %.6f rad locked (closure error %.2e)\n",
                lift.crank.getQ(naive), lift.crank.getQ(held), lift.closureError(held));
    EXPECT_GT(std::abs(lift.crank.getQ(naive) - 0.25), 0.1);
    EXPECT_NEAR(lift.crank.getQ(held), 0.25, 1e-15);
    EXPECT_LE(lift.closureError(held), 1e-9);
    EXPECT_LE(relativeChange(lift.deck->getModalAmplitudes(held), eta0), 1e-12);
}

TEST(ClosedLoopAssembly, AGuessFarFromTheClosureMayLandOnTheOtherBranch) {
    // Crank locked at 0.25 rad, coupler and rocker guessed at 0: the
    // Assembler closes the loop on the crossed (anti-parallelogram) branch.
    Lift lift(false);
    State s = lift.guess(0.25, deflection());
    Assembler assembler(lift.system);
    assembler.lockMobilizer(lift.crank);
    assembler.setErrorTolerance(1e-10);
    assembler.assemble(s);
    std::printf("far guess: loop error %.2e m, rocker q - crank q = %.4f rad\n", lift.loopError(s),
                lift.rocker.getQ(s) - lift.crank.getQ(s));
    EXPECT_LE(lift.loopError(s), 1e-10);
    EXPECT_GT(lift.closureError(s), 0.1);
}

TEST(ClosedLoopAssembly, ProjectUKeepsAHandSetSpeedOnlyWhenLockedAndRatesSetThroughThePlate) {
    Lift lift(false);
    State s = lift.guess(0.25, deflection());
    Assembler assembler(lift.system);
    assembler.lockMobilizer(lift.crank);
    assembler.setErrorTolerance(1e-12);
    lift.coupler.setQ(s, -(Lift::theta0 + 0.25) + 0.2);
    lift.rocker.setQ(s, 0.05);
    assembler.assemble(s);
    lift.system.realize(s, Stage::Position);
    const double Omega = Lift::A * Lift::w;  // 3.77 rad/s
    Vector etaDot(4, 0.0);
    etaDot[0] = 0.05;
    etaDot[2] = -0.02;
    lift.crank.setU(s, Omega);
    lift.deck->setModalRates(s, etaDot);

    State byHand = s;
    lift.system.realize(byHand, Stage::Velocity);
    lift.system.projectU(byHand, 1e-12);
    State locked = s;
    lift.crank.lockAt(locked, Omega, Motion::Velocity);
    lift.system.realize(locked, Stage::Velocity);
    lift.system.projectU(locked, 1e-12);
    lift.crank.unlock(locked);
    lift.system.realize(locked, Stage::Velocity);
    std::printf(
        "crank set to %.4f rad/s: %.4f after projectU, %.12f locked (coupler %.12f, rocker "
        "%.12f); loop velocity error %.2e; deck rates changed by %.2e\n",
        Omega, lift.crank.getU(byHand), lift.crank.getU(locked), lift.coupler.getU(locked),
        lift.rocker.getU(locked), max(abs(lift.loop.getVelocityErrorsAsVector(locked))),
        relativeChange(lift.deck->getModalRates(locked), etaDot));
    EXPECT_LT(lift.crank.getU(byHand), 0.2 * Omega);  // 0.128 rad/s measured
    EXPECT_NEAR(lift.crank.getU(locked), Omega, 1e-12 * Omega);
    EXPECT_NEAR(lift.coupler.getU(locked), -Omega, 1e-9 * Omega);
    EXPECT_NEAR(lift.rocker.getU(locked), Omega, 1e-9 * Omega);
    EXPECT_LE(max(abs(lift.loop.getVelocityErrorsAsVector(locked))), 1e-12);
    EXPECT_LE(max(abs(locked.getUErr())), 1e-12);  // the deck's velocity constraint too
    EXPECT_LE(relativeChange(lift.deck->getModalRates(locked), etaDot), 1e-12);

    // Rates written into the carriers' transverse u (not through
    // setModalRates) miss the in-plane rates the foreshortening needs, and
    // projectU repairs them by changing the deflection rates too.
    State raw = locked;
    const std::vector<UIndex> ui = lift.deck->getUIndices(raw);
    for (UIndex u : ui) raw.updU()[u] = 0;
    int k = 0;
    for (MobilizedBodyIndex b : lift.deck->getCarrierBodies()) {
        const int nu = lift.matter.getMobilizedBody(b).getNumU(raw);
        raw.updU()[ui[k + nu - 1]] =
            locked.getU()[ui[k + nu - 1]];  // Slider: z; Translation: x, y, z
        k += nu;
    }
    lift.system.realize(raw, Stage::Velocity);
    const double rawError = max(abs(raw.getUErr()));
    lift.system.projectU(raw, 1e-12);
    std::printf(
        "rates written to the transverse u: velocity constraint error %.2e, after projectU "
        "deflection rates changed by %.2e\n",
        rawError, relativeChange(lift.deck->getModalRates(raw), etaDot));
    EXPECT_GT(rawError, 1e-7);
    EXPECT_GT(relativeChange(lift.deck->getModalRates(raw), etaDot), 1e-7);
}

TEST(ClosedLoopAssembly, StaticSolveThenProjectUGivesVelocitiesConsistentWithTheLoop) {
    Lift lift(true);
    State s = lift.guess(0, deflection());
    Assembler assembler(lift.system);
    assembler.setErrorTolerance(1e-10);
    assembler.assemble(s);
    const flexfold::StaticSolveResult r = flexfold::solveStaticEquilibrium(lift.system, s);
    const double Omega = Lift::A * Lift::w;
    const double before = max(abs(lift.loop.getVelocityErrorsAsVector(s)));
    EXPECT_NEAR(lift.crank.getU(s), Omega, 1e-12);  // the Motion's speed
    EXPECT_EQ(lift.coupler.getU(s), 0);             // the free u at rest
    lift.system.projectU(s, 1e-12);
    std::printf(
        "equilibrium: %d iterations, max |udot| %.2e, tip %.6f mm; loop velocity error "
        "%.3f m/s, after projectU %.2e (crank %.6f, coupler %.6f, rocker %.6f)\n",
        r.iterations, r.residualNorm, 1e3 * lift.deck->calcDeflection(s, 0.3, 0.15), before,
        max(abs(lift.loop.getVelocityErrorsAsVector(s))), lift.crank.getU(s), lift.coupler.getU(s),
        lift.rocker.getU(s));
    EXPECT_GT(before, 1.0);
    EXPECT_LE(max(abs(s.getUErr())), 1e-12);
    EXPECT_NEAR(lift.crank.getU(s), Omega, 1e-12);  // prescribed: projectU cannot change it
    EXPECT_NEAR(lift.coupler.getU(s), -Omega, 1e-9);
    EXPECT_NEAR(lift.rocker.getU(s), Omega, 1e-9);
    EXPECT_LE(max(abs(lift.deck->getModalRates(s))), 1e-12);  // deck at rest on the coupler
}

TEST(ClosedLoopAssembly, EnergyBalanceOfTheDrivenRunClosesToTheIntegratorAccuracy) {
    for (double accuracy : {1e-6, 1e-8}) {
        Lift lift(true);
        State s = lift.guess(0, Vector(4, 0.0));
        Assembler assembler(lift.system);
        assembler.setErrorTolerance(1e-10);
        assembler.assemble(s);
        flexfold::solveStaticEquilibrium(lift.system, s);
        RungeKuttaMersonIntegrator integ(lift.system);
        integ.setAccuracy(accuracy);
        integ.setConstraintTolerance(1e-2 * accuracy);
        TimeStepper ts(lift.system, integ);
        ts.initialize(s);  // projects the velocities as projectU does above
        const auto balance = [&](const State& st) {
            lift.system.realize(st, Stage::Acceleration);
            return lift.system.calcEnergy(st) - lift.work.motionWork.getValue(st) -
                   lift.work.constraintWork.getValue(st);
        };
        const double B0 = balance(integ.getState());
        double worst = 0, maxWork = 0, maxWc = 0, tipMin = 0;
        for (int k = 1; k <= 100; ++k) {
            ts.stepTo(0.005 * k);
            const State& st = integ.getState();
            worst = std::max(worst, std::abs(balance(st) - B0));
            maxWork = std::max(maxWork, std::abs(lift.work.motionWork.getValue(st)));
            maxWc = std::max(maxWc, std::abs(lift.work.constraintWork.getValue(st)));
            tipMin = std::min(tipMin, lift.deck->calcDeflection(st, 0.3, 0.15));
        }
        std::printf(
            "accuracy %.0e: %d steps, largest |E - W - E0| %.2e J = %.2e of the largest "
            "|W_motion| %.4f J; largest |W_constraint| %.2e J; lowest tip %.4f mm\n",
            accuracy, integ.getNumStepsTaken(), worst, worst / maxWork, maxWork, maxWc,
            1e3 * tipMin);
        EXPECT_GT(maxWork, 1.0);  // the drive does real work
        EXPECT_LT(worst, accuracy * maxWork) << accuracy;
        EXPECT_LT(maxWc, 1e-6 * maxWork);  // the Ball and the foreshortening are workless
    }
}

}  // namespace flexfold_test
