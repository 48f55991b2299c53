// ExampleLinkageFold: the folding wing's fold driven through a linkage whose
// rod ends on the flexible outer plate (docs/composing.md, "Connecting to the
// plate"). The fold hinge itself is free; only the crank is driven.
//
// The paper's Section 3 wing (rigid 0.4 x 0.4 m inner panel, flexible
// 0.2 x 0.4 m outer plate, linear fidelity, 4 modes) sits on Ground as in the
// scenarios (Z up; a positive fold lifts the tip), root hinge locked, under
// gravity. A crank of 25 mm turns on a pin on the inner panel, 70 mm inboard
// of the fold hinge and 40 mm above the panel, at mid-chord; Motion::Sinusoid
// swings it q = 70 deg sin(2 pi 0.5 t). A rod, a Constraint::Rod of the
// length it has at q = 0, joins the crank's end to a PlatePointFrame at the
// plate point (x, y) = (50 mm, 200 mm) of the outer plate: a four-bar crank
// and rocker whose rocker is the plate, so turning the crank folds the
// plate about its free fold hinge, and the rod's push bends the plate near
// its root.
//
// It prints, every 0.25 s, the fold angle, the plate's tip deflection, the
// rod's and the plate-point frame's constraint errors and the energy
// balance E - E0 - W_motion - W_constraint (PrescribedWork.h), and writes
// frames and a contact sheet (OffscreenRenderer, headless) to image_dir.
//
//   usage: ExampleLinkageFold [duration_s = 2] [image_dir = linkage-fold]
//          (image_dir "" writes no images)
#include "flexfold/element/PlateDecorations.h"
#include "flexfold/element/PlatePointFrame.h"
#include "flexfold/element/PrescribedWork.h"
#include "flexfold/wing/Scenario.h"
#ifdef FLEXFOLD_HAVE_RENDER
#include "flexfold/render/FrameReporter.h"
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
#include <string>

using namespace SimTK;

namespace {

// Draws the crank (pivot to crank pin) and the rod (crank pin to plate point).
class LinkageDrawing : public DecorationGenerator {
public:
    LinkageDrawing(const MobilizedBody& crank, Vec3 pin_B, const MobilizedBody& end)
        : crank_(crank), pin_B_(pin_B), end_(end) {}
    void generateDecorations(const State& s, Array_<DecorativeGeometry>& g) override {
        const Vec3 pivot = crank_.getBodyOriginLocation(s);
        const Vec3 pin = crank_.findStationLocationInGround(s, pin_B_);
        const Vec3 tip = end_.getBodyOriginLocation(s);
        g.push_back(DecorativeLine(pivot, pin).setColor(Vec3(0.2, 0.2, 0.2)).setLineThickness(4));
        g.push_back(DecorativeLine(pin, tip).setColor(Vec3(0.8, 0.1, 0.1)).setLineThickness(4));
    }

private:
    const MobilizedBody& crank_;
    Vec3 pin_B_;
    const MobilizedBody& end_;
};

}  // namespace

