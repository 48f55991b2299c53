// The compare-references study in a small configuration: its
// output is complete (every scenario and model, CSV and JSON agreeing with
// the result) and self-consistent (the segment chains converge at second
// order towards the reference they are extrapolated to; the assumed-mode
// models sit where the independent measurements of
// docs/reference-models.md put them; the named ratios follow from the rows);
// bad options are refused, in the library and on the command line.
#include "flexfold/references/CalculixDriver.h"
#include "flexfold/references/CompareReferences.h"

#include "support/TestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

using flexfold::CompareReferencesOptions;
using flexfold::CompareReferencesResult;
using flexfold::CompareRow;
using testing::HasSubstr;

using flexfold::test::readAll;
using flexfold::test::runCli;

std::string tempDir(const std::string& name) {
    const std::string d = flexfold::test::tempPath("cr_" + name);
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}

const CompareRow* find(const CompareReferencesResult& r, const std::string& scenario,
                       const std::string& model, int size) {
    for (const CompareRow& row : r.rows)
        if (row.scenario == scenario && row.model == model && row.size == size) return &row;
    return nullptr;
}

CompareReferencesOptions smallOptions() {
    CompareReferencesOptions o;
    o.scenarios = {"spinup", "swing", "frequencies"};  // the new two have their own tests
    o.spinupDuration_s = 8;                            // past the peak lag at 6.8 s
    o.swingDuration_s = 2;
    o.segments = {4, 6, 8};
    o.modes = {3};
    o.gridStrips = {2, 4};
    o.ritzFunctions = {6};
    o.calculix = true;
    o.calculixExecutable = "/nonexistent/ccx";  // the skip path (CalculixTest covers ccx)
    return o;
}

