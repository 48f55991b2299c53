// SpinStudies: the Campbell and Kane spin-up drivers against independent
// values (beam theory: Southwell coefficients, the exact ω² − Ω² of the
// linear model, a quasi-static Galerkin solution of the rotating beam
// written here), their files and JSON reports, and the `flexfold campbell` / `flexfold spinup`
// subcommands (JSON parsed, bad arguments refused with exit code 2).
#include "flexfold/io/ModelFile.h"
#include "flexfold/references/KaneSpinup.h"
#include "flexfold/references/SpinupJson.h"
#include "flexfold/studies/Campbell.h"
#include "support/TestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

using flexfold::CampbellOptions;
using flexfold::CampbellResult;
using flexfold::Fidelity;
using flexfold::KaneBeam;
using flexfold::SpinAxis;
using flexfold::SpinupOptions;
using flexfold::SpinupResult;
using testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

using flexfold::test::readAll;
using flexfold::test::tempPath;

std::vector<std::vector<std::string>> readCsv(const std::string& path) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(readAll(path));
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> row;
        std::string cell;
        std::istringstream ls(line);
        while (std::getline(ls, cell, ',')) row.push_back(cell);
        if (!line.empty() && line.back() == ',') row.push_back("");
        rows.push_back(row);
    }
    return rows;
}

// A narrow plate (span/chord = 20), Poisson's ratio 0: a beam.
std::shared_ptr<const flexfold::PlateModel> narrowPlate() {
    flexfold::Material mat;
    mat.poissonRatio = 0;
    flexfold::PlateModelOptions opt;
    opt.spanwiseFunctions = 6;
    opt.chordwiseFunctions = 2;
    return std::make_shared<flexfold::PlateModel>(flexfold::Planform::rectangle(1.0, 0.05), mat,
                                                  opt);
}

}  // namespace

// ------------------------------------------------------------- Campbell ----

TEST(SpinStudies, CampbellSlopesAreTheBeamValues) {
    auto model = narrowPlate();
    CampbellOptions o;
    o.maxSpinRatio = 0.3;
    o.numPoints = 4;
    o.numModes = 4;
    o.axis = SpinAxis::HingeLine;
    o.fidelities = {Fidelity::Linear, Fidelity::Nonlinear};
    int calls = 0;
    o.control.onProgress = [&](const flexfold::ProgressReport& p) {
        ++calls;
        EXPECT_EQ(p.task, "campbell");
        EXPECT_EQ(int(p.done), calls);
        EXPECT_EQ(int(p.total), 8);
    };
    const CampbellResult hinge = flexfold::runCampbell(model, o);
    EXPECT_EQ(calls, 8);
    ASSERT_EQ(hinge.curves.size(), 2u);
    ASSERT_EQ(hinge.spinRate_rad_s.size(), 4u);
    const double w0 = model->getNaturalFrequency_rad_s(0);
    EXPECT_DOUBLE_EQ(hinge.omega0_rad_s, w0);
    EXPECT_DOUBLE_EQ(hinge.spinRate_rad_s[0], 0.0);
    EXPECT_NEAR(hinge.spinRate_rad_s[3], 0.3 * w0, 1e-12 * w0);
    // At rest the frequencies are the Ritz frequencies (both fidelities).
    for (const auto& c : hinge.curves)
        for (int k = 0; k < 2; ++k)
            EXPECT_NEAR(c.frequencies_Hz[0].at(k) / model->getNaturalFrequency_Hz(k), 1.0, 1e-6);
    // Beam theory: in-plane bending of a spinning cantilever, d(ω1²)/d(Ω²) =
    // 1.193 (Southwell) − 1 (the in-plane centrifugal softening) = 0.193;
    // without foreshortening only the −1 remains.
    EXPECT_NEAR(flexfold::calcStiffeningSlope(hinge, 0), -1.0, 0.02);
    EXPECT_NEAR(flexfold::calcStiffeningSlope(hinge, 1), 0.193, 0.02 * 0.193);

    o.axis = SpinAxis::PlateNormal;
    o.fidelities = {Fidelity::Nonlinear};
    o.control.onProgress = nullptr;
    const CampbellResult normal = flexfold::runCampbell(model, o);
    EXPECT_NEAR(flexfold::calcStiffeningSlope(normal, 0), 1.193, 0.02 * 1.193);

    // The CSV holds exactly these arrays.
    const std::string csv = tempPath("campbell.csv");
    flexfold::writeCampbellCsv(hinge, csv);
    const auto rows = readCsv(csv);
    ASSERT_EQ(rows.size(), 5u);
    ASSERT_GE(rows[0].size(), 6u);
    EXPECT_EQ(rows[0][0], "spin_rad_s");
    EXPECT_EQ(rows[0][1], "spin_ratio");
    EXPECT_EQ(rows[0][2], "linear_max_growth_1_s");
    EXPECT_EQ(rows[0][3], "linear_f1_Hz");
    EXPECT_EQ(rows[0][4], "linear_growth1_1_s");
    const int nr = int(hinge.curves[0].frequencies_Hz[0].size());
    const int nonlinearF1 = 2 + (1 + 2 * nr) + 1;
    ASSERT_EQ(int(rows[0].size()), 2 + 2 * (1 + 2 * nr));
    EXPECT_EQ(rows[0][nonlinearF1], "nonlinear_f1_Hz");
    for (int i = 0; i < 4; ++i) {
        ASSERT_EQ(rows[i + 1].size(), rows[0].size()) << "row " << i;
        EXPECT_NEAR(std::stod(rows[i + 1][0]), hinge.spinRate_rad_s[i], 1e-9 * w0);
        EXPECT_NEAR(std::stod(rows[i + 1][1]), hinge.spinRate_rad_s[i] / w0, 1e-9);
        EXPECT_NEAR(std::stod(rows[i + 1][3]), hinge.curves[0].frequencies_Hz[i][0],
                    1e-9 * hinge.curves[0].frequencies_Hz[i][0]);
        EXPECT_NEAR(std::stod(rows[i + 1][nonlinearF1]), hinge.curves[1].frequencies_Hz[i][0],
                    1e-9 * hinge.curves[1].frequencies_Hz[i][0]);
    }
    std::remove(csv.c_str());
}

