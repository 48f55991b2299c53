// A flexible deck on a mechanism nobody here wrote: Simbody's scissor lift
// (examples/ExampleScissorLift.cpp of the Simbody sources, planar in X-Y,
// Y up, pins along Z), rebuilt from scratch as a user would and given the
// platform a real lift has: a deck pinned along its root edge at the top of
// one scissor link and resting at its far end on pads at the top of the
// other (PlatePointSupport::pointInPlane: rollers, the deck slides on them).
// Checked against what does not come from the element: the deck's sag and
// the pads' reaction against the simply supported Euler-Bernoulli beam
// (5 q L⁴/(384 EI), q L/2), its static equilibrium found by flexfold's
// solveStaticEquilibrium with the lift held by its drive; then the lift
// driven up and down: the energy balance with the drive's work and the
// constraint errors of the scissor's loop and of the pads.
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/PlatePointSupport.h"
#include "flexfold/element/PrescribedWork.h"
#include "flexfold/element/StaticEquilibrium.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

namespace flexfold_test {
using namespace SimTK;

namespace {

// The drive of link A: q(t) = a (1 − cos ωt), starting at rest (Motion::
// Sinusoid has no offset and starts at its largest speed).
class LiftDrive : public Motion::Custom::Implementation {
public:
    LiftDrive(double amplitude_rad, double omega_rad_s) : a_(amplitude_rad), w_(omega_rad_s) {}
    Motion::Level getLevel(const State&) const override { return Motion::Position; }
    void calcPrescribedPosition(const State& s, int, Real* q) const override {
        q[0] = a_ * (1 - std::cos(w_ * s.getTime()));
    }
    void calcPrescribedPositionDot(const State& s, int, Real* qdot) const override {
        qdot[0] = a_ * w_ * std::sin(w_ * s.getTime());
    }
    void calcPrescribedPositionDotDot(const State& s, int, Real* qdotdot) const override {
        qdotdot[0] = a_ * w_ * w_ * std::cos(w_ * s.getTime());
    }

private:
    double a_, w_;
};

// Link of length 2 l along its body x axis, centred on its body origin.
Body::Rigid link(double mass, double halfLength) {
    return Body::Rigid(MassProperties(mass, Vec3(0), UnitInertia::brick(halfLength, 0.02, 0.01)));
}

// The deck: aluminium, 6 mm, 0.1 m wide, ν = 0 (so that the beam formulas
// are its reference), span `span_m`.
std::shared_ptr<const flexfold::PlateModel> deck(double span_m) {
    flexfold::Material m;
    m.youngsModulus_Pa = 70e9;
    m.poissonRatio = 0;
    m.density_kg_m3 = 2700;
    m.thickness_m = 0.006;
    flexfold::PlateModelOptions o;  // the default basis
    return std::make_shared<flexfold::PlateModel>(flexfold::Planform::rectangle(span_m, 0.1), m, o);
}

// One scissor level: link A pinned to Ground at its lower end, at angle
// alpha0 + q_A (q_A driven); link B pinned to A at both midpoints, its lower
// end on a Ground roller (y = 0); the platform pinned at B's upper end; the
// deck clamped on the platform along its root edge (so hinged to B), its
// far corners on pads fixed on A's upper end.
struct ScissorLift {
    static constexpr double l = 0.5, chord = 0.1;
    const double alpha0 = 30 * Pi / 180;
    const double span = 2 * l * std::cos(alpha0);  // the tops' distance at alpha0
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Pin A, B, platform;
    std::unique_ptr<flexfold::FlexiblePlate> plate;
    std::vector<flexfold::PlatePointSupport> pads;
    std::unique_ptr<flexfold::PrescribedWorkMeasures> work;

