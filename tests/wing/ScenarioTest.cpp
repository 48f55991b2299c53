// Scenario files and the scenario run: every file error is reported with the
// file, the key and what is allowed; runs write complete CSV/JSON files, or
// files marked as partial; the energy balance of a run closes; the shipped
// scenario and wing model files are valid.
#include "flexfold/wing/Scenario.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

using namespace flexfold;

namespace {

const std::string kSource = FLEXFOLD_SOURCE_DIR;
const std::string kModel = kSource + "/examples/models/section3-wing.toml";

// A per-process scratch folder, removed at exit.
const std::string& scratch() {
    static const std::string dir = [] {
        const std::string d = (std::filesystem::temp_directory_path() /
                               ("flexfold-scenario-test-" + std::to_string(::getpid())))
                                  .string();
        std::filesystem::create_directories(d);
        std::atexit([] {
            std::error_code ec;
            std::filesystem::remove_all(
                std::filesystem::temp_directory_path() /
                    ("flexfold-scenario-test-" + std::to_string(::getpid())),
                ec);
        });
        return d;
    }();
    return dir;
}

// A short, valid scenario: Section 3 wing, the fold hinge driven by the
// paper's torque form, root locked, no gravity, undamped. `extra` is appended
// (TOML tables), `top` goes before the first table. Integrated tightly
// (RK-Merson 1e-7) so that the energy balance checks the model, not the
// integrator.
std::string scenarioText(const std::string& top = "", const std::string& extra = "",
                         const std::string& fold =
                             "mode = \"free\"\n[hinges.fold.torque]\nkind = \"sine\"\n"
                             "amplitude_N_m = 0.04\nfrequency_Hz = 0.8\nend_s = 30.0\n") {
    return "description = \"test\"\nmodel = \"" + kModel +
           "\"\nfidelity = \"linear\"\nmodes = 3\nduration_s = 0.2\nreport_interval_s = 0.01\n" +
           top +
           "\n[integrator]\nmethod = \"rk-merson\"\naccuracy = 1e-7\n[hinges.root]\nmode = "
           "\"locked\"\n[hinges.fold]\n" +
           fold + "\n[frames]\nenabled = false\n" + extra;
}

ScenarioSpec parse(const std::string& text) {
    return parseScenarioText(text, "test.toml", ".");
}

void expectError(const std::string& text, const std::vector<std::string>& fragments) {
    try {
        parse(text);
        ADD_FAILURE() << "no error for:\n" << text;
    } catch (const std::invalid_argument& e) {
        const std::string msg = e.what();
        for (const std::string& f : fragments)
            EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
    }
}

std::string readFile(const std::string& path) {
    std::ifstream in(path);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

}  // namespace

TEST(Scenario, ValidFileIsRead) {
    const ScenarioSpec sp = parse(scenarioText());
    EXPECT_EQ(sp.fidelity, Fidelity::Linear);
    EXPECT_EQ(sp.numModes, 3);
    EXPECT_DOUBLE_EQ(sp.duration_s, 0.2);
    ASSERT_EQ(sp.hinges.size(), 2u);
    EXPECT_EQ(sp.hinges[0].actuation.mode, HingeActuation::Mode::Locked);
    EXPECT_EQ(sp.hinges[1].actuation.mode, HingeActuation::Mode::Free);
    EXPECT_EQ(sp.hinges[1].torque.kind, TimeSignal::Kind::Sine);
    EXPECT_NEAR(sp.hinges[1].torque(0.3125), 0.04, 1e-15);  // sin(2π 0.8 0.3125) = 1
    EXPECT_EQ(sp.hinges[1].torque(31.0), 0.0);              // off after 30 s
    EXPECT_FALSE(sp.frames.enabled);
    ASSERT_EQ(sp.wing.innerPanels.size(), 1u);
    EXPECT_DOUBLE_EQ(sp.wing.innerPanels[0].planform.span_m, 0.4);
}

TEST(Scenario, ShippedFilesAreValid) {
    for (const char* m : {"section3-wing.toml", "section4-wing.toml"}) {
        const FoldingWingFileSpec w = loadFoldingWingFile(kSource + "/examples/models/" + m);
        EXPECT_NO_THROW(w.makeGeometry()) << m;
    }
    const ScenarioSpec sp = loadScenarioFile(kSource + "/examples/scenarios/fold-0-40-0.toml");
    EXPECT_EQ(sp.fidelity, Fidelity::Nonlinear);
    EXPECT_EQ(sp.hinges[1].actuation.mode, HingeActuation::Mode::Prescribed);
    EXPECT_NEAR(sp.hinges[1].actuation.schedule.getMaxAngle(), 40 * SimTK::Pi / 180, 1e-14);
    EXPECT_NEAR(sp.hinges[1].actuation.schedule.getAngle(sp.duration_s), 0.0, 1e-14);
    // The swept wing's outer root chord is the inner panel's tip chord.
    EXPECT_NEAR(sp.wing.outerPlate.planform.rootChord_m, sp.wing.innerPanels[0].planform.tipChord(),
                1e-7);
}

TEST(Scenario, FileErrorsAreReportedClearly) {
    // Unknown key, with the nearest known key suggested.
    expectError(scenarioText("duraton_s = 3.0\n"),
                {"test.toml", "duraton_s", "did you mean 'duration_s'"});
    // Unknown table.
    expectError(scenarioText("", "[gravty]\nenabled = true\n"),
                {"gravty", "did you mean 'gravity'"});
    // Bad angle units: radians where degrees are expected.
    expectError(scenarioText("", "", "mode = \"locked\"\nangle_rad = 0.5\n"),
                {"[hinges.fold] angle_rad", "degrees", "angle_deg"});
    expectError(
        scenarioText("", "",
                     "mode = \"prescribed\"\ntimes_s = [0.0, 0.1]\nangles_rad = [0.0, 0.7]\n"),
        {"angles_rad", "degrees", "angles_deg"});
    // Negative duration.
    {
        std::string t = scenarioText();
        t.replace(t.find("duration_s = 0.2"), 16, "duration_s = -1.0");
        expectError(t, {"duration_s = -1.0", "out of range", "> 0"});
    }
    // Missing model file.
    {
        std::string t = scenarioText();
        t.replace(t.find(kModel), kModel.size(), "/nonexistent/wing.toml");
        expectError(t, {"model", "/nonexistent/wing.toml", "does not exist"});
    }
    // Report interval longer than the run.
    {
        std::string t = scenarioText();
        t.replace(t.find("report_interval_s = 0.01"), 24, "report_interval_s = 5.0");
        expectError(t, {"report_interval_s = 5.0", "longer than the run", "duration_s = 0.2"});
    }
    // A fold schedule outside the hinge stops.
    expectError(
        scenarioText("", "",
                     "mode = \"prescribed\"\ntimes_s = [0.0, 0.1]\nangles_deg = [0.0, 60.0]\n"
                     "[hinges.fold.stops]\nlower_deg = -10.0\nupper_deg = 45.0\n"),
        {"angles_deg", "outside the hinge stops", "45"});
    // A schedule that runs past the end of the run.
    expectError(
        scenarioText("", "",
                     "mode = \"prescribed\"\ntimes_s = [0.0, 5.0]\nangles_deg = [0.0, 40.0]\n"),
        {"times_s", "after the end of the run"});
    // Times that do not increase.
    expectError(
        scenarioText("", "",
                     "mode = \"prescribed\"\ntimes_s = [0.1, 0.1]\nangles_deg = [0.0, 40.0]\n"),
        {"times_s", "increase strictly"});
    // Wrong fidelity, a key of another mode, too many modes, a bad point load.
    {
        std::string t = scenarioText();
        t.replace(t.find("fidelity = \"linear\""), 19, "fidelity = \"nonlinaer\"");
        expectError(t, {"fidelity", "nonlinaer", "did you mean \"nonlinear\""});
    }
    expectError(scenarioText("", "", "mode = \"locked\"\nstiffness_N_m_rad = 3.0\n"),
                {"stiffness_N_m_rad", "not used by mode = \"locked\""});
    {
        std::string t = scenarioText();
        t.replace(t.find("modes = 3"), 9, "modes = 200");
        expectError(t, {"modes = 200", "out of range"});
    }
    expectError(
        scenarioText(
            "", "[loads.point]\nx_m = 0.1\ny_m = 0.9\nkind = \"constant\"\namplitude_N = 1.0\n"),
        {"[loads.point] y_m", "outside the outer plate"});
    expectError(scenarioText("initial_deflection = \"static\"\n"),
                {"initial_deflection", "needs gravity"});
}

TEST(Scenario, FramesCameraAutomaticViewAndDeformationScale) {
    const ScenarioSpec d = parse(scenarioText());
    EXPECT_EQ(d.frames.camera, "fold");
    EXPECT_EQ(d.frames.automaticView, "frozen");
    EXPECT_EQ(d.frames.deformationScale, 1.0);
    const ScenarioSpec sp = parse(scenarioText(
        "", "camera = \"follow-plate\"\nautomatic_view = \"growing\"\ndeformation_scale = 25\n"));
    EXPECT_EQ(sp.frames.camera, "follow-plate");
    EXPECT_EQ(sp.frames.automaticView, "growing");
    EXPECT_EQ(sp.frames.deformationScale, 25.0);
    EXPECT_EQ(parse(scenarioText("", "camera = \"on-plate\"\n")).frames.camera, "on-plate");
    expectError(scenarioText("", "camera = \"plate\"\n"),
                {"camera", "plate", "on-plate", "follow-plate"});
    expectError(scenarioText("", "automatic_view = \"grow\"\n"), {"automatic_view", "growing"});
    expectError(scenarioText("", "deformation_scale = 0\n"), {"deformation_scale", "0"});
    expectError(scenarioText("", "deformation_scale = -3\n"), {"deformation_scale"});
}

TEST(Scenario, WingFileErrorsAreReportedClearly) {
    const std::string good = readFile(kSource + "/examples/models/section4-wing.toml");
    std::string bad = good;
    bad.replace(bad.find("root_chord_m = 0.5682191"), 24, "root_chord_m = 0.6");
    try {
        parseFoldingWingText(bad, "wing.toml");
        ADD_FAILURE() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("must equal the inner panel's tip chord"),
                  std::string::npos)
            << e.what();
    }
    bad = good;
    bad.replace(bad.find("span_m = 0.4"), 12, "spam_m = 0.4");
    try {
        parseFoldingWingText(bad, "wing.toml");
        ADD_FAILURE() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("did you mean 'span_m'"), std::string::npos)
            << e.what();
    }
}