TEST(SpinStudies, CampbellLinearModelLosesStabilityAboveOmega0AboutTheHingeLine) {
    auto model = narrowPlate();
    CampbellOptions o;
    o.maxSpinRatio = 2;
    o.numPoints = 3;  // Ω = 0, ω0, 2ω0
    o.numModes = 3;
    o.fidelities = {Fidelity::Linear, Fidelity::Nonlinear};
    const CampbellResult r = flexfold::runCampbell(model, o);
    const double w0 = r.omega0_rad_s;
    // Without foreshortening the rotating-frame equations are η̈ + (ω_i² − Ω²) η = 0
    // exactly: at Ω = 2ω0 the first root is real, λ = √3 ω0, frequency 0.
    const auto& lin = r.curves[0];
    EXPECT_EQ(lin.frequencies_Hz[2][0], 0.0);
    EXPECT_NEAR(lin.growthRate_1_s[2][0] / (std::sqrt(3.0) * w0), 1.0, 1e-4);
    const double w2 = model->getNaturalFrequency_rad_s(1);
    EXPECT_NEAR(2 * kPi * lin.frequencies_Hz[2][1] / std::sqrt(w2 * w2 - 4 * w0 * w0), 1.0, 1e-4);
    // The nonlinear model stays stable and stiffer than at rest.
    const auto& nl = r.curves[1];
    for (int i = 0; i < 3; ++i) {
        EXPECT_GT(nl.frequencies_Hz[i][0], 0.0);
        for (double g : nl.growthRate_1_s[i]) EXPECT_LT(g, 1e-3 * w0);
    }
    EXPECT_GT(nl.frequencies_Hz[2][0], nl.frequencies_Hz[0][0] * 1.05);
}

// The README's Campbell table: the paper's Section 3 outer plate
// (examples/models/section3-outer-plate.toml) spinning about its hinge line,
// 6 modes, at Ω/ω0 = 0, 0.5, ..., 3 (`flexfold campbell
// examples/models/section3-outer-plate.toml --points 7`), every cell to the
// digits printed there (half a unit of the third decimal). Prints the table.
TEST(SpinStudies, CampbellTableOfTheReadme) {
    const flexfold::PlateModelSpec spec = flexfold::loadPlateModelFile(
        std::string(FLEXFOLD_SOURCE_DIR) + "/examples/models/section3-outer-plate.toml");
    const auto model =
        std::make_shared<flexfold::PlateModel>(spec.planform, spec.material, spec.options);
    CampbellOptions o;
    o.axis = SpinAxis::HingeLine;
    o.fidelities = {Fidelity::Linear, Fidelity::Nonlinear};
    o.maxSpinRatio = 3;
    o.numPoints = 7;
    o.numModes = 6;
    const CampbellResult r = flexfold::runCampbell(model, o);  // no progress callback
    EXPECT_TRUE(r.complete) << r.stopReason;
    ASSERT_EQ(r.curves.size(), 2u);
    ASSERT_EQ(r.spinRate_rad_s.size(), 7u);
    // README: one row per (fidelity, root); kUnstable: a real root with
    // growth > 0 (frequency 0); kNeutral: Ω = ω0 exactly, the root at 0.
    constexpr double kUnstable = -1, kNeutral = -2;
    struct Row {
        const char* name;
        int curve, root;
        double f[7];
    };
    const Row rows[] = {
        {"linear f1", 0, 0, {21.030, 18.212, kNeutral, kUnstable, kUnstable, kUnstable, kUnstable}},
        {"linear f2", 0, 1, {32.220, 30.456, 24.411, 6.563, kUnstable, kUnstable, kUnstable}},
        {"nonlinear f1", 1, 0, {21.030, 21.531, 22.890, 24.813, 27.047, 29.454, 31.972}},
        {"nonlinear f2", 1, 1, {32.220, 32.467, 33.176, 34.270, 35.669, 37.310, 39.149}},
    };
    const double halfUnit = 0.5e-3 * (1 + 1e-9);
    std::printf("| Omega/omega0 | 0 | 0.5 | 1.0 | 1.5 | 2.0 | 2.5 | 3.0 |\n");
    for (const Row& row : rows) {
        std::printf("| %s |", row.name);
        for (int i = 0; i < 7; ++i) {
            const double f =
                r.curves[size_t(row.curve)].frequencies_Hz[size_t(i)].at(size_t(row.root));
            const double g =
                r.curves[size_t(row.curve)].growthRate_1_s[size_t(i)].at(size_t(row.root));
            if (f == 0 && g > 0)
                std::printf(" unstable (growth %.0f /s) |", g);
            else
                std::printf(" %.3f |", f);
            const std::string at = std::string(row.name) + " at ratio " + std::to_string(0.5 * i);
            if (row.f[i] == kUnstable) {
                EXPECT_EQ(f, 0.0) << at;
                EXPECT_GT(g, 1.0) << at;
            } else if (row.f[i] == kNeutral) {
                EXPECT_LT(f, halfUnit) << at;  // printed 0.000
                EXPECT_LT(std::abs(g), 1e-2 * r.omega0_rad_s) << at;
            } else {
                EXPECT_NEAR(f, row.f[i], halfUnit) << at;
                EXPECT_LT(g, 1e-6 * r.omega0_rad_s) << at;
            }
        }
        std::printf("\n");
    }
}

