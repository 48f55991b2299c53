// ExampleFreeFlyingPlate: a FlexiblePlate composed into a bigger model.
//
// A rigid box "fuselage" flies free (a Free mobilizer, no gravity). A wing
// plate is hinged to its side on a Pin along the plate's hinge line, held
// by a torsional spring, and its floating frame F is that hinged body: the
// plate knows nothing of the fuselage. The fuselage starts tumbling and
// drifting, the wing starts vibrating in its first two modes and folded by
// 0.1 rad. With no external load the system's linear and angular momentum
// are constants of the motion (and, undamped, its energy): the program
// prints them at intervals with their relative drift, together with the
// plate's modal amplitudes, the hinge angle and the fuselage's angular
// velocity, where the wing's vibration shows.
//
// Usage: ExampleFreeFlyingPlate [linear|nonlinear (default)] [DURATION_s=4]
//                               [ACCURACY=1e-7]
#include "flexfold/element/FlexiblePlate.h"

#include "SimTKsimbody.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>

int main(int argc, char** argv) {
    try {
        using namespace SimTK;
        const flexfold::Fidelity fidelity =
            flexfold::fidelityFromString(argc > 1 ? argv[1] : "nonlinear");
        const double duration = argc > 2 ? std::atof(argv[2]) : 4.0;
        const double accuracy = argc > 3 ? std::atof(argv[3]) : 1e-7;
        if (!(accuracy > 0 && accuracy <= 1e-2))
            throw std::invalid_argument("accuracy " + std::to_string(accuracy) +
                                        " is outside (0, 0.01]");
        if (!(duration > 0 && duration <= 1000))
            throw std::invalid_argument("duration " + std::to_string(duration) +
                                        " s is outside (0, 1000]");

        // The wing plate: 0.4 m span x 0.4 m chord, 1 mm GFRP (first mode ~2.6 Hz).
        flexfold::Material mat;
        mat.thickness_m = 0.001;
        flexfold::PlateModelOptions basis;
        basis.spanwiseFunctions = 4;
        basis.chordwiseFunctions = 3;
        auto model = std::make_shared<flexfold::PlateModel>(flexfold::Planform::rectangle(0.4, 0.4),
                                                            mat, basis);

        MultibodySystem system;
        SimbodyMatterSubsystem matter(system);
        GeneralForceSubsystem forces(system);

        // Fuselage: a 2 m x 0.3 m x 0.3 m box of 20 kg, its x axis forward.
        const Vec3 half(1.0, 0.15, 0.15);
        const double mf = 20;
        const Body::Rigid fuselageBody(MassProperties(mf, Vec3(0), UnitInertia::brick(half) * mf));
        MobilizedBody::Free fuselage(matter.Ground(), Transform(), fuselageBody, Transform());

        // Wing hinge on the fuselage's +y side: F's x (span) along the
        // fuselage's y, F's y (hinge line, leading edge forward) along its −x,
        // F's z up. The Pin turns about the z axis of its frames (P): P's z is
        // put on F's y, and the plate frame is given on the hinge body by
        // X_PF = R_FP⁻¹ (the hinge body itself carries no mass).
        const Rotation R_BF(Pi / 2, ZAxis);
        const Rotation R_FP(UnitVec3(0, 1, 0), ZAxis);
        const Vec3 p_BF(0.2, half[1], 0);  // hinge line from 0.2 m forward of the centre, aft
        MobilizedBody::Pin hinge(fuselage, Transform(R_BF * R_FP, p_BF),
                                 Body::Rigid(MassProperties(0, Vec3(0), Inertia(0))), Transform());
        Force::MobilityLinearSpring(forces, hinge, 0, 0.5 /*N m/rad*/, 0);

        flexfold::FlexiblePlateOptions po;
        po.fidelity = fidelity;
        po.numModes = 4;
        flexfold::FlexiblePlate wing(forces, hinge, Transform(~R_FP), model, po);

        State s = system.realizeTopology();
        system.realize(s, Stage::Model);
        const double etaScale = std::sqrt(model->getMass_kg()) * model->getPlanform().span_m;
        Vector eta(4, 0.0);
        eta[0] = 0.03 * etaScale;  // tip deflection of a few centimetres
        eta[1] = -0.01 * etaScale;
        wing.setModalAmplitudes(s, eta);
        hinge.setAngle(s, 0.1);
        fuselage.setUToFitAngularVelocity(s, Vec3(0.3, -0.2, 0.5));
        fuselage.setUToFitLinearVelocity(s, Vec3(1.0, 0.1, -0.2));

        RungeKuttaMersonIntegrator integ(system);
        integ.setAccuracy(accuracy);
        integ.setConstraintTolerance(1e-2 * accuracy);
        integ.initialize(s);
        system.realize(integ.getState(), Stage::Velocity);
        const SpatialVec P0 = matter.calcSystemMomentumAboutGroundOrigin(integ.getState());
        const double E0 = system.calcEnergy(integ.getState());

        std::printf(
            "Free-flying fuselage (%g kg box) with a %s flexible wing plate (%.3g kg, %d modes, "
            "f1 = %.3g Hz) on a sprung fold hinge; no gravity.\n",
            mf, flexfold::toString(fidelity), model->getMass_kg(), po.numModes,
            model->getNaturalFrequency_Hz(0));
        std::printf(
            "Initial momentum about the Ground origin: L = (%.6g, %.6g, %.6g) kg m/s, "
            "H = (%.6g, %.6g, %.6g) kg m^2/s; energy %.6g J\n\n",
            P0[1][0], P0[1][1], P0[1][2], P0[0][0], P0[0][1], P0[0][2], E0);
        std::printf("%6s %11s %11s %11s %11s %11s %11s %10s %22s\n", "t [s]", "dL/|L|", "dH/|H|",
                    "dE/E", "eta1", "eta2", "tip w [m]", "hinge", "fuselage w_B [rad/s]");
        double worstL = 0, worstH = 0, worstE = 0;
        const double dt = duration / 16;
        for (int k = 0; k <= 16; ++k) {
            const double t = k * dt;
            while (integ.getTime() < t * (1 - 1e-14)) integ.stepTo(t);
            const State& st = integ.getState();
            system.realize(st, Stage::Velocity);
            const SpatialVec P = matter.calcSystemMomentumAboutGroundOrigin(st);
            const double dL = (P[1] - P0[1]).norm() / P0[1].norm();
            const double dH = (P[0] - P0[0]).norm() / P0[0].norm();
            const double dE = (system.calcEnergy(st) - E0) / E0;
            worstL = std::max(worstL, dL);
            worstH = std::max(worstH, dH);
            worstE = std::max(worstE, std::abs(dE));
            const Vector e = wing.getModalAmplitudes(st);
            const Vec3 w_B = ~fuselage.getBodyRotation(st) * fuselage.getBodyAngularVelocity(st);
            std::printf(
                "%6.2f %11.2e %11.2e %11.2e %11.4g %11.4g %11.4g %10.4f %7.4f %7.4f %7.4f\n", t, dL,
                dH, dE, e[0], e[1], wing.calcDeflection(st, 0.4, 0.2), hinge.getAngle(st), w_B[0],
                w_B[1], w_B[2]);
        }
        std::printf(
            "\nLargest relative drift over %g s: linear momentum %.2e, angular momentum %.2e, "
            "energy %.2e\n"
            "(integrator accuracy %g; %d steps). The fuselage's body-frame angular velocity "
            "wobbles\n"
            "with the wing's vibration and fold-spring motion while the totals stay constant.\n",
            duration, worstL, worstH, worstE, accuracy, integ.getNumStepsTaken());
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ExampleFreeFlyingPlate: error: %s\n", e.what());
        return 1;
    }
}
