// The study subcommands (include/flexfold/studies/Studies.h, docs/studies.md):
//   flexfold torque-sweep | frequencies | excitation | compare  STUDY.toml --out DIR
//       [--threads N] [--shard i/n] [--merge SHARD_DIR...] [--no-render]
// A thin layer over flexfold::runStudy / mergeStudyShards; the frequencies
// command also draws the mode shapes (OSMesa renderer) of the cases it ran
// or merged (the scenes layer's renderStudyModeShapes).
#include "cli/Commands.h"
#include "cli/Interrupt.h"

#include "flexfold/studies/Studies.h"

#ifdef FLEXFOLD_HAVE_RENDER
#include "flexfold/scenes/StudyModeShapes.h"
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
#ifdef FLEXFOLD_HAVE_RENDER
    StudyModeShapeImagesOptions images;
    images.width_px = a.width;
    images.height_px = a.height;
    if (kind == StudyKind::Frequencies && !a.noRender) images.validate();  // before the study runs
#endif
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
        renderStudyModeShapes(spec, a.outDir, r.caseIds, images,
                              [](const StudyModeShapeImages& drawn) {
                                  std::cerr << "frequencies: mode shapes of " << drawn.caseId
                                            << " in " << drawn.contactSheet << "\n";
                              });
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