TEST(Scenario, RunWritesCompleteFilesAndTheEnergyBalanceCloses) {
    for (Fidelity fid : {Fidelity::Rigid, Fidelity::Linear, Fidelity::Nonlinear}) {
        ScenarioSpec sp = parse(scenarioText());
        sp.fidelity = fid;  // the same file in every fidelity
        ScenarioRun run(sp);
        const std::string out = scratch() + "/run-" + toString(fid);
        ScenarioRunOptions o;
        o.outDir = out;
        const ScenarioResult r = run.run(o);
        EXPECT_TRUE(r.complete) << r.failure;
        EXPECT_EQ(r.rows, 21);
        // Undamped: the torque's work is the change of energy.
        EXPECT_GT(r.actuatorWork_J, 1e-6);
        EXPECT_LT(std::abs(r.energyResidual_J), 1e-5 * r.energyScale_J) << toString(fid);
        std::printf("[ energy ] %s: actuator work %.6e J, residual %.2e J (%.1e relative)\n",
                    toString(fid), r.actuatorWork_J, r.energyResidual_J,
                    r.energyResidual_J / r.energyScale_J);
        const std::string csv = readFile(out + "/timeseries.csv");
        EXPECT_EQ(csv.find("# partial"), std::string::npos);
        EXPECT_NE(csv.find("t_s,theta1_deg,theta2_deg"), std::string::npos);
        EXPECT_NE(csv.find("w_tip_m,tip_x_m,tip_y_m,tip_z_m,eta1,eta2,eta3,strain_energy_J"),
                  std::string::npos);
        const nlohmann::json j = nlohmann::json::parse(readFile(out + "/summary.json"));
        EXPECT_TRUE(j["complete"].get<bool>());
        EXPECT_EQ(j["fidelity"].get<std::string>(), toString(fid));
        EXPECT_NEAR(j["end_time_s"].get<double>(), 0.2, 1e-12);
        EXPECT_GT(j["steps"].get<int>(), 0);
        // No temporary files left behind.
        for (const auto& e : std::filesystem::directory_iterator(out))
            EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
    }
}

