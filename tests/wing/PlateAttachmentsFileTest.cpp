// Masses, supports and springs at outer-plate points, read from wing files
// ([[outer.masses]]) and scenario files ([[supports]], [[springs]]): each key
// is read and applied (checked against an independent figure: the system's
// mass, a Rayleigh quotient, the constraint tolerance, the energy balance),
// and each bad value is refused with the file, the key, the value and why.
#include "flexfold/wing/Scenario.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

using namespace flexfold;
using namespace SimTK;

namespace {

const std::string kSource = FLEXFOLD_SOURCE_DIR;
const std::string kModel = kSource + "/examples/models/section3-wing.toml";

std::string readFile(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

const std::string& scratch() {
    static const std::string dir = [] {
        const auto d = std::filesystem::temp_directory_path() /
                       ("flexfold-attach-test-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        std::atexit([] {
            std::error_code ec;
            std::filesystem::remove_all(std::filesystem::temp_directory_path() /
                                            ("flexfold-attach-test-" + std::to_string(::getpid())),
                                        ec);
        });
        return d.string();
    }();
    return dir;
}

// The Section 3 wing (0.4 x 0.4 m inner panel, 0.2 x 0.4 m outer plate,
// 2 mm, 1600 kg/m^3) with `extra` appended.
std::string wingText(const std::string& extra) {
    return readFile(kModel) + "\n" + extra;
}

void expectWingError(const std::string& extra, const std::vector<std::string>& fragments) {
    try {
        parseFoldingWingText(wingText(extra), "wing.toml");
        ADD_FAILURE() << "no error for:\n" << extra;
    } catch (const std::invalid_argument& e) {
        const std::string msg = e.what();
        for (const std::string& f : fragments)
            EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
    }
}

// A short scenario on `model`: root locked, the fold free under a sine
// torque, no gravity, RK-Merson 1e-7 (so that the energy balance checks the
// model, not the integrator). `extra` is appended.
std::string scenarioText(const std::string& extra, const std::string& model = kModel,
                         double duration = 0.2) {
    return "model = \"" + model +
           "\"\nfidelity = \"linear\"\nmodes = 3\nduration_s = " + std::to_string(duration) +
           "\nreport_interval_s = 0.01\n[integrator]\nmethod = \"rk-merson\"\naccuracy = 1e-7\n"
           "[hinges.root]\nmode = \"locked\"\n[hinges.fold]\nmode = \"free\"\n"
           "[hinges.fold.torque]\nkind = \"sine\"\namplitude_N_m = 0.04\nfrequency_Hz = 2.0\n"
           "[frames]\nenabled = false\n" +
           extra;
}

void expectScenarioError(const std::string& extra, const std::vector<std::string>& fragments) {
    try {
        parseScenarioText(scenarioText(extra), "test.toml", ".");
        ADD_FAILURE() << "no error for:\n" << extra;
    } catch (const std::invalid_argument& e) {
        const std::string msg = e.what();
        for (const std::string& f : fragments)
            EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
    }
}

// Records the largest position error of the run's supports at every report.
class SupportErrorReporter : public PeriodicEventReporter {
public:
    SupportErrorReporter(const ScenarioRun& run, double interval, double& maxError)
        : PeriodicEventReporter(interval), run_(run), maxError_(maxError) {}
    void handleEvent(const State& s) const override {
        for (const PlatePointSupport& p : run_.getSupports())
            maxError_ = std::max(maxError_, p.calcPositionError(s));
    }

private:
    const ScenarioRun& run_;
    double& maxError_;
};

const char* kTipMass =
    "[[outer.masses]]\nx_m = 0.2\ny_m = 0.2\nmass_kg = 0.05\n"
    "inertia_kg_m2 = [1e-5, 1e-5, 2e-5, 0, 0, 0]\n";

}  // namespace

