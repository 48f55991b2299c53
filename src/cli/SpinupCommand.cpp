// `flexfold spinup --omega-s W --fidelity linear|nonlinear --modes N
//   --duration 20 --out DIR [--json]`: the Kane-Ryan-Banerjee spin-up
// benchmark (a thin layer over flexfold::runSpinup; see docs/spin-studies.md).
// A diverged run is a result of the study (exit code 0), reported as such.
#include "cli/Commands.h"
#include "cli/IntegratorOptions.h"
#include "cli/Interrupt.h"

#include "flexfold/references/KaneSpinup.h"
#include "flexfold/references/SpinupJson.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <unistd.h>

namespace flexfold {
namespace cli {

namespace {

struct SpinupArgs {
    double omegaS = 6;
    double spinupTime = 15;
    std::string fidelity = "nonlinear";
    int modes = 4;
    int spanwise = 12;
    double duration = 20;
    double accuracy = SpinupOptions().integration.accuracy;
    IntegratorArgs integrator;
    double reportInterval = 0.01;
    std::string outDir = "spinup-out";
    bool json = false;
};

void runSpinupCommand(const SpinupArgs& a) {
    SpinupOptions o;
    o.profile.finalRate_rad_s = a.omegaS;
    o.profile.spinupTime_s = a.spinupTime;
    o.fidelity = fidelityFromString(a.fidelity);
    o.numModes = a.modes;
    o.beam.spanwiseFunctions = a.spanwise;
    o.duration_s = a.duration;
    applyIntegratorArgs(a.integrator, o.integration, "spinup");
    o.integration.accuracy = a.accuracy;
    o.reportInterval_s = a.reportInterval;
    o.validate();
    // On a terminal the line is rewritten in place; to a file or pipe, one line each.
    const bool terminal = ::isatty(STDERR_FILENO) == 1;
    o.control.onProgress = makeProgressPrinter(std::cerr, terminal);
    InterruptGuard guard;  // SIGINT/SIGTERM: stop, write the samples so far, exit 130/143
    o.control.stopFlag = guard.getFlag();
    const SpinupResult r = runSpinup(o);
    if (r.diverged)
        std::cerr << (terminal ? "\n" : "") << "spinup: stopped: " << r.stopReason << "\n";

    std::filesystem::create_directories(a.outDir);
    const std::filesystem::path dir = std::filesystem::absolute(a.outDir);
    const std::string csv = (dir / "spinup.csv").string();
    const std::string png = (dir / "spinup.png").string();
    writeSpinupCsv(r, csv);
    if (r.interrupted) {
        if (terminal) std::cerr << '\n';
        guard.throwIfInterrupted(
            "spinup", r.stopReason + "; the samples so far are in " + csv + " (marked partial)");
    }
    char title[160];
    std::snprintf(title, sizeof title, "Kane spin-up, Omega_s = %g rad/s, %s, %d modes", a.omegaS,
                  a.fidelity.c_str(), a.modes);
    CsvPlotFiles files;
    files.csvPath = csv;
    files.pngPath = png;
    files.plot = plotSpinup(r, csv, png, title);
    std::fprintf(stderr, "spinup: wrote %s; %s\n", csv.c_str(), files.plot.message.c_str());

    if (a.json) {
        std::cout << spinupResultJson(r, o, files) << '\n';
        return;
    }
    std::printf(
        "Kane-Ryan-Banerjee spin-up: Omega_s = %g rad/s, T_s = %g s, %s fidelity, %d modes "
        "(omega1 = %.4g rad/s)\n",
        a.omegaS, a.spinupTime, a.fidelity.c_str(), a.modes, r.firstFrequency_rad_s);
    std::printf("  min tip deflection %.6g m at t = %.4g s\n", r.minTipDeflection_m, r.timeOfMin_s);
    std::printf("  max tip deflection %.6g m at t = %.4g s\n", r.maxTipDeflection_m, r.timeOfMax_s);
    if (r.diverged)
        std::printf("  DIVERGED: %s\n", r.stopReason.c_str());
    else
        std::printf("  completed %g s in %d steps (%s, accuracy %g)\n", r.endTime_s, r.numSteps,
                    o.integration.method.c_str(), o.integration.accuracy);
}

void addSpinupCommand(CLI::App& app) {
    auto a = std::make_shared<SpinupArgs>();
    CLI::App* sub = app.add_subcommand(
        "spinup",
        "Kane-Ryan-Banerjee spin-up of a 10 m beam-like plate (geometric stiffening benchmark)");
    sub->add_option("--omega-s", a->omegaS, "final spin rate Omega_s [rad/s], in (0, 1000]")
        ->capture_default_str();
    sub->add_option("--spinup-time", a->spinupTime, "spin-up time T_s [s]")->capture_default_str();
    sub->add_option("--fidelity", a->fidelity, "linear or nonlinear")
        ->capture_default_str()
        ->check(CLI::IsMember({"linear", "nonlinear"}));
    sub->add_option("--modes,-n", a->modes, "Ritz modes retained (>= 3 for nonlinear)")
        ->capture_default_str();
    sub->add_option("--spanwise", a->spanwise, "spanwise polynomial functions of the beam's basis")
        ->capture_default_str();
    sub->add_option("--duration", a->duration, "simulated time [s], in (0, 1e4]")
        ->capture_default_str();
    addIntegratorOptions(*sub, a->integrator, SpinupOptions().integration, "the FlexiblePlate");
    sub->add_option("--accuracy", a->accuracy, "accuracy of the --integrator, in (0, 0.1]")
        ->capture_default_str();
    sub->add_option("--report-interval", a->reportInterval, "sample interval of the history [s]")
        ->capture_default_str();
    sub->add_option("--out", a->outDir, "output folder (spinup.csv, spinup.png)")
        ->capture_default_str();
    sub->add_flag("--json", a->json, "print JSON instead of a summary");
    sub->callback([a] { runSpinupCommand(*a); });
}

const CommandRegistration registerSpinup("spinup", &addSpinupCommand);

}  // namespace

}  // namespace cli
}  // namespace flexfold
