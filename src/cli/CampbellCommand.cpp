// `flexfold campbell MODEL.toml --axis hinge|normal --fidelity linear|nonlinear|all
//   --omega-max-ratio R --points N --modes N --out DIR [--json]`: the plate's
// frequencies about a steady spin of its floating frame (a thin layer over
// flexfold::runCampbell; see docs/spin-studies.md).
#include "cli/Commands.h"
#include "cli/Interrupt.h"

#include "flexfold/io/ModelFile.h"
#include "flexfold/studies/Campbell.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <unistd.h>

namespace flexfold {
namespace cli {

namespace {

struct CampbellArgs {
    std::string modelFile;
    std::string axis = "hinge";
    std::string fidelity = "all";
    double maxRatio = 3;
    int points = 31;
    int modes = 6;
    std::string outDir = "campbell-out";
    bool json = false;
};

void runCampbellCommand(const CampbellArgs& a) {
    CampbellOptions o;
    o.axis = spinAxisFromString(a.axis);
    if (a.fidelity == "all")
        o.fidelities = {Fidelity::Linear, Fidelity::Nonlinear};
    else
        o.fidelities = {fidelityFromString(a.fidelity)};
    o.maxSpinRatio = a.maxRatio;
    o.numPoints = a.points;
    o.numModes = a.modes;
    o.validate();  // bad options are refused before the model is built
    const PlateModelSpec spec = loadPlateModelFile(a.modelFile);
    const auto model = std::make_shared<PlateModel>(spec.planform, spec.material, spec.options);
    // On a terminal the line is rewritten in place; to a file or pipe, one line each.
    const bool terminal = ::isatty(STDERR_FILENO) == 1;
    o.control.onProgress = makeProgressPrinter(std::cerr, terminal);
    InterruptGuard guard;  // SIGINT/SIGTERM: stop, write the points done, exit 130/143
    o.control.stopFlag = guard.getFlag();
    const CampbellResult r = runCampbell(model, o);

    std::filesystem::create_directories(a.outDir);
    const std::filesystem::path dir = std::filesystem::absolute(a.outDir);
    const std::string csv = (dir / "campbell.csv").string();
    const std::string png = (dir / "campbell.png").string();
    writeCampbellCsv(r, csv);
    if (!r.complete) {
        if (terminal) std::cerr << '\n';
        guard.throwIfInterrupted(
            "campbell", r.stopReason + "; the points done are in " + csv + " (marked partial)");
    }
    CsvPlotFiles files;
    files.csvPath = csv;
    files.pngPath = png;
    files.plot = plotCampbell(r, csv, png);
    std::fprintf(stderr, "campbell: wrote %s; %s\n", csv.c_str(), files.plot.message.c_str());

    if (a.json) {
        std::cout << campbellResultJson(r, o, a.modelFile, files) << '\n';
        return;
    }

    std::printf("Campbell diagram: spin about the %s, omega0 = %.6g rad/s (%.6g Hz)\n",
                r.axis == SpinAxis::HingeLine ? "hinge line" : "plate normal", r.omega0_rad_s,
                r.omega0_rad_s / (2 * 3.14159265358979323846));
    std::printf("rotating-frame frequencies [Hz]; 'g=' marks a real root (growth rate [1/s])\n");
    std::printf("%12s %10s", "Omega_rad_s", "Omega/w0");
    for (const CampbellCurve& c : r.curves)
        std::printf(" %14s_f1 %14s_f2", toString(c.fidelity), toString(c.fidelity));
    std::printf("\n");
    for (size_t i = 0; i < r.spinRate_rad_s.size(); ++i) {
        std::printf("%12.6g %10.4f", r.spinRate_rad_s[i], r.spinRate_rad_s[i] / r.omega0_rad_s);
        for (const CampbellCurve& c : r.curves)
            for (int k = 0; k < 2; ++k) {
                const auto& f = c.frequencies_Hz[i];
                const auto& g = c.growthRate_1_s[i];
                char cell[40] = "-";
                if (k < int(f.size())) {
                    if (f[k] > 0)
                        std::snprintf(cell, sizeof cell, "%.6g", f[k]);
                    else
                        std::snprintf(cell, sizeof cell, "g=%.4g", g[k]);
                }
                std::printf(" %17s", cell);
            }
        std::printf("\n");
    }
}

void addCampbellCommand(CLI::App& app) {
    auto a = std::make_shared<CampbellArgs>();
    CLI::App* sub = app.add_subcommand(
        "campbell", "frequencies of a plate about a steady spin of its frame (Campbell diagram)");
    sub->add_option("model", a->modelFile, "plate model file (TOML; docs/file-formats.md)")
        ->required();
    sub->add_option("--axis", a->axis, "spin axis: hinge (F's y, the fold line) or normal (F's z)")
        ->capture_default_str()
        ->check(CLI::IsMember({"hinge", "normal"}));
    sub->add_option("--fidelity", a->fidelity, "linear, nonlinear or all")
        ->capture_default_str()
        ->check(CLI::IsMember({"linear", "nonlinear", "all"}));
    sub->add_option("--omega-max-ratio", a->maxRatio, "largest spin rate / omega0, in (0, 100]")
        ->capture_default_str();
    sub->add_option("--points", a->points,
                    "number of spin rates from 0 to the largest, in [2, 10000]")
        ->capture_default_str();
    sub->add_option("--modes,-n", a->modes, "Ritz modes retained (>= 3 for nonlinear)")
        ->capture_default_str();
    sub->add_option("--out", a->outDir, "output folder (campbell.csv, campbell.png)")
        ->capture_default_str();
    sub->add_flag("--json", a->json, "print JSON instead of a table");
    sub->callback([a] { runCampbellCommand(*a); });
}

const CommandRegistration registerCampbell("campbell", &addCampbellCommand);

}  // namespace

}  // namespace cli
}  // namespace flexfold