TEST(CompareReferences, SmallStudyIsCompleteAndSelfConsistent) {
    CompareReferencesOptions o = smallOptions();
    int calls = 0, lastTotal = 0;
    o.control.onProgress = [&](const flexfold::ProgressReport& p) {
        const int done = int(p.done), total = int(p.total);
        EXPECT_LE(done, total);
        ++calls;
        lastTotal = total;
    };
    const CompareReferencesResult r = runCompareReferences(o);
    // spin-up: 3 chains, rigid, linear FP, nonlinear FP, linear and nonlinear direct;
    // swing: the same with a rigid run; frequencies: 1 Ritz, 2 grids (no CalculiX).
    EXPECT_EQ(r.rows.size(), size_t(8 + 8 + 3));
    EXPECT_EQ(calls, lastTotal + 1) << "progress before each run and once at the end";
    ASSERT_EQ(r.messages.size(), 1u);
    EXPECT_THAT(r.messages[0],
                HasSubstr("CalculiX column skipped: ccx not found at '/nonexistent/ccx'"));
    EXPECT_EQ(r.references.size(), 3u);

    for (const CompareRow& row : r.rows) {
        if (row.model != "rigid" || row.scenario != "spinup") EXPECT_GT(row.time_s, 0) << row.model;
        if (!row.diverged)
            EXPECT_TRUE(std::isfinite(row.historyError)) << row.scenario << " " << row.model;
    }
    for (const std::string s : {"spinup", "swing"}) {
        const CompareRow *c4 = find(r, s, "rigid segments", 4),
                         *c6 = find(r, s, "rigid segments", 6),
                         *c8 = find(r, s, "rigid segments", 8);
        ASSERT_TRUE(c4 && c6 && c8);
        EXPECT_FALSE(c4->inReference);
        EXPECT_TRUE(c6->inReference && c8->inReference);
        // Second order: e(4)/e(6) ≈ (6/4)² = 2.25 against the extrapolated reference.
        EXPECT_NEAR(c4->historyError / c6->historyError, 2.25, 0.5) << s;
        EXPECT_GT(c6->historyError, c8->historyError) << s;
    }
    // Where the independent measurements (docs/reference-models.md 4, 5) put
    // the models on the spin-up: the exact second-order equations 0.1 %, the
    // mechanism 0.4 %, the linear one far off (its stiffness vanishes at Ω = ω1).
    const CompareRow* fp = find(r, "spinup", "nonlinear FlexiblePlate", 3);
    const CompareRow* dm = find(r, "spinup", "nonlinear direct", 3);
    const CompareRow* lin = find(r, "spinup", "linear FlexiblePlate", 3);
    ASSERT_TRUE(fp && dm && lin);
    EXPECT_NEAR(fp->peakError, 0.0038, 0.0015);
    EXPECT_NEAR(dm->peakError, 0.0012, 0.0008);
    EXPECT_GT(lin->historyError, 0.5);
    EXPECT_NEAR(r.referencePeak_m, -0.5737, 0.002)
        << "the Richardson peak of docs/reference-models.md 4";
    // Linear FlexiblePlate and the linear direct model are the same equations.
    const CompareRow* ld = find(r, "spinup", "linear direct", 3);
    ASSERT_TRUE(ld);
    EXPECT_NEAR(lin->historyError, ld->historyError, 1e-4 * ld->historyError);
    // Swing: rigid is the deflection itself off; the flexible models below 1 %.
    EXPECT_GT(find(r, "swing", "rigid", 0)->historyError, 0.05);
    EXPECT_LT(find(r, "swing", "nonlinear FlexiblePlate", 3)->historyError, 0.01);
    // Frequencies: the grid converges; the Ritz basis is the cheap accurate one.
    const CompareRow *g2 = find(r, "frequencies", "segment grid", 8),
                     *g4 = find(r, "frequencies", "segment grid", 32);
    ASSERT_TRUE(g2 && g4);
    EXPECT_LT(g4->historyError, g2->historyError);

    // Ratios: each named; the "equal accuracy" one follows from the rows.
    bool sawEqual = false;
    for (const auto& q : r.ratios) {
        EXPECT_TRUE(std::isfinite(q.value) && q.value > 0) << q.name;
        if (q.name ==
            "spinup: rigid segments of equal accuracy / nonlinear FlexiblePlate (3 modes)") {
            sawEqual = true;
            // n = 4 √(e4/e_fp), t = A n^p fitted through the chain's three runs.
            const double n = 4 * std::sqrt(find(r, "spinup", "rigid segments", 4)->historyError /
                                           fp->historyError);
            EXPECT_GT(n, 8) << "FlexiblePlate beats the finest chain here";
            double mx = 0, my = 0;
            for (int k : {4, 6, 8}) {
                mx += std::log(double(k)) / 3;
                my += std::log(find(r, "spinup", "rigid segments", k)->time_s) / 3;
            }
            double sxy = 0, sxx = 0;
            for (int k : {4, 6, 8}) {
                const double dx = std::log(double(k)) - mx;
                sxy += dx * (std::log(find(r, "spinup", "rigid segments", k)->time_s) - my);
                sxx += dx * dx;
            }
            const double t = std::exp(my + sxy / sxx * (std::log(n) - mx));
            EXPECT_NEAR(q.value, t / fp->time_s, 1e-9 * q.value);
            // Whether the ratio exceeds 1 is a speed claim: the benchmark
            // (bench/CompareReferencesBench) measures it, not this test (it
            // flips under the sanitizers, which slow the models unevenly).
        }
    }
    EXPECT_TRUE(sawEqual);
    // The direct model (0.12 %) needs about 28 segments: beyond the finest
    // chain run (8), so the fit is extrapolated, and the detail says so.
    bool sawDirect = false;
    for (const auto& q : r.ratios)
        if (q.name == "spinup: rigid segments of equal accuracy / nonlinear direct (3 modes)") {
            sawDirect = true;
            EXPECT_THAT(q.detail, HasSubstr("(extrapolated beyond the finest chain, 8 segments)"));
        } else if (q.name == "spinup: rigid segments at 1% / nonlinear direct (3 modes)") {
            // 4 √(e4/1 %) ≈ 10 segments: beyond 8 as well.
            EXPECT_THAT(q.detail, HasSubstr("extrapolated beyond the finest chain"));
        }
    EXPECT_TRUE(sawDirect);

    // Files: CSV and JSON hold the same rows.
    const std::string dir = tempDir("small");
    writeCompareReferencesCsv(r, dir + "/c.csv");
    writeCompareReferencesJson(r, o, dir + "/c.json");
    std::istringstream csv(readAll(dir + "/c.csv"));
    std::string line;
    int lines = 0;
    std::getline(csv, line);
    EXPECT_EQ(line,
              "scenario,model,resolution,size,dof,time_s,steps,peak_error,history_error,diverged,"
              "in_reference,note");
    while (std::getline(csv, line)) ++lines;
    EXPECT_EQ(lines, int(r.rows.size()));
    const nlohmann::json j = nlohmann::json::parse(readAll(dir + "/c.json"));
    ASSERT_EQ(j["rows"].size(), r.rows.size());
    for (size_t k = 0; k < r.rows.size(); ++k) {
        EXPECT_EQ(j["rows"][k]["model"], r.rows[k].model);
        if (std::isfinite(r.rows[k].historyError))
            EXPECT_NEAR(j["rows"][k]["history_error"].get<double>(), r.rows[k].historyError, 1e-12);
    }
    EXPECT_EQ(j["ratios"].size(), r.ratios.size());
    EXPECT_EQ(j["options"]["segments"], nlohmann::json({4, 6, 8}));
    std::filesystem::remove_all(dir);
}