TEST(PlateAttachmentsFile, WingFileMassIsReadAndLowersTheFirstFrequencyAsRayleighSays) {
    const FoldingWingFileSpec bare = parseFoldingWingText(wingText(""), "wing.toml");
    const FoldingWingFileSpec w = parseFoldingWingText(
        wingText(std::string(kTipMass) +
                 "[[outer.masses]]\nx_m = 0.1\ny_m = 0.1\nmass_kg = 0.01\noffset_m = [0.01, 0.0, "
                 "0.0]\n"),
        "wing.toml");
    ASSERT_EQ(w.outerPlate.options.carriedMasses.size(), 2u);
    const CarriedMass& m = w.outerPlate.options.carriedMasses[0];
    EXPECT_DOUBLE_EQ(m.x_m, 0.2);
    EXPECT_DOUBLE_EQ(m.y_m, 0.2);
    EXPECT_DOUBLE_EQ(m.mass_kg, 0.05);
    EXPECT_DOUBLE_EQ(m.inertia_kg_m2[2], 2e-5);
    EXPECT_DOUBLE_EQ(w.outerPlate.options.carriedMasses[1].centreOffset_m[0], 0.01);

    // A light point mass at the tip: the single-mode Rayleigh quotient with
    // the bare plate's mass-normalised first mode, ω² ≈ ω0² / (1 + m φ(P)²),
    // is an upper bound of the Ritz answer and close to it.
    const FoldingWingFileSpec one = parseFoldingWingText(
        wingText("[[outer.masses]]\nx_m = 0.2\ny_m = 0.2\nmass_kg = 0.01\n"), "wing.toml");
    const auto g0 = bare.makeGeometry(), g1 = one.makeGeometry();
    const double w0 = g0.outerPlate->getNaturalFrequency_rad_s(0);
    const double w1 = g1.outerPlate->getNaturalFrequency_rad_s(0);
    const double phi = g0.outerPlate->evalMode(0, 0.2, 0.2).w;
    const double rayleigh = w0 / std::sqrt(1 + 0.01 * phi * phi);
    std::printf("first frequency: bare %.4f Hz, with 10 g at the tip %.4f Hz, Rayleigh %.4f Hz\n",
                w0 / (2 * Pi), w1 / (2 * Pi), rayleigh / (2 * Pi));
    EXPECT_LT(w1, w0);
    EXPECT_LE(w1, rayleigh * (1 + 1e-9));
    EXPECT_NEAR(w1 / rayleigh, 1.0, 0.01) << "w0 " << w0 << " w1 " << w1 << " R " << rayleigh;
}

TEST(PlateAttachmentsFile, TheSystemMassIsThePanelsPlusTheCarriedMass) {
    const std::string wingPath = scratch() + "/tip-mass-wing.toml";
    std::ofstream(wingPath) << wingText(kTipMass);
    ScenarioRun run(parseScenarioText(scenarioText("", wingPath), "test.toml", "."));
    const State& s = run.getInitialState();
    // 0.4 x 0.4 and 0.2 x 0.4 m laminae, 2 mm, 1600 kg/m^3, and 0.05 kg.
    const double expected = (0.16 + 0.08) * 0.002 * 1600 + 0.05;
    EXPECT_NEAR(run.getMatter().calcSystemMass(s), expected, 1e-9 * expected);
}

TEST(PlateAttachmentsFile, BadMassesAreRefusedWithTheValueAndTheReason) {
    expectWingError("[[outer.masses]]\nx_m = 0.1\ny_m = 0.5\nmass_kg = 0.01\n",
                    {"wing.toml", "[outer.masses[0]] y_m = 0.5", "outside the outer plate",
                     "chord runs from y = 0 to 0.4 m"});
    expectWingError("[[outer.masses]]\nx_m = 0.3\ny_m = 0.1\nmass_kg = 0.01\n",
                    {"x_m = 0.3", "0 <= value <= 0.2"});
    expectWingError("[[outer.masses]]\nx_m = 0.1\ny_m = 0.1\nmass_kg = 0\n",
                    {"mass_kg = 0", "> 0"});
    expectWingError(
        "[[outer.masses]]\nx_m = 0.1\ny_m = 0.1\nmass_kg = 0.01\n"
        "inertia_kg_m2 = [1, 0, 0, 0, 0, 0]\n",
        {"inertia_kg_m2", "triangle"});
    expectWingError(
        "[[outer.masses]]\nx_m = 0.1\ny_m = 0.1\nmass_kg = 0.01\n"
        "offset_m = [0, 0]\n",
        {"offset_m", "3 numbers"});
    expectWingError("[[outer.masses]]\nx_m = 0.1\ny_m = 0.1\nmas_kg = 0.01\n",
                    {"unknown key 'mas_kg'", "did you mean 'mass_kg'"});
    expectWingError("[[outer.masses]]\nx_m = 0.1\ny_m = 0.1\n", {"mass_kg"});
    expectWingError("[outer.masses]\nx_m = 0.1\n", {"masses", "array of tables"});
}

