// `flexfold run SCENARIO.toml --out DIR [--fidelity F] [--no-render] [--camera C]
// [--deformation-scale K]`: runs a folding-wing scenario
// (include/flexfold/wing/Scenario.h) and writes
// DIR/timeseries.csv, DIR/summary.json and, unless --no-render or
// [frames] enabled = false, DIR/frames/frame_NNNNN.png, DIR/NAME.mp4,
// DIR/NAME.gif and DIR/contact-sheet.png (NAME = the scenario file's stem).
// The same code runs `flexfold render --scenario FILE --out DIR`
// (src/cli/RenderCommand.cpp).
#include "cli/Commands.h"
#include "cli/Interrupt.h"
#include "cli/ScenarioCommand.h"

#include "flexfold/wing/Scenario.h"

#ifdef FLEXFOLD_HAVE_RENDER
#include "flexfold/render/FrameReporter.h"
#include "flexfold/render/OffscreenRenderer.h"
#include "flexfold/render/PlateCameras.h"
#include "flexfold/render/PlateSurface.h"
#endif

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include <unistd.h>

namespace flexfold {
namespace cli {

namespace {

#ifdef FLEXFOLD_HAVE_RENDER
/** Screen text: the hinge angles and the tip deflection of the frame. */
class WingCaption : public SimTK::DecorationGenerator {
public:
    explicit WingCaption(const FoldingWing& wing) : wing_(wing) {}
    void generateDecorations(const SimTK::State& s,
                             SimTK::Array_<SimTK::DecorativeGeometry>& geometry) override {
        char b[160];
        const int n = wing_.getNumHinges();
        std::snprintf(b, sizeof b, "root %.1f deg  fold %.1f deg  tip w %+.3f mm",
                      wing_.getHingeAngle(s, 0) * 180 / SimTK::Pi,
                      wing_.getHingeAngle(s, n - 1) * 180 / SimTK::Pi,
                      1000 * wing_.calcTipDeflection(s));
        geometry.push_back(SimTK::DecorativeText(b).setIsScreenText(true));
    }

private:
    const FoldingWing& wing_;
};

// The scenario's camera: "fold" is the folding wing's own view; every other
// name is the render library's (flexfold/render/PlateCameras.h).
Camera makeCamera(const ScenarioSpec& sp, const FlexiblePlate& outerPlate) {
    if (sp.frames.camera != "fold")
        return cameraFromName(sp.frames.camera, &outerPlate, SimTK::ZAxis);
    // From behind the wing, inboard and above, looking at the wing's middle
    // (the right wing extends to the right of the image): the outer plate
    // faces the camera flat and folded. Auto-fit keeps the direction and
    // fits the distance.
    const FoldingWingFileSpec& w = sp.wing;
    const double span = w.innerPanels[0].planform.span_m + w.outerPlate.planform.span_m;
    const SimTK::Vec3 target(0.5 * span, -0.4 * w.innerPanels[0].planform.rootChord_m, 0.05 * span);
    const SimTK::Vec3 dir(-0.45, -1.25, 0.65);
    Camera cam =
        Camera::lookAt(target + dir * span, target, SimTK::Vec3(0, 0, 1), 28 * SimTK::Pi / 180);
    cam.setAutoFit(true).setFitMargin(1.15);
    return cam.setUpAxis(SimTK::ZAxis);
}
#endif

std::string stemOf(const std::string& path) {
    return std::filesystem::path(path).stem().string();
}

}  // namespace

void runScenarioCommand(const ScenarioCommandArgs& a) {
    if (a.outDir.empty()) throw std::invalid_argument("--out: an output folder is required");
    ScenarioSpec spec = loadScenarioFile(a.scenarioFile);
    if (!a.fidelity.empty())
        spec.fidelity = fidelityFromString(a.fidelity);  // throws invalid_argument
    if (a.forceRender) spec.frames.enabled = true;
    if (!a.camera.empty()) spec.frames.camera = a.camera;
    if (a.deformationScale > 0) spec.frames.deformationScale = a.deformationScale;
    const bool frames = a.render && spec.frames.enabled;
#ifndef FLEXFOLD_HAVE_RENDER
    if (frames && a.forceRender)
        throw std::runtime_error(
            "render: this flexfold was built without the renderer (FLEXFOLD_BUILD_RENDER=OFF)");
    if (frames)
        std::cerr << "flexfold run: built without the renderer; no frames (use --no-render to "
                     "silence this)\n";
#endif
    std::filesystem::create_directories(a.outDir);
    ScenarioRun run(spec);
    std::cerr << "flexfold run: " << a.scenarioFile << " (" << toString(spec.fidelity) << ", "
              << spec.numModes << " modes, " << spec.duration_s << " s) -> " << a.outDir << "\n";

#ifdef FLEXFOLD_HAVE_RENDER
    std::shared_ptr<OffscreenRenderer> renderer;
    FrameReporter* reporter = nullptr;
    const std::string framesDir = a.outDir + "/frames";
    if (frames) {
        renderer = std::make_shared<OffscreenRenderer>(spec.frames.width_px, spec.frames.height_px,
                                                       spec.frames.antialiasing);
        renderer->setBackgroundGradient(SimTK::Vec3(0.78, 0.83, 0.90),
                                        SimTK::Vec3(0.97, 0.97, 0.98));
        renderer->setCamera(makeCamera(spec, run.getWing().getOuterPlate()));
        GroundGrid grid;
        grid.normalAxis = SimTK::ZAxis;
        grid.autoHeight = false;
        grid.height_m = -0.12;
        grid.spacing_m = 0.1;
        renderer->setGroundGrid(grid);
        ScalarColoring c;
        c.map = colorMapFromName(spec.frames.colorMap);
        if (spec.frames.colorRange_mm > 0) {
            c.range = ScalarColoring::Range::Fixed;
            c.fixedMin = -1e-3 * spec.frames.colorRange_mm;
            c.fixedMax = 1e-3 * spec.frames.colorRange_mm;
        }
        c.label = "w [mm]";
        c.labelScale = 1000;
        renderer->setScalarColoring(c);
        renderer->setAutomaticView(automaticViewFromName(spec.frames.automaticView));
        auto plateSurface =
            std::make_shared<PlateSurfaceSource>(run.getWing().getOuterPlate(), 41, 25);
        plateSurface->setDeformationScale(spec.frames.deformationScale);
        renderer->addSurfaceSource(plateSurface);
        renderer->addDecorationGenerator(std::make_shared<WingCaption>(run.getWing()));
        reporter = new FrameReporter(run.getSystem(), renderer, framesDir, 1.0 / spec.frames.fps);
        const std::string scaleNote =
            PlateSurfaceSource::formatDeformationScale(spec.frames.deformationScale);
        if (spec.frames.timeCaption)
            reporter->setTimeCaption(stemOf(a.scenarioFile) + "  " +
                                     std::string(toString(spec.fidelity)) + "  t = %.2f s" +
                                     (scaleNote.empty() ? "" : "  " + scaleNote));
        else if (!scaleNote.empty())
            renderer->setCaption(scaleNote);
        run.updSystem().addEventReporter(reporter);  // the System adopts it
    }
#endif

    // SIGINT/SIGTERM stop the run at its next report (cli/Interrupt.h).
    InterruptGuard guard;
    ScenarioResult res;
    {
        ScenarioRunOptions o;
        o.outDir = a.outDir;
        o.control.onProgress = makeProgressPrinter(std::cerr, ::isatty(STDERR_FILENO) != 0);
        o.control.stopFlag = guard.getFlag();
        res = run.run(o);
        if (res.plateValidity.verdict != PlateValidityVerdict::Valid) {
            char b[64];
            std::snprintf(b, sizeof b, " (worst at t = %.6g s)", res.timeOfWorstValidity_s);
            std::cerr << "flexfold run: warning: outer plate "
                      << toString(res.plateValidity.verdict) << ": " << res.plateValidity.message
                      << b << "\n";
        }
    }

#ifdef FLEXFOLD_HAVE_RENDER
    if (reporter) {
        res.render.frames = reporter->getNumFrames();
        res.render.framesFolder = framesDir;
        if (res.complete && !guard.isInterrupted() && reporter->getNumFrames() > 0) {
            const std::string name = stemOf(a.scenarioFile);
            const std::string mp4 = a.outDir + "/" + name + ".mp4",
                              gif = a.outDir + "/" + name + ".gif";
            std::cerr << "flexfold run: assembling " << reporter->getNumFrames() << " frames\n";
            if (assembleVideo(framesDir, spec.frames.fps, mp4, gif, std::cerr)) {
                res.render.videoMp4 = mp4;
                res.render.videoGif = gif;
            }
            const std::string sheet = a.outDir + "/contact-sheet.png";
            makeRunContactSheet(reporter->getFramePaths(), spec.frames.width_px, sheet);
            res.render.contactSheet = sheet;
        }
        res.writeSummary(a.outDir, spec);  // now with the render outputs
    }
#endif

    std::printf("flexfold run: %s  %s  %d steps  wall %.1f s\n",
                res.complete ? "complete" : "PARTIAL", toString(spec.fidelity), res.steps,
                res.wallTime_s);
    std::printf("  max |w_tip| = %.4g mm at t = %.3f s; final angles",
                1000 * res.maxAbsTipDeflection_m, res.timeOfMaxTipDeflection_s);
    for (double q : res.finalAngles_deg) std::printf(" %.3f", q);
    std::printf(
        " deg\n  energy: E0 = %.6g J, E = %.6g J, actuator work %.6g J, damping loss %.6g J, "
        "residual %.3g J (largest over the run %.3g J)\n",
        res.initialEnergy_J, res.finalEnergy_J, res.actuatorWork_J, res.dampingLoss_J,
        res.energyResidual_J, res.maxAbsEnergyResidual_J);
    std::printf("  outputs in %s\n", a.outDir.c_str());
    const std::string where =
        "t = " + std::to_string(res.endTime_s) + " s; partial results in " + a.outDir;
    guard.throwIfInterrupted("run", (res.complete ? "after the run, at " : "stopped at ") + where);
    if (!res.complete)
        throw std::runtime_error("the run stopped early: " + res.failure +
                                 " at t = " + std::to_string(res.endTime_s) +
                                 " s; partial results in " + a.outDir);
}

void addFrameOptions(CLI::App& sub, ScenarioCommandArgs& args) {
    sub.add_option("--camera", args.camera,
                   "Override [frames] camera: fold, isometric, front, side, top, on-plate, "
                   "follow-plate")
        ->check(CLI::IsMember(
            {"fold", "isometric", "front", "side", "top", "on-plate", "follow-plate"}));
    sub.add_option("--deformation-scale", args.deformationScale,
                   "Override [frames] deformation_scale: draw the deformation k times (> 0)")
        ->check(CLI::PositiveNumber);
}

namespace {

void addRunCommand(CLI::App& app) {
    auto args = std::make_shared<ScenarioCommandArgs>();
    CLI::App* sub =
        app.add_subcommand("run", "Run a folding-wing scenario (CSV, summary, frames, video)");
    sub->add_option("scenario", args->scenarioFile, "Scenario file (TOML)")->required();
    sub->add_option("--out", args->outDir, "Output folder")->required();
    sub->add_option("--fidelity", args->fidelity,
                    "Override the file's fidelity: rigid, linear or nonlinear");
    sub->add_flag(
        "--no-render", [args](std::int64_t) { args->render = false; }, "Do not render frames");
    addFrameOptions(*sub, *args);
    sub->callback([args] { runScenarioCommand(*args); });
}

const CommandRegistration registerRun("run", &addRunCommand);

}  // namespace
}  // namespace cli
}  // namespace flexfold