TEST(SpinStudies, CampbellRefusesBadOptions) {
    auto model = narrowPlate();
    CampbellOptions o;
    o.maxSpinRatio = -1;
    EXPECT_THAT([&] { flexfold::runCampbell(model, o); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("-1")));
    o = CampbellOptions();
    o.numPoints = 1;
    EXPECT_THAT([&] { flexfold::runCampbell(model, o); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("number of points 1")));
    o = CampbellOptions();
    o.fidelities = {Fidelity::Rigid};
    EXPECT_THAT([&] { flexfold::runCampbell(model, o); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("rigid")));
    o = CampbellOptions();
    o.numModes = 2;
    EXPECT_THAT([&] { flexfold::runCampbell(model, o); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("numModes = 2")));
    o.numModes = 99;
    o.fidelities = {Fidelity::Linear};
    EXPECT_THAT([&] { flexfold::runCampbell(model, o); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("numModes = 99")));
    EXPECT_THROW(flexfold::spinAxisFromString("diagonal"), std::invalid_argument);
    // A NaN ratio selected every point (every comparison false).
    flexfold::CampbellResult r;
    r.curves.resize(1);
    for (double bad : {std::nan(""), 0.0, -0.3})
        EXPECT_THAT([&] { flexfold::calcStiffeningSlope(r, 0, bad); },
                    testing::ThrowsMessage<std::invalid_argument>(
                        HasSubstr("calcStiffeningSlope: maxRatio = ")));
    EXPECT_THAT(
        [&] { flexfold::plotCampbell(r, "never.csv", "never.png", 0); },
        testing::ThrowsMessage<std::invalid_argument>(HasSubstr("plotCampbell: numRoots = 0")));
}

TEST(SpinStudies, CampbellResultJsonHoldsTheResultAndTheFiles) {
    CampbellResult r;
    r.axis = SpinAxis::PlateNormal;
    r.omega0_rad_s = 10;
    r.spinRate_rad_s = {0, 1, 2};
    flexfold::CampbellCurve c;
    c.fidelity = Fidelity::Nonlinear;
    c.frequencies_Hz = {{1.5, 4}, {1.6, 4.1}, {1.7, 4.2}};
    c.growthRate_1_s = {{0, 0}, {0, NAN}, {0, 0}};
    r.curves = {c};
    CampbellOptions o;
    o.fidelities = {Fidelity::Nonlinear};
    flexfold::CsvPlotFiles files;
    files.csvPath = "/out/campbell.csv";
    files.pngPath = "/out/campbell.png";
    files.plot.message = "gnuplot not found";
    const nlohmann::json j =
        nlohmann::json::parse(flexfold::campbellResultJson(r, o, "plate.toml", files));
    EXPECT_EQ(j.at("model_file"), "plate.toml");
    EXPECT_EQ(j.at("axis"), "normal");
    EXPECT_EQ(j.at("fidelity"), "nonlinear");
    EXPECT_EQ(j.at("omega0_rad_s").get<double>(), 10);
    EXPECT_EQ(j.at("omega_rad_s").get<std::vector<double>>(), r.spinRate_rad_s);
    ASSERT_EQ(j.at("curves").size(), 1u);
    const nlohmann::json& cj = j.at("curves")[0];
    EXPECT_EQ(cj.at("fidelity"), "nonlinear");
    EXPECT_EQ(cj.at("frequencies_Hz")[2][1].get<double>(), 4.2);
    EXPECT_TRUE(cj.at("growth_rate_1_s")[1][1].is_null());  // non-finite: null
    // Ω = 1 rad/s is within 0.3 ω0: the curve has its stiffening slope.
    EXPECT_DOUBLE_EQ(cj.at("stiffening_slope").get<double>(), flexfold::calcStiffeningSlope(r, 0));
    // One curve: its frequencies also at the top.
    EXPECT_EQ(j.at("frequencies_Hz"), cj.at("frequencies_Hz"));
    EXPECT_EQ(j.at("growth_rate_1_s"), cj.at("growth_rate_1_s"));
    EXPECT_EQ(j.at("csv"), "/out/campbell.csv");
    EXPECT_TRUE(j.at("plot").is_null());  // not drawn
    EXPECT_EQ(j.at("plot_message"), "gnuplot not found");

    // Two fidelities, points beyond 0.3 ω0: "all", no top-level frequencies
    // and no slope; a drawn plot is named.
    r.spinRate_rad_s = {0, 5, 10};
    flexfold::CampbellCurve lin = c;
    lin.fidelity = Fidelity::Linear;
    r.curves = {lin, c};
    o.fidelities = {Fidelity::Linear, Fidelity::Nonlinear};
    files.plot.written = true;
    const nlohmann::json k =
        nlohmann::json::parse(flexfold::campbellResultJson(r, o, "plate.toml", files));
    EXPECT_EQ(k.at("fidelity"), "all");
    ASSERT_EQ(k.at("curves").size(), 2u);
    EXPECT_EQ(k.at("curves")[0].at("fidelity"), "linear");
    EXPECT_FALSE(k.at("curves")[0].contains("stiffening_slope"));
    EXPECT_FALSE(k.contains("frequencies_Hz"));
    EXPECT_EQ(k.at("plot"), "/out/campbell.png");
}