// The models under comparison on generalized-alpha: FlexiblePlate and the
// timed chains take it, the reference does not. Its two chains are run once
// more at RK-Merson 1e-6 (two more runs), so the reference is the RK-Merson
// study's to rounding; FlexiblePlate's error moves by the integration error
// of generalized-alpha at 1e-6 (measured 0.03 % of the peak on the 20 s
// spin-up, SpinStudies.GeneralizedAlphaSpinupAgreesWithRungeKuttaMerson),
// and the stiff chains need a fraction of RK-Merson's steps. RK-Merson
// tighter than the reference serves as the reference itself (no more runs).
TEST(CompareReferences, GeneralizedAlphaModelsKeepTheRungeKuttaMersonReference) {
    CompareReferencesOptions o = smallOptions();
    o.scenarios = {"spinup"};
    int calls = 0, lastTotal = 0;
    o.control.onProgress = [&](const flexfold::ProgressReport& p) {
        ++calls;
        lastTotal = int(p.total);
    };
    const CompareReferencesResult rk = runCompareReferences(o);
    EXPECT_EQ(lastTotal, 3 + 2 + 3) << "3 chains, 2 FlexiblePlate + 2 direct, 1 rigid";
    calls = 0;
    o.integration = flexfold::IntegrationOptions::forMethod("generalized-alpha");
    const CompareReferencesResult ga = runCompareReferences(o);
    EXPECT_EQ(lastTotal, 3 + 2 + 2 + 3) << "and the two reference chains";
    EXPECT_EQ(calls, lastTotal + 1);
    EXPECT_NEAR(ga.referencePeak_m, rk.referencePeak_m, 1e-12);
    ASSERT_EQ(ga.references.size(), 1u);
    EXPECT_THAT(ga.references[0],
                HasSubstr("8-segment histories (rk-merson at accuracy 1e-06); peak"));
    const CompareRow *fpRk = find(rk, "spinup", "nonlinear FlexiblePlate", 3),
                     *fpGa = find(ga, "spinup", "nonlinear FlexiblePlate", 3);
    const CompareRow *c8Rk = find(rk, "spinup", "rigid segments", 8),
                     *c8Ga = find(ga, "spinup", "rigid segments", 8);
    ASSERT_TRUE(fpRk && fpGa && c8Rk && c8Ga);
    std::printf(
        "[ measured ] spin-up, 8 s: nonlinear FlexiblePlate error %.4f %% (RK-Merson) / %.4f %% "
        "(generalized-alpha); 8-segment chain %ld / %ld steps\n",
        100 * fpRk->historyError, 100 * fpGa->historyError, c8Rk->steps, c8Ga->steps);
    EXPECT_NEAR(fpGa->historyError, fpRk->historyError, 5e-4);
    EXPECT_TRUE(c8Ga->inReference);
    EXPECT_LT(c8Ga->steps, c8Rk->steps / 4);
    const CompareRow* dRk = find(rk, "spinup", "nonlinear direct", 3);
    const CompareRow* dGa = find(ga, "spinup", "nonlinear direct", 3);
    ASSERT_TRUE(dRk && dGa);
    EXPECT_NEAR(dGa->historyError, dRk->historyError, 1e-12) << "the direct model's own integrator";

    const std::string dir = tempDir("ga");
    writeCompareReferencesJson(ga, o, dir + "/c.json");
    const nlohmann::json j = nlohmann::json::parse(readAll(dir + "/c.json"));
    EXPECT_EQ(j["options"]["integration"]["method"], "generalized-alpha");
    EXPECT_EQ(j["options"]["integration"]["spectral_radius"].get<double>(), 0.8);
    EXPECT_EQ(j["options"]["reference_integration"]["method"], "rk-merson");
    EXPECT_EQ(j["options"]["reference_integration"]["accuracy"].get<double>(), 1e-6);
    EXPECT_EQ(j["options"]["accuracy"].get<double>(), 1e-6);
    std::filesystem::remove_all(dir);

    o.integration = flexfold::IntegrationOptions::forMethod("rk-merson");
    o.integration.accuracy = 1e-7;
    const CompareReferencesResult tight = runCompareReferences(o);
    EXPECT_EQ(lastTotal, 3 + 2 + 3);
    EXPECT_NEAR(tight.referencePeak_m, rk.referencePeak_m, 1e-5 * std::abs(rk.referencePeak_m));
}

