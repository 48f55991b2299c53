// ExampleComposePendulum: a flexible plate fin composed into a Simbody model
// that was not built for it (docs/composing.md walks through it).
//
// The host model is the kind of program every Simbody user has: a chain of
// ten links on Ball joints hanging under gravity, drawn with Simbody's default
// geometry, started from random joint angles. The fin, a nonlinear
// FlexiblePlate, goes on the last link at a frame X_BF on that link, with
// three changes to the host program:
//   1. the random start skips the plate's own coordinates (FlexiblePlate::ownsQ),
//   2. a PlateValidityMonitor checks the plate while the loop runs,
//   3. a PlateDecorationGenerator draws the deformed fin and hides Simbody's
//      default geometry of the fin's internal bodies (the host's stays).
// Headless: it prints the energy balance and the fin's validity, and (built
// with flexfold::render) writes a few images.
//
//   usage: ExampleComposePendulum [duration_s = 2] [image_dir = compose-pendulum]
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/PlateDecorations.h"
#include "flexfold/element/PlateValidity.h"
#ifdef FLEXFOLD_HAVE_RENDER
#include "flexfold/render/OffscreenRenderer.h"
#endif

#include "SimTKsimbody.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <memory>
#include <random>
#include <string>

using namespace SimTK;

int main(int argc, char** argv) {
    try {
        const double duration = argc > 1 ? std::atof(argv[1]) : 2.0;
        const std::string imageDir = argc > 2 ? argv[2] : "compose-pendulum";
        if (!(duration > 0 && duration <= 100)) {
            std::fprintf(stderr, "error: duration %s s is outside (0, 100]\n",
                         argc > 1 ? argv[1] : "?");
            return 2;
        }

        // ------------------------------------------ the host model --
        MultibodySystem system;
        SimbodyMatterSubsystem matter(system);
        GeneralForceSubsystem forces(system);
        Force::UniformGravity gravity(forces, matter, Vec3(0, -9.81, 0));

        // Each link: 0.5 kg concentrated 0.2 m below its joint, a little
        // inertia about its mass centre; the next joint at the mass point.
        const int numLinks = 10;
        const double linkLength = 0.2;
        const Vec3 p_BJ(0, -linkLength, 0);
        const Body::Rigid linkBody(
            MassProperties(0.5, p_BJ, Inertia(5e-4).shiftFromMassCenter(p_BJ, 0.5)));
        MobilizedBody parent = matter.Ground();
        for (int k = 0; k < numLinks; ++k) {
            MobilizedBody::Ball link(parent, Transform(k == 0 ? Vec3(0) : p_BJ), linkBody,
                                     Transform());
            parent = link;
        }
        MobilizedBody& last = parent;

        // -------------------------------------------------- the fin --
        // A 0.25 m x 0.15 m plate (2 mm, 1600 kg/m^3, 10 GPa: first bending
        // mode about 13 Hz), its plate frame F at the last link's mass point:
        // span (F's x) along the link's -y, chord (F's y) along its x.
        flexfold::PlateModelOptions basis;
        basis.spanwiseFunctions = 5;
        basis.chordwiseFunctions = 3;
        auto model = std::make_shared<flexfold::PlateModel>(
            flexfold::Planform::rectangle(0.25, 0.15), flexfold::Material(), basis);
        flexfold::FlexiblePlateOptions po;
        po.fidelity = flexfold::Fidelity::Nonlinear;
        po.numModes = 4;  // the nonlinear fidelity needs at least 3
        const Transform X_BF(Rotation(-Pi / 2, ZAxis), p_BJ);
        flexfold::FlexiblePlate fin(forces, last, X_BF, model, po);

        State s = system.realizeTopology();
        system.realize(s, Stage::Model);
        std::printf(
            "model: %d links, fin of %d modes; the state has %d q and %d u, %d q and %d u "
            "of them the fin's\n",
            numLinks, fin.getNumModes(), s.getNQ(), s.getNU(), fin.getNumQ(), fin.getNumU());

        // ------------------------------------- the random start --
        // The host program's loop randomises every generalized coordinate;
        // the plate's are skipped, so the fin starts undeformed.
        std::mt19937 rng(2026);
        std::uniform_real_distribution<double> random(-0.6, 0.6);
        for (int i = 0; i < s.getNQ(); ++i)
            if (!fin.ownsQ(s, QIndex(i))) s.updQ()[i] = random(rng);
        system.realize(s, Stage::Position);
        const Vector eta0 = fin.getModalAmplitudes(s);
        double maxEta = 0;
        for (int i = 0; i < eta0.size(); ++i) maxEta = std::max(maxEta, std::abs(eta0[i]));
        std::printf("plate coordinates after the randomisation: max |eta| = %g (%s)\n", maxEta,
                    maxEta == 0 ? "untouched" : "CHANGED");

        // --------------------------------------------- simulation --
        // Accuracy 1e-6: at 1e-3 the error control fights the fin's fast
        // modes (thousands of rejected steps); see docs/composing.md.
        RungeKuttaMersonIntegrator integ(system);
        integ.setAccuracy(1e-6);
        integ.setConstraintTolerance(1e-8);
        TimeStepper ts(system, integ);
        ts.initialize(s);
        const flexfold::PlateValidityMonitor monitor(fin);
        flexfold::PlateValidity worst = monitor.check(integ.getState());

#ifdef FLEXFOLD_HAVE_RENDER
        std::unique_ptr<flexfold::OffscreenRenderer> renderer;
        if (!imageDir.empty()) {
            std::filesystem::create_directories(imageDir);
            renderer = std::make_unique<flexfold::OffscreenRenderer>(480, 480, 2);
            renderer->setCamera(flexfold::Camera::lookAt(Vec3(1.6, -0.6, 2.6), Vec3(0, -1.0, 0),
                                                         Vec3(0, 1, 0), 40 * Pi / 180)
                                    .setAutoFit(true));
            flexfold::PlateDecorationOptions d;
            d.colorByDeflection = true;
            d.deflectionRange_m = 0.003;
            renderer->addDecorationGenerator(
                std::make_shared<flexfold::PlateDecorationGenerator>(fin, d));
        }
#endif
        const int numReports = 40;
        const double E0 = system.calcEnergy(integ.getState());
        double maxDrift = 0, maxKE = 0, maxW = 0;
        int image = 0;
        for (int k = 0; k <= numReports; ++k) {
            if (k > 0) ts.stepTo(duration * k / numReports);
            const State& st = integ.getState();
            system.realize(st, Stage::Velocity);
            maxDrift = std::max(maxDrift, std::abs(system.calcEnergy(st) - E0));
            maxKE = std::max(maxKE, system.calcKineticEnergy(st));
            const flexfold::PlateValidity v = monitor.check(st);
            worst = flexfold::PlateValidityMonitor::worse(worst, v);
            maxW = std::max(maxW, v.maxDeflection_m);
#ifdef FLEXFOLD_HAVE_RENDER
            if (renderer && k % (numReports / 4) == 0) {
                char name[64];
                std::snprintf(name, sizeof name, "/pendulum_%d.png", image++);
                char caption[64];
                std::snprintf(caption, sizeof caption, "plate fin on a chain, t = %.2f s",
                              st.getTime());
                renderer->setCaption(caption);
                renderer->render(system, st).writePng(imageDir + name);
            }
#endif
        }
        std::printf("simulated %g s: %d steps (%d rejected) at accuracy 1e-6\n", duration,
                    integ.getNumStepsTaken(), integ.getNumErrorTestFailures());
        std::printf(
            "energy: E0 = %.6f J, max |E - E0| = %.3g J = %.3g of the largest kinetic "
            "energy %.4f J\n",
            E0, maxDrift, maxDrift / maxKE, maxKE);
        std::printf("fin: max |w| = %.3f mm, worst validity %s: %s\n", 1e3 * maxW,
                    flexfold::toString(worst.verdict), worst.message.c_str());
        std::printf("constraint error at the end: %.3g m\n",
                    fin.calcConstraintError(integ.getState()));
        if (image > 0) std::printf("wrote %d images to %s/\n", image, imageDir.c_str());
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
}
