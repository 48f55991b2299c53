// `flexfold compare-references [--quick] [--limits] --out DIR ...`: every
// model of the hinged plate on the same scenarios, timed, against converged
// references (a thin layer over flexfold::runCompareReferences and
// flexfold::runForeshorteningLimits; see docs/reference-models.md, section 5).
#include "cli/Commands.h"
#include "cli/IntegratorOptions.h"
#include "cli/Interrupt.h"

#include "flexfold/references/CompareReferences.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexfold {
namespace cli {

namespace {

struct CompareArgs {
    CompareReferencesOptions o;
    std::string outDir = "compare-references-out";
    bool quick = false;
    bool limits = false;
    bool limitsOnly = false;
    bool noCalculix = false;
    std::vector<double> limitsTimes;
    double foldRootAngle_deg = 0.3 * 180 / M_PI;
    IntegratorArgs integrator;
    double accuracy = CompareReferencesOptions().integration.accuracy;
};

std::string pct(double v) {
    if (!std::isfinite(v)) return "-";
    char b[32];
    std::snprintf(b, sizeof b, "%.3g %%", 100 * v);
    return b;
}

void runCompareCommand(CompareArgs a) {
    CompareReferencesOptions& o = a.o;
    if (a.quick) o.makeQuick();
    // Degrees only at the interface: refuse a bad value in the unit it was given.
    if (!(std::isfinite(a.foldRootAngle_deg) && std::abs(a.foldRootAngle_deg) <= 90)) {
        char b[160];
        std::snprintf(b, sizeof b,
                      "compare-references: --fold-root-angle = %g deg is outside the allowed range "
                      "[-90, 90] deg",
                      a.foldRootAngle_deg);
        throw std::invalid_argument(b);
    }
    o.foldRootAngle_rad = a.foldRootAngle_deg * M_PI / 180;
    if (a.noCalculix) o.calculix = false;
    applyIntegratorArgs(a.integrator, o.integration, "compare-references");
    o.integration.accuracy = o.accuracy = a.accuracy;
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    // One line per run, whether to a terminal or a file.
    auto progress = [elapsed](const ProgressReport& p) {
        std::fprintf(stderr, "compare-references: [%d/%d] %s%s (%.1f s)\n", int(p.done),
                     int(p.total), p.task == "limits" ? "limits: " : "", p.detail.c_str(),
                     elapsed());
    };
    InterruptGuard guard;  // SIGINT/SIGTERM: stop before the next run, write the runs done
    o.control.onProgress = progress;
    o.control.stopFlag = guard.getFlag();
    ForeshorteningLimitsOptions lo;
    lo.control.onProgress = progress;
    lo.control.stopFlag = guard.getFlag();
    if (!a.limitsTimes.empty()) lo.spinupTimes_s = a.limitsTimes;
    // Check everything before the first run.
    if (!a.limitsOnly) o.validate();
    if (a.limits || a.limitsOnly) lo.validate();

    std::filesystem::create_directories(a.outDir);
    const std::filesystem::path dir = std::filesystem::absolute(a.outDir);
    if (!a.limitsOnly) {
        const CompareReferencesResult r = runCompareReferences(o);
        const std::string csv = (dir / "compare-references.csv").string();
        const std::string json = (dir / "compare-references.json").string();
        const std::string png = (dir / "compare-references.png").string();
        writeCompareReferencesCsv(r, csv);
        writeCompareReferencesJson(r, o, json);
        if (r.interrupted) {
            std::fprintf(stderr, "compare-references: %s\n", r.stopReason.c_str());
            guard.throwIfInterrupted("compare-references", "the runs done are in " + csv + " and " +
                                                               json + " (marked partial)");
        }
        const PlotOutcome plot = plotCompareReferences(r, csv, png);
        std::fprintf(stderr, "compare-references: wrote %s, %s; %s\n", csv.c_str(), json.c_str(),
                     plot.message.c_str());
        for (const std::string& m : r.messages)
            std::fprintf(stderr, "compare-references: %s\n", m.c_str());

        std::printf("Accuracy against cost (wall time of one run, median of %d):\n", o.repeats);
        std::printf(
            "integration: FlexiblePlate, FoldingWing and segment chains %s; direct model "
            "DormandPrince45 at accuracy %g; reference chains %s\n\n",
            o.integration.describe().c_str(), o.accuracy,
            o.referenceIntegration.describe().c_str());
        std::printf(
            "| scenario | model | resolution | time [s] | steps | peak error | history error | "
            "note |\n");
        std::printf("|---|---|---|---|---|---|---|---|\n");
        for (const CompareRow& row : r.rows)
            std::printf("| %s | %s | %s | %.4g | %ld | %s | %s | %s%s%s |\n", row.scenario.c_str(),
                        row.model.c_str(), row.resolution.c_str(), row.time_s, row.steps,
                        pct(row.peakError).c_str(), pct(row.historyError).c_str(),
                        row.inReference ? "in the reference" : "",
                        row.inReference && !row.note.empty() ? "; " : "", row.note.c_str());
        std::printf("\nReferences:\n");
        for (const std::string& s : r.references) std::printf("  %s\n", s.c_str());
        std::printf("\nRatios:\n");
        for (const CompareRatio& q : r.ratios)
            std::printf("  %s: %.3g\n      (%s)\n", q.name.c_str(), q.value, q.detail.c_str());
    }
    if (a.limits || a.limitsOnly) {
        const ForeshorteningLimitsResult r = runForeshorteningLimits(lo);
        const std::string csv = (dir / "foreshortening-limits.csv").string();
        const std::string json = (dir / "foreshortening-limits.json").string();
        writeForeshorteningLimitsCsv(r, csv);
        writeForeshorteningLimitsJson(r, json);
        if (r.interrupted) {
            std::fprintf(stderr, "compare-references: limits: %s\n", r.stopReason.c_str());
            guard.throwIfInterrupted(
                "compare-references",
                "the limits done are in " + csv + " and " + json + " (marked partial)");
        }
        std::fprintf(stderr, "compare-references: wrote %s, %s\n", csv.c_str(), json.c_str());
        std::printf(
            "\nLimits of the second-order foreshortening (Kane spin-up, Omega_s = %g rad/s):\n\n",
            lo.finalRate_rad_s);
        std::printf(
            "| T_s [s] | peak alpha [rad/s^2] | reference [m] | correction [m] | |w|/L | direct | "
            "FlexiblePlate |\n|---|---|---|---|---|---|---|\n");
        for (const ForeshorteningLimitsRow& row : r.rows)
            std::printf(
                "| %g | %.3g | %.4f | %.4f | %.1f %% | %.4f (%+.2f %%) | %.4f (%+.2f %%) |\n",
                row.spinupTime_s, row.peakAcceleration_rad_s2, row.reference_m, row.correction_m,
                100 * row.deflectionOverSpan, row.direct_m, 100 * row.directExcess,
                row.flexiblePlate_m, 100 * row.flexiblePlateExcess);
        std::printf("\nexcess = a (w/L)^2: a = %.3g (FlexiblePlate), %.3g (direct model)\n",
                    r.flexiblePlateCoefficient, r.directCoefficient);
        for (size_t k = 0; k < r.levels.size(); ++k)
            std::printf("  %g %% excess at |w|/L = %s (FlexiblePlate), %s (direct model)\n",
                        100 * r.levels[k], pct(r.flexiblePlateAt[k]).c_str(),
                        pct(r.directAt[k]).c_str());
    }
}

void addCompareReferencesCommand(CLI::App& app) {
    auto a = std::make_shared<CompareArgs>();
    CLI::App* sub =
        app.add_subcommand("compare-references",
                           "Time every model (rigid, linear and nonlinear FlexiblePlate, direct "
                           "model, rigid-segment chains and grids, "
                           "CalculiX) on the spin-up, the torque-driven swing, the plate "
                           "frequencies at rest and under spin, and the "
                           "two-hinge fold; accuracy against cost");
    CompareReferencesOptions& o = a->o;
    sub->add_option("--out", a->outDir, "output folder (compare-references.csv/.json/.png)")
        ->capture_default_str();
    std::string names;
    for (const std::string& n : compareReferencesScenarios())
        names += (names.empty() ? "" : ", ") + n;
    sub->add_option("--scenarios", o.scenarios, "a comma-separated subset of: " + names)
        ->capture_default_str()
        ->delimiter(',');
    sub->add_option("--modes", o.modes, "modes of the assumed-mode models (each 3..12)")
        ->capture_default_str()
        ->delimiter(',');
    sub->add_option("--segments", o.segments,
                    "rigid-segment chains (at least three; the two finest make the reference)")
        ->capture_default_str()
        ->delimiter(',');
    sub->add_option("--grid-strips", o.gridStrips,
                    "strips of the segment grids (spanwise = 2 x strips)")
        ->capture_default_str()
        ->delimiter(',');
    sub->add_option("--ritz", o.ritzFunctions, "spanwise functions of the Ritz bases compared")
        ->capture_default_str()
        ->delimiter(',');
    sub->add_option("--ccx-meshes", o.calculixMeshes,
                    "spanwise S8R elements of the CalculiX meshes")
        ->capture_default_str()
        ->delimiter(',');
    sub->add_flag("--no-calculix", a->noCalculix, "leave out the CalculiX column");
    sub->add_option("--ccx", o.calculixExecutable, "path of ccx (default: ccx on PATH)");
    sub->add_option("--omega-s", o.spinupFinalRate_rad_s, "spin-up final rate [rad/s]")
        ->capture_default_str();
    sub->add_option("--spinup-time", o.spinupTime_s, "spin-up time T_s [s]")->capture_default_str();
    sub->add_option("--spinup-duration", o.spinupDuration_s, "simulated spin-up time [s]")
        ->capture_default_str();
    sub->add_option("--swing-torque", o.swingTorque_N_m, "swing torque amplitude [N m]")
        ->capture_default_str();
    sub->add_option("--swing-frequency", o.swingFrequency_Hz, "swing torque frequency [Hz]")
        ->capture_default_str();
    sub->add_option("--swing-duration", o.swingDuration_s, "simulated swing time [s]")
        ->capture_default_str();
    sub->add_option("--spin-max-ratio", o.spinMaxRatio, "spin-frequencies: largest Omega/omega0")
        ->capture_default_str();
    sub->add_option("--spin-points", o.spinPoints,
                    "spin-frequencies: spin rates from 0 (evenly spaced)")
        ->capture_default_str();
    sub->add_option("--spin-modes", o.spinModes,
                    "spin-frequencies: modes of FlexiblePlate and the direct model")
        ->capture_default_str();
    sub->add_option("--fold-torque", o.foldTorque_N_m, "fold: fold-hinge torque amplitude [N m]")
        ->capture_default_str();
    sub->add_option("--fold-frequency", o.foldFrequency_Hz, "fold: torque frequency [Hz]")
        ->capture_default_str();
    sub->add_option("--fold-duration", o.foldDuration_s, "fold: simulated time [s]")
        ->capture_default_str();
    sub->add_option("--fold-root-angle", a->foldRootAngle_deg,
                    "fold: peak of the prescribed root angle [deg]")
        ->capture_default_str();
    sub->add_option("--fold-inner-span", o.foldInnerSpan_m,
                    "fold: span of the rigid inner panel [m]")
        ->capture_default_str();
    addIntegratorOptions(*sub, a->integrator, o.integration,
                         "the Simbody models compared (FlexiblePlate, FoldingWing, segment "
                         "chains; the reference chains stay at " +
                             o.referenceIntegration.describe() + ")");
    sub->add_option("--accuracy", a->accuracy,
                    "integrator accuracy of every model compared (--integrator and the direct "
                    "model's DormandPrince45)")
        ->capture_default_str();
    sub->add_option("--report-interval", o.reportInterval_s, "sample interval [s]")
        ->capture_default_str();
    sub->add_option("--target-error", o.targetError, "matched accuracy of the ratios (0.01 = 1 %)")
        ->capture_default_str();
    sub->add_option("--repeats", o.repeats, "timed runs per model (median)")->capture_default_str();
    sub->add_flag("--quick", a->quick,
                  "small configuration (short runs, coarse grids) for a smoke test");
    sub->add_flag("--limits", a->limits,
                  "also run the limits study of the second-order foreshortening (spin-ups of "
                  "shorter T_s; minutes)");
    sub->add_flag("--limits-only", a->limitsOnly, "run only the limits study");
    sub->add_option("--limits-times", a->limitsTimes, "spin-up times T_s of the limits study [s]")
        ->delimiter(',');
    sub->callback([a] { runCompareCommand(*a); });
}

const CommandRegistration registerCompareReferences("compare-references",
                                                    &addCompareReferencesCommand);

}  // namespace

}  // namespace cli
}  // namespace flexfold