TEST(Scenario, PrescribedFoldUnderGravityBalancesMotorWork) {
    const ScenarioSpec sp = parse(
        scenarioText("initial_deflection = \"static\"\n", "[gravity]\nenabled = true\n",
                     "mode = \"prescribed\"\ntimes_s = [0.02, 0.18]\nangles_deg = [0.0, 30.0]\n"));
    ScenarioRun run(sp);
    const ScenarioResult r = run.run(ScenarioRunOptions());
    ASSERT_TRUE(r.complete) << r.failure;
    EXPECT_NEAR(r.finalAngles_deg[1], 30.0, 1e-9);
    EXPECT_GT(r.actuatorWork_J, 0.01);  // lifting the outer plate
    EXPECT_LT(std::abs(r.energyResidual_J), 1e-4 * r.energyScale_J)
        << "motor work " << r.actuatorWork_J << " J, residual " << r.energyResidual_J << " J";
}

TEST(Scenario, PlateLoadsDoTheWorkTheEnergyBalanceCounts) {
    // The paper's transverse excitation p sin(2π F t) on the first transverse
    // coordinate (p = 1, F = 10 Hz) plus a point force at the tip, with the
    // wing clamped (both hinges locked); undamped.
    const ScenarioSpec sp = parse(scenarioText(
        "",
        "[loads.modal]\nmode = 1\nkind = \"sine\"\namplitude = 1.0\nfrequency_Hz = 10.0\n"
        "[loads.point]\nx_m = 0.2\ny_m = 0.3\ndirection = [0.0, 0.3, 1.0]\nkind = \"sine\"\n"
        "amplitude_N = 0.5\nfrequency_Hz = 17.0\n",
        "mode = \"locked\"\nangle_deg = 20.0\n"));
    for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear}) {
        ScenarioSpec s2 = sp;
        s2.fidelity = fid;
        ScenarioRun run(s2);
        const ScenarioResult r = run.run(ScenarioRunOptions());
        ASSERT_TRUE(r.complete) << r.failure;
        EXPECT_EQ(r.actuatorWork_J, 0.0);  // locked hinges do no work
        EXPECT_GT(r.energyScale_J, 1e-7);
        EXPECT_LT(std::abs(r.energyResidual_J), 1e-4 * r.energyScale_J)
            << toString(fid) << ": load work " << r.loadWork_J << " J, ΔE "
            << r.finalEnergy_J - r.initialEnergy_J;
        EXPECT_GT(r.maxAbsTipDeflection_m, 1e-5);
    }
}

TEST(Scenario, IntegratorTableChoosesTheMethodAndItsDefaults) {
    // No [integrator] keys: the automatic choice at the default accuracy.
    const std::string noTable = "description = \"t\"\nmodel = \"" + kModel +
                                "\"\nduration_s = 0.2\n[frames]\nenabled = false\n";
    const ScenarioSpec d = parse(noTable);
    EXPECT_EQ(d.integration.method, "auto");
    EXPECT_EQ(d.integration.accuracy, 1e-6);
    EXPECT_EQ(d.integration.spectralRadius, 0.8);
    // A method without an accuracy takes the default accuracy.
    const ScenarioSpec rk = parse(noTable + "[integrator]\nmethod = \"rk-merson\"\n");
    EXPECT_EQ(rk.integration.method, "rk-merson");
    EXPECT_EQ(rk.integration.accuracy, 1e-6);
    const ScenarioSpec ga =
        parse(noTable + "[integrator]\nmethod = \"generalized-alpha\"\nspectral_radius = 0.5\n");
    EXPECT_EQ(ga.integration.spectralRadius, 0.5);
    EXPECT_EQ(ga.integration.accuracy, 1e-6);
    EXPECT_EQ(parse(noTable + "[integrator]\nspectral_radius = 0.6\n").integration.spectralRadius,
              0.6);  // auto's generalized-alpha
    expectError(noTable + "[integrator]\nmethod = \"rk3\"\nspectral_radius = 0.5\n",
                {"test.toml", "spectral_radius", "generalized-alpha", "rk3"});
    expectError(noTable + "[integrator]\nspectral_radius = 1.5\n",
                {"test.toml", "spectral_radius", "1.5"});
    expectError(noTable + "[integrator]\nmethod = \"euler\"\n",
                {"test.toml", "method", "euler", "generalized-alpha", "rk-merson"});
    EXPECT_THROW(IntegrationOptions::forMethod("euler"), std::invalid_argument);
    // Steps end at the reports unless the file asks for interpolation; the
    // setting is the run's, kept when a method is named.
    EXPECT_FALSE(d.integration.interpolateReports);
    EXPECT_FALSE(rk.integration.interpolateReports);
    EXPECT_TRUE(parse(noTable + "[integrator]\ninterpolate_reports = true\nmethod = \"rk3\"\n")
                    .integration.interpolateReports);
    expectError(noTable + "[integrator]\ninterpolate_reports = 1\n",
                {"test.toml", "interpolate_reports"});
}

