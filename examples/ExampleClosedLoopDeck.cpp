// ExampleClosedLoopDeck: a flexible deck on a closed-loop mechanism, assembled
// with the deck deflected, started from its static equilibrium with the
// loop's velocities made consistent, and run with its energy balance closed
// by the work of the drive (docs/composing.md, "Closed loops").
//
// The mechanism is a parallelogram lift in the vertical x-y plane (pins along
// z, gravity -y): a crank and a rocker of 0.3 m on ground pivots 0.4 m apart
// carry a 0.4 m coupler, which stays level; the loop is closed by a
// Constraint::Ball between the coupler's end and the rocker's tip. A
// Motion::Sinusoid swings the crank, q = A sin(w t), 0.4 rad at 1.5 Hz, so it
// starts at its fastest, 3.77 rad/s. The deck, a nonlinear FlexiblePlate of
// 4 modes (0.3 m x 0.3 m, 4 mm), is cantilevered from the coupler, out of
// the plane, so its weight and the lift's accelerations bend it.
//
// It prints what goes wrong with the obvious ways of assembling and of
// setting velocities, and what works:
//   1. assembly with a deflected deck (SimTK::Assembler),
//   2. a driver speed set by hand and System::projectU,
//   3. the static equilibrium under gravity (flexfold::solveStaticEquilibrium),
//   4. a run with KE + PE - W_motion - W_constraint held constant.
//
//   usage: ExampleClosedLoopDeck [duration_s = 1]
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/PrescribedWork.h"
#include "flexfold/element/StaticEquilibrium.h"

#include "SimTKsimbody.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>

using namespace SimTK;