TEST(PlateAttachmentsFile, SupportsAreReadAndHoldThePointToTheConstraintTolerance) {
    // A point-in-plane support on the inner panel's plane (normal z of P_0)
    // at a plate point off the fold axis holds the fold flat; a ball on
    // Ground at the point's initial location does the same. Ground of a
    // scenario: X_GW = rotation by π about X; F's origin at (0.4, 0, 0) in W.
    const std::string supports[] = {
        "[[supports]]\nx_m = 0.1\ny_m = 0.2\nkind = \"point-in-plane\"\non = \"inner\"\n"
        "normal = [0, 0, 2]\n",
        "[[supports]]\nx_m = 0.15\ny_m = 0.3\nkind = \"ball\"\non = \"ground\"\n"
        "station_m = [0.55, -0.3, 0.0]\n"};
    ScenarioRun free(parseScenarioText(scenarioText(""), "test.toml", "."));
    const ScenarioResult freeRes = free.run({});
    const double freeAngle = std::abs(freeRes.finalAngles_deg.at(1));
    EXPECT_GT(freeAngle, 1.0);
    for (const std::string& extra : supports) {
        const ScenarioSpec spec = parseScenarioText(scenarioText(extra), "test.toml", ".");
        ASSERT_EQ(spec.supports.size(), 1u);
        ScenarioRun run(spec);
        ASSERT_EQ(run.getSupports().size(), 1u);
        double maxError = 0;
        run.updSystem().addEventReporter(new SupportErrorReporter(run, 0.01, maxError));
        const ScenarioResult res = run.run({});
        ASSERT_TRUE(res.complete) << res.failure;
        // Simbody projects to the constraint tolerance (= the accuracy, 1e-7).
        EXPECT_LT(maxError, 1e-7) << extra;
        EXPECT_LT(std::abs(res.finalAngles_deg.at(1)), 0.05 * freeAngle) << extra;
        // The supports are workless, and the held wing barely moves: its
        // balance is measured against the free run's energy scale (the ball's
        // residual, 4e-7 J = 9e-5 of it, is the little work the torque does
        // on the held fold, which the ball's second-order spanwise row
        // absorbs: next test).
        EXPECT_LT(res.maxAbsEnergyResidual_J, 2e-4 * freeRes.energyScale_J) << extra;
        std::printf(
            "  energy: max |residual| %.3g J, scale %.3g J (free run %.3g J), actuator "
            "work %.3g J\n",
            res.maxAbsEnergyResidual_J, res.energyScale_J, freeRes.energyScale_J,
            res.actuatorWork_J);
        std::printf("support %s: max position error %.3g m, fold %.4g deg (free %.4g deg)\n",
                    spec.supports[0].ball ? "ball" : "point-in-plane", maxError,
                    res.finalAngles_deg.at(1), freeAngle);
    }
    const ScenarioSpec s = parseScenarioText(scenarioText(supports[0]), "test.toml", ".");
    EXPECT_EQ(s.supports[0].on, ScenarioBody::Inner);
    EXPECT_FALSE(s.supports[0].ball);
    EXPECT_NEAR(s.supports[0].normal[2], 1.0, 1e-15);  // normalised
}