// -------------------------------------------------------------- spin-up ----

TEST(SpinStudies, SpinupProfileIsKanesAndItsDerivativesAreExact) {
    flexfold::SpinupProfile p;
    p.finalRate_rad_s = 6;
    p.spinupTime_s = 15;
    EXPECT_NEAR(p.angle(15), 6 * 7.5, 1e-12);  // Ωs Ts / 2
    EXPECT_NEAR(p.angle(15 - 1e-9), p.angle(15 + 1e-9), 1e-7);
    EXPECT_NEAR(p.rate(15), 6, 1e-12);
    EXPECT_NEAR(p.acceleration(7.5), 2 * 6 / 15.0, 1e-12);  // peak 2 Ωs / Ts
    EXPECT_NEAR(p.angle(20), 6 * (20 - 7.5), 1e-12);
    const double h = 1e-5;
    for (double t : {0.3, 4.0, 9.9, 14.7, 17.0}) {
        EXPECT_NEAR((p.angle(t + h) - p.angle(t - h)) / (2 * h), p.rate(t), 1e-7) << t;
        EXPECT_NEAR((p.rate(t + h) - p.rate(t - h)) / (2 * h), p.acceleration(t), 1e-7) << t;
    }
}

TEST(SpinStudies, KaneBeamPlateIsTheEulerBernoulliBeam) {
    const KaneBeam beam;
    auto model = beam.makePlateModel();
    const auto& mat = model->getMaterial();
    EXPECT_NEAR(mat.youngsModulus_Pa, 1.68e12, 1e-3 * 1.68e12);
    EXPECT_NEAR(mat.density_kg_m3, 1200, 1e-9);
    EXPECT_NEAR(mat.flexuralRigidity() * beam.chord_m, 1.4e4, 1e-8 * 1.4e4);
    EXPECT_NEAR(mat.arealDensity() * beam.chord_m, 1.2, 1e-12);
    // Cantilever: ω_i = β_i² sqrt(EI/(m L⁴)), β_i L = 1.8751, 4.6941, 7.8548.
    const double s = std::sqrt(1.4e4 / (1.2 * 1e4));
    const double beta[] = {1.875104, 4.694091, 7.854757};
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(model->getNaturalFrequency_rad_s(i) / (beta[i] * beta[i] * s), 1.0, 1e-5) << i;
    KaneBeam bad;
    bad.chord_m = 0;
    EXPECT_THAT([&] { bad.makePlateModel(); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("chord_m = 0")));
}

namespace {
// Quasi-static in-plane deflection of the spinning beam (rotating frame):
//   EI w'''' − (T w')' − m Ω² w = −m α x,  T = m Ω² (L² − x²)/2,
// clamped at the hub, free at the tip; Galerkin with w = Σ c_k (x/L)^(k+2),
// all integrals in closed form. Independent of the plate model's code.
double quasiStaticTipDeflection(double EI, double m, double L, double Omega, double alpha) {
    const int K = 10;
    Eigen::MatrixXd A(K, K);
    Eigen::VectorXd b(K);
    for (int k = 0; k < K; ++k) {
        b[k] = -m * alpha * L * L / (k + 4);
        for (int j = 0; j < K; ++j) {
            const double p = k + j;
            A(k, j) =
                EI / (L * L * L) * (k + 2) * (k + 1) * (j + 2) * (j + 1) / (p + 1) +
                0.5 * m * Omega * Omega * L * (k + 2) * (j + 2) * (1 / (p + 3) - 1 / (p + 5)) -
                m * Omega * Omega * L / (p + 5);
        }
    }
    return A.fullPivLu().solve(b).sum();
}
}  // namespace

