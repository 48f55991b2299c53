// ExampleFuselageWings: two folding wings composed onto a free-flying fuselage.
//
// A rigid fuselage flies free (MobilizedBody::Free, no gravity). On each
// side a FoldingWing (the paper's Section 4 wing: rigid inner panel, flexible
// swept outer plate, nonlinear fidelity) is attached to the fuselage body;
// the wings know nothing of the fuselage. The root hinges are locked; the
// fold hinges follow prescribed schedules (Motion), mirrored so that both
// tips fold UP together: 0 -> 40 deg and back. Everything starts at rest.
//
// What it shows:
//  1. The fold motors are internal: the system's linear and angular momentum
//     stay zero (to integrator accuracy), although every body moves.
//  2. The fuselage answers: it heaves and pitches as the wings' mass moves
//     up and back, and the outer plates' vibration (excited by the fold's
//     start and stop) shows in the fuselage's vertical motion at the wing's
//     bending frequency.
//
// Usage: ExampleFuselageWings [--frames DIR]   (frames need flexfold::render)
#include "flexfold/wing/FoldingWing.h"

#ifdef FLEXFOLD_HAVE_RENDER
#include "flexfold/render/FrameReporter.h"
#include "flexfold/render/OffscreenRenderer.h"
#include "flexfold/render/PlateSurface.h"
#endif

#include "SimTKsimbody.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <vector>

namespace {

using namespace SimTK;

flexfold::Planform swept(double span, double root) {
    flexfold::Planform p;
    p.span_m = span;
    p.rootChord_m = root;
    p.leadingEdgeSweep_rad = 27 * Pi / 180;
    p.trailingEdgeSweep_rad = -4 * Pi / 180;
    return p;
}

// Amplitude of the component of x(t) at frequency f (least squares on sin,
// cos and a straight line, so that a drift does not leak in).
double amplitudeAt(const std::vector<double>& t, const std::vector<double>& x, double f) {
    // Normal equations for [1, t, sin, cos] (4x4, solved by Gaussian elimination).
    double A[4][5] = {};
    for (size_t k = 0; k < t.size(); ++k) {
        const double b[4] = {1, t[k] - t[0], std::sin(2 * Pi * f * t[k]),
                             std::cos(2 * Pi * f * t[k])};
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) A[i][j] += b[i] * b[j];
            A[i][4] += b[i] * x[k];
        }
    }
    for (int c = 0; c < 4; ++c)
        for (int r = c + 1; r < 4; ++r) {
            const double m = A[r][c] / A[c][c];
            for (int j = c; j < 5; ++j) A[r][j] -= m * A[c][j];
        }
    double s[4];
    for (int r = 3; r >= 0; --r) {
        double v = A[r][4];
        for (int j = r + 1; j < 4; ++j) v -= A[r][j] * s[j];
        s[r] = v / A[r][r];
    }
    return std::hypot(s[2], s[3]);
}

}  // namespace