// Where the ball's energy residual above comes from. With the fold hinge
// free, a turn θ about the fold line moves the plate point P = (x, y) along
// the plate normal by x θ (which the plate's bending at P can undo: a point
// in plane alone lets the fold turn) and along the span by −x θ²/2 only: the
// ball's spanwise row is second order in θ, its Jacobian row ∝ θ vanishes
// at θ = 0. The linear plate has no second-order in-plane motion (no
// foreshortening) to meet it, so that row holds the fold, through the
// acceleration-level equation θ θ̈ + θ̇² = 0 with a multiplier ∝ 1/θ, while
// its position error x θ²/2 (3e-11 m here) stays below the constraint
// tolerance and is never projected. Its force works through the velocity
// error the integrator leaves, and absorbs the torque's work on the fold:
// the residual is about −W_act at every accuracy. The spanwise plane alone
// (with the normal one) reproduces it; the chordwise one does not.
TEST(PlateAttachmentsFile, BallOffTheFoldLineHoldsTheFoldThroughASecondOrderRow) {
    const std::string at = "x_m = 0.15\ny_m = 0.3\non = \"ground\"\n";
    const std::string ball =
        "[[supports]]\n" + at + "kind = \"ball\"\nstation_m = [0.55, -0.3, 0.0]\n";
    const std::string normal =
        "[[supports]]\n" + at + "kind = \"point-in-plane\"\nnormal = [0, 0, 1]\n";
    const std::string spanwise = "[[supports]]\n" + at +
                                 "kind = \"point-in-plane\"\nnormal = [1, 0, 0]\nheight_m = 0.55\n";
    const std::string chordwise = "[[supports]]\n" + at +
                                  "kind = \"point-in-plane\"\nnormal = [0, 1, 0]\nheight_m = -0.3\n";
    auto run = [](const std::string& supports, double accuracy, double tolerance) {
        std::string text = scenarioText(supports);
        const std::string from = "accuracy = 1e-7\n";
        char b[96];
        std::snprintf(b, sizeof b, "accuracy = %g\nconstraint_tolerance = %g\n", accuracy, tolerance);
        text.replace(text.find(from), from.size(), b);
        ScenarioRun r(parseScenarioText(text, "test.toml", "."));
        const ScenarioResult res = r.run({});
        EXPECT_TRUE(res.complete) << res.failure;
        std::printf("  accuracy %g, tolerance %g: fold %.3g deg, W_act %.4g J, residual %.4g J\n",
                    accuracy, tolerance, res.finalAngles_deg.at(1), res.actuatorWork_J,
                    res.energyResidual_J);
        return res;
    };
    std::printf("ball:\n");
    for (double accuracy : {1e-5, 1e-7, 1e-9}) {
        const ScenarioResult r = run(ball, accuracy, 0);
        // Not the integrator's error: the same at every accuracy.
        EXPECT_NEAR(r.energyResidual_J / -r.actuatorWork_J, 1.0, 0.05) << accuracy;
        EXPECT_NEAR(r.energyResidual_J, -4.3e-7, 0.2e-7) << accuracy;
    }
    std::printf("normal and spanwise planes:\n");
    const ScenarioResult zx = run(normal + spanwise, 1e-7, 0);
    EXPECT_NEAR(zx.energyResidual_J / -zx.actuatorWork_J, 1.0, 0.05);
    std::printf("normal and chordwise planes:\n");
    const ScenarioResult zy = run(normal + chordwise, 1e-7, 0);
    // The fold turns with the plate's bending at P, and the balance closes.
    EXPECT_GT(std::abs(zy.finalAngles_deg.at(1)), 10 * std::abs(zx.finalAngles_deg.at(1)));
    EXPECT_LT(std::abs(zy.energyResidual_J), 1e-6 * std::abs(zy.actuatorWork_J));
    // Tolerances below the position error make the projection hold the
    // fold tighter and absorb less, but a projection along a row ∝ θ is
    // ill-conditioned: at 1e-12 it already adds energy (and at 1e-13 the
    // run stops for energy growth, at 1e-14 the integrator cannot advance:
    // docs/folding-wing.md), so this is no cure.
    std::printf("ball, tolerances below x theta^2/2 = 3e-11 m:\n");
    double previousAngle = 2e-3, previousResidual = 4.3e-7;
    for (double tolerance : {1e-11, 1e-12}) {
        const ScenarioResult r = run(ball, 1e-7, tolerance);
        EXPECT_LT(std::abs(r.finalAngles_deg.at(1)), 0.5 * previousAngle) << tolerance;
        EXPECT_LT(std::abs(r.energyResidual_J), 0.5 * previousResidual) << tolerance;
        previousAngle = std::abs(r.finalAngles_deg.at(1));
        previousResidual = std::abs(r.energyResidual_J);
    }
}