TEST(SpinStudies, NonlinearSpinupStaysBoundedAndFollowsTheQuasiStaticDeflection) {
    SpinupOptions o;
    o.profile.finalRate_rad_s = 6;
    o.fidelity = Fidelity::Nonlinear;
    o.numModes = 4;
    o.duration_s = 20;
    o.reportInterval_s = 0.05;
    const SpinupResult r = flexfold::runSpinup(o);
    ASSERT_FALSE(r.diverged) << r.stopReason;
    EXPECT_NEAR(r.endTime_s, 20, 1e-9);
    EXPECT_EQ(r.history.size(), 401u);
    EXPECT_GT(r.numSteps, 0);
    // Bounded: the tip lags by about 6% of the length at most (Kane et al.'s
    // Fig. for Ωs = 6 rad/s dips to about −0.55 m near t = 7 s).
    EXPECT_LT(std::abs(r.minTipDeflection_m), 0.7);
    EXPECT_GT(std::abs(r.minTipDeflection_m), 0.4);
    EXPECT_GT(r.timeOfMin_s, 5.0);
    EXPECT_LT(r.timeOfMin_s, 9.0);
    // The load period (15 s) is ten times the beam's first period, so the
    // response follows the quasi-static deflection; at t = Ts/2: Ω = Ωs/2,
    // α = 2Ωs/Ts.
    const double wqs = quasiStaticTipDeflection(1.4e4, 1.2, 10, 3.0, 0.8);
    double wMid = 0;
    for (const auto& s : r.history)
        if (std::abs(s.t_s - 7.5) < 1e-9) wMid = s.tipDeflection_m;
    // The README: quasi-static -0.5595 m, simulated -0.5610 m (4 digits each).
    std::printf("spin-up at Ts/2: simulated %.4f m, quasi-static %.4f m\n", wMid, wqs);
    EXPECT_NEAR(wqs, -0.5595, 0.5e-4);
    EXPECT_NEAR(wMid, -0.5610, 0.5e-4);
    EXPECT_NEAR(wMid / wqs, 1.0, 0.005)
        << "simulated " << wMid << " m, quasi-static " << wqs << " m";
    // At the end of the spin-up α = 0: the quasi-static deflection is 0, and
    // what remains is a small free vibration about the steady spin.
    EXPECT_LT(std::abs(r.tipDeflectionAtSpinupEnd_m), 0.02 * std::abs(r.minTipDeflection_m));
    for (const auto& s : r.history) {
        if (s.t_s > 15) EXPECT_LT(std::abs(s.tipDeflection_m), 0.02) << "t = " << s.t_s;
    }
    // The hub follows the prescribed schedule.
    EXPECT_NEAR(r.history.back().hubAngle_rad, o.profile.angle(20), 1e-9);
    EXPECT_NEAR(r.history.back().hubRate_rad_s, 6, 1e-9);
}

// The README's Kane-Ryan-Banerjee table (`flexfold spinup --omega-s W
// --modes N`: report interval 0.01 s, accuracy 1e-6): the minimum tip
// deflection for 3, 4 and 6 modes to the five decimals printed, its time
// (every mode count) and the maximum (3 modes) to the digits printed, the
// spread of 3 and 4 modes about 6 (the "converged to 0.12 %" figure), and
// the time at which the linear fidelity diverges (3 modes) to the tenth of
// a second.
TEST(SpinStudies, KaneSpinupTableOfTheReadme) {
    struct Row {
        double omegaS;
        double minTip[3];  // 3, 4, 6 modes
        double timeOfMin, maxTip, maxTipHalfUnit, linearDivergence;
    };
    const Row rows[] = {{4, {-0.40080, -0.40077, -0.40080}, 6.95, 0.00405, 0.5e-5, 13.4},
                        {6, {-0.57591, -0.57588, -0.57601}, 6.77, 0.0038, 0.5e-4, 9.2},
                        {10, {-0.86588, -0.86610, -0.86686}, 6.47, 0.0065, 0.5e-4, 7.1}};
    const int modes[3] = {3, 4, 6};
    double spread = 0;
    for (const Row& row : rows) {
        double minTip[3];
        for (int k = 0; k < 3; ++k) {
            SpinupOptions o;
            o.profile.finalRate_rad_s = row.omegaS;
            o.fidelity = Fidelity::Nonlinear;
            o.numModes = modes[k];
            const SpinupResult r = flexfold::runSpinup(o);
            ASSERT_FALSE(r.diverged) << r.stopReason;
            minTip[k] = r.minTipDeflection_m;
            std::printf(
                "Kane spin-up Omega_s = %g, %d modes: min tip %.5f m at %.2f s, max tip %.5f m\n",
                row.omegaS, modes[k], r.minTipDeflection_m, r.timeOfMin_s, r.maxTipDeflection_m);
            EXPECT_NEAR(r.minTipDeflection_m, row.minTip[k], 0.5e-5 * (1 + 1e-6))
                << "Omega_s " << row.omegaS << ", " << modes[k] << " modes";
            EXPECT_NEAR(r.timeOfMin_s, row.timeOfMin, 0.005 + 1e-9)
                << "Omega_s " << row.omegaS << ", " << modes[k] << " modes";
            if (modes[k] == 3)
                EXPECT_NEAR(r.maxTipDeflection_m, row.maxTip, row.maxTipHalfUnit * (1 + 1e-6))
                    << "Omega_s " << row.omegaS;
        }
        for (int k = 0; k < 2; ++k) spread = std::max(spread, std::abs(minTip[k] / minTip[2] - 1));
        SpinupOptions o;
        o.profile.finalRate_rad_s = row.omegaS;
        o.fidelity = Fidelity::Linear;
        o.numModes = 3;
        const SpinupResult lin = flexfold::runSpinup(o);
        std::printf("Kane spin-up Omega_s = %g, linear 3 modes: |tip| > L at t = %.2f s\n",
                    row.omegaS, lin.endTime_s);
        EXPECT_TRUE(lin.diverged);
        EXPECT_NEAR(lin.endTime_s, row.linearDivergence, 0.05 + 1e-9) << "Omega_s " << row.omegaS;
    }
    std::printf("Kane spin-up: 3 and 4 modes within %.3f %% of 6 modes\n", 100 * spread);
    EXPECT_LT(spread, 1.25e-3);
}

