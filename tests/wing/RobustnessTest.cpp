// Failure paths of the long-running commands and of the scenario runner
// (docs/robustness.md): a run interrupted by SIGINT or SIGTERM, energy
// growing without bound, a constraint that cannot be satisfied, an initial
// state that cannot be assembled and an integrator failure each stop with a
// message that says when and why, leave only complete files marked as
// partial (no NaN, no temporary files), and exit with the documented code
// (130 / 143 for a signal, 1 for a failed run, 2 for bad input).
//
// CLI tests run the built `flexfold` (FLEXFOLD_CLI) as a child process.
#include "flexfold/wing/Scenario.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace flexfold;
using testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

const std::string kSource = FLEXFOLD_SOURCE_DIR;
const std::string kWing = kSource + "/examples/models/section3-wing.toml";
const std::string kPlate = kSource + "/examples/models/square-aluminium-cantilever.toml";

// A per-process scratch folder (CTest runs these tests in parallel), removed at exit.
const std::string& scratch() {
    static const std::string dir = [] {
        const std::string d =
            (fs::temp_directory_path() / ("flexfold-robustness-" + std::to_string(::getpid())))
                .string();
        fs::create_directories(d);
        std::atexit([] {
            std::error_code ec;
            fs::remove_all(
                fs::temp_directory_path() / ("flexfold-robustness-" + std::to_string(::getpid())),
                ec);
        });
        return d;
    }();
    return dir;
}

