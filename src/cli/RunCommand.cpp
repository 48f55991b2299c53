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
#include "flexfold/scenes/ScenarioRenderer.h"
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
    for (const std::string& w : run.getWing().getOuterPlate().getWarnings())
        std::cerr << "flexfold run: warning: outer plate: " << w << "\n";

#ifdef FLEXFOLD_HAVE_RENDER
    std::unique_ptr<ScenarioRenderer> renderer;
    if (frames)
        renderer =
            std::make_unique<ScenarioRenderer>(run, a.outDir + "/frames", stemOf(a.scenarioFile));
#endif

    // SIGINT/SIGTERM stop the run at its next report (cli/Interrupt.h).
    InterruptGuard guard;
    ScenarioResult res;
    {
        ScenarioRunOptions o;
        o.outDir = a.outDir;
        o.control.onProgress = makeProgressPrinter(std::cerr, ::isatty(STDERR_FILENO) != 0);
        o.control.stopFlag = guard.getFlag();
#ifdef FLEXFOLD_HAVE_RENDER
        // The frames, and after a complete run their video and contact
        // sheet, go into the summary the run writes.
        if (renderer)
            o.onFinished = [&](ScenarioResult& r) {
                r.render = renderer->getOutputs();
                if (r.complete && !guard.isInterrupted() && renderer->getNumFrames() > 0) {
                    std::cerr << "flexfold run: assembling " << renderer->getNumFrames()
                              << " frames\n";
                    renderer->assemble(a.outDir, r.render, std::cerr);
                }
            };
#endif
        res = run.run(o);
        if (res.plateValidity.verdict != PlateValidityVerdict::Valid) {
            char b[64];
            std::snprintf(b, sizeof b, " (worst at t = %.6g s)", res.timeOfWorstValidity_s);
            std::cerr << "flexfold run: warning: outer plate "
                      << toString(res.plateValidity.verdict) << ": " << res.plateValidity.message
                      << b << "\n";
        }
    }

    // A run the energy stop let finish whose balance was off by more than
    // 1 % of the energy that moved (ScenarioResult::energyBalanceWarning).
    if (const std::string w = res.energyBalanceWarning(); !w.empty())
        std::cerr << "flexfold run: warning: " << w << "\n";

    std::printf("flexfold run: %s  %s  %d steps  wall %.1f s\n",
                res.complete ? "complete" : "PARTIAL", toString(spec.fidelity), res.steps,
                res.wallTime_s);
    std::printf("  integrator: %s\n", res.methodSummary.c_str());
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