// onFinished runs after the CSV is written and before summary.json: what it
// adds to the result is in the summary; if it throws, the summary is still
// written (without its additions) and the exception reaches the caller.
TEST(Scenario, WhatOnFinishedAddsIsInTheSummary) {
    namespace fs = std::filesystem;
    const ScenarioSpec sp = parse(scenarioText());
    {
        ScenarioRun run(sp);
        ScenarioRunOptions o;
        o.outDir = scratch() + "/on-finished";
        bool csvWritten = false;
        o.onFinished = [&](ScenarioResult& r) {
            csvWritten = fs::exists(o.outDir + "/timeseries.csv");
            EXPECT_FALSE(fs::exists(o.outDir + "/summary.json"));
            r.render.frames = 7;
            r.render.contactSheet = "sheet.png";
        };
        fs::remove_all(o.outDir);
        const ScenarioResult res = run.run(o);
        ASSERT_TRUE(res.complete) << res.failure;
        EXPECT_TRUE(csvWritten);
        const nlohmann::json j = nlohmann::json::parse(readFile(o.outDir + "/summary.json"));
        EXPECT_EQ(j["frames"].get<int>(), 7);
        EXPECT_EQ(j["contact_sheet"].get<std::string>(), "sheet.png");
        EXPECT_EQ(res.render.frames.value(), 7);
    }
    {
        ScenarioRun run(sp);
        ScenarioRunOptions o;
        o.outDir = scratch() + "/on-finished-throws";
        fs::remove_all(o.outDir);
        o.onFinished = [](ScenarioResult& r) {
            r.render.frames = 3;
            throw std::runtime_error("ffmpeg failed");
        };
        EXPECT_THROW(run.run(o), std::runtime_error);
        const nlohmann::json j = nlohmann::json::parse(readFile(o.outDir + "/summary.json"));
        EXPECT_TRUE(j["complete"].get<bool>());
        EXPECT_EQ(j["frames"].get<int>(), 3);  // as it stood when the caller gave up
    }
}

// interpolate_reports = false ends a step at every report time (at least one
// step per report interval, every row a computed state); true lets the steps
// run past the reports (reports every millisecond: far fewer steps than rows). The two
// histories agree (both converged), and the summary says which was used.
TEST(Scenario, ReportsEndTheStepsOrAreInterpolated) {
    ScenarioSpec base = parse(scenarioText());
    base.fidelity = Fidelity::Rigid;
    base.duration_s = 2.0;
    base.reportInterval_s = 0.001;
    base.integration = ScenarioSpec().integration;
    std::vector<std::vector<double>> theta(2);
    ScenarioResult res[2];
    for (int k = 0; k < 2; ++k) {
        ScenarioSpec sp = base;
        sp.integration.interpolateReports = k == 1;
        ScenarioRun run(sp);
        ScenarioRunOptions o;
        o.outDir = scratch() + "/reports-" + std::to_string(k);
        res[k] = run.run(o);
        ASSERT_TRUE(res[k].complete) << res[k].failure;
        const nlohmann::json j = nlohmann::json::parse(readFile(o.outDir + "/summary.json"));
        EXPECT_EQ(j["interpolate_reports"].get<bool>(), k == 1);
        std::istringstream csv(readFile(o.outDir + "/timeseries.csv"));
        std::string line;
        std::getline(csv, line);  // comment
        std::getline(csv, line);  // header
        ASSERT_EQ(line.rfind("t_s,theta1_deg,theta2_deg,", 0), 0u) << line;
        while (std::getline(csv, line)) {
            std::istringstream in(line);
            std::string t, a1, a2;
            std::getline(in, t, ',');
            std::getline(in, a1, ',');
            std::getline(in, a2, ',');
            theta[size_t(k)].push_back(std::stod(a2));
        }
    }
    EXPECT_EQ(res[0].rows, 2001);
    EXPECT_EQ(res[1].rows, 2001);
    EXPECT_GE(res[0].steps, res[0].rows - 1);
    EXPECT_LT(res[1].steps, (res[1].rows - 1) / 2);
    ASSERT_EQ(theta[0].size(), theta[1].size());
    double peak = 0, worst = 0;
    for (size_t i = 0; i < theta[0].size(); ++i) {
        peak = std::max(peak, std::abs(theta[0][i]));
        worst = std::max(worst, std::abs(theta[0][i] - theta[1][i]));
    }
    EXPECT_GT(peak, 1.0);  // degrees: the fold moves
    EXPECT_LT(worst, 1e-4 * peak);
}