// The grid-of-equal-accuracy ratio is against the cheapest Ritz basis
// whatever the order of the options, and says when the grid it needs lies
// beyond the grids run (none of 4x2 .. 8x4 reaches 1 %).
TEST(CompareReferences, GridRatioIsAgainstTheCheapestRitzBasisAndSaysWhenExtrapolated) {
    CompareReferencesOptions o;
    o.scenarios = {"frequencies"};
    o.gridStrips = {2, 3, 4};
    o.ritzFunctions = {8, 6};
    o.calculix = false;
    const CompareReferencesResult r = runCompareReferences(o);
    int grids = 0;
    for (const auto& q : r.ratios)
        if (q.name.rfind("frequencies: segment grid at", 0) == 0) {
            ++grids;
            EXPECT_EQ(q.name, "frequencies: segment grid at 1% / Ritz (6x4 functions)");
            EXPECT_THAT(q.detail, HasSubstr("(extrapolated beyond the finest grid, 8 x 4)"));
        }
    EXPECT_EQ(grids, 1);
}

// A duration that is not a multiple of the report interval: the Simbody runs
// (chains, FlexiblePlate) report at the end too, as the direct model does,
// not only at the last whole interval (0.2 s of a 0.24 s run).
TEST(CompareReferences, RunsToTheEndOfALastPartialReportInterval) {
    auto peakOf = [](double duration) {
        CompareReferencesOptions o;
        o.scenarios = {"swing"};
        o.segments = {2, 3, 4};
        o.modes = {3};
        o.reportInterval_s = 0.1;
        o.swingDuration_s = duration;
        const CompareReferencesResult r = runCompareReferences(o);
        EXPECT_EQ(r.references.size(), 1u);
        const std::string& ref = r.references.at(0);
        const size_t at = ref.find("peak |w| in F ");
        EXPECT_NE(at, std::string::npos) << ref;
        return std::stod(ref.substr(at + 14));
    };
    const double w20 = peakOf(0.2), w24 = peakOf(0.24);
    EXPECT_GT(w24, w20 * 1.05) << "the reference's peak |w| grows from 0.2 s to 0.24 s";
}