// The spin-up with generalized-alpha (rho_inf 0.8) against RK-Merson at 1e-8,
// an independent integrator that is converged here (its 1e-6 and 1e-10
// histories agree to 1e-5 of the peak): at accuracy 1e-6 the tip history
// agrees within 0.1 % of the peak, RMS over the reports (measured 0.035 %),
// in fewer steps (measured 646 against 1199 for RK-Merson at 1e-6). The
// error falls at the method's order: the local error ~h³ is held at the
// accuracy, so the global error ~h² falls by 10^(2/3) = 4.6 per decade
// (measured 4.3 from 1e-6 to 1e-7). The linear model diverges at the same
// time (9.17 s, LinearSpinupDivergesAndStopsCleanly).
TEST(SpinStudies, GeneralizedAlphaSpinupAgreesWithRungeKuttaMerson) {
    SpinupOptions o;
    o.profile.finalRate_rad_s = 6;
    o.fidelity = Fidelity::Nonlinear;
    o.numModes = 4;
    ASSERT_EQ(o.integration.method, "rk-merson") << "the default (KaneSpinupTableOfTheReadme)";
    const SpinupResult rk6 = flexfold::runSpinup(o);
    o.integration.accuracy = 1e-8;
    const SpinupResult ref = flexfold::runSpinup(o);
    ASSERT_FALSE(ref.diverged) << ref.stopReason;
    double peak = 0;
    for (const auto& s : ref.history) peak = std::max(peak, std::abs(s.tipDeflection_m));
    auto rmsError = [&](const SpinupResult& r) {
        EXPECT_EQ(r.history.size(), ref.history.size());
        double sum = 0;
        for (size_t k = 0; k < ref.history.size(); ++k) {
            EXPECT_NEAR(r.history[k].t_s, ref.history[k].t_s, 1e-12);
            const double d = r.history[k].tipDeflection_m - ref.history[k].tipDeflection_m;
            sum += d * d;
        }
        return std::sqrt(sum / double(ref.history.size())) / peak;
    };
    EXPECT_LT(rmsError(rk6), 1e-5);
    o.integration = flexfold::IntegrationOptions::forMethod("generalized-alpha");
    ASSERT_EQ(o.integration.spectralRadius, 0.8);
    const SpinupResult ga6 = flexfold::runSpinup(o);
    o.integration.accuracy = 1e-7;
    const SpinupResult ga7 = flexfold::runSpinup(o);
    ASSERT_FALSE(ga6.diverged || ga7.diverged) << ga6.stopReason << ga7.stopReason;
    const double e6 = rmsError(ga6), e7 = rmsError(ga7);
    std::printf(
        "spin-up, generalized-alpha against RK-Merson 1e-8: RMS %.4f %% of the peak at 1e-6 "
        "(%d steps; RK-Merson 1e-6: %d), %.4f %% at 1e-7 (%d steps)\n",
        100 * e6, ga6.numSteps, rk6.numSteps, 100 * e7, ga7.numSteps);
    EXPECT_LT(e6, 1e-3);
    EXPECT_LT(ga6.numSteps, rk6.numSteps);
    EXPECT_GT(e6 / e7, 3.0);
    EXPECT_LT(e6 / e7, 6.5);
    EXPECT_NEAR(ga6.timeOfMin_s, ref.timeOfMin_s, 0.0105);

    o.integration.accuracy = 1e-6;
    o.fidelity = Fidelity::Linear;
    o.numModes = 3;
    const SpinupResult lin = flexfold::runSpinup(o);
    EXPECT_TRUE(lin.diverged);
    EXPECT_NEAR(lin.endTime_s, 9.17, 0.05);
}

TEST(SpinStudies, LinearSpinupDivergesAndStopsCleanly) {
    SpinupOptions o;
    o.profile.finalRate_rad_s = 6;
    o.fidelity = Fidelity::Linear;
    o.numModes = 3;
    o.reportInterval_s = 0.05;
    const SpinupResult r = flexfold::runSpinup(o);
    EXPECT_TRUE(r.diverged);
    EXPECT_THAT(r.stopReason, HasSubstr("exceeds the beam length"));
    EXPECT_LT(r.endTime_s, 20);
    // It diverges after Ω passes ω1 ≈ 3.8 rad/s (t ≈ 8.5 s for Ωs = 6): |tip| > L
    // at 9.17 s, seen at the next report (KaneSpinupTableOfTheReadme holds the
    // README's 9.2 s).
    EXPECT_NEAR(r.endTime_s, 9.17, 0.05);
    EXPECT_LT(r.minTipDeflection_m, -10.0);
    EXPECT_NEAR(r.history.back().t_s, r.endTime_s, 1e-12);
    // The CSV is complete up to the stop.
    const std::string csv = tempPath("spinup.csv");
    flexfold::writeSpinupCsv(r, csv);
    const auto rows = readCsv(csv);
    ASSERT_EQ(rows.size(), r.history.size() + 1);
    EXPECT_EQ(rows[0], (std::vector<std::string>{"t_s", "tip_deflection_m", "hub_angle_rad",
                                                 "hub_rate_rad_s"}));
    ASSERT_EQ(rows.back().size(), 4u);
    EXPECT_NEAR(std::stod(rows.back()[0]), r.endTime_s, 1e-9);
    EXPECT_NEAR(std::stod(rows.back()[1]), r.history.back().tipDeflection_m, 1e-9);
    std::remove(csv.c_str());
}