// The default integration against a converged one (RK-Merson at 1e-9) on a
// free, torque-driven fold of the nonlinear plate: the hinge angle and the
// tip's height agree to 0.1 % RMS of their peaks; the tip deflection, a
// fraction of a millimetre that no integrator at accuracy 1e-6 resolves to
// that level, to no worse than twice the error of RK-Merson 1e-6; and the
// energy balance of each run closes.
TEST(Scenario, DefaultIntegrationAgreesWithAConvergedRun) {
    ScenarioSpec base = parse(scenarioText());
    base.fidelity = Fidelity::Nonlinear;
    base.duration_s = 1.0;
    base.integration = ScenarioSpec().integration;  // the default
    ASSERT_EQ(base.integration.method, "auto");
    // 0: the default, 1: RK-Merson at the same accuracy, 2: the reference,
    // 3: generalized-alpha at the accuracy auto gives it (1e-6 / 100).
    std::vector<ScenarioSpec> specs(4, base);
    specs[1].integration = IntegrationOptions::forMethod("rk-merson");
    specs[2].integration = IntegrationOptions::forMethod("rk-merson");
    specs[2].integration.accuracy = 1e-9;
    specs[3].integration = IntegrationOptions::forMethod("generalized-alpha");
    specs[3].integration.accuracy = 1e-8;
    for (ScenarioSpec& sp : specs) sp.integration.interpolateReports = false;
    const std::vector<std::string> cols = {"theta2_deg", "tip_z_m", "w_tip_m"};
    std::vector<std::vector<std::vector<double>>> h(4, std::vector<std::vector<double>>(3));
    long realizations[4] = {0, 0, 0, 0};
    for (int k = 0; k < 4; ++k) {
        ScenarioRun run(specs[size_t(k)]);
        const std::string out = scratch() + "/default-integration-" + std::to_string(k);
        ScenarioRunOptions o;
        o.outDir = out;
        const ScenarioResult r = run.run(o);
        ASSERT_TRUE(r.complete) << r.failure;
        realizations[k] = r.realizations;
        EXPECT_LT(std::abs(r.energyResidual_J), (k == 0 || k == 3 ? 1e-5 : 1e-7) * r.energyScale_J)
            << k;
        if (k == 0) {  // summary.json says which method integrated which stretch
            const nlohmann::json j = nlohmann::json::parse(readFile(out + "/summary.json"));
            EXPECT_EQ(j["integrator"], "auto");
            const nlohmann::json& hist = j["method_history"];
            ASSERT_TRUE(hist.is_array());
            ASSERT_GE(hist.size(), 2u);  // at least the two probes
            EXPECT_EQ(hist[0]["method"], "rk-merson");
            EXPECT_EQ(hist[0]["start_s"].get<double>(), 0.0);
            EXPECT_NEAR(hist.back()["end_s"].get<double>(), 1.0, 1e-12);
            long steps = 0;
            for (size_t g = 0; g < hist.size(); ++g) {
                if (g > 0) EXPECT_EQ(hist[g]["start_s"], hist[g - 1]["end_s"]) << g;
                steps += hist[g]["steps"].get<long>();
            }
            EXPECT_EQ(steps, r.steps);
            EXPECT_EQ(j["method_switches"].get<int>(), r.methodSwitches);
            EXPECT_NE(j["method_summary"].get<std::string>().find("auto: rk-merson"),
                      std::string::npos);
        }
        std::istringstream csv(readFile(out + "/timeseries.csv"));
        std::string line;
        std::getline(csv, line);  // comment
        std::getline(csv, line);  // header
        std::vector<int> at;
        for (const std::string& c : cols) {
            int col = 0;
            for (size_t p = 0; p < line.find(c + ","); ++p) col += line[p] == ',';
            at.push_back(col);
        }
        while (std::getline(csv, line)) {
            std::vector<double> cells;
            std::istringstream in(line);
            std::string cell;
            while (std::getline(in, cell, ',')) cells.push_back(std::stod(cell));
            for (size_t c = 0; c < cols.size(); ++c)
                h[size_t(k)][c].push_back(cells[size_t(at[c])]);
        }
    }
    auto rmsError = [&](int k, size_t c) {
        const std::vector<double>&a = h[size_t(k)][c], &ref = h[2][c];  // 2: the reference
        EXPECT_EQ(a.size(), 101u);
        EXPECT_EQ(ref.size(), a.size());
        double peak = 0, sum = 0;
        for (size_t i = 0; i < a.size() && i < ref.size(); ++i) {
            peak = std::max(peak, std::abs(ref[i]));
            sum += (a[i] - ref[i]) * (a[i] - ref[i]);
        }
        EXPECT_GT(peak, 0.0);
        return std::sqrt(sum / double(a.size())) / peak;
    };
    for (size_t c = 0; c < 2; ++c) EXPECT_LT(rmsError(0, c), 1e-3) << cols[c];
    // auto's error lies between its two methods' (it runs one or the other),
    // and its cost is within 1.3x of the cheaper one.
    const double wAuto = rmsError(0, 2), wRk = rmsError(1, 2), wGa = rmsError(3, 2);
    EXPECT_LT(wAuto, 1.2 * std::max(wRk, wGa));
    std::printf(
        "[ integration ] default (auto): theta2 %.2g %%, tip height %.2g %%, w_tip %.2g %% RMS "
        "of the peak, %ld realizations; RK-Merson 1e-6: w_tip %.2g %%, %ld realizations; "
        "generalized-alpha 1e-8: w_tip %.2g %%, %ld realizations\n",
        100 * rmsError(0, 0), 100 * rmsError(0, 1), 100 * wAuto, realizations[0], 100 * wRk,
        realizations[1], 100 * wGa, realizations[3]);
    EXPECT_LT(double(realizations[0]), 1.3 * double(std::min(realizations[1], realizations[3])));
}