TEST(CompareReferences, RefusesBadOptions) {
    auto refused = [](auto change, const std::string& message) {
        CompareReferencesOptions o = smallOptions();
        change(o);
        EXPECT_THAT([&] { o.validate(); },
                    testing::ThrowsMessage<std::invalid_argument>(HasSubstr(message)));
        EXPECT_THAT([&] { runCompareReferences(o); },
                    testing::ThrowsMessage<std::invalid_argument>(HasSubstr(message)));
    };
    refused(
        [](CompareReferencesOptions& o) {
            o.segments = {8, 16};
        },
        "segments needs at least 3 value(s); 2 given");
    refused(
        [](CompareReferencesOptions& o) {
            o.segments = {8, 16, 8};
        },
        "segments value 8 is repeated");
    refused(
        [](CompareReferencesOptions& o) {
            o.segments = {1, 8, 16};
        },
        "segments value 1 is outside the allowed range [2, 512]");
    refused([](CompareReferencesOptions& o) { o.modes = {2}; },
            "modes value 2 is outside the allowed range [3, 12]");
    refused(
        [](CompareReferencesOptions& o) {
            o.scenarios = {"spinup", "bogus"};
        },
        "scenario 'bogus' is not one of: spinup, swing, frequencies, spin-frequencies, fold");
    refused(
        [](CompareReferencesOptions& o) {
            o.scenarios = {"fold", "fold"};
        },
        "scenario 'fold' is repeated");
    refused([](CompareReferencesOptions& o) { o.spinPoints = 1; },
            "spin points = 1 is outside the allowed range [2, 21]");
    refused([](CompareReferencesOptions& o) { o.spinModes = 4; },
            "spin modes = 4 is outside the allowed range [5, 12]");
    refused([](CompareReferencesOptions& o) { o.spinMaxRatio = 0; },
            "the largest spin ratio Omega/omega0 = 0 is outside the allowed range (0, 2]");
    refused([](CompareReferencesOptions& o) { o.foldTorque_N_m = 0; }, "the fold torque = 0 N m");
    refused([](CompareReferencesOptions& o) { o.foldRootAngle_rad = 2; },
            "the fold scenario's root angle [rad] = 2");
    refused([](CompareReferencesOptions& o) { o.foldInnerSpan_m = -1; },
            "the fold scenario's inner span [m] = -1");
    refused([](CompareReferencesOptions& o) { o.scenarios.clear(); }, "no scenario given");
    refused([](CompareReferencesOptions& o) { o.repeats = 0; },
            "repeats = 0 is outside the allowed range [1, 50]");
    refused([](CompareReferencesOptions& o) { o.accuracy = 0; },
            "the direct model's integrator accuracy = 0");
    refused([](CompareReferencesOptions& o) { o.integration.method = "leapfrog"; },
            "compare-references: integration: integration method 'leapfrog' is not one of");
    refused([](CompareReferencesOptions& o) { o.integration.accuracy = 0.05; },
            "the integration accuracy = 0.05 is outside the allowed range (0, 0.01]");
    refused(
        [](CompareReferencesOptions& o) {
            o.integration = flexfold::IntegrationOptions::forMethod("generalized-alpha");
            o.integration.spectralRadius = 2;
        },
        "compare-references: integration: spectral radius rho_inf = 2 is outside [0, 1]");
    refused([](CompareReferencesOptions& o) { o.referenceIntegration.accuracy = 0; },
            "the reference integration accuracy = 0 is outside");
    refused([](CompareReferencesOptions& o) { o.targetError = 0.9; }, "the target error = 0.9");
    refused([](CompareReferencesOptions& o) { o.swingTorque_N_m = 0; }, "the swing torque = 0 N m");
    refused([](CompareReferencesOptions& o) { o.spinupDuration_s = -1; },
            "the spin-up duration [s] = -1");
    // A report interval longer than a run (before: the swing gave one sample
    // and NaN errors, the spin-up failed after the first chain had run).
    refused(
        [](CompareReferencesOptions& o) {
            o.swingDuration_s = 0.5;
            o.reportInterval_s = 1;
        },
        "the report interval 1 s is longer than the swing duration 0.5 s");
    refused(
        [](CompareReferencesOptions& o) {
            o.spinupDuration_s = 0.5;
            o.reportInterval_s = 0.75;
        },
        "the report interval 0.75 s is longer than the spinup duration 0.5 s");

    flexfold::ForeshorteningLimitsOptions lo;
    lo.segments = {16, 32, 64};
    EXPECT_THAT([&] { lo.validate(); }, testing::ThrowsMessage<std::invalid_argument>(
                                            HasSubstr("exactly two segment counts; 3 given")));
    lo = flexfold::ForeshorteningLimitsOptions();
    lo.spinupTimes_s = {5};
    EXPECT_THAT([&] { runForeshorteningLimits(lo); },
                testing::ThrowsMessage<std::invalid_argument>(
                    HasSubstr("at least two spin-up times; 1 given")));
}

