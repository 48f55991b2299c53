// What a scenario run costs, and how much of it is the runner's own work, on
// the flagship fold (examples/scenarios/fold-0-40-0.toml, frames off,
// 8 s simulated), for each integration choice, in one process:
//   full      ScenarioRun::run as `flexfold run` executes it: the sampler at
//             every report (health checks, validity monitor, energy ledger,
//             CSV row, progress) and the CSV and summary written
//   reports   the same System and integration delivering a State at every
//             report time to a reporter that does nothing: the integration
//             with the run's output times (interpolated states, or steps
//             ended at the reports with interpolate_reports = false)
//   bare      the same System (bodies, forces, work integrals) and
//             integration with one report at the end: the integration alone
//   runner share = (full - reports) / full: sampling, monitors, ledger, CSV
//   output times = (reports - bare) / full: what the report times cost the
//             integration
//   step ratio = (full / its steps) / (bare / its steps)
// Medians of --repeats runs (default 5). Not a timed test: the figures are
// ratios measured in the same run.
//
//   build/bench/RunnerCostBench [--repeats N] [--methods LIST]
// LIST: comma-separated entries, "file" (the scenario file's own
// [integrator]) or METHOD[@ACCURACY][/interpolated]: the method's defaults
// (accuracy 1e-6), steps ended at the reports unless "/interpolated".
// Default: file,generalized-alpha,generalized-alpha/interpolated,rk-merson.
#include "flexfold/wing/Scenario.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace {

// The source tree (FLEXFOLD_SOURCE_DIR, set by bench/CMakeLists.txt).
std::string sourceDir() {
    return FLEXFOLD_SOURCE_DIR;
}

struct Figures {
    double wall = 0;  // median [s]
    int steps = 0, rows = 0;
    long realizations = 0;
    double tipMax = 0, residual = 0, maxResidual = 0, scale = 0;
};

// A reporter that takes the State and does nothing with it.
class NullReporter : public SimTK::PeriodicEventReporter {
public:
    explicit NullReporter(double interval) : SimTK::PeriodicEventReporter(interval) {}
    void handleEvent(const SimTK::State&) const override {}
};

// One run; nullReportInterval > 0: a NullReporter at that interval is added.
void runOnce(const flexfold::ScenarioSpec& spec, const std::string& outDir,
             double nullReportInterval, std::vector<double>& walls, Figures& f) {
    flexfold::ScenarioRun run(spec);
    if (nullReportInterval > 0)
        run.updSystem().addEventReporter(new NullReporter(nullReportInterval));
    flexfold::ScenarioRunOptions o;
    o.outDir = outDir;
    const auto c0 = std::chrono::steady_clock::now();
    const flexfold::ScenarioResult r = run.run(o);
    walls.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count());
    if (!r.complete) {
        std::fprintf(stderr, "RunnerCostBench: the run failed: %s\n", r.failure.c_str());
        std::exit(1);
    }
    f.steps = r.steps;
    f.rows = r.rows;
    f.realizations = r.realizations;
    f.tipMax = r.maxAbsTipDeflection_m;
    f.residual = r.energyResidual_J;
    f.maxResidual = r.maxAbsEnergyResidual_J;
    f.scale = r.energyScale_J;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    int repeats = 5;
    std::string methods = "file,generalized-alpha,generalized-alpha/interpolated,rk-merson";
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) {
            repeats = std::atoi(argv[++i]);
        } else if (!std::strcmp(argv[i], "--methods") && i + 1 < argc) {
            methods = argv[++i];
        } else {
            std::fprintf(stderr, "usage: %s [--repeats N] [--methods m1,m2]\n", argv[0]);
            return 2;
        }
    }
    if (repeats < 1 || repeats > 100) {
        std::fprintf(stderr, "RunnerCostBench: --repeats %d is outside 1..100\n", repeats);
        return 2;
    }
    flexfold::ScenarioSpec base =
        flexfold::loadScenarioFile(sourceDir() + "/examples/scenarios/fold-0-40-0.toml");
    base.frames.enabled = false;
    const std::string out =
        (std::filesystem::temp_directory_path() / "flexfold-runner-cost-bench").string();
    std::printf("flagship fold, %g s simulated, %d modes, frames off; medians of %d runs\n",
                base.duration_s, base.numModes, repeats);
    std::printf("%-38s %8s %8s %8s %7s %7s %6s %6s %6s %6s %10s %10s\n", "integration", "full [s]",
                "reports", "bare [s]", "runner", "output", "step", "steps", "bare", "x real",
                "final res.", "max res.");
    std::printf(
        "  (file: the scenario's [integrator]; /interpolated: interpolate_reports = "
        "true, otherwise steps end at the reports; residuals of the energy balance\n"
        "   E - E0 - W + D [J], at the end and the largest over the run)\n");
    std::stringstream list(methods);
    std::string m;
    while (std::getline(list, m, ',')) {
        flexfold::ScenarioSpec full = base;
        if (m != "file") {
            const std::string suffix = "/interpolated";
            const bool interpolated =
                m.size() > suffix.size() &&
                m.compare(m.size() - suffix.size(), suffix.size(), suffix) == 0;
            std::string method = interpolated ? m.substr(0, m.size() - suffix.size()) : m;
            double accuracy = 0;
            if (const size_t at = method.find('@'); at != std::string::npos) {
                char* end = nullptr;
                accuracy = std::strtod(method.c_str() + at + 1, &end);
                if (!end || *end != '\0' || !(accuracy > 0)) {
                    std::fprintf(stderr, "RunnerCostBench: bad accuracy in '%s'\n", m.c_str());
                    return 2;
                }
                method.resize(at);
            }
            try {
                full.integration = flexfold::IntegrationOptions::forMethod(method);
                if (accuracy > 0) full.integration.accuracy = accuracy;
                full.integration.interpolateReports = interpolated;
                full.integration.validate();
            } catch (const std::exception& e) {
                std::fprintf(stderr, "RunnerCostBench: %s\n", e.what());
                return 2;
            }
        }
        flexfold::ScenarioSpec bare = full;
        bare.reportInterval_s = bare.duration_s;
        // The three runs interleaved, so that a change of the machine's load
        // falls on all three alike.
        Figures a, r, b;
        std::vector<double> wa, wr, wb;
        for (int k = 0; k < repeats; ++k) {
            runOnce(full, out + "/full", 0, wa, a);
            runOnce(bare, out + "/reports", full.reportInterval_s, wr, r);
            runOnce(bare, out + "/bare", 0, wb, b);
        }
        a.wall = median(wa);
        r.wall = median(wr);
        b.wall = median(wb);
        char name[64];
        std::snprintf(name, sizeof name, "%s %g",
                      m == "file" ? full.integration.method.c_str() : m.c_str(),
                      full.integration.accuracy);
        std::printf("%-38s %8.4f %8.4f %8.4f %6.1f%% %6.1f%% %6.2f %6d %6d %6.1f %10.3g %10.3g\n",
                    name, a.wall, r.wall, b.wall, 100 * (a.wall - r.wall) / a.wall,
                    100 * (r.wall - b.wall) / a.wall, (a.wall / a.steps) / (b.wall / b.steps),
                    a.steps, b.steps, base.duration_s / a.wall, a.residual, a.maxResidual);
    }
    std::filesystem::remove_all(out);
    return 0;
}