namespace {

// A bar of mass m and length L along its body x axis.
Body::Rigid bar(double m, double L) {
    const Vec3 c(L / 2, 0, 0);
    return Body::Rigid(MassProperties(m, c, Inertia(c, m) + Inertia(0.002)));
}

// The part of an Assembler or Ipopt message that says what failed.
std::string reason(const std::exception& e) {
    const std::string what = e.what();
    const size_t at = what.find("Ipopt:");
    return at == std::string::npos ? what : what.substr(at, what.find('\n', at) - at);
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const double duration = argc > 1 ? std::atof(argv[1]) : 1.0;
        if (!(duration > 0 && duration <= 100)) {
            std::fprintf(stderr, "error: duration %s s is outside (0, 100]\n", argv[1]);
            return 2;
        }

        // --------------------------------------------- the mechanism --
        const double L = 0.3, d = 0.4;           // crank = rocker, coupler = pivot distance
        const double theta0 = Pi / 3;            // the crank's angle at q = 0
        const double A = 0.4, w = 2 * Pi * 1.5;  // drive: q = A sin(w t)
        MultibodySystem system;
        SimbodyMatterSubsystem matter(system);
        GeneralForceSubsystem forces(system);
        Force::UniformGravity gravity(forces, matter, Vec3(0, -9.81, 0));
        const Rotation tilt(theta0, ZAxis);
        MobilizedBody::Pin crank(matter.Ground(), Transform(tilt), bar(1, L), Transform());
        MobilizedBody::Pin coupler(crank, Transform(Vec3(L, 0, 0)), bar(2, d), Transform());
        MobilizedBody::Pin rocker(matter.Ground(), Transform(tilt, Vec3(d, 0, 0)), bar(1, L),
                                  Transform());
        Constraint::Ball loop(coupler, Vec3(d, 0, 0), rocker, Vec3(L, 0, 0));
        Motion::Sinusoid drive(crank, Motion::Position, A, w, 0);
        // Closed, the parallelogram has rocker q = crank q, coupler q = -(theta0 + crank q).

        // ------------------------------------------------- the deck --
        // Plate frame F on the coupler: span (x_F) out of the plane (z), chord
        // (y_F) along the coupler (x), normal (z_F) up (y); root leading edge
        // 0.05 m along the coupler.
        flexfold::Material panel;  // 10 GPa, 1600 kg/m^3, nu 0.3 (the defaults), 4 mm
        panel.thickness_m = 0.004;
        flexfold::PlateModelOptions basis;
        basis.spanwiseFunctions = 4;
        basis.chordwiseFunctions = 3;
        auto model = std::make_shared<flexfold::PlateModel>(flexfold::Planform::rectangle(0.3, 0.3),
                                                            panel, basis);
        flexfold::FlexiblePlateOptions po;
        po.fidelity = flexfold::Fidelity::Nonlinear;
        po.numModes = 4;
        Mat33 R_BF;
        R_BF.col(0) = Vec3(0, 0, 1);
        R_BF.col(1) = Vec3(1, 0, 0);
        R_BF.col(2) = Vec3(0, 1, 0);
        flexfold::FlexiblePlate deck(forces, coupler, Transform(Rotation(R_BF), Vec3(0.05, 0, 0)),
                                     model, po);
        const flexfold::PrescribedWorkMeasures work = flexfold::addPrescribedWorkMeasures(forces);
        const double tipX = 0.3, tipY = 0.15;  // the deck's tip, mid-chord

        State guess = system.realizeTopology();
        system.realize(guess, Stage::Model);
        std::printf(
            "model: parallelogram lift + deck of %d modes (%.1f ... %.1f Hz); %d q, of them "
            "%d the deck's\n",
            deck.getNumModes(), model->getNaturalFrequency_Hz(0), model->getNaturalFrequency_Hz(3),
            guess.getNQ(), deck.getNumQ());

        // ------------------------------- 1. assembly, deck deflected --
        // A rough guess for the loop (coupler and rocker at 0: the loop is
        // open by 0.2 m) and the deck deflected 3 mm at its tip, set through
        // setModalAmplitudes (never by writing the plate's q).
        Vector eta0(deck.getNumModes(), 0.0);
        eta0[0] = 1;
        deck.setModalAmplitudes(guess, eta0);
        system.realize(guess, Stage::Position);
        eta0 *= 0.003 / deck.calcDeflection(guess, tipX, tipY);
        eta0[1] = 0.2 * eta0[0];
        deck.setModalAmplitudes(guess, eta0);
        system.realize(guess, Stage::Position);
        std::printf("guess: loop open by %.3g m, deck tip %.3f mm\n",
                    max(abs(loop.getPositionErrorsAsVector(guess))),
                    1e3 * deck.calcDeflection(guess, tipX, tipY));
        const auto deflectionChange = [&](const State& s) {
            return max(abs(deck.getModalAmplitudes(s) - eta0)) / max(abs(eta0));
        };
        const auto loopError = [&](const State& s) {
            system.realize(s, Stage::Position);
            return max(abs(loop.getPositionErrorsAsVector(s)));
        };

        // (a) The obvious precaution, locking the deck's coordinates in the
        // Assembler, is refused: Ipopt still counts the deck's six
        // foreshortening equations and has too few free q for them.
        {
            State s = guess;
            Assembler assembler(system);
            for (MobilizedBodyIndex b : deck.getCarrierBodies()) assembler.lockMobilizer(b);
            try {
                assembler.assemble(s);
                std::printf("assembly, deck locked: assembled\n");
            } catch (const std::exception& e) {
                std::printf("assembly, deck locked: refused (%s)\n", reason(e).c_str());
            }
        }
        // (b) At its default tolerance (1e-4) the Assembler leaves the loop
        // open by tens of micrometres.
        {
            State s = guess;
            Assembler assembler(system);
            assembler.assemble(s);
            std::printf(
                "assembly, default tolerance %g: loop error %.2g m, deck deflection "
                "changed by %.1g\n",
                assembler.getErrorToleranceInUse(), loopError(s), deflectionChange(s));
        }
        // (c) Right: leave the deck's q free (the loop's equations do not
        // involve them and their own constraint holds, so nothing moves
        // them) and ask for a real tolerance. The crank, driven by a Motion,
        // is held at its prescribed angle by the Assembler itself.
        State s = guess;
        {
            Assembler assembler(system);
            assembler.setErrorTolerance(1e-10);
            assembler.assemble(s);
            std::printf(
                "assembly, tolerance 1e-10: loop error %.2g m, deck deflection changed by "
                "%.1g, tip %.6f mm, foreshortening error %.1g m, crank %.3g rad, |rocker - crank| "
                "%.1g "
                "rad (the parallelogram)\n",
                loopError(s), deflectionChange(s), 1e3 * deck.calcDeflection(s, tipX, tipY),
                deck.calcConstraintError(s), crank.getQ(s),
                std::abs(rocker.getQ(s) - crank.getQ(s)));
        }
        // (d) A driver that is not prescribed (a spring or a torque drives
        // the crank) is just another free q to the Assembler: the angle set
        // is lost unless the crank is locked.
        {
            State free = guess;
            drive.disable(free);
            system.realize(free, Stage::Model);
            crank.setQ(free, 0.25);  // and a guess near the closure at that angle
            coupler.setQ(free, -(theta0 + 0.25) + 0.2);
            rocker.setQ(free, 0.25 - 0.2);
            State naive = free, held = free;
            Assembler(system).assemble(naive);
            Assembler assembler(system);
            assembler.lockMobilizer(crank);
            assembler.setErrorTolerance(1e-10);
            assembler.assemble(held);
            std::printf(
                "free crank set to 0.25 rad: Assembler gives %.4f rad; with "
                "lockMobilizer(crank) %.4f rad (loop error %.1g m, |rocker - crank| %.1g "
                "rad)\n",
                crank.getQ(naive), crank.getQ(held), loopError(held),
                std::abs(rocker.getQ(held) - crank.getQ(held)));

            // ----------------------------- 2. velocities by hand --
            // The same free crank set to 3.77 rad/s with coupler and rocker
            // at rest: projectU finds the least change that satisfies the
            // loop, and most of it is the crank's. Lock the crank at the
            // speed wanted (MobilizedBody::lockAt, velocity level) for the
            // projection. The deck's rates go in through setModalRates.
            Vector etaDot(deck.getNumModes(), 0.0);
            etaDot[0] = 0.05;
            system.realize(held, Stage::Position);
            crank.setU(held, A * w);
            deck.setModalRates(held, etaDot);
            State byHand = held;
            system.realize(byHand, Stage::Velocity);
            system.projectU(byHand, 1e-12);
            State locked = held;
            crank.lockAt(locked, A * w, Motion::Velocity);
            system.realize(locked, Stage::Velocity);
            system.projectU(locked, 1e-12);
            crank.unlock(locked);
            system.realize(locked, Stage::Velocity);
            std::printf(
                "crank speed set to %.3f rad/s: projectU gives %.3f rad/s; locked at "
                "velocity %.6f rad/s (coupler %.6f, rocker %.6f, loop velocity error "
                "%.1g m/s, deck rates changed by %.1g)\n",
                A * w, crank.getU(byHand), crank.getU(locked), coupler.getU(locked),
                rocker.getU(locked), max(abs(loop.getVelocityErrorsAsVector(locked))),
                max(abs(deck.getModalRates(locked) - etaDot)) / max(abs(etaDot)));
        }

        // ----------------------------------- 3. static equilibrium --
        // From the assembled state at t = 0: the crank held at its Motion's
        // angle, the deck sags under its weight (the 3 mm set for the
        // assembly are replaced by the equilibrium).
        const flexfold::StaticSolveResult eq = flexfold::solveStaticEquilibrium(system, s);
        std::printf(
            "equilibrium: %d iterations, max |udot| %.1g, constraint error %.1g; deck tip "
            "%.4f mm, crank %.3g rad\n",
            eq.iterations, eq.residualNorm, eq.constraintError,
            1e3 * deck.calcDeflection(s, tipX, tipY), crank.getQ(s));
        // The solver leaves the free u at 0 and the crank at its Motion's
        // speed, so the loop's velocity constraint is violated; the crank is
        // prescribed, so projectU moves only coupler and rocker (and the
        // integrator's initialize() would do the same).
        const double verr0 = max(abs(loop.getVelocityErrorsAsVector(s)));
        system.projectU(s, 1e-12);
        std::printf(
            "initial velocities: loop velocity error %.3g m/s after the static solve, %.1g "
            "after projectU; crank %.4f rad/s, coupler %.4f, rocker %.4f\n",
            verr0, max(abs(loop.getVelocityErrorsAsVector(s))), crank.getU(s), coupler.getU(s),
            rocker.getU(s));

        // --------------------------------------------------- 4. run --
        RungeKuttaMersonIntegrator integ(system);
        integ.setAccuracy(1e-8);
        integ.setConstraintTolerance(1e-10);
        TimeStepper ts(system, integ);
        ts.initialize(s);
        const auto balance = [&](const State& st) {
            system.realize(st, Stage::Acceleration);
            return system.calcEnergy(st) - work.motionWork.getValue(st) -
                   work.constraintWork.getValue(st);
        };
        const double B0 = balance(integ.getState());
        double worst = 0, maxWork = 0, tipMin = 1e9, tipMax = -1e9, maxLoopErr = 0;
        const int reports = 200;
        for (int k = 1; k <= reports; ++k) {
            ts.stepTo(duration * k / reports);
            const State& st = integ.getState();
            worst = std::max(worst, std::abs(balance(st) - B0));
            maxWork = std::max(maxWork, std::abs(work.motionWork.getValue(st)));
            const double tip = deck.calcDeflection(st, tipX, tipY);
            tipMin = std::min(tipMin, tip);
            tipMax = std::max(tipMax, tip);
            maxLoopErr = std::max(maxLoopErr, loopError(st));
        }
        const State& end = integ.getState();
        std::printf(
            "run: %g s, %d steps at accuracy 1e-8; deck tip %.3f ... %.3f mm; largest loop "
            "error %.1g m, foreshortening error at the end %.1g m\n",
            duration, integ.getNumStepsTaken(), 1e3 * tipMin, 1e3 * tipMax, maxLoopErr,
            deck.calcConstraintError(end));
        std::printf(
            "energy balance: W_motion %.6f J, W_constraint %.1g J at the end; max |KE + PE "
            "- W_motion - W_constraint - E0| = %.2g J = %.2g of the largest |W_motion| "
            "%.4f J\n",
            work.motionWork.getValue(end), work.constraintWork.getValue(end), worst,
            worst / maxWork, maxWork);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
}