TEST(PlateAttachmentsFile, BadSupportsAreRefusedWithTheValueAndTheReason) {
    const std::string head = "[[supports]]\nkind = \"point-in-plane\"\nnormal = [0, 0, 1]\n";
    expectScenarioError(head + "x_m = 0.0\ny_m = 0.2\n",
                        {"test.toml", "[supports[0]] x_m = 0", "clamped root edge",
                         "a support cannot be there", "0 < x_m <= 0.2"});
    expectScenarioError(head + "x_m = 0.1\ny_m = -0.1\n",
                        {"y_m = -0.1", "outside the outer plate", "from y = 0 to 0.4 m"});
    expectScenarioError(head + "x_m = 0.1\ny_m = 0.2\non = \"outer\"\n",
                        {"on = 'outer'", "ground", "inner"});
    expectScenarioError(head + "x_m = 0.1\ny_m = 0.2\nstation_m = [0, 0, 0]\n",
                        {"station_m", "only for kind = \"ball\""});
    expectScenarioError(
        "[[supports]]\nkind = \"point-in-plane\"\nnormal = [0, 0, 0]\nx_m = 0.1\ny_m = 0.2\n",
        {"normal", "zero"});
    expectScenarioError("[[supports]]\nkind = \"pin\"\nx_m = 0.1\ny_m = 0.2\n",
                        {"kind = 'pin'", "point-in-plane", "ball"});
    expectScenarioError("[[supports]]\nkind = \"ball\"\nx_m = 0.1\ny_m = 0.2\n", {"station_m"});
    expectScenarioError(
        "[[supports]]\nkind = \"ball\"\nx_m = 0.1\ny_m = 0.2\n"
        "station_m = [0, 0, 0]\nnormal = [0, 0, 1]\n",
        {"normal", "only for kind = \"point-in-plane\""});
    expectScenarioError(head + "x_m = 0.1\ny_m = 0.2\nheigth_m = 0\n",
                        {"unknown key 'heigth_m'", "did you mean 'height_m'"});
    try {
        parseScenarioText("supports = 3\n" + scenarioText(""), "test.toml", ".");
        ADD_FAILURE() << "no error";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("array of tables [[supports]]"), std::string::npos)
            << e.what();
    }
}

