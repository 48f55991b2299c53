// A long scenario run in bounded memory: a run three times as long as
// another of the same scenario ends with the same resident memory and
// reaches the same peak, to a margin that keeping one Simbody State per
// report (what a recorder that stored its samples as States, or a reporter
// that leaked a copy, would do) exceeds several times over.
#include "flexfold/wing/Scenario.h"

#include "support/MemoryProbe.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using flexfold::ScenarioResult;
using flexfold::ScenarioRun;
using flexfold::ScenarioRunOptions;
using flexfold::ScenarioSpec;
using flexfold::test::peakResidentBytes;
using flexfold::test::residentBytes;

constexpr long long kMB = 1024 * 1024;

const std::string kSource = FLEXFOLD_SOURCE_DIR;

// The Section 3 wing, nonlinear, 3 modes, folded 0 -> 30 -> 0 deg under
// gravity on a quintic schedule that repeats every 0.4 s: the longer run
// does the same thing more often.
ScenarioSpec scenario(double duration_s) {
    std::string text = "model = \"" + kSource + "/examples/models/section3-wing.toml\"\n" +
                       "fidelity = \"nonlinear\"\nmodes = 3\ndamping_ratio = 0.02\n" +
                       "duration_s = " + std::to_string(duration_s) + "\n" +
                       "report_interval_s = 0.002\n"
                       "[gravity]\nenabled = true\nacceleration_m_s2 = [0.0, 0.0, -9.81]\n"
                       "[hinges.root]\nmode = \"locked\"\n"
                       "[hinges.fold]\nmode = \"prescribed\"\nprofile = \"quintic\"\n";
    std::string times = "times_s = [", angles = "angles_deg = [";
    for (int k = 0; 0.4 * k <= duration_s; ++k) {
        times += (k ? ", " : "") + std::to_string(0.4 * k);
        angles += (k ? ", " : "") + std::string(k % 2 ? "30.0" : "0.0");
    }
    text += times + "]\n" + angles + "]\n[frames]\nenabled = false\n";
    return flexfold::parseScenarioText(text, "memory.toml", ".");
}

ScenarioResult runOnce(double duration_s, const std::string& outDir) {
    ScenarioRun run(scenario(duration_s));
    ScenarioRunOptions o;
    o.outDir = outDir;
    return run.run(o);
}

TEST(ScenarioMemory, ALongerRunNeedsNoMoreMemory) {
    constexpr double kT = 0.4;
    constexpr long long kMargin = 3 * kMB;
    const std::string dir =
        (fs::temp_directory_path() / ("flexfold-scenario-memory-" + std::to_string(::getpid())))
            .string();

    // Warm-up: a first run of the same scenario (allocator pools, Simbody's
    // and the integrator's first-use allocations).
    const ScenarioResult warm = runOnce(kT, dir + "/warm");
    ASSERT_TRUE(warm.complete) << warm.failure;
    const long long rssShort = residentBytes();
    const ScenarioResult shortRun = runOnce(kT, dir + "/short");
    ASSERT_TRUE(shortRun.complete) << shortRun.failure;
    const long long rssAfterShort = residentBytes(), peakAfterShort = peakResidentBytes();
    const ScenarioResult longRun = runOnce(3 * kT, dir + "/long");
    ASSERT_TRUE(longRun.complete) << longRun.failure;
    const long long rssAfterLong = residentBytes(), peakAfterLong = peakResidentBytes();
    fs::remove_all(dir);

    // The margin must be small against one State per report of the extra
    // 2T of simulated time.
    SimTK::State probe;
    {
        ScenarioRun run(scenario(kT));
        probe = run.getInitialState();
    }
    const int extraReports = longRun.rows - shortRun.rows;
    ASSERT_GT(extraReports, 0);
    const long long before = residentBytes();
    std::vector<std::unique_ptr<SimTK::State>> states;
    for (int i = 0; i < extraReports; ++i) states.push_back(std::make_unique<SimTK::State>(probe));
    const long long oneStatePerReport = residentBytes() - before;
    EXPECT_GT(oneStatePerReport, 3 * kMargin)
        << "the margin no longer detects a State kept per report (" << extraReports
        << " States take " << oneStatePerReport / kMB << " MB)";

    std::printf(
        "[ memory ] resident %.1f MB after a %g s run, %.1f MB after a %g s run; peak %.1f MB, "
        "%.1f MB; %d extra States take %.1f MB\n",
        double(rssAfterShort) / kMB, kT, double(rssAfterLong) / kMB, 3 * kT,
        double(peakAfterShort) / kMB, double(peakAfterLong) / kMB, extraReports,
        double(oneStatePerReport) / kMB);
    EXPECT_LE(rssAfterShort - rssShort, kMargin) << "a run of " << kT << " s kept memory";
    EXPECT_LE(rssAfterLong - rssAfterShort, kMargin)
        << "resident memory " << rssAfterShort / kMB << " MB after a " << kT << " s run, "
        << rssAfterLong / kMB << " MB after a " << 3 * kT << " s run";
    EXPECT_LE(peakAfterLong - peakAfterShort, kMargin)
        << "peak resident memory " << peakAfterShort / kMB << " MB up to a " << kT << " s run, "
        << peakAfterLong / kMB << " MB with a " << 3 * kT << " s run (" << shortRun.rows << " vs "
        << longRun.rows << " rows)";
}

}  // namespace