// The flagship (examples/scenarios/fold-0-40-0.toml) at a loose accuracy,
// 1e-3: fixed RK-Merson lets the outer plate's stiff top modes grow past
// their stability limit (its error estimate, an RMS over every state, does
// not see a few states grow) and the runner stops it on the energy balance;
// auto caps its RK-Merson steps at that limit (the stiffest |lambda| from
// generalized-alpha's Jacobian) and stays near the file's own converged run
// (generalized-alpha 1e-7, 0.02 % of the peak from RK-Merson 1e-9). Before the
// cap auto's answer here was 7.3 % RMS and 136 % at worst.
TEST(Scenario, AutoAtALooseAccuracyKeepsTheFlagshipsPlateStable) {
    const ScenarioSpec file = loadScenarioFile(kSource + "/examples/scenarios/fold-0-40-0.toml");
    auto tipHistory = [](const std::string& out) {
        std::istringstream csv(readFile(out + "/timeseries.csv"));
        std::string line;
        std::getline(csv, line);  // comment
        std::getline(csv, line);  // header
        int col = 0;
        for (size_t p = 0; p < line.find("w_tip_m,"); ++p) col += line[p] == ',';
        std::vector<double> w;
        while (std::getline(csv, line)) {
            std::istringstream in(line);
            std::string cell;
            for (int c = 0; c <= col; ++c) std::getline(in, cell, ',');
            w.push_back(std::stod(cell));
        }
        return w;
    };
    auto run = [&](const std::string& method, double accuracy, ScenarioResult& r) {
        ScenarioSpec sp = file;
        if (!method.empty()) {
            sp.integration = IntegrationOptions::forMethod(method);
            sp.integration.accuracy = accuracy;
            sp.integration.interpolateReports = file.integration.interpolateReports;
        }
        const std::string out = scratch() + "/loose-" + (method.empty() ? "file" : method);
        ScenarioRunOptions o;
        o.outDir = out;
        r = ScenarioRun(sp).run(o);
        return out;
    };
    ScenarioResult ref, rk, au;
    const std::vector<double> wRef = tipHistory(run("", 0, ref));
    ASSERT_TRUE(ref.complete) << ref.failure;
    run("rk-merson", 1e-3, rk);
    EXPECT_FALSE(rk.complete) << "fixed RK-Merson 1e-3 no longer fails here: the test shows nothing";
    EXPECT_NE(rk.failure.find("energy growing without bound"), std::string::npos) << rk.failure;
    const std::vector<double> w = tipHistory(run("auto", 1e-3, au));
    ASSERT_TRUE(au.complete) << au.failure;
    ASSERT_EQ(w.size(), wRef.size());
    double peak = 0, sum = 0, worst = 0;
    for (size_t i = 0; i < w.size(); ++i) {
        peak = std::max(peak, std::abs(wRef[i]));
        sum += (w[i] - wRef[i]) * (w[i] - wRef[i]);
        worst = std::max(worst, std::abs(w[i] - wRef[i]));
    }
    const double rms = std::sqrt(sum / double(w.size())) / peak;
    std::printf("[ integration ] flagship, auto 1e-3: w_tip %.3g %% RMS, %.3g %% at worst of the "
                "peak; RK-Merson 1e-3: %s\n         %s\n",
                100 * rms, 100 * worst / peak, rk.failure.substr(0, 60).c_str(),
                au.methodSummary.c_str());
    EXPECT_LT(rms, 1e-3);
    EXPECT_LT(worst / peak, 5e-3);
    EXPECT_LT(std::abs(au.energyResidual_J), 1e-3 * au.energyScale_J);
}

TEST(Scenario, InterruptedRunIsMarkedPartial) {
    const ScenarioSpec sp = parse(scenarioText());
    ScenarioRun run(sp);
    volatile std::sig_atomic_t flag = 1;
    ScenarioRunOptions o;
    o.outDir = scratch() + "/interrupted";
    o.control.stopFlag = &flag;
    const ScenarioResult r = run.run(o);
    EXPECT_FALSE(r.complete);
    EXPECT_NE(r.failure.find("interrupted"), std::string::npos);
    const std::string csv = readFile(o.outDir + "/timeseries.csv");
    EXPECT_EQ(csv.rfind("# partial: interrupted", 0), 0u) << csv.substr(0, 80);
    const nlohmann::json j = nlohmann::json::parse(readFile(o.outDir + "/summary.json"));
    EXPECT_FALSE(j["complete"].get<bool>());
}

// summary.json has one writer (ScenarioResult::toJson): the run writes it,
// and a caller that rendered the run rewrites it with the render outputs,
// whose keys appear only when set and after every key of the run.
TEST(Scenario, SummaryCarriesTheRenderOutputsWhenSet) {
    const ScenarioSpec sp = parse(scenarioText());
    ScenarioRun run(sp);
    ScenarioRunOptions o;
    o.outDir = scratch() + "/render-outputs";
    ScenarioResult r = run.run(o);
    ASSERT_TRUE(r.complete) << r.failure;
    const std::string written = readFile(o.outDir + "/summary.json");
    EXPECT_EQ(written, r.toJson(sp));
    const nlohmann::ordered_json plain = nlohmann::ordered_json::parse(written);
    for (const char* key : {"frames", "frames_folder", "video_mp4", "video_gif", "contact_sheet"})
        EXPECT_FALSE(plain.contains(key)) << key;

    r.render.frames = 21;
    r.render.framesFolder = o.outDir + "/frames";
    r.render.contactSheet = o.outDir + "/contact-sheet.png";
    r.writeSummary(o.outDir, sp);
    const nlohmann::ordered_json partial =
        nlohmann::ordered_json::parse(readFile(o.outDir + "/summary.json"));
    EXPECT_EQ(partial["frames"].get<int>(), 21);
    EXPECT_EQ(partial["frames_folder"].get<std::string>(), o.outDir + "/frames");
    EXPECT_EQ(partial["contact_sheet"].get<std::string>(), o.outDir + "/contact-sheet.png");
    EXPECT_FALSE(partial.contains("video_mp4"));  // no ffmpeg: no video keys
    EXPECT_FALSE(partial.contains("video_gif"));

    r.render.videoMp4 = o.outDir + "/wing.mp4";
    r.render.videoGif = o.outDir + "/wing.gif";
    r.writeSummary(o.outDir, sp);
    const nlohmann::ordered_json full =
        nlohmann::ordered_json::parse(readFile(o.outDir + "/summary.json"));
    std::vector<std::string> keys, expected;
    for (auto it = full.begin(); it != full.end(); ++it) keys.push_back(it.key());
    for (auto it = plain.begin(); it != plain.end(); ++it) expected.push_back(it.key());
    expected.insert(expected.end(),
                    {"frames", "frames_folder", "video_mp4", "video_gif", "contact_sheet"});
    EXPECT_EQ(keys, expected);
    EXPECT_EQ(full["video_mp4"].get<std::string>(), o.outDir + "/wing.mp4");
    EXPECT_EQ(full["video_gif"].get<std::string>(), o.outDir + "/wing.gif");
    for (auto it = plain.begin(); it != plain.end(); ++it) EXPECT_EQ(full[it.key()], it.value());
}