TEST(CompareReferencesCli, RefusesBadOptionsWithClearMessages) {
    const std::string dir = tempDir("cli_bad");
    flexfold::test::CliRun r = runCli("compare-references --segments 8,16 --out " + dir + "/o");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_THAT(r.err, HasSubstr("segments needs at least 3 value(s); 2 given"));
    EXPECT_FALSE(std::filesystem::exists(dir + "/o")) << "checked before anything is written";
    r = runCli("compare-references --scenarios spinup,bogus --out " + dir + "/o");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_THAT(
        r.err,
        HasSubstr(
            "scenario 'bogus' is not one of: spinup, swing, frequencies, spin-frequencies, fold"));
    // Degrees at the interface: the message names the value as given.
    r = runCli("compare-references --scenarios fold --fold-root-angle 100 --out " + dir + "/o");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_THAT(
        r.err, HasSubstr("--fold-root-angle = 100 deg is outside the allowed range [-90, 90] deg"));
    EXPECT_FALSE(std::filesystem::exists(dir + "/o"));
    r = runCli("compare-references --integrator leapfrog --out " + dir + "/o");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_THAT(r.err, HasSubstr("--integrator: leapfrog not in"));
    r = runCli("compare-references --spectral-radius 0.5 --out " + dir + "/o");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_THAT(r.err, HasSubstr("compare-references: --spectral-radius applies to --integrator "
                                 "generalized-alpha or auto only, not to 'rk-merson'"));
    r = runCli("compare-references --integrator generalized-alpha --spectral-radius -0.1 --out " +
               dir + "/o");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_THAT(r.err, HasSubstr("--spectral-radius: rho_inf = -0.1 is outside the allowed range"));
    r = runCli("compare-references --accuracy 0.05 --out " + dir + "/o");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_THAT(r.err, HasSubstr("accuracy = 0.05 is outside the allowed range (0, 0.01]"));
    EXPECT_FALSE(std::filesystem::exists(dir + "/o"));
    r = runCli("compare-references --limits-only --limits-times 5 --out " + dir + "/o");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_THAT(r.err, HasSubstr("at least two spin-up times; 1 given"));
    std::filesystem::remove_all(dir);
}

TEST(CompareReferencesCli, FrequencyStudyWritesItsFiles) {
    const std::string dir = tempDir("cli_freq");
    const flexfold::test::CliRun r = runCli(
        "compare-references --scenarios frequencies --grid-strips 2,3,4 --ritz 6 --no-calculix "
        "--out " +
        dir + "/o");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_THAT(r.err, HasSubstr("compare-references: [0/"));
    EXPECT_THAT(r.out, HasSubstr("| frequencies | segment grid | 8x4 |"));
    EXPECT_THAT(r.out, HasSubstr("frequencies: segment grid at"));
    EXPECT_TRUE(std::filesystem::exists(dir + "/o/compare-references.csv"));
    EXPECT_TRUE(std::filesystem::exists(dir + "/o/compare-references.json"));
    const nlohmann::json j = nlohmann::json::parse(readAll(dir + "/o/compare-references.json"));
    EXPECT_EQ(j["rows"].size(), 4u);
    for (const auto& e : std::filesystem::directory_iterator(dir + "/o"))
        EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos)
            << "no temporary file left";
    std::filesystem::remove_all(dir);
}