TEST(SpinStudies, SpinupRefusesBadOptions) {
    auto refuses = [](const SpinupOptions& o, const std::string& what) {
        EXPECT_THAT([&] { flexfold::runSpinup(o); },
                    testing::ThrowsMessage<std::invalid_argument>(HasSubstr(what)));
    };
    SpinupOptions o;
    o.profile.finalRate_rad_s = -4;
    refuses(o, "Omega_s = -4");
    o = SpinupOptions();
    o.duration_s = 0;
    refuses(o, "duration 0 s");
    o = SpinupOptions();
    o.fidelity = Fidelity::Rigid;
    refuses(o, "rigid");
    o = SpinupOptions();
    o.numModes = 2;
    refuses(o, "numModes = 2");
    o = SpinupOptions();
    o.reportInterval_s = 30;
    refuses(o, "report interval 30");
    o = SpinupOptions();
    o.integration.method = "leapfrog";
    refuses(o, "spin-up: integration method 'leapfrog' is not one of auto, rk-merson");
    o = SpinupOptions();
    o.integration.accuracy = 0.5;
    refuses(o, "spin-up: the integration accuracy 0.5 is outside the allowed range (0, 0.1]");
    o = SpinupOptions();
    o.integration = flexfold::IntegrationOptions::forMethod("generalized-alpha");
    o.integration.spectralRadius = 1.5;
    refuses(o, "spin-up: spectral radius rho_inf = 1.5 is outside [0, 1]");
    o = SpinupOptions();
    o.accuracy = 0;
    refuses(o, "spin-up: the direct model's integrator accuracy 0 is outside");
}

TEST(SpinStudies, SpinupResultJsonHoldsTheOptionsTheResultAndTheFiles) {
    SpinupOptions o;
    o.profile.finalRate_rad_s = 4;
    o.profile.spinupTime_s = 10;
    o.fidelity = Fidelity::Linear;
    o.numModes = 3;
    o.duration_s = 12;
    SpinupResult r;
    r.history.resize(7);
    r.minTipDeflection_m = -0.25;
    r.timeOfMin_s = 3;
    r.maxTipDeflection_m = NAN;
    r.timeOfMax_s = 4;
    r.tipDeflectionAtSpinupEnd_m = -0.1;
    r.diverged = true;
    r.endTime_s = 9;  // before Ts
    r.stopReason = "tip deflection exceeds the beam length";
    r.numSteps = 123;
    r.firstFrequency_rad_s = 3.5;
    flexfold::CsvPlotFiles files;
    files.csvPath = "/out/spinup.csv";
    files.pngPath = "/out/spinup.png";
    files.plot.written = true;
    files.plot.message = "wrote /out/spinup.png";
    const nlohmann::json j = nlohmann::json::parse(flexfold::spinupResultJson(r, o, files));
    EXPECT_EQ(j.at("omega_s_rad_s").get<double>(), 4);
    EXPECT_EQ(j.at("spinup_time_s").get<double>(), 10);
    EXPECT_EQ(j.at("fidelity"), "linear");
    EXPECT_EQ(j.at("modes").get<int>(), 3);
    EXPECT_EQ(j.at("duration_s").get<double>(), 12);
    EXPECT_EQ(j.at("accuracy").get<double>(), o.integration.accuracy);
    EXPECT_EQ(j.at("integrator"), o.integration.method);
    EXPECT_FALSE(j.contains("spectral_radius"));  // rk-merson
    EXPECT_EQ(j.at("first_frequency_rad_s").get<double>(), 3.5);
    EXPECT_EQ(j.at("min_tip_deflection_m").get<double>(), -0.25);
    EXPECT_TRUE(j.at("max_tip_deflection_m").is_null());  // non-finite: null
    EXPECT_EQ(j.at("time_of_min_s").get<double>(), 3);
    EXPECT_EQ(j.at("time_of_max_s").get<double>(), 4);
    EXPECT_FALSE(j.contains("tip_deflection_at_spinup_end_m"));  // Ts not reached
    EXPECT_TRUE(j.at("diverged").get<bool>());
    EXPECT_EQ(j.at("stop_reason"), r.stopReason);
    EXPECT_EQ(j.at("end_time_s").get<double>(), 9);
    EXPECT_EQ(j.at("steps").get<int>(), 123);
    EXPECT_EQ(j.at("samples").get<size_t>(), 7u);
    EXPECT_EQ(j.at("csv"), "/out/spinup.csv");
    EXPECT_EQ(j.at("plot"), "/out/spinup.png");
    EXPECT_EQ(j.at("plot_message"), "wrote /out/spinup.png");

    // Ts reached, generalized-alpha, no plot drawn.
    r.endTime_s = 12;
    o.integration = flexfold::IntegrationOptions::forMethod("generalized-alpha");
    files.plot.written = false;
    const nlohmann::json k = nlohmann::json::parse(flexfold::spinupResultJson(r, o, files));
    EXPECT_EQ(k.at("tip_deflection_at_spinup_end_m").get<double>(), -0.1);
    EXPECT_EQ(k.at("integrator"), "generalized-alpha");
    EXPECT_EQ(k.at("spectral_radius").get<double>(), o.integration.spectralRadius);
    EXPECT_TRUE(k.at("plot").is_null());
}

// ------------------------------------------------------------------ CLI ----

namespace {
using flexfold::test::CliRun;
using flexfold::test::runCli;

const char* kNarrowModel = R"(
description = "narrow plate, Poisson 0"
[planform]
span_m = 1.0
root_chord_m = 0.05
[material]
youngs_modulus_Pa = 10e9
poisson_ratio = 0.0
density_kg_m3 = 1600
thickness_m = 0.002
[basis]
kind = "polynomial"
spanwise = 6
chordwise = 2
)";
}  // namespace