std::string readFile(const std::string& path) {
    std::ifstream in(path);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string writeFile(const std::string& name, const std::string& text) {
    const std::string path = scratch() + "/" + name;
    std::ofstream(path) << text;
    return path;
}

// The Section 3 wing, root locked, the fold hinge free under a sine torque.
std::string scenario(const std::string& fidelity, double duration_s, const std::string& integrator,
                     const std::string& extra = "") {
    return "description = \"robustness\"\nmodel = \"" + kWing + "\"\nfidelity = \"" + fidelity +
           "\"\nmodes = 3\nduration_s = " + std::to_string(duration_s) +
           "\nreport_interval_s = 0.01\n[integrator]\n" + integrator +
           "\n[hinges.root]\nmode = \"locked\"\n[hinges.fold]\nmode = "
           "\"free\"\n[hinges.fold.torque]\n"
           "kind = \"sine\"\namplitude_N_m = 0.04\nfrequency_Hz = 0.8\n[frames]\nenabled = "
           "false\n" +
           extra;
}

// --------------------------------------------------------- child process --

struct Child {
    pid_t pid = -1;
    std::string errPath;
};

Child spawn(const std::vector<std::string>& args, const std::string& errName) {
    Child c;
    c.errPath = scratch() + "/" + errName;
    std::vector<std::string> all = {FLEXFOLD_CLI};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    c.pid = ::fork();
    if (c.pid == 0) {
        const int err = ::open(c.errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int null = ::open("/dev/null", O_WRONLY);
        ::dup2(err, 2);
        ::dup2(null, 1);
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    return c;
}

// Waits until the child's stderr contains `needle` (true), or it exits or
// the time runs out (false).
bool waitForOutput(const Child& c, const std::string& needle, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
        if (readFile(c.errPath).find(needle) != std::string::npos) return true;
        int status;
        if (::waitpid(c.pid, &status, WNOHANG) == c.pid) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
}

// The exit code, or 1000 + the signal that ended it, or -1 after a timeout
// (the child is then killed).
int waitExit(const Child& c, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    int status = 0;
    while (std::chrono::steady_clock::now() < end) {
        const pid_t r = ::waitpid(c.pid, &status, WNOHANG);
        if (r == c.pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ::kill(c.pid, SIGKILL);
    ::waitpid(c.pid, &status, 0);
    return -1;
}

struct CliRun {
    int exitCode = -1;
    std::string err;
};

CliRun runToEnd(const std::vector<std::string>& args, const std::string& errName,
                double timeout_s = 600) {
    const Child c = spawn(args, errName);
    CliRun r;
    r.exitCode = waitExit(c, timeout_s);
    r.err = readFile(c.errPath);
    return r;
}

// ------------------------------------------------------------ the files --

// Every file in `dir` is complete: no temporary (.tmp.PID) file is left.
void expectNoTemporaryFiles(const std::string& dir) {
    for (const auto& e : fs::recursive_directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos)
            << "left over: " << e.path();
}

// A CSV marked as partial: first line "# partial: <fragment>...", then
// comment lines, a header, and rows with as many finite numbers as the
// header has names, each ending in a newline. Returns the number of rows.
int expectMarkedCsv(const std::string& path, const std::string& fragment) {
    const std::string text = readFile(path);
    EXPECT_EQ(text.rfind("# partial: ", 0), 0u) << path << " starts with: " << text.substr(0, 120);
    const std::string first = text.substr(0, text.find('\n'));
    EXPECT_THAT(first, HasSubstr(fragment));
    EXPECT_FALSE(text.empty() || text.back() != '\n') << path << ": the last line is not complete";
    std::istringstream lines(text);
    std::string line;
    size_t columns = 0;
    int rows = 0;
    while (std::getline(lines, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::vector<std::string> cells;
        std::istringstream ls(line);
        std::string cell;
        while (std::getline(ls, cell, ',')) cells.push_back(cell);
        if (columns == 0) {  // the header
            columns = cells.size();
            continue;
        }
        ++rows;
        EXPECT_EQ(cells.size(), columns) << path << ": " << line;
        for (const std::string& v : cells) {
            if (v.empty()) continue;  // a missing root (Campbell)
            char* end = nullptr;
            const double x = std::strtod(v.c_str(), &end);
            EXPECT_TRUE(end && *end == '\0' && std::isfinite(x))
                << path << ": '" << v << "' in " << line;
        }
    }
    EXPECT_GT(columns, 0u) << path << ": no header";
    return rows;
}

// summary.json of a partial run: "complete": false and the failure.
void expectPartialSummary(const std::string& path, const std::string& fragment) {
    const nlohmann::json j = nlohmann::json::parse(readFile(path));
    EXPECT_FALSE(j["complete"].get<bool>());
    EXPECT_THAT(j["failure"].get<std::string>(), HasSubstr(fragment));
    // JSON has no NaN: that it parsed shows none was written (the summary
    // writes a non-finite value as null).
}

}  // namespace

// ================================================================ signals ==

void checkInterruptedRun(int sig, int expectedExit, const std::string& name) {
    const std::string file =
        writeFile(name + ".toml", scenario("nonlinear", 20.0, "accuracy = 1e-7"));
    const std::string out = scratch() + "/" + name;
    const Child c = spawn({"run", file, "--out", out, "--no-render"}, name + ".err");
    // The first progress line comes from inside the run (handlers installed).
    ASSERT_TRUE(waitForOutput(c, "5%", 300)) << readFile(c.errPath);
    ASSERT_EQ(::kill(c.pid, sig), 0);
    const int code = waitExit(c, 300);
    const std::string err = readFile(c.errPath);
    EXPECT_EQ(code, expectedExit) << err;
    const std::string signame = sig == SIGINT ? "SIGINT" : "SIGTERM";
    EXPECT_THAT(err, HasSubstr("interrupted by " + signame));
    EXPECT_THAT(err, HasSubstr("stopped at t = "));
    EXPECT_THAT(err, HasSubstr(out));
    EXPECT_GT(expectMarkedCsv(out + "/timeseries.csv", "interrupted by " + signame), 10);
    expectPartialSummary(out + "/summary.json", "interrupted by " + signame);
    expectNoTemporaryFiles(out);
}

TEST(Interrupt, SigintStopsARunWithExitCode130AndMarkedFiles) {
    checkInterruptedRun(SIGINT, 130, "sigint");
}

TEST(Interrupt, SigtermStopsARunWithExitCode143AndMarkedFiles) {
    checkInterruptedRun(SIGTERM, 143, "sigterm");
}

TEST(Interrupt, SigintStopsCampbellAndKeepsThePointsDone) {
    const std::string out = scratch() + "/campbell";
    const Child c = spawn({"campbell", kPlate, "--fidelity", "all", "--points", "10000", "--modes",
                           "4", "--out", out},
                          "campbell.err");
    ASSERT_TRUE(waitForOutput(c, "linearisations", 300)) << readFile(c.errPath);
    ASSERT_EQ(::kill(c.pid, SIGINT), 0);
    const int code = waitExit(c, 300);
    const std::string err = readFile(c.errPath);
    EXPECT_EQ(code, 130) << err;
    EXPECT_THAT(err, HasSubstr("campbell: interrupted by SIGINT"));
    EXPECT_THAT(err, HasSubstr("of 20000 linearisations"));
    EXPECT_GE(expectMarkedCsv(out + "/campbell.csv", "interrupted by SIGINT after"), 0);
    EXPECT_FALSE(fs::exists(out + "/campbell.png"));  // no plot of a partial result
    expectNoTemporaryFiles(out);
}

TEST(Interrupt, SigintStopsSpinupAndKeepsTheSamples) {
    const std::string out = scratch() + "/spinup";
    // Progress comes every 5% of the duration: the first line after ~100 s simulated.
    const Child c = spawn({"spinup", "--duration", "2000", "--out", out}, "spinup.err");
    ASSERT_TRUE(waitForOutput(c, "flexfold spinup:", 300)) << readFile(c.errPath);
    ASSERT_EQ(::kill(c.pid, SIGINT), 0);
    const int code = waitExit(c, 300);
    const std::string err = readFile(c.errPath);
    EXPECT_EQ(code, 130) << err;
    EXPECT_THAT(err, HasSubstr("spinup: interrupted by SIGINT"));
    EXPECT_GE(expectMarkedCsv(out + "/spinup.csv", "interrupted by SIGINT at t = "), 1);
    EXPECT_FALSE(fs::exists(out + "/spinup.png"));
    expectNoTemporaryFiles(out);
}

TEST(Interrupt, SigintStopsCompareReferencesAndKeepsTheRunsDone) {
    const std::string out = scratch() + "/compare";
    const Child c = spawn({"compare-references", "--quick", "--scenarios", "spinup,swing",
                           "--no-calculix", "--out", out},
                          "compare.err");
    // "[2/N]": the second run has begun, so the first one's row is done.
    ASSERT_TRUE(waitForOutput(c, "[2/", 300)) << readFile(c.errPath);
    ASSERT_EQ(::kill(c.pid, SIGINT), 0);
    const int code = waitExit(c, 300);
    const std::string err = readFile(c.errPath);
    EXPECT_EQ(code, 130) << err;
    EXPECT_THAT(err, HasSubstr("compare-references: interrupted by SIGINT"));
    EXPECT_THAT(err, HasSubstr("(marked partial)"));
    // The CSV: the mark, the header, one complete line per run done.
    const std::string text = readFile(out + "/compare-references.csv");
    EXPECT_EQ(text.rfind("# partial: interrupted by SIGINT after ", 0), 0u) << text.substr(0, 120);
    EXPECT_EQ(text.back(), '\n');
    const size_t lines = size_t(std::count(text.begin(), text.end(), '\n'));
    EXPECT_GE(lines, 3u) << text;  // mark, header, at least one row
    const nlohmann::json j = nlohmann::json::parse(readFile(out + "/compare-references.json"));
    EXPECT_FALSE(j["complete"].get<bool>());
    const std::string why = j["stop_reason"].get<std::string>();
    EXPECT_THAT(why, HasSubstr("interrupted by SIGINT after"));
    int done = 0, total = 0;
    ASSERT_EQ(std::sscanf(why.c_str() + why.find("after"), "after %d of %d runs", &done, &total), 2)
        << why;
    EXPECT_GE(done, 2);
    EXPECT_LT(done, total);  // stopped before the end
    EXPECT_EQ(j["rows"].size(), lines - 2);
    EXPECT_FALSE(fs::exists(out + "/compare-references.png"));  // no plot of a partial result
    expectNoTemporaryFiles(out);
}

// ========================================================= failed runs ==

TEST(FailedRun, EnergyGrowingWithoutBoundStopsTheRun) {
    // RK-Merson at accuracy 0.5: the integration creates energy within the
    // first tenth of a second (more than half the energy that moved). (auto
    // keeps its RK-Merson steps inside their stability limit, and runs this
    // stably: AutoAtALooseAccuracyKeepsTheFlagshipsPlateStable.)
    const std::string file = writeFile(
        "energy.toml", scenario("nonlinear", 2.0, "method = \"rk-merson\"\naccuracy = 0.5"));
    const std::string out = scratch() + "/energy";
    const CliRun r = runToEnd({"run", file, "--out", out, "--no-render"}, "energy.err");
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr("energy growing without bound"));
    EXPECT_THAT(r.err, HasSubstr("exceeds max_energy_growth = 0.5"));
    EXPECT_THAT(r.err, HasSubstr("at t = "));
    expectMarkedCsv(out + "/timeseries.csv", "energy growing without bound");
    expectPartialSummary(out + "/summary.json", "energy growing without bound");
    expectNoTemporaryFiles(out);

    // The same run with the check off completes (the check, not the
    // integrator, stopped it).
    const std::string off = writeFile(
        "energy-off.toml",
        scenario("nonlinear", 0.2, "method = \"rk-merson\"\naccuracy = 0.5\nmax_energy_growth = 0"));
    const CliRun r2 =
        runToEnd({"run", off, "--out", scratch() + "/energy-off", "--no-render"}, "energy-off.err");
    EXPECT_EQ(r2.exitCode, 0) << r2.err;
    // ... and says that its energy balance is off.
    EXPECT_THAT(r2.err, HasSubstr("warning: the energy balance E - E0 - W + D is off by up to"));
    EXPECT_THAT(r2.err, HasSubstr("the integration is not accurate"));
    const nlohmann::json j =
        nlohmann::json::parse(readFile(scratch() + "/energy-off/summary.json"));
    EXPECT_THAT(j["energy"]["warning"].get<std::string>(), HasSubstr("is off by up to"));
}

TEST(FailedRun, EnergyPumpedInByAnUnaccountedForceIsDetected) {
    // An accurate run, but a force outside the energy balance (negative
    // damping on the fold hinge) feeds the motion: the runner must see the
    // energy appear from nowhere and stop.
    ScenarioSpec sp =
        parseScenarioText(scenario("linear", 5.0, "accuracy = 1e-7"), "pump.toml", ".");
    ScenarioRun run(sp);
    class Pump : public SimTK::Force::Custom::Implementation {
    public:
        explicit Pump(const SimTK::MobilizedBody& b) : b_(b) {}
        void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                       SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const override {
            b_.applyOneMobilityForce(s, 0, 5.0 * b_.getOneU(s, 0), mobilityForces);
        }
        SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

    private:
        SimTK::MobilizedBody b_;
    };
    SimTK::GeneralForceSubsystem extra(run.updSystem());
    SimTK::Force::Custom(extra, new Pump(run.getWing().getHingeBody(1)));
    ScenarioRunOptions o;
    o.outDir = scratch() + "/pump";
    const ScenarioResult r = run.run(o);
    EXPECT_FALSE(r.complete);
    EXPECT_THAT(r.failure, HasSubstr("energy growing without bound"));
    EXPECT_GT(r.endTime_s, 0.0);
    EXPECT_LT(r.endTime_s, 5.0);
    expectMarkedCsv(o.outDir + "/timeseries.csv", "energy growing without bound");
    expectPartialSummary(o.outDir + "/summary.json", "energy growing without bound");
}

TEST(FailedRun, ConstraintThatCannotBeSatisfiedStopsTheRun) {
    // CPodes asked to hold the foreshortening constraint to 1e-14 at
    // accuracy 1e-3, its reports interpolated between its long steps: the
    // error of the reported states is far above that.
    const std::string file = writeFile(
        "constraint.toml", scenario("nonlinear", 1.0,
                                    "method = \"cpodes\"\naccuracy = 1e-3\nconstraint_tolerance = "
                                    "1e-14\ninterpolate_reports = true"));
    const std::string out = scratch() + "/constraint";
    const CliRun r = runToEnd({"run", file, "--out", out, "--no-render"}, "constraint.err");
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr("constraint cannot be satisfied"));
    EXPECT_THAT(r.err, HasSubstr("at t = "));
    expectMarkedCsv(out + "/timeseries.csv", "constraint cannot be satisfied");
    expectPartialSummary(out + "/summary.json", "constraint cannot be satisfied");
    expectNoTemporaryFiles(out);
}

TEST(FailedRun, InitialStateThatCannotBeAssembledIsReported) {
    // A rod from Ground to the fold hinge's body 10 m long: no configuration
    // of the locked-root wing satisfies it.
    ScenarioSpec sp =
        parseScenarioText(scenario("linear", 0.2, "accuracy = 1e-6"), "rod.toml", ".");
    ScenarioRun run(sp);
    SimTK::SimbodyMatterSubsystem& matter = run.updSystem().updMatterSubsystem();
    SimTK::Constraint::Rod(
        matter.updGround(), SimTK::Vec3(0),
        matter.updMobilizedBody(run.getWing().getHingeBody(1).getMobilizedBodyIndex()),
        SimTK::Vec3(0), 10.0);
    ScenarioRunOptions o;
    o.outDir = scratch() + "/rod";
    const ScenarioResult r = run.run(o);
    EXPECT_FALSE(r.complete);
    EXPECT_THAT(r.failure, HasSubstr("the initial state cannot be assembled"));
    EXPECT_EQ(expectMarkedCsv(o.outDir + "/timeseries.csv", "cannot be assembled"), 0);
    expectPartialSummary(o.outDir + "/summary.json", "cannot be assembled");
}

TEST(FailedRun, IntegratorFailureOnANaNForceIsReported) {
    // A force that turns NaN at t = 0.05 s: the integrator cannot take a
    // step; the rows before it are kept, none with a NaN.
    ScenarioSpec sp =
        parseScenarioText(scenario("linear", 0.5, "accuracy = 1e-6"), "nan.toml", ".");
    ScenarioRun run(sp);
    class NaNAfter : public SimTK::Force::Custom::Implementation {
    public:
        explicit NaNAfter(const SimTK::MobilizedBody& b) : b_(b) {}
        void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                       SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const override {
            if (s.getTime() > 0.05) b_.applyOneMobilityForce(s, 0, SimTK::NaN, mobilityForces);
        }
        SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

    private:
        SimTK::MobilizedBody b_;
    };
    SimTK::GeneralForceSubsystem extra(run.updSystem());
    SimTK::Force::Custom(extra, new NaNAfter(run.getWing().getHingeBody(1)));
    ScenarioRunOptions o;
    o.outDir = scratch() + "/nan";
    const ScenarioResult r = run.run(o);
    EXPECT_FALSE(r.complete);
    EXPECT_TRUE(r.failure.find("integration failed") != std::string::npos ||
                r.failure.find("non-finite") != std::string::npos)
        << r.failure;
    // The last report before the failing step (t = 0.04 or 0.05 s).
    EXPECT_GE(r.endTime_s, 0.04 - 1e-12);
    EXPECT_LT(r.endTime_s, 0.1);
    EXPECT_GE(expectMarkedCsv(o.outDir + "/timeseries.csv", ""), 4);
    expectPartialSummary(o.outDir + "/summary.json", "");
}

// ====================================================== input checking ==

namespace {
void expectRefused(const std::string& text, const std::vector<std::string>& fragments) {
    try {
        parseScenarioText(text, "check.toml", ".");
        ADD_FAILURE() << "accepted:\n" << text;
    } catch (const std::invalid_argument& e) {
        for (const std::string& f : fragments) EXPECT_THAT(e.what(), HasSubstr(f));
    }
}
}  // namespace

TEST(InputChecks, FailureLimitsOfTheIntegratorTable) {
    expectRefused(scenario("linear", 0.2, "max_energy_growth = -1"),
                  {"check.toml", "[integrator] max_energy_growth = -1", "out of range"});
    expectRefused(scenario("linear", 0.2, "max_energy_growth = \"off\""),
                  {"max_energy_growth", "wrong type"});
    expectRefused(scenario("linear", 0.2, "max_step_s = 5.0"),
                  {"max_step_s = 5", "longer than the run", "duration_s = 0.2"});
    expectRefused(scenario("linear", 0.2, "max_energy_grow = 1.0"),
                  {"did you mean 'max_energy_growth'"});
}

TEST(InputChecks, ModesBeyondTheBasisAreRefusedInScenarioAndApi) {
    std::string text = scenario("linear", 0.2, "accuracy = 1e-6");
    text.replace(text.find("modes = 3"), 9, "modes = 200");
    expectRefused(text, {"check.toml", "modes = 200"});
    // The C++ API: FlexiblePlate refuses more modes than its model has.
    ScenarioSpec sp =
        parseScenarioText(scenario("linear", 0.2, "accuracy = 1e-6"), "api.toml", ".");
    sp.numModes = 10000;
    try {
        ScenarioRun run(sp);
        ADD_FAILURE() << "10000 modes accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("api.toml"));
        EXPECT_THAT(e.what(), HasSubstr("numModes = 10000"));
    }
}
