// Study sweeps in bounded memory: every case's System, states and outputs
// are released when the case ends, so a sweep of 3N cases in one process
// ends with the resident memory of a sweep of N cases and reaches the same
// peak, to a margin that keeping one case's ScenarioRun per case exceeds
// several times over.
#include "flexfold/studies/Studies.h"

#include "support/MemoryProbe.h"
#include "support/SmallWing.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using flexfold::test::peakResidentBytes;
using flexfold::test::residentBytes;

constexpr long long kMB = 1024 * 1024;

const std::string kModel = flexfold::test::smallWingModelToml(4, 3);

// Three modes, 0.1 s: short cases.
const std::string kScenario = flexfold::test::studyBaseScenarioToml(3, "0.1");

void writeText(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
}

// A torque sweep of `cases` drive frequencies (one amplitude, one fidelity).
flexfold::StudySpec sweep(const std::string& dir, int cases) {
    std::string freqs;
    for (int k = 0; k < cases; ++k) freqs += (k ? ", " : "") + std::to_string(0.5 + 0.25 * k);
    const std::string text =
        "study = \"torque-sweep\"\nscenario = \"base.toml\"\nfidelities = [\"nonlinear\"]\n"
        "[torque]\nfrequencies_Hz = [" +
        freqs +
        "]\namplitudes_N_m = [0.04]\n"
        "end_s = 0.08\nwindow_start_s = 0.05\n";
    return flexfold::parseStudyText(text, dir + "/study.toml", dir);
}

flexfold::StudyRunResult runSweep(const std::string& dir, int cases, const std::string& out) {
    flexfold::StudyOptions o;
    o.outDir = out;
    o.threads = 1;  // one worker: the cases run one after another
    return flexfold::runStudy(sweep(dir, cases), o);
}

TEST(StudySweepMemory, ASweepOfMoreCasesNeedsNoMoreMemory) {
    constexpr int kN = 8;
    constexpr long long kMargin = 3 * kMB / 4;
    const std::string dir =
        (fs::temp_directory_path() / ("flexfold-sweep-memory-" + std::to_string(::getpid())))
            .string();
    fs::create_directories(dir);
    writeText(dir + "/wing.toml", kModel);
    writeText(dir + "/base.toml", kScenario);

    // Warm-up: a first sweep (allocator pools, first-use allocations).
    ASSERT_TRUE(runSweep(dir, kN, dir + "/warm").complete);
    const long long rssWarm = residentBytes();
    const flexfold::StudyRunResult shortSweep = runSweep(dir, kN, dir + "/short");
    ASSERT_TRUE(shortSweep.complete);
    const long long rssShort = residentBytes(), peakShort = peakResidentBytes();
    const flexfold::StudyRunResult longSweep = runSweep(dir, 3 * kN, dir + "/long");
    ASSERT_TRUE(longSweep.complete);
    ASSERT_EQ(longSweep.casesRun, 3 * kN);
    const long long rssLong = residentBytes(), peakLong = peakResidentBytes();

    // The margin must be small against the 2N extra cases' runs (System,
    // states, recorded rows) kept alive.
    const flexfold::StudySpec spec = sweep(dir, 1);
    const long long before = residentBytes();
    {
        std::vector<std::unique_ptr<flexfold::ScenarioRun>> runs;
        for (int k = 0; k < 2 * kN; ++k) {
            runs.push_back(std::make_unique<flexfold::ScenarioRun>(spec.base));
            ASSERT_TRUE(runs.back()->run(flexfold::ScenarioRunOptions()).complete);
        }
        const long long oneRunPerCase = residentBytes() - before;
        std::printf("[ memory ] %d ScenarioRuns kept take %.1f MB\n", 2 * kN,
                    double(oneRunPerCase) / kMB);
        EXPECT_GT(oneRunPerCase, 2 * kMargin)
            << "the margin no longer detects a ScenarioRun kept per case (" << 2 * kN << " take "
            << oneRunPerCase / kMB << " MB)";
    }
    fs::remove_all(dir);

    std::printf(
        "[ memory ] resident %.1f MB after %d cases, %.1f MB after %d; peak %.1f MB, %.1f MB\n",
        double(rssShort) / kMB, kN, double(rssLong) / kMB, 3 * kN, double(peakShort) / kMB,
        double(peakLong) / kMB);
    EXPECT_LE(rssShort - rssWarm, kMargin) << "a sweep of " << kN << " cases kept memory";
    EXPECT_LE(rssLong - rssShort, kMargin)
        << "resident memory " << rssShort / kMB << " MB after " << kN << " cases, " << rssLong / kMB
        << " MB after " << 3 * kN;
    EXPECT_LE(peakLong - peakShort, kMargin)
        << "peak resident memory " << peakShort / kMB << " MB up to a sweep of " << kN << " cases, "
        << peakLong / kMB << " MB with a sweep of " << 3 * kN;
}

}  // namespace
