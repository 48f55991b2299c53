// Tests of `flexfold modes`: the program run on the example model files (text
// and --json output, JSON parsed with nlohmann), and bad files or options
// refused with exit code 2 and a message that names the key.
#include "support/TestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

using testing::HasSubstr;

namespace {

using flexfold::test::CliRun;
using flexfold::test::readAll;
using flexfold::test::runCli;
using flexfold::test::tempPath;

std::string model(const std::string& name) {
    return std::string("\"") + FLEXFOLD_SOURCE_DIR + "/examples/models/" + name + "\"";
}

std::string writeFile(const std::string& name, const std::string& text) {
    const std::string path = tempPath(name);
    std::ofstream(path) << text;
    return path;
}

const char* kGoodModel = R"(
[planform]
span_m = 0.3
root_chord_m = 0.3
[material]
youngs_modulus_Pa = 70e9
poisson_ratio = 0.3
density_kg_m3 = 2700
thickness_m = 0.002
)";

}  // namespace

TEST(CliModes, PrintsFrequencyTableForEveryExampleModel) {
    for (const char* name : {"section3-outer-plate.toml", "section4-outer-plate.toml",
                             "square-aluminium-cantilever.toml"}) {
        const CliRun r = runCli("modes " + model(name));
        EXPECT_EQ(r.exitCode, 0) << name << "\n" << r.err;
        EXPECT_THAT(r.out, HasSubstr("frequency_Hz"));
        EXPECT_THAT(r.out, HasSubstr("lambda"));
        EXPECT_THAT(r.out, HasSubstr("mass"));
        EXPECT_THAT(r.out, HasSubstr("centre of mass"));
        EXPECT_TRUE(r.err.empty()) << r.err;
    }
}

TEST(CliModes, JsonOutputHasFrequenciesLambdaAndMass) {
    const CliRun r =
        runCli("modes " + model("square-aluminium-cantilever.toml") + " --json --modes 5");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j.at("frequencies_Hz").size(), 5u);
    ASSERT_EQ(j.at("lambda").size(), 5u);
    // Square CFFF plate, nu = 0.3: lambda_1 = 3.471 (converged).
    EXPECT_NEAR(j["lambda"][0].get<double>(), 3.471, 0.002);
    EXPECT_NEAR(j["lambda"][1].get<double>(), 8.506, 0.005);
    // Independent: 0.3 x 0.3 x 0.002 m of aluminium at 2700 kg/m^3.
    EXPECT_NEAR(j.at("mass_kg").get<double>(), 0.3 * 0.3 * 0.002 * 2700, 1e-12);
    EXPECT_NEAR(j.at("center_of_mass_m")[0].get<double>(), 0.15, 1e-12);
    EXPECT_NEAR(j.at("center_of_mass_m")[1].get<double>(), 0.15, 1e-12);
    EXPECT_EQ(j.at("basis").at("kind"), "polynomial");
    EXPECT_GT(j.at("quadrature").at("span").get<int>(), 0);
    // Hz and lambda are consistent: f = lambda / (2 pi a^2) sqrt(D / (rho h)).
    const double D = 70e9 * std::pow(0.002, 3) / (12 * (1 - 0.09));
    const double f1 = j["lambda"][0].get<double>() / (2 * M_PI * 0.09) * std::sqrt(D / 5.4);
    EXPECT_NEAR(j["frequencies_Hz"][0].get<double>(), f1, 1e-9 * f1);
}

TEST(CliModes, Section4JsonHasSweptPlanform) {
    const CliRun r = runCli("modes " + model("section4-outer-plate.toml") + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("frequencies_Hz").size(), 10u);
    EXPECT_NEAR(j.at("planform").at("leading_edge_sweep_deg").get<double>(), 27.0, 1e-12);
    EXPECT_NEAR(j["frequencies_Hz"][0].get<double>(), 22.0, 0.5);  // beam estimate ~ 20 Hz
}

TEST(CliModes, BasisOverridesFromTheCommandLine) {
    const CliRun r = runCli("modes " + model("square-aluminium-cantilever.toml") +
                            " --json --basis beam --spanwise 6 --chordwise 6 --modes 1");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["basis"]["kind"], "beam");
    EXPECT_NEAR(j["lambda"][0].get<double>(), 3.492, 0.002);  // Leissa's beam-function value
}

TEST(CliModes, BadFilesGiveExitCode2AndNameTheKey) {
    std::string bad = kGoodModel;
    bad.replace(bad.find("thickness_m = 0.002"), 19, "thickness_m = -0.002");
    CliRun r = runCli("modes \"" + writeFile("neg.toml", bad) + "\"");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_THAT(r.err, HasSubstr("flexfold: error:"));
    EXPECT_THAT(r.err, HasSubstr("thickness_m = -0.002"));
    EXPECT_THAT(r.err, HasSubstr("> 0"));
    EXPECT_TRUE(r.out.empty());

    r = runCli("modes \"" +
               writeFile("typo.toml", std::string(kGoodModel) + "[basis]\nspanwize = 4\n") + "\"");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_THAT(r.err, HasSubstr("unknown key 'spanwize'"));
    EXPECT_THAT(r.err, HasSubstr("did you mean 'spanwise'?"));

    r = runCli("modes \"" + writeFile("syntax.toml", "[planform\n") + "\"");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_THAT(r.err, HasSubstr("TOML syntax error"));

    r = runCli("modes /nonexistent/model.toml");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_THAT(r.err, HasSubstr("cannot open"));
}

TEST(CliModes, BadOptionsGiveExitCode2) {
    CliRun r = runCli("modes " + model("section3-outer-plate.toml") + " --modes 1000");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_THAT(r.err, HasSubstr("--modes 1000 is out of range; allowed: 1..120"));
    r = runCli("modes");
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_THAT(r.err, HasSubstr("model is required"));
    r = runCli("modes " + model("section3-outer-plate.toml") + " --basis splines");
    EXPECT_EQ(r.exitCode, 2);
    r = runCli("");
    EXPECT_EQ(r.exitCode, 2);
    r = runCli("--help");
    EXPECT_EQ(r.exitCode, 0);
    EXPECT_THAT(r.out, HasSubstr("modes"));
}