int main(int argc, char** argv) {
    try {
        const double duration = argc > 1 ? std::atof(argv[1]) : 2.0;
        const std::string imageDir = argc > 2 ? argv[2] : "linkage-fold";
        if (!(duration > 0 && duration <= 100)) {
            std::fprintf(stderr, "error: duration %s s is outside (0, 100]\n", argv[1]);
            return 2;
        }

        // -------------------------------------------------- the wing --
        MultibodySystem system;
        SimbodyMatterSubsystem matter(system);
        GeneralForceSubsystem forces(system);
        matter.setShowDefaultGeometry(false);
        Force::UniformGravity(forces, matter, Vec3(0, 0, -9.81));
        // examples/models/section3-wing.toml, with a smaller basis.
        const flexfold::FoldingWingFileSpec file = flexfold::parseFoldingWingText(R"(
            [inner]
            span_m = 0.4
            root_chord_m = 0.4
            [outer.planform]
            span_m = 0.2
            root_chord_m = 0.4
            [outer.material]
            youngs_modulus_Pa = 10e9
            poisson_ratio = 0.3
            density_kg_m3 = 1600.0
            thickness_m = 0.002
            [outer.basis]
            spanwise = 8
            chordwise = 6
        )",
                                                                                  "linkage wing");
        flexfold::FoldingWingOptions o;
        o.plate.fidelity = flexfold::Fidelity::Linear;
        o.plate.numModes = 4;
        o.hinges = {flexfold::HingeActuation::locked(0), flexfold::HingeActuation::free()};
        flexfold::FoldingWing wing(forces, matter.updGround(), flexfold::scenarioWingPlacement(),
                                   file.makeGeometry(), o);
        flexfold::FlexiblePlate& plate = wing.updOuterPlate();
        MobilizedBody& inner = const_cast<MobilizedBody&>(wing.getHingeBody(0));

        // ------------------------------------------------ the linkage --
        // In the inner panel's frame P_0 (x spanwise, y aft along the chord,
        // z its normal, which points DOWN here; the pivot is above the panel): the fold hinge is
        // the line x = 0.4 m; the crank turns about P_0's y axis (the pin's z axis).
        const double r = 0.025, amplitude = 70 * Pi / 180, frequency_Hz = 0.5;
        const Vec3 pivot_P(0.33, 0.2, -0.04);
        const Rotation R_PM(-Pi / 2, XAxis);  // pin axis z_M = y_P
        MobilizedBody::Pin crank(inner, Transform(R_PM, pivot_P),
                                 Body::Rigid(MassProperties(
                                     0.02, Vec3(r / 2, 0, 0),
                                     Inertia(Vec3(r / 2, 0, 0), 0.02) + Inertia(1e-6, 2e-6, 2e-6))),
                                 Transform());
        Motion::Sinusoid(crank, Motion::Position, amplitude, 2 * Pi * frequency_Hz, 0.0);
        // The rod's plate end: a body following the plate point (5 g fitting).
        const double xA = 0.05, yA = 0.2;
        flexfold::PlatePointFrame end(plate, xA, yA, MassProperties(0.005, Vec3(0), Inertia(2e-7)));
        // The rod's length: that at q = 0, with the plate flat and undeformed.
        const Vec3 pin_B(r, 0, 0);
        const Vec3 pinAt0_P = pivot_P + R_PM * pin_B;
        const Vec3 endAt0_P = wing.getHingeFrameOnInboardBody(1).p() + Vec3(xA, yA, 0);
        const double rodLength = (endAt0_P - pinAt0_P).norm();
        Constraint::Rod rod(crank, pin_B, end.updBody(), Vec3(0), rodLength);
        const flexfold::PrescribedWorkMeasures work = flexfold::addPrescribedWorkMeasures(forces);
        std::printf(
            "linkage: crank %.0f mm, rod %.1f mm to the plate point (%.0f, %.0f) mm; "
            "crank q = %.0f deg sin(2 pi %.1f t); fold hinge free\n",
            1e3 * r, 1e3 * rodLength, 1e3 * xA, 1e3 * yA, amplitude * 180 / Pi, frequency_Hz);

#ifdef FLEXFOLD_HAVE_RENDER
        flexfold::FrameReporter* frames = nullptr;
        if (!imageDir.empty()) {
            auto renderer = std::make_shared<flexfold::OffscreenRenderer>(480, 360, 2);
            renderer->setCamera(flexfold::Camera::lookAt(
                Vec3(1.25, -1.2, 0.55), Vec3(0.42, -0.2, 0.05), Vec3(0, 0, 1), 35 * Pi / 180));
            flexfold::PlateDecorationOptions d;
            d.colorByDeflection = true;
            d.deflectionRange_m = 0.002;
            renderer->addDecorationGenerator(
                std::make_shared<flexfold::PlateDecorationGenerator>(plate, d));
            renderer->addDecorationGenerator(
                std::make_shared<LinkageDrawing>(crank, pin_B, end.getBody()));
            frames = new flexfold::FrameReporter(system, renderer, imageDir, duration / 15);
            frames->setTimeCaption("crank-driven fold, t = %.2f s");
            system.addEventReporter(frames);
        }
#endif

        // ------------------------------------------------------ run --
        State s = system.realizeTopology();
        system.realize(s, Stage::Model);
        wing.setInitialState(s);
        end.setBodyToFollow(s);
        RungeKuttaMersonIntegrator integ(system);
        integ.setAccuracy(1e-6);
        integ.setConstraintTolerance(1e-9);
        TimeStepper ts(system, integ);
        ts.initialize(s);  // projects: the fold starts with the rod's velocity
        auto balance = [&](const State& st) {
            return system.calcEnergy(st) - work.motionWork.getValue(st) -
                   work.constraintWork.getValue(st);
        };
        const State& st = integ.getState();
        system.realize(st, Stage::Acceleration);
        const double B0 = balance(st);
        double maxResidual = 0, maxWork = 0, maxRodError = 0, maxEndError = 0;
        double minFold = 1e9, maxFold = -1e9;
        const int reports = std::max(1, int(std::lround(duration / 0.05)));
        std::printf(
            "    t [s]  crank [deg]  fold [deg]  w_tip [mm]  rod error [m]  energy residual [J]\n");
        for (int k = 0; k <= reports; ++k) {
            if (k > 0) ts.stepTo(duration * k / reports);
            system.realize(st, Stage::Acceleration);
            const double fold = wing.getHingeAngle(st, 1) * 180 / Pi;
            const double rodError = std::abs((crank.findStationLocationInGround(st, pin_B) -
                                              end.getBody().getBodyOriginLocation(st))
                                                 .norm() -
                                             rodLength);
            const double residual = balance(st) - B0;
            maxRodError = std::max(maxRodError, rodError);
            maxEndError = std::max(maxEndError, end.calcPositionError(st));
            maxResidual = std::max(maxResidual, std::abs(residual));
            maxWork = std::max(maxWork, std::abs(work.motionWork.getValue(st)));
            minFold = std::min(minFold, fold);
            maxFold = std::max(maxFold, fold);
            if (k % 5 == 0)
                std::printf("  %7.3f  %11.2f  %10.3f  %10.4f  %13.3g  %19.3g\n", st.getTime(),
                            crank.getOneQ(st, 0) * 180 / Pi, fold, 1e3 * wing.calcTipDeflection(st),
                            rodError, residual);
        }
        std::printf("simulated %g s: %d steps; fold angle from %.2f to %.2f deg\n", duration,
                    integ.getNumStepsTaken(), minFold, maxFold);
        std::printf("constraint errors: rod max %.3g m, plate-point frame max %.3g, plate %.3g m\n",
                    maxRodError, maxEndError, plate.calcConstraintError(st));
        std::printf(
            "energy balance: max |E - E0 - W_motion - W_constraint| = %.3g J "
            "(largest |W_motion| %.4f J)\n",
            maxResidual, maxWork);
#ifdef FLEXFOLD_HAVE_RENDER
        if (frames) {
            const std::string sheet = imageDir + "/contact-sheet.png";
            flexfold::makeContactSheet(flexfold::pickContactSheetFrames(frames->getFramePaths(), 8),
                                       4, 240, sheet);
            std::printf("wrote %d frames and %s\n", frames->getNumFrames(), sheet.c_str());
        }
#endif
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
}