// Frequencies under steady spin about the hinge line: the nonlinear models'
// first stiffening slope k1 = d(ω1²)/d(Ω²) against CalculiX's prestressed
// perturbation frequencies (graded 8 x 4 S8R, about 1 s) within the 3 % that
// tests/MembraneTest.cpp established for bending modes; FlexiblePlate and
// the direct model are the same second-order equations (to the central
// differences); the linear models lose stiffness as ω1² = ω0² − Ω² (k1 = −1).
TEST(CompareReferences, SpinFrequenciesAgreeWithCalculixAndTheDirectModel) {
    FLEXFOLD_REQUIRE_TOOL(flexfold::CalculixDriver::isAvailable(),
                          "ccx (Debian package calculix-ccx) not installed");
    CompareReferencesOptions o;
    o.scenarios = {"spin-frequencies"};
    o.ritzFunctions = {6};
    o.calculixMeshes = {8};
    const CompareReferencesResult r = runCompareReferences(o);
    ASSERT_EQ(r.rows.size(), 6u);
    ASSERT_EQ(r.references.size(), 1u);
    EXPECT_THAT(r.references[0],
                HasSubstr("the spin shift of the finest CalculiX mesh (8x4 elements)"));
    const CompareRow* fp = find(r, "spin-frequencies", "nonlinear FlexiblePlate", 8);
    const CompareRow* mem = find(r, "spin-frequencies", "nonlinear FlexiblePlate (membrane)", 8);
    const CompareRow* dm = find(r, "spin-frequencies", "nonlinear direct", 8);
    const CompareRow* lin = find(r, "spin-frequencies", "linear FlexiblePlate", 8);
    const CompareRow* ld = find(r, "spin-frequencies", "linear direct", 8);
    const CompareRow* fe = find(r, "spin-frequencies", "CalculiX S8R graded", 32);
    ASSERT_TRUE(fp && mem && dm && lin && ld && fe);
    EXPECT_TRUE(fe->inReference);
    EXPECT_NEAR(fe->peakError, 0, 1e-9) << "the reference's own slope";
    for (const CompareRow* row : {fp, mem, dm}) {
        EXPECT_LT(row->peakError, 0.03) << row->model << ": k1 against CalculiX";
        // Five frequencies at three rates: the 6 x 4 basis's error at rest
        // (0.49 %, the frequency scenario) plus the slope's share.
        EXPECT_LT(row->historyError, 0.01) << row->model;
        EXPECT_GT(row->time_s, 0);
    }
    EXPECT_NEAR(fp->peakError, dm->peakError, 1e-3);
    EXPECT_NEAR(fp->historyError, dm->historyError, 1e-4);
    // k1 = −1 against CalculiX's ≈ 0.19: |−1 − k| / k ≈ 6.3.
    EXPECT_NEAR(lin->peakError, 1 / 0.188 + 1, 0.3);
    EXPECT_NEAR(lin->peakError, ld->peakError, 1e-3 * ld->peakError);
    EXPECT_GT(lin->historyError, 0.5) << "ω1 nearly vanishes at Ω = ω0";
}

// The two-hinge fold (prescribed root, torque on the free fold hinge): the
// rigid-segment chains converge at second order to their extrapolation; the
// nonlinear FoldingWing and the two-hinge direct model both sit within
// 0.3 % of that independent reference (so within 0.6 % of each other), and
// the linear ones, the same equations, have the same error.
TEST(CompareReferences, FoldFlexiblePlateAgreesWithTheDirectModelAndTheChains) {
    CompareReferencesOptions o;
    o.scenarios = {"fold"};
    o.segments = {4, 6, 8};
    o.modes = {3};
    o.foldDuration_s = 2;
    const CompareReferencesResult r = runCompareReferences(o);
    ASSERT_EQ(r.rows.size(), 8u);
    const CompareRow *c4 = find(r, "fold", "rigid segments", 4),
                     *c6 = find(r, "fold", "rigid segments", 6),
                     *c8 = find(r, "fold", "rigid segments", 8);
    ASSERT_TRUE(c4 && c6 && c8);
    EXPECT_NEAR(c4->historyError / c6->historyError, 2.25, 0.5);
    const CompareRow* fp = find(r, "fold", "nonlinear FlexiblePlate", 3);
    const CompareRow* dm = find(r, "fold", "nonlinear direct", 3);
    const CompareRow* lin = find(r, "fold", "linear FlexiblePlate", 3);
    const CompareRow* ld = find(r, "fold", "linear direct", 3);
    const CompareRow* rigid = find(r, "fold", "rigid", 0);
    ASSERT_TRUE(fp && dm && lin && ld && rigid);
    EXPECT_LT(fp->historyError, 0.003);
    EXPECT_LT(dm->historyError, 0.003);
    EXPECT_NEAR(lin->historyError, ld->historyError, 1e-3 * ld->historyError);
    EXPECT_GT(lin->historyError, fp->historyError) << "the linear model misses the foreshortening";
    EXPECT_GT(rigid->historyError, 0.05);
    EXPECT_EQ(fp->note, "FoldingWing");
    bool sawRatio = false;
    for (const auto& q : r.ratios)
        sawRatio =
            sawRatio || q.name == "fold: nonlinear FlexiblePlate / nonlinear direct (3 modes)";
    EXPECT_TRUE(sawRatio);
}

