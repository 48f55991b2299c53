// addPrescribedWorkMeasures: the energy balance of driven models closes,
// KE + PE − W_motion − W_constraint = constant, to the integrator's
// accuracy (a conservation law the measures do not enforce).
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/PrescribedWork.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace flexfold_test {
using namespace SimTK;
using flexfold::Fidelity;
using flexfold::FlexiblePlate;
using flexfold::FlexiblePlateOptions;
using flexfold::Material;
using flexfold::Planform;
using flexfold::PlateModel;
using flexfold::PlateModelOptions;

namespace {

Body::Rigid bodyAt(double m, const Vec3& c, const Inertia& Ic) {
    return Body::Rigid(MassProperties(m, c, Ic + Inertia(c, m)));
}

enum class Drive { Motion, ConstantSpeedConstraint };

// A driven arm (Motion::Sinusoid on its pin, or a ConstantSpeed constraint)
// with a free pendulum link on it carrying a plate, under gravity, no
// damping. Returns the largest |E − W_motion − W_constraint − E0| over 1 s
// relative to the largest |W|, and the works at the end.
double balanceError(Drive drive, Fidelity fid, double& Wm, double& Wc, double& Wmax) {
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    Force::UniformGravity(forces, matter, Vec3(0, -9.81, 0));
    MobilizedBody::Pin arm(matter.Ground(), Transform(), bodyAt(2, Vec3(0.2, 0, 0), Inertia(0.05)),
                           Transform());
    if (drive == Drive::Motion)
        Motion::Sinusoid(arm, Motion::Position, 0.5, 6.0, 0.0);
    else
        Constraint::ConstantSpeed(arm, 2.0);
    MobilizedBody::Pin link(arm, Transform(Vec3(0.4, 0, 0)),
                            bodyAt(1, Vec3(0, -0.3, 0), Inertia(0.01, 0.002, 0.01)), Transform());
    PlateModelOptions po;
    po.spanwiseFunctions = 4;
    po.chordwiseFunctions = 3;
    auto model = std::make_shared<PlateModel>(Planform::rectangle(0.25, 0.1), Material(), po);
    FlexiblePlateOptions o;
    o.fidelity = fid;
    o.numModes = 3;
    // Span along the link (−y), normal along x: the swing bends it.
    FlexiblePlate plate(forces, link, Transform(Rotation(-Pi / 2, ZAxis) * Rotation(Pi / 2, XAxis),
                                                Vec3(0, -0.35, 0)),
                        model, o);
    const flexfold::PrescribedWorkMeasures work = flexfold::addPrescribedWorkMeasures(forces);
    State s = system.realizeTopology();
    link.setQ(s, 0.3);
    RungeKuttaMersonIntegrator integ(system);
    integ.setAccuracy(1e-9);
    integ.setConstraintTolerance(1e-11);
    integ.initialize(s);
    const auto balance = [&](const State& st) {
        system.realize(st, Stage::Acceleration);
        return system.calcEnergy(st) - work.motionWork.getValue(st) -
               work.constraintWork.getValue(st);
    };
    const double B0 = balance(integ.getState());
    double worst = 0;
    Wmax = 0;
    for (int k = 1; k <= 100; ++k) {
        const double t = 0.01 * k;
        while (integ.getTime() < t * (1 - 1e-14)) integ.stepTo(t);
        const State& st = integ.getState();
        worst = std::max(worst, std::abs(balance(st) - B0));
        Wmax = std::max(Wmax, std::abs(work.motionWork.getValue(st)) +
                                  std::abs(work.constraintWork.getValue(st)));
    }
    Wm = work.motionWork.getValue(integ.getState());
    Wc = work.constraintWork.getValue(integ.getState());
    return worst / Wmax;
}

}  // namespace

TEST(PrescribedWork, EnergyBalanceOfADrivenPendulumWithAPlateCloses) {
    for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear}) {
        double Wm, Wc, Wmax;
        const double err = balanceError(Drive::Motion, fid, Wm, Wc, Wmax);
        std::printf("Motion::Sinusoid, %s plate: W_motion %.9f J, W_constraint %.2e J at 1 s, "
                    "largest |E - W - E0| %.2e of the largest |W| %.4f J\n",
                    flexfold::toString(fid), Wm, Wc, err, Wmax);
        EXPECT_LT(err, 1e-6) << flexfold::toString(fid);
        EXPECT_GT(Wmax, 0.1);                  // the drive does real work
        EXPECT_LT(std::abs(Wc), 1e-7 * Wmax);  // the plate's constraint is workless
    }
}

TEST(PrescribedWork, WorkOfADrivingConstraintIsCounted) {
    // The same arm driven at constant speed by Constraint::ConstantSpeed:
    // now the constraint does the work, the Motions none.
    double Wm, Wc, Wmax;
    const double err = balanceError(Drive::ConstantSpeedConstraint, Fidelity::Nonlinear, Wm, Wc,
                                    Wmax);
    std::printf("ConstantSpeed constraint: W_motion %.2e J, W_constraint %.9f J at 1 s, largest "
                "|E - W - E0| %.2e of the largest |W| %.4f J\n",
                Wm, Wc, err, Wmax);
    EXPECT_LT(err, 1e-6);
    EXPECT_GT(Wmax, 0.1);
    EXPECT_NEAR(Wm, 0, 1e-12);
}

TEST(PrescribedWork, RefusesAForceSubsystemOutsideASystem) {
    GeneralForceSubsystem loose;
    EXPECT_THAT([&] { flexfold::addPrescribedWorkMeasures(loose); },
                testing::ThrowsMessage<std::invalid_argument>(
                    testing::HasSubstr("not part of a MultibodySystem")));
}

}  // namespace flexfold_test