TEST(SpinStudiesCli, CampbellPrintsJsonAndWritesTheCsv) {
    const std::string modelPath = tempPath("narrow.toml");
    std::ofstream(modelPath) << kNarrowModel;
    const std::string out = tempPath("campbell_out");
    const CliRun r = runCli("campbell \"" + modelPath +
                            "\" --axis hinge --fidelity nonlinear --omega-max-ratio 0.3 "
                            "--points 4 --modes 4 --out \"" +
                            out + "\" --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("fidelity"), "nonlinear");
    EXPECT_EQ(j.at("axis"), "hinge");
    ASSERT_EQ(j.at("omega_rad_s").size(), 4u);
    ASSERT_EQ(j.at("frequencies_Hz").size(), 4u);
    EXPECT_EQ(j.at("frequencies_Hz")[0].size(), 4u);
    EXPECT_NEAR(j.at("curves")[0].at("stiffening_slope").get<double>(), 0.193, 0.02 * 0.193);
    EXPECT_TRUE(std::filesystem::exists(out + "/campbell.csv"));
    EXPECT_THAT(r.err, HasSubstr("campbell.csv"));
    // Table output, both fidelities.
    const CliRun t = runCli("campbell \"" + modelPath +
                            "\" --fidelity all --points 3 --modes 3 --out \"" + out + "\"");
    ASSERT_EQ(t.exitCode, 0) << t.err;
    EXPECT_THAT(t.out, HasSubstr("linear_f1"));
    EXPECT_THAT(t.out, HasSubstr("nonlinear_f1"));
    EXPECT_THAT(t.out, HasSubstr("g="));  // the linear model's real root at Ω = 3ω0
    std::filesystem::remove_all(out);
    std::remove(modelPath.c_str());
}

TEST(SpinStudiesCli, SpinupReportsTheDivergenceAsAResult) {
    const std::string out = tempPath("spinup_out");
    const CliRun r = runCli(
        "spinup --omega-s 6 --fidelity linear --modes 3 --duration 20 --report-interval 0.05 "
        "--out \"" +
        out + "\" --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j.at("diverged").get<bool>());
    EXPECT_LT(j.at("min_tip_deflection_m").get<double>(), -10.0);
    EXPECT_TRUE(j.contains("max_tip_deflection_m"));
    EXPECT_TRUE(j.contains("time_of_min_s"));
    EXPECT_GT(j.at("steps").get<int>(), 0);
    EXPECT_THAT(r.err, HasSubstr("stopped"));
    const auto rows = readCsv(out + "/spinup.csv");
    EXPECT_EQ(rows.size(), j.at("samples").get<size_t>() + 1);
    std::filesystem::remove_all(out);
}

TEST(SpinStudiesCli, BadArgumentsExitWithCode2AndNameTheValue) {
    const std::string out = tempPath("bad_out");
    struct Case {
        std::string args, expect;
    };
    const Case cases[] = {
        {"spinup --omega-s -3 --out \"" + out + "\"", "-3"},
        {"spinup --omega-s=-3 --out \"" + out + "\"", "-3"},
        {"spinup --fidelity wobbly --out \"" + out + "\"", "wobbly"},
        {"spinup --duration 0 --out \"" + out + "\"", "duration 0"},
        {"spinup --modes 0 --out \"" + out + "\"", "numModes = 0"},
        {"spinup --integrator leapfrog --out \"" + out + "\"", "--integrator: leapfrog not in"},
        {"spinup --integrator generalized-alpha --spectral-radius 1.5 --out \"" + out + "\"",
         "--spectral-radius: rho_inf = 1.5 is outside the allowed range [0, 1]"},
        {"spinup --spectral-radius 0.5 --out \"" + out + "\"",
         "--spectral-radius applies to --integrator generalized-alpha or auto only, not to "
         "'rk-merson'"},
        {"spinup --integrator generalized-alpha --accuracy 0.5 --out \"" + out + "\"",
         "integration accuracy 0.5"},
        {"campbell nonexistent-model.toml --out \"" + out + "\"", "nonexistent-model.toml"},
        {"campbell x.toml --fidelity rigid --out \"" + out + "\"", "rigid"},
        {"campbell x.toml --omega-max-ratio -2 --out \"" + out + "\"", "-2"},
        {"campbell x.toml --axis sideways --out \"" + out + "\"", "sideways"},
    };
    for (const Case& c : cases) {
        const CliRun r = runCli(c.args);
        EXPECT_EQ(r.exitCode, 2) << c.args << "\n" << r.err;
        EXPECT_THAT(r.err, HasSubstr(c.expect)) << c.args;
        EXPECT_TRUE(r.out.empty()) << c.args;
    }
    EXPECT_FALSE(std::filesystem::exists(out + "/spinup.csv"));
    std::filesystem::remove_all(out);
}

TEST(SpinStudiesCli, SpinupTakesTheIntegrator) {
    const std::string out = tempPath("spinup_ga_out");
    const CliRun r = runCli(
        "spinup --duration 3 --integrator generalized-alpha --spectral-radius 0.5 --accuracy 1e-5 "
        "--out \"" +
        out + "\" --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("integrator"), "generalized-alpha");
    EXPECT_EQ(j.at("spectral_radius").get<double>(), 0.5);
    EXPECT_EQ(j.at("accuracy").get<double>(), 1e-5);
    EXPECT_FALSE(j.at("diverged").get<bool>());
    const CliRun t = runCli("spinup --duration 3 --out \"" + out + "\"");
    ASSERT_EQ(t.exitCode, 0) << t.err;
    EXPECT_THAT(t.out, HasSubstr("steps (rk-merson, accuracy 1e-06)"));
    std::filesystem::remove_all(out);
}