int main(int argc, char** argv) {
    try {
        std::string framesDir;
        for (int i = 1; i < argc; ++i) {
            if (std::strcmp(argv[i], "--frames") == 0 && i + 1 < argc)
                framesDir = argv[++i];
            else
                throw std::invalid_argument(std::string("unknown argument '") + argv[i] +
                                            "'; usage: ExampleFuselageWings [--frames DIR]");
        }

        // ---------------------------------------------------- the wing --
        flexfold::FoldingWingGeometry wing;
        flexfold::RigidPanel inner;
        inner.planform = swept(0.4, 0.8);  // 2 mm, 1600 kg/m^3 (the defaults)
        wing.innerPanels.push_back(inner);
        flexfold::PlateModelOptions basis;
        basis.spanwiseFunctions = 6;
        basis.chordwiseFunctions = 5;
        wing.outerPlate = std::make_shared<flexfold::PlateModel>(
            swept(0.2, inner.planform.tipChord()), flexfold::Material(), basis);

        MultibodySystem system;
        SimbodyMatterSubsystem matter(system);
        GeneralForceSubsystem forces(system);
        matter.setShowDefaultGeometry(false);

        // Fuselage: a 1.4 m x 0.16 m x 0.16 m box of 2.5 kg; x forward, y left, z up.
        const Vec3 half(0.7, 0.08, 0.08);
        const double mf = 2.5;
        Body::Rigid fuselageBody(MassProperties(mf, Vec3(0), UnitInertia::brick(half) * mf));
        fuselageBody.addDecoration(Transform(),
                                   DecorativeBrick(half).setColor(Vec3(0.85, 0.86, 0.88)));
        MobilizedBody::Free fuselage(matter.Ground(), Transform(), fuselageBody, Transform());

        // Wing root frames W on the fuselage sides, leading edge 0.1 m ahead of
        // the fuselage's centre. W: x spanwise (outboard), y aft along the root
        // chord, z = x × y. Right wing: x = −y_B, y = −x_B, z = −z_B (a positive
        // fold lifts the tip). Left wing: x = +y_B, y = −x_B, z = +z_B (a
        // positive fold lowers the tip, so its schedule is mirrored).
        const Rotation R_right(Mat33(0, -1, 0, -1, 0, 0, 0, 0, -1));
        const Rotation R_left(Mat33(0, -1, 0, 1, 0, 0, 0, 0, 1));
        const double fold = 40 * Pi / 180;
        const std::vector<double> times = {0.3, 1.3, 2.5, 3.5};
        flexfold::FoldingWingOptions right, left;
        for (flexfold::FoldingWingOptions* o : {&right, &left}) {
            o->plate.fidelity = flexfold::Fidelity::Nonlinear;
            o->plate.numModes = 6;
            o->plate.dampingRatio = {0.005};
        }
        right.hinges = {flexfold::HingeActuation::locked(0),
                        flexfold::HingeActuation::prescribed(
                            flexfold::AngleSchedule(times, {0, fold, fold, 0}))};
        left.hinges = {flexfold::HingeActuation::locked(0),
                       flexfold::HingeActuation::prescribed(
                           flexfold::AngleSchedule(times, {0, -fold, -fold, 0}))};
        flexfold::FoldingWing rightWing(forces, fuselage, Transform(R_right, Vec3(0.1, -0.08, 0)),
                                        wing, right);
        flexfold::FoldingWing leftWing(forces, fuselage, Transform(R_left, Vec3(0.1, 0.08, 0)),
                                       wing, left);

#ifdef FLEXFOLD_HAVE_RENDER
        if (!framesDir.empty()) {
            auto renderer = std::make_shared<flexfold::OffscreenRenderer>(640, 400, 2);
            renderer->setBackgroundGradient(Vec3(0.78, 0.83, 0.90), Vec3(0.97));
            renderer->setCamera(flexfold::Camera::lookAt(Vec3(-1.3, -1.1, 2.3), Vec3(0, 0, 0),
                                                         Vec3(0, 0, 1), 30 * Pi / 180)
                                    .setAutoFit(true)
                                    .setUpAxis(ZAxis));
            flexfold::GroundGrid grid;
            grid.normalAxis = ZAxis;
            renderer->setGroundGrid(grid);
            flexfold::ScalarColoring c;
            c.range = flexfold::ScalarColoring::Range::Fixed;
            c.fixedMin = -5e-5;
            c.fixedMax = 5e-5;
            c.label = "w [mm]";
            c.labelScale = 1000;
            renderer->setScalarColoring(c);
            renderer->setFreezeAutomaticView(true);
            renderer->addSurfaceSource(
                std::make_shared<flexfold::PlateSurfaceSource>(rightWing.getOuterPlate()));
            renderer->addSurfaceSource(
                std::make_shared<flexfold::PlateSurfaceSource>(leftWing.getOuterPlate()));
            auto* frames = new flexfold::FrameReporter(system, renderer, framesDir, 0.1);
            frames->setTimeCaption("fuselage + two folding wings, t = %.2f s");
            system.addEventReporter(frames);
        }
#else
        if (!framesDir.empty()) std::printf("(built without flexfold::render: no frames)\n");
#endif

        State s = system.realizeTopology();
        system.realize(s, Stage::Model);
        rightWing.setInitialState(s);
        leftWing.setInitialState(s);
        system.realize(s, Stage::Velocity);

        RungeKuttaMersonIntegrator integ(system);
        integ.setAccuracy(1e-8);
        integ.setConstraintTolerance(1e-10);
        TimeStepper ts(system, integ);
        ts.initialize(s);

        std::printf(
            "Two Section-4 folding wings on a free fuselage (no gravity), nonlinear plates, 6 "
            "modes.\n");
        std::printf("Both tips fold up 0 -> 40 deg (%.1f-%.1f s) and back (%.1f-%.1f s).\n\n",
                    times[0], times[1], times[2], times[3]);
        std::printf("%6s %8s %8s %11s %11s %11s %10s %10s %10s\n", "t [s]", "R fold", "L fold",
                    "fus z [mm]", "fus vz[mm/s]", "pitch [mrad]", "|P| sys", "|H| sys", "|P| fus");
        const double T = 5.0, dt = 0.002;
        double maxP = 0, maxH = 0, maxPf = 0, maxLateral = 0;
        std::vector<double> th, vz;  // fuselage vertical velocity while the wings hold at 40 deg
        for (int k = 0; k <= int(std::lround(T / dt)); ++k) {
            const double t = k * dt;
            if (k > 0) ts.stepTo(t);
            const State& st = integ.getState();
            system.realize(st, Stage::Velocity);
            const SpatialVec P = matter.calcSystemMomentumAboutGroundOrigin(st);
            const SpatialVec Pf = fuselage.calcBodyMomentumAboutBodyOriginInGround(st);
            maxP = std::max(maxP, P[1].norm());
            maxH = std::max(maxH, P[0].norm());
            maxPf = std::max(maxPf, Pf[1].norm());
            const Vec3 p = fuselage.getBodyOriginLocation(st),
                       v = fuselage.getBodyOriginVelocity(st);
            const Vec3 w = fuselage.getBodyAngularVelocity(st);
            maxLateral = std::max(
                maxLateral, std::max(std::abs(v[1]), std::max(std::abs(w[0]), std::abs(w[2]))));
            if (t > times[1] + 0.1 && t < times[2]) {
                th.push_back(t);
                vz.push_back(v[2]);
            }
            if (k % 125 == 0) {
                const double pitch =
                    fuselage.getBodyRotation(st).convertRotationToBodyFixedXYZ()[1];
                std::printf("%6.2f %8.2f %8.2f %11.4f %11.4f %11.4f %10.2e %10.2e %10.2e\n", t,
                            rightWing.getHingeAngle(st, 1) * 180 / Pi,
                            leftWing.getHingeAngle(st, 1) * 180 / Pi, 1000 * p[2], 1000 * v[2],
                            1000 * pitch, P[1].norm(), P[0].norm(), Pf[1].norm());
            }
        }
        std::printf(
            "\nMomentum: max |P_system| = %.2e kg m/s and max |H_system| = %.2e kg m^2/s over %.0f "
            "s,\n"
            "while the fuselage alone carried up to |P| = %.2e kg m/s: the system's momentum stays "
            "zero\n"
            "(ratio %.1e). Symmetric fold: the fuselage's sideways velocity, roll and yaw rates "
            "stay below %.1e.\n",
            maxP, maxH, T, maxPf, maxP / maxPf, maxLateral);

        // The outer plates' vibration in the fuselage's heave while the wings hold at 40 deg.
        const double f1 = wing.outerPlate->getNaturalFrequency_Hz(0);
        double bestF = 0, bestA = 0;
        for (double f = 5; f <= 80; f += 0.05) {
            const double a = amplitudeAt(th, vz, f);
            if (a > bestA) {
                bestA = a;
                bestF = f;
            }
        }
        std::printf(
            "\nWhile the wings hold at 40 deg (%.1f-%.1f s), the fuselage's vertical velocity "
            "oscillates\n"
            "with its strongest component at %.2f Hz (amplitude %.3f mm/s): the outer plates' "
            "first bending\n"
            "mode (%.2f Hz clamped; a little higher here, the fuselage being free), seen in the "
            "fuselage.\n",
            th.front(), th.back(), bestF, 1000 * bestA, f1);
        if (!framesDir.empty()) std::printf("Frames written to %s\n", framesDir.c_str());
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ExampleFuselageWings: %s\n", e.what());
        return 1;
    }
}
