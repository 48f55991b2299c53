// What a scenario run costs, and how much of it is the runner's own work, on
// the flagship fold (examples/scenarios/fold-0-40-0.toml, frames off,
// 8 s simulated), for the default integration and the former default
// (RK-Merson 1e-6), in one process:
//   full      ScenarioRun::run as `flexfold run` executes it: the sampler at
//             every report (health checks, validity monitor, energy ledger,
//             CSV row, progress) and the CSV and summary written
//   bare      the same System (bodies, forces, work integrals) and
//             integration with one report at the end: what the integration
//             alone costs
//   runner share = (full - bare) / full
// Medians of --repeats runs (default 5). Not a timed test: the figures are
// ratios measured in the same run.
//
//   build/bench/RunnerCostBench [--repeats N] [--methods generalized-alpha,rk-merson]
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
    double tipMax = 0, residual = 0, scale = 0;
};

Figures measure(const flexfold::ScenarioSpec& spec, int repeats, const std::string& outDir) {
    std::vector<double> walls;
    Figures f;
    for (int k = 0; k < repeats; ++k) {
        flexfold::ScenarioRun run(spec);
        flexfold::ScenarioRunOptions o;
        o.outDir = outDir;
        const auto c0 = std::chrono::steady_clock::now();
        const flexfold::ScenarioResult r = run.run(o);
        walls.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count());
        if (!r.complete) {
            std::fprintf(stderr, "RunnerCostBench: the run failed: %s\n", r.failure.c_str());
            std::exit(1);
        }
        f.steps = r.steps;
        f.rows = r.rows;
        f.realizations = r.realizations;
        f.tipMax = r.maxAbsTipDeflection_m;
        f.residual = r.energyResidual_J;
        f.scale = r.energyScale_J;
    }
    std::sort(walls.begin(), walls.end());
    f.wall = walls[walls.size() / 2];
    return f;
}

}  // namespace

int main(int argc, char** argv) {
    int repeats = 5;
    std::string methods = "generalized-alpha,rk-merson";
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
    std::printf("%-30s %9s %9s %7s %6s %13s %12s %13s\n", "integration", "full [s]", "bare [s]",
                "runner", "steps", "realizations", "x real time", "energy resid.");
    std::stringstream list(methods);
    std::string m;
    while (std::getline(list, m, ',')) {
        flexfold::ScenarioSpec full = base;
        full.integration = flexfold::IntegrationOptions::forMethod(m);
        flexfold::ScenarioSpec bare = full;
        bare.reportInterval_s = bare.duration_s;
        const Figures a = measure(full, repeats, out + "/full");
        const Figures b = measure(bare, repeats, out + "/bare");
        char name[64];
        std::snprintf(name, sizeof name, "%s %g", m.c_str(), full.integration.accuracy);
        std::printf("%-30s %9.4f %9.4f %6.1f%% %6d %13ld %12.1f %13.3g\n", name, a.wall, b.wall,
                    100 * (a.wall - b.wall) / a.wall, a.steps, a.realizations,
                    base.duration_s / a.wall, a.residual / a.scale);
    }
    std::filesystem::remove_all(out);
    return 0;
}