TEST(PlateAttachmentsFile, SpringsAreReadAndTheirEnergyAndDampingCloseTheBalance) {
    // Tip spring to a Ground station above and outboard of the plate's tip
    // (the tip's mid-chord point is (0.6, -0.2, 0) in Ground).
    auto spring = [](double k, double c) {
        return "[[springs]]\nx_m = 0.2\ny_m = 0.2\nto = \"ground\"\nstation_m = [0.65, -0.2, "
               "0.1]\nstiffness_N_m = " +
               std::to_string(k) + "\nrest_length_m = 0.05\ndamping_N_s_m = " + std::to_string(c) +
               "\n";
    };
    const ScenarioSpec spec = parseScenarioText(scenarioText(spring(40, 0.3)), "test.toml", ".");
    ASSERT_EQ(spec.springs.size(), 1u);
    EXPECT_EQ(spec.springs[0].to, ScenarioBody::Ground);
    EXPECT_DOUBLE_EQ(spec.springs[0].stiffness_N_m, 40);
    EXPECT_DOUBLE_EQ(spec.springs[0].restLength_m, 0.05);
    EXPECT_DOUBLE_EQ(spec.springs[0].damping_N_s_m, 0.3);

    ScenarioRun bare(parseScenarioText(scenarioText(""), "test.toml", "."));
    const ScenarioResult r0 = bare.run({});
    for (double c : {0.0, 0.3}) {
        ScenarioRun run(parseScenarioText(scenarioText(spring(40, c)), "test.toml", "."));
        const ScenarioResult r = run.run({});
        ASSERT_TRUE(r.complete) << r.failure;
        // The preloaded spring (|d| ≈ 0.11 m > 0.05 m) pulls the tip up: the
        // fold moves differently from the bare run.
        EXPECT_GT(std::abs(r.finalAngles_deg.at(1) - r0.finalAngles_deg.at(1)), 1.0);
        // Its potential is in E (System::calcEnergy), its damper's loss in D.
        EXPECT_LT(r.maxAbsEnergyResidual_J, 1e-5 * r.energyScale_J) << "c = " << c;
        if (c > 0) {
            EXPECT_GT(r.dampingLoss_J, 1e3 * r.maxAbsEnergyResidual_J);
        } else {
            EXPECT_EQ(r.dampingLoss_J, 0.0);
        }
        std::printf(
            "spring c = %g: fold %.4g deg (bare %.4g), damping loss %.3g J, max |residual| "
            "%.3g J of scale %.3g J\n",
            c, r.finalAngles_deg.at(1), r0.finalAngles_deg.at(1), r.dampingLoss_J,
            r.maxAbsEnergyResidual_J, r.energyScale_J);
    }
}

TEST(PlateAttachmentsFile, BadSpringsAreRefusedWithTheValueAndTheReason) {
    const std::string head = "[[springs]]\nstation_m = [0, 0, 0]\n";
    expectScenarioError(head + "x_m = 0.1\ny_m = 0.5\nstiffness_N_m = 1\n",
                        {"[springs[0]] y_m = 0.5", "outside the outer plate"});
    expectScenarioError(head + "x_m = 0.1\ny_m = 0.2\nstiffness_N_m = -1\n",
                        {"stiffness_N_m = -1", ">= 0"});
    expectScenarioError(head + "x_m = 0.1\ny_m = 0.2\nstiffness_N_m = 0\n",
                        {"stiffness_N_m = 0", "does nothing"});
    expectScenarioError(head + "x_m = 0.1\ny_m = 0.2\nstiffness_N_m = 1\nrest_length_m = -0.1\n",
                        {"rest_length_m = -0.1"});
    expectScenarioError(head + "x_m = 0.1\ny_m = 0.2\nstiffness_N_m = 1\nto = \"fold\"\n",
                        {"to = 'fold'", "ground", "inner"});
    expectScenarioError("[[springs]]\nx_m = 0.1\ny_m = 0.2\nstiffness_N_m = 1\n", {"station_m"});
    expectScenarioError(head + "x_m = 0.1\ny_m = 0.2\nstifness_N_m = 1\n",
                        {"did you mean 'stiffness_N_m'"});
}

TEST(PlateAttachmentsFile, AttachmentsAfterTheTopologyIsRealizedAreRefused) {
    // The runner adds every attachment in its constructor, before the
    // topology, so a file cannot reach this path; the library refuses it.
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    FoldingWing wing(forces, matter.updGround(), Transform(),
                     parseFoldingWingText(wingText(""), "wing.toml").makeGeometry());
    system.realizeTopology();
    FlexiblePlate& plate = wing.updOuterPlate();
    EXPECT_THROW(PlatePointSupport::ball(plate, 0.1, 0.2, matter.getGround(), Vec3(0)),
                 std::logic_error);
    EXPECT_THROW(plate.addPointSpring(0.1, 0.2, matter.getGround(), Vec3(0), 1.0, 0.0),
                 std::logic_error);
}