TEST(CompareReferencesCli, NewScenariosWriteTheirRows) {
    const std::string dir = tempDir("cli_new");
    const flexfold::test::CliRun r =
        runCli("compare-references --quick --scenarios spin-frequencies,fold --no-calculix --out " +
               dir + "/o");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_THAT(
        r.out,
        HasSubstr("| spin-frequencies | nonlinear FlexiblePlate (membrane) | 8 modes of 6x4 |"));
    EXPECT_THAT(r.out, HasSubstr("| fold | nonlinear FlexiblePlate | 3 modes |"));
    EXPECT_THAT(r.out, HasSubstr("(no CalculiX: not an independent reference)"));
    const nlohmann::json j = nlohmann::json::parse(readAll(dir + "/o/compare-references.json"));
    EXPECT_EQ(j["rows"].size(), 5u + 8u)
        << "spin: 2 nonlinear FP, direct, linear FP and direct; fold: 3 chains + 5";
    EXPECT_EQ(j["options"]["scenarios"], nlohmann::json({"spin-frequencies", "fold"}));
    EXPECT_NEAR(j["options"]["fold_root_angle_rad"].get<double>(), 0.3, 1e-12);
    EXPECT_EQ(j["options"]["integration"]["method"], "rk-merson");
    EXPECT_THAT(r.out, HasSubstr("integration: FlexiblePlate, FoldingWing and segment chains "
                                 "rk-merson at accuracy 1e-06"));
    std::filesystem::remove_all(dir);
}

TEST(CompareReferencesCli, TakesTheIntegratorOfTheModels) {
    const std::string dir = tempDir("cli_ga");
    const flexfold::test::CliRun r = runCli(
        "compare-references --quick --scenarios fold --integrator generalized-alpha "
        "--spectral-radius 0.5 --accuracy 1e-5 --out " +
        dir + "/o");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_THAT(r.out, HasSubstr("integration: FlexiblePlate, FoldingWing and segment chains "
                                 "generalized-alpha (rho_inf 0.5) at accuracy 1e-05; direct model "
                                 "DormandPrince45 at accuracy 1e-05; reference chains rk-merson "
                                 "at accuracy 1e-06"));
    EXPECT_THAT(r.err,
                HasSubstr("fold: reference chain, 16 segments (rk-merson at accuracy 1e-06)"));
    const nlohmann::json j = nlohmann::json::parse(readAll(dir + "/o/compare-references.json"));
    EXPECT_EQ(j["options"]["integration"]["method"], "generalized-alpha");
    EXPECT_EQ(j["options"]["integration"]["spectral_radius"].get<double>(), 0.5);
    EXPECT_EQ(j["options"]["integration"]["accuracy"].get<double>(), 1e-5);
    EXPECT_EQ(j["options"]["accuracy"].get<double>(), 1e-5);
    EXPECT_EQ(j["rows"].size(), 8u);
    std::filesystem::remove_all(dir);
}

}  // namespace