    ScissorLift(flexfold::Fidelity fidelity, int modes, double driveAmplitude_rad) {
        Force::UniformGravity(forces, matter, Vec3(0, -9.81, 0));
        // q_A = 0 at alpha0: the inboard frame carries the offset.
        A = MobilizedBody::Pin(matter.Ground(), Transform(Rotation(alpha0, ZAxis)), link(1.0, l),
                               Transform(Vec3(-l, 0, 0)));
        // B turns by −2 alpha relative to A (B's x from its upper to its
        // lower end); the same offset trick makes q_B = 0 there.
        B = MobilizedBody::Pin(A, Transform(Rotation(-2 * alpha0, ZAxis)), link(1.0, l),
                               Transform());
        Constraint::PointInPlane(matter.Ground(), UnitVec3(YAxis), 0, B, Vec3(l, 0, 0));
        // The platform at B's upper end, level at q = 0; massless (the deck
        // is its mass).
        platform = MobilizedBody::Pin(B, Transform(Rotation(alpha0, ZAxis), Vec3(-l, 0, 0)),
                                      Body::Rigid(MassProperties(0, Vec3(0), Inertia(0))),
                                      Transform());
        // Deck frame F: span along X, normal up (+Y), chord along −Z,
        // centred on the scissor's plane.
        flexfold::FlexiblePlateOptions o;
        o.fidelity = fidelity;
        o.numModes = modes;
        plate = std::make_unique<flexfold::FlexiblePlate>(
            forces, platform, Transform(Rotation(-Pi / 2, XAxis), Vec3(0, 0, chord / 2)),
            deck(span), o);
        // Pads on A's upper end: planes through it, level at alpha0 (Ground's
        // Y in A's frame).
        const Vec3 top_A(l, 0, 0), up_A(std::sin(alpha0), std::cos(alpha0), 0);
        for (double y : {0.0, chord})
            pads.push_back(flexfold::PlatePointSupport::pointInPlane(*plate, span, y, A, up_A,
                                                                     dot(up_A, top_A)));
        // The drive (amplitude 0: the lift held at alpha0).
        Motion::Custom(A, new LiftDrive(driveAmplitude_rad, 2 * Pi * 0.5));
        work = std::make_unique<flexfold::PrescribedWorkMeasures>(
            flexfold::addPrescribedWorkMeasures(forces));
    }
    // The deck's sag at mid-span, mid-chord, from the line of its supports
    // (w measured in F, which turns with the platform).
    double sag(const State& s) const {
        const double y = chord / 2;
        return plate->calcDeflection(s, span / 2, y) -
               0.5 * (plate->calcDeflection(s, 0, y) + plate->calcDeflection(s, span, y));
    }
};

}  // namespace

TEST(ScissorLiftDeck, StaticSagAndPadReactionsAreThoseOfTheSimplySupportedBeam) {
    const double EI = 70e9 * 0.1 * std::pow(0.006, 3) / 12, q = 2700 * 0.1 * 0.006 * 9.81;
    std::printf("[ scissor deck ] modes | sag / (5qL^4/384EI) - 1, pads / (qL/2) - 1\n");
    double previous = 1;
    for (int modes : {4, 8, 12}) {
        ScissorLift lift(flexfold::Fidelity::Linear, modes, 0);
        const double L = lift.span;
        State s = lift.system.realizeTopology();
        lift.system.realize(s, Stage::Velocity);
        for (const auto& p : lift.pads) EXPECT_LT(p.calcPositionError(s), 1e-15);
        // The default acceleration tolerance, 1e-9 m/s², is below the
        // round-off of this deck's forces with 12 modes (the solver says so).
        flexfold::StaticSolveOptions so;
        so.accelerationTolerance = 1e-7;
        const flexfold::StaticSolveResult r = flexfold::solveStaticEquilibrium(lift.system, s, so);
        lift.system.realize(s, Stage::Acceleration);
        const double sag = -lift.sag(s), beam = 5 * q * std::pow(L, 4) / (384 * EI);
        double pads = 0;
        for (const auto& p : lift.pads) pads += p.findForceOnPlateInGround(s)[1];
        const double eSag = sag / beam - 1, eReaction = pads / (q * L / 2) - 1;
        std::printf("[ scissor deck ] %2d    | %+.3e  %+.3e  (sag %.4f mm, %d Newton steps)\n",
                    modes, eSag, eReaction, 1e3 * sag, r.iterations);
        EXPECT_LT(std::abs(eSag), previous);
        previous = std::abs(eSag);
        // Statics of the whole deck about the platform's pin, exact but for
        // the platform's turn (β ≈ −3.4e-3 rad: the deck rotates until its
        // far end is on the pads), whose lever-arm changes are O(β²).
        EXPECT_NEAR(eReaction, 0, 2e-5);
        // The lift holds: the drive's q stays, the roller keeps B's end down.
        EXPECT_NEAR(lift.A.getOneQ(s, 0), 0.0, 1e-15);
        EXPECT_NEAR(lift.B.findStationLocationInGround(s, Vec3(ScissorLift::l, 0, 0))[1], 0, 1e-10);
    }
    // The exact solution in F is in the default basis's span (the root's
    // slope is the platform's turn: w_F = q (x⁴ − 2 L x³)/(24 EI), a
    // combination of s² P_i, i < 6); at 12 modes the error falls to the
    // pads' −4.7e-6, the O(β²) above: those modes hold it.
    EXPECT_LT(previous, 1e-5);
}

TEST(ScissorLiftDeck, DrivenLiftKeepsItsEnergyBalanceAndConstraints) {
    ScissorLift lift(flexfold::Fidelity::Nonlinear, 4, 10 * Pi / 180);
    State s = lift.system.realizeTopology();
    lift.system.realize(s, Stage::Velocity);
    flexfold::solveStaticEquilibrium(lift.system, s);  // start at rest on the pads
    lift.work->motionWork.setValue(s, 0);
    lift.work->constraintWork.setValue(s, 0);
    RungeKuttaMersonIntegrator integ(lift.system);
    integ.setAccuracy(1e-7);
    integ.setConstraintTolerance(1e-9);
    TimeStepper ts(lift.system, integ);
    ts.initialize(s);
    const double E0 = lift.system.calcEnergy(ts.getState());
    double maxResidual = 0, maxWork = 0, maxPadError = 0, maxLoopError = 0, maxSag = 0;
    for (int k = 1; k <= 20; ++k) {
        ts.stepTo(0.05 * k);  // 1 s: the lift goes up by 2a
        const State& st = integ.getState();
        lift.system.realize(st, Stage::Acceleration);
        const double W = lift.work->motionWork.getValue(st) + lift.work->constraintWork.getValue(st);
        maxResidual = std::max(maxResidual, std::abs(lift.system.calcEnergy(st) - E0 - W));
        maxWork = std::max(maxWork, std::abs(lift.work->motionWork.getValue(st)));
        for (const auto& p : lift.pads) maxPadError = std::max(maxPadError, p.calcPositionError(st));
        maxLoopError = std::max(maxLoopError,
                                std::abs(lift.B.findStationLocationInGround(
                                    st, Vec3(ScissorLift::l, 0, 0))[1]));
        maxSag = std::max(maxSag, std::abs(lift.sag(st)));
    }
    std::printf("[ scissor deck ] driven: drive work up to %.4g J, energy residual %.3g J, "
                "pads' error %.2e m, loop error %.2e m, sag up to %.4f mm, %d steps\n",
                maxWork, maxResidual, maxPadError, maxLoopError, 1e3 * maxSag,
                integ.getNumStepsTaken());
    EXPECT_GT(maxWork, 1.0);  // the lift raises the deck and the links
    EXPECT_LT(maxResidual, 1e-6 * maxWork);
    EXPECT_LT(maxPadError, 1e-8);
    EXPECT_LT(maxLoopError, 1e-8);
}

}  // namespace flexfold_test
