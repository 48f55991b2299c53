// The study subcommands (include/flexfold/studies/Studies.h, docs/studies.md):
//   flexfold torque-sweep | frequencies | excitation | compare  STUDY.toml --out DIR
//       [--threads N] [--shard i/n] [--merge SHARD_DIR...] [--no-render]
// A thin layer over flexfold::runStudy / mergeStudyShards; the frequencies
// command also draws the mode shapes (OSMesa renderer) of the cases it ran
// or merged.
#include "cli/Commands.h"
#include "cli/Interrupt.h"

#include "flexfold/studies/ModeShapePoses.h"
#include "flexfold/studies/Studies.h"

#ifdef FLEXFOLD_HAVE_RENDER
#include "flexfold/render/FrameReporter.h"
#include "flexfold/render/OffscreenRenderer.h"
#include "flexfold/render/PlateSurface.h"
#endif

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace flexfold {
namespace cli {
namespace {

struct StudyArgs {
    std::string studyFile, outDir, shard = "1/1";
    int threads = 0;
    std::vector<std::string> merge;
    bool noRender = false;
    int width = 480, height = 360;
};

#ifdef FLEXFOLD_HAVE_RENDER
// Draws every mode of each frequencies case it ran (ModeShapePoses: the
// scaled eigenvector on the wing at its fold angle) and a sheet of them.
void renderModeShapes(const StudySpec& spec, const std::string& outDir,
                      const std::vector<std::string>& ids, const StudyArgs& a) {
    for (const StudyCase& c : makeStudyCases(spec)) {
        if (std::find(ids.begin(), ids.end(), c.id) == ids.end()) continue;
        const ModeShapePoses modes(spec, c, outDir);
        if (modes.getNumModes() == 0) continue;
        OffscreenRenderer renderer(a.width, a.height, 2);
        if (c.fidelity != Fidelity::Rigid)
            renderer.addSurfaceSource(
                std::make_shared<PlateSurfaceSource>(modes.getWing().getOuterPlate(), 31, 21));
        renderer.setCamera(Camera::isometric());
        const std::string dir = outDir + "/cases/" + c.id;
        std::vector<std::string> frames;
        for (int k = 0; k < modes.getNumModes(); ++k) {
            char caption[160];
            std::snprintf(caption, sizeof caption,
                          "%s, fold %.0f deg, mode %d: %.2f Hz, lambda %.2f", toString(c.fidelity),
                          c.foldAngle_rad * 180 / SimTK::Pi, k + 1, modes.getFrequency_Hz(k),
                          modes.getLambda(k));
            renderer.setCaption(caption);
            const std::string path = dir + "/mode_" + std::to_string(k + 1) + ".png";
            renderer.renderToPng(modes.getSystem(), modes.calcPosedState(k), path);
            frames.push_back(path);
        }
        makeContactSheet(frames, 2, a.width / 2, dir + "/modes.png");
        std::cerr << "frequencies: mode shapes of " << c.id << " in " << dir << "/modes.png\n";
    }
}
#endif

// The study's progress lines as they are, one per report, whether to a
// terminal or a file: several cases run at once, so no line is rewritten.
void printStudyLine(const ProgressReport& report) {
    std::cerr << report.detail << '\n' << std::flush;
}

void runStudyCommand(StudyKind kind, const StudyArgs& a) {
    if (a.outDir.empty()) throw std::invalid_argument("--out: an output folder is required");
    const StudySpec spec = loadStudyFile(a.studyFile);
    if (spec.getKind() != kind)
        throw std::invalid_argument(a.studyFile + ": study = \"" + toString(spec.getKind()) +
                                    "\" cannot be run by `flexfold " + toString(kind) +
                                    "`; run it with `flexfold " + toString(spec.getKind()) + " " +
                                    a.studyFile + "`");
    StudyRunResult r;
    if (!a.merge.empty()) {
        if (a.shard != "1/1") throw std::invalid_argument("--merge and --shard exclude each other");
        RunControl control;
        control.onProgress = printStudyLine;
        r = mergeStudyShards(spec, a.merge, a.outDir, control);
    } else {
        StudyOptions o;
        o.outDir = a.outDir;
        o.threads = a.threads;
        o.shard = StudyShard::parse(a.shard);
        o.control.onProgress = printStudyLine;
        InterruptGuard guard;  // SIGINT/SIGTERM: the running cases stop, marked partial
        o.control.stopFlag = guard.getFlag();
        r = runStudy(spec, o);
        guard.throwIfInterrupted(toString(kind), "finished cases are in " + a.outDir +
                                                     "; summary.json says complete: false");
    }
    for (const std::string& n : r.notes) std::cerr << toString(kind) << ": " << n << "\n";
    if (kind == StudyKind::Frequencies && !a.noRender && r.complete) {
#ifdef FLEXFOLD_HAVE_RENDER
        renderModeShapes(spec, a.outDir, r.caseIds, a);
#else
        std::cerr << "frequencies: built without the renderer; no mode-shape images\n";
#endif
    }
    std::cout << toString(kind) << ": " << (r.complete ? "complete" : "incomplete") << ", "
              << r.caseIds.size() << " of " << r.casesTotal << " cases; summary " << r.summaryPath
              << "\n";
    if (!r.complete)
        throw std::runtime_error(std::string(toString(kind)) + ": some cases did not finish (see " +
                                 r.summaryPath + ")");
}

void addStudyCommand(CLI::App& app, StudyKind kind, const std::string& help) {
    auto args = std::make_shared<StudyArgs>();
    CLI::App* sub = app.add_subcommand(toString(kind), help);
    sub->add_option("study", args->studyFile, "Study file (TOML), e.g. examples/studies/...")
        ->required();
    sub->add_option("--out", args->outDir, "Output folder, e.g. renders/NAME")->required();
    sub->add_option("--threads", args->threads, "Worker threads (0: all local cores)")
        ->capture_default_str();
    sub->add_option("--shard", args->shard,
                    "Run only shard i of n (cases k with k mod n = i-1), e.g. 2/8")
        ->capture_default_str();
    sub->add_option("--merge", args->merge,
                    "Merge these shard output folders into --out (runs no case)");
    if (kind == StudyKind::Frequencies) {
        sub->add_flag("--no-render", args->noRender, "Do not draw the mode shapes");
        sub->add_option("--width", args->width, "Mode image width [px]")->capture_default_str();
        sub->add_option("--height", args->height, "Mode image height [px]")->capture_default_str();
    }
    sub->callback([args, kind] { runStudyCommand(kind, *args); });
}

void addTorqueSweep(CLI::App& app) {
    addStudyCommand(
        app, StudyKind::TorqueSweep,
        "Paper Figs. 2-5: fold-hinge torque sweep (drive frequency x amplitude x fidelity)");
}
void addFrequencies(CLI::App& app) {
    addStudyCommand(
        app, StudyKind::Frequencies,
        "Paper Table 1: whole-wing natural frequencies at fold angles, rigid/linear/nonlinear");
}
void addExcitation(CLI::App& app) {
    addStudyCommand(app, StudyKind::Excitation,
                    "Paper Figs. 7-9: modal excitation p sin(2 pi F t) at fold angles");
}
void addCompare(CLI::App& app) {
    addStudyCommand(app, StudyKind::Compare,
                    "One scenario in several fidelities, overlaid and differenced");
}

const CommandRegistration registerTorqueSweep("torque-sweep", &addTorqueSweep);
const CommandRegistration registerFrequencies("frequencies", &addFrequencies);
const CommandRegistration registerExcitation("excitation", &addExcitation);
const CommandRegistration registerCompare("compare", &addCompare);

}  // namespace
}  // namespace cli
}  // namespace flexfold