// summary.json names every attachment of the run with the file's values: a
// carried mass (wing file), a point load, a support and a spring (scenario
// file). The outer plate (fold hinge free, root locked, gravity, modal
// damping ratio 1) settles on a roller at its tip, so the support's final
// reaction is the static one of the moment balance about the fold axis:
// R x_S = g (m_plate x_c + m x_m) + P x_P (the damper-only spring exerts
// nothing at rest; lever arms from the fold axis, x in F).
TEST(Scenario, SummaryListsTheAttachmentsWithTheirParametersAndTheSupportsRecords) {
    const std::string wing = scratch() + "/attachments-wing.toml";
    std::ofstream(wing) << readFile(kModel)
                        << "\n[[outer.masses]]\nx_m = 0.15\ny_m = 0.1\nmass_kg = 0.05\n"
                           "offset_m = [0.01, 0.02, 0.0]\n"
                           "inertia_kg_m2 = [1e-5, 2e-5, 3e-5, 0, 0, 0]\n";
    const std::string file = scratch() + "/attachments.toml";
    std::ofstream(file)
        << "model = \"" << wing
        << "\"\nfidelity = \"linear\"\nmodes = 4\ndamping_ratio = 1.0\nduration_s = 0.3\n"
           "report_interval_s = 0.01\n"
           "[integrator]\nmethod = \"rk-merson\"\naccuracy = 1e-8\n"
           "[gravity]\nenabled = true\n"
           "[hinges.root]\nmode = \"locked\"\n[hinges.fold]\nmode = \"free\"\n"
           "[loads.point]\nx_m = 0.1\ny_m = 0.3\ndirection = [0, 0, 2]\nframe = \"plate\"\n"
           "kind = \"constant\"\namplitude_N = 0.2\nstart_s = 0.0\n"
           "[[supports]]\nx_m = 0.2\ny_m = 0.2\nkind = \"point-in-plane\"\non = \"ground\"\n"
           "normal = [0, 0, 1]\nheight_m = 0.0\n"
           "[[springs]]\nx_m = 0.2\ny_m = 0.35\nto = \"inner\"\nstation_m = [0.3, 0.35, 0.05]\n"
           "stiffness_N_m = 0.0\nrest_length_m = 0.0\ndamping_N_s_m = 0.2\n"
           "[frames]\nenabled = false\n";
    const ScenarioSpec sp = loadScenarioFile(file);
    ScenarioRun run(sp);
    ScenarioRunOptions o;
    o.outDir = scratch() + "/attachments";
    const ScenarioResult r = run.run(o);
    ASSERT_TRUE(r.complete) << r.failure;
    const nlohmann::json j = nlohmann::json::parse(readFile(o.outDir + "/summary.json"));
    ASSERT_TRUE(j.contains("attachments"));
    const nlohmann::json& a = j["attachments"];
    auto expectVec = [](const nlohmann::json& v, std::vector<double> want, const char* what) {
        ASSERT_EQ(v.size(), want.size()) << what;
        for (size_t i = 0; i < want.size(); ++i)
            EXPECT_DOUBLE_EQ(v[i].get<double>(), want[i]) << what;
    };

    ASSERT_EQ(a["carried_masses"].size(), 1u);
    const nlohmann::json& m = a["carried_masses"][0];
    EXPECT_DOUBLE_EQ(m["x_m"].get<double>(), 0.15);
    EXPECT_DOUBLE_EQ(m["y_m"].get<double>(), 0.1);
    EXPECT_DOUBLE_EQ(m["mass_kg"].get<double>(), 0.05);
    expectVec(m["offset_m"], {0.01, 0.02, 0.0}, "offset_m");
    expectVec(m["inertia_kg_m2"], {1e-5, 2e-5, 3e-5, 0, 0, 0}, "inertia_kg_m2");

    ASSERT_EQ(a["point_loads"].size(), 1u);
    const nlohmann::json& p = a["point_loads"][0];
    EXPECT_DOUBLE_EQ(p["x_m"].get<double>(), 0.1);
    EXPECT_DOUBLE_EQ(p["y_m"].get<double>(), 0.3);
    expectVec(p["direction"], {0, 0, 1}, "direction");  // the file's [0, 0, 2], as applied
    EXPECT_EQ(p["frame"].get<std::string>(), "plate");
    EXPECT_EQ(p["signal"]["kind"].get<std::string>(), "constant");
    EXPECT_DOUBLE_EQ(p["signal"]["amplitude_N"].get<double>(), 0.2);
    EXPECT_DOUBLE_EQ(p["signal"]["start_s"].get<double>(), 0.0);
    EXPECT_FALSE(p["signal"].contains("end_s"));  // never ends

    ASSERT_EQ(a["springs"].size(), 1u);
    const nlohmann::json& k = a["springs"][0];
    EXPECT_DOUBLE_EQ(k["x_m"].get<double>(), 0.2);
    EXPECT_DOUBLE_EQ(k["y_m"].get<double>(), 0.35);
    EXPECT_EQ(k["to"].get<std::string>(), "inner");
    expectVec(k["station_m"], {0.3, 0.35, 0.05}, "station_m");
    EXPECT_DOUBLE_EQ(k["stiffness_N_m"].get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(k["rest_length_m"].get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(k["damping_N_s_m"].get<double>(), 0.2);

    ASSERT_EQ(a["supports"].size(), 1u);
    const nlohmann::json& su = a["supports"][0];
    EXPECT_DOUBLE_EQ(su["x_m"].get<double>(), 0.2);
    EXPECT_DOUBLE_EQ(su["y_m"].get<double>(), 0.2);
    EXPECT_EQ(su["kind"].get<std::string>(), "point-in-plane");
    EXPECT_EQ(su["on"].get<std::string>(), "ground");
    expectVec(su["normal"], {0, 0, 1}, "normal");
    EXPECT_DOUBLE_EQ(su["height_m"].get<double>(), 0.0);
    EXPECT_FALSE(su.contains("station_m"));  // a ball's key
    EXPECT_EQ(su["equations"].get<int>(), 1);
    // What the run measured: the error stays at the constraint tolerance
    // (= the accuracy), and the settled reaction is the static one.
    const double maxError = su["max_position_error_m"].get<double>();
    EXPECT_GE(maxError, 0.0);
    EXPECT_LT(maxError, 1e-8);
    const double g = 9.81, mPlate = 0.2 * 0.4 * 0.002 * 1600;
    const double R = (g * (mPlate * 0.1 + 0.05 * 0.16) + 0.2 * 0.1) / 0.2;
    const nlohmann::json& fin = su["final_reaction_N"];
    ASSERT_EQ(fin.size(), 3u);
    EXPECT_NEAR(fin[2].get<double>() / R, 1.0, 1e-4) << fin.dump();
    EXPECT_NEAR(fin[0].get<double>(), 0.0, 1e-6 * R);  // the plane holds along Z only
    EXPECT_NEAR(fin[1].get<double>(), 0.0, 1e-6 * R);
    const double maxReaction = su["max_reaction_N"].get<double>();
    EXPECT_GE(maxReaction, std::abs(fin[2].get<double>()) * (1 - 1e-12));
    const double tMax = su["time_of_max_reaction_s"].get<double>();
    EXPECT_GE(tMax, 0.0);
    EXPECT_LE(tMax, 0.3 + 1e-12);
    ASSERT_EQ(r.supports.size(), 1u);
    EXPECT_EQ(maxReaction, r.supports[0].maxReaction_N);
    std::printf(
        "[ attachments ] support: max error %.3g m, max reaction %.5g N at %.3f s, final "
        "%.6g N (static %.6g N)\n",
        maxError, maxReaction, tMax, fin[2].get<double>(), R);

    // A run without attachments lists empty arrays.
    ScenarioRun bare(parse(scenarioText()));
    const ScenarioResult rb = bare.run({});
    const nlohmann::json jb = nlohmann::json::parse(rb.toJson(bare.getSpec()));
    for (const char* key : {"carried_masses", "point_loads", "supports", "springs"})
        EXPECT_TRUE(jb["attachments"][key].empty()) << key;
}

TEST(Scenario, NonFiniteStateStopsTheRunMarkedPartial) {
    ScenarioSpec sp = parse(scenarioText());
    // A torque that becomes infinite at t = 0.05 s (not writable in a file:
    // the reader refuses non-finite numbers).
    sp.hinges[1].torque.kind = TimeSignal::Kind::Constant;
    sp.hinges[1].torque.amplitude = std::numeric_limits<double>::infinity();
    sp.hinges[1].torque.start_s = 0.05;
    ScenarioRun run(sp);
    ScenarioRunOptions o;
    o.outDir = scratch() + "/nonfinite";
    const ScenarioResult r = run.run(o);
    EXPECT_FALSE(r.complete);
    EXPECT_LT(r.endTime_s, 0.1);
    std::printf("[ partial ] %s at t = %.4f s\n", r.failure.c_str(), r.endTime_s);
    const std::string csv = readFile(o.outDir + "/timeseries.csv");
    EXPECT_EQ(csv.rfind("# partial: ", 0), 0u) << csv.substr(0, 200);
    // No NaN or infinity reaches the data rows.
    std::istringstream lines(csv);
    std::string line;
    int dataRows = 0;
    while (std::getline(lines, line)) {
        if (line.empty() || line[0] == '#' || line[0] == 't') continue;
        ++dataRows;
        EXPECT_EQ(line.find("nan"), std::string::npos) << line;
        EXPECT_EQ(line.find("inf"), std::string::npos) << line;
    }
    EXPECT_GE(dataRows, 2) << r.failure << " at "
                           << r.endTime_s;  // what was computed before the failure is kept
    const nlohmann::json j = nlohmann::json::parse(readFile(o.outDir + "/summary.json"));
    EXPECT_FALSE(j["complete"].get<bool>());
    EXPECT_FALSE(j["failure"].get<std::string>().empty());
}

TEST(Scenario, CommandLineRunAndErrors) {
    const std::string cli = FLEXFOLD_CLI;
    const std::string file = scratch() + "/cli.toml";
    {
        std::ofstream f(file);
        f << scenarioText();
    }
    const std::string out = scratch() + "/cli-out";
    int rc = std::system((cli + " run " + file + " --out " + out +
                          " --fidelity nonlinear --no-render > " + scratch() + "/cli.log 2>&1")
                             .c_str());
    EXPECT_EQ(WEXITSTATUS(rc), 0) << readFile(scratch() + "/cli.log");
    EXPECT_TRUE(std::filesystem::exists(out + "/timeseries.csv"));
    const nlohmann::json j = nlohmann::json::parse(readFile(out + "/summary.json"));
    EXPECT_EQ(j["fidelity"].get<std::string>(), "nonlinear");
    EXPECT_EQ(j["energy"]["warning"].get<std::string>(), "");
    EXPECT_NE(readFile(scratch() + "/cli.log").find("100%"),
              std::string::npos);  // progress on stderr
    // An accurate run: no warning about its energy balance (RobustnessTest
    // has the run that gets one).
    EXPECT_EQ(readFile(scratch() + "/cli.log").find("energy balance"), std::string::npos)
        << readFile(scratch() + "/cli.log");

    {
        std::ofstream f(file);
        f << scenarioText("duraton_s = 1.0\n");
    }
    rc = std::system(
        (cli + " run " + file + " --out " + out + " --no-render > " + scratch() + "/cli2.log 2>&1")
            .c_str());
    EXPECT_EQ(WEXITSTATUS(rc), 2);
    EXPECT_NE(readFile(scratch() + "/cli2.log").find("did you mean 'duration_s'"),
              std::string::npos);
    rc = std::system(
        (cli + " run " + file + " --out " + out + " --fidelity stiff > /dev/null 2>&1").c_str());
    EXPECT_EQ(WEXITSTATUS(rc), 2);
}
