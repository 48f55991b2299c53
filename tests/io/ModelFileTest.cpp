// Tests of the plate model file reader (ModelFile.h), the modes JSON of a
// plate model (PlateModesJson.h) and the reusable TOML helpers
// (internal/TomlRead.h): values read and converted once (degrees to
// radians), and every bad input refused with a message naming the file, the
// key, the value and what is allowed.
#include "flexfold/io/ModelFile.h"
#include "flexfold/io/PlateModesJson.h"

#include "io/internal/TomlRead.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

using flexfold::BasisKind;
using flexfold::ChordwiseReference;
using flexfold::parsePlateModelText;
using flexfold::PlateModelSpec;
using testing::HasSubstr;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

const char* kMaterial = R"(
[material]
youngs_modulus_Pa = 10e9
poisson_ratio = 0.3
density_kg_m3 = 1600
thickness_m = 0.002
)";

std::string withMaterial(const std::string& planformAndBasis) {
    return planformAndBasis + kMaterial;
}

const char* kPlanform = R"(
[planform]
span_m = 0.2
root_chord_m = 0.4
)";

// Parses `text` and expects std::invalid_argument whose message contains
// every string of `parts` (and the file name).
void expectRefused(const std::string& text, const std::vector<std::string>& parts) {
    try {
        parsePlateModelText(text, "model.toml");
        ADD_FAILURE() << "accepted:\n" << text;
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("model.toml"));
        for (const auto& p : parts) EXPECT_THAT(e.what(), HasSubstr(p)) << text;
    }
}

}  // namespace

// ---------------------------------------------------------- good files ----

TEST(ModelFile, ReadsAllKeysAndConvertsDegrees) {
    const PlateModelSpec s = parsePlateModelText(R"(
description = "test plate"
[planform]
span_m = 0.25
root_chord_m = 0.5
leading_edge_sweep_deg = 27
trailing_edge_sweep_deg = -4.0
[material]
youngs_modulus_Pa = 70e9
poisson_ratio = 0.33
density_kg_m3 = 2700.0
thickness_m = 0.003
[basis]
kind = "beam"
spanwise = 7
chordwise = 4
quadrature_span = 30
quadrature_chord = 20
chordwise_reference = "mid_chord"
)",
                                                 "model.toml");
    EXPECT_EQ(s.description, "test plate");
    EXPECT_DOUBLE_EQ(s.planform.span_m, 0.25);
    EXPECT_DOUBLE_EQ(s.planform.rootChord_m, 0.5);
    EXPECT_NEAR(s.planform.leadingEdgeSweep_rad, 27 * kDeg, 1e-15);
    EXPECT_NEAR(s.planform.trailingEdgeSweep_rad, -4 * kDeg, 1e-15);
    EXPECT_DOUBLE_EQ(s.material.youngsModulus_Pa, 70e9);
    EXPECT_DOUBLE_EQ(s.material.poissonRatio, 0.33);
    EXPECT_DOUBLE_EQ(s.material.density_kg_m3, 2700);  // integer or float both accepted
    EXPECT_DOUBLE_EQ(s.material.thickness_m, 0.003);
    EXPECT_EQ(s.options.basis, BasisKind::BeamFunctions);
    EXPECT_EQ(s.options.spanwiseFunctions, 7);
    EXPECT_EQ(s.options.chordwiseFunctions, 4);
    EXPECT_EQ(s.options.quadratureOrderSpan, 30);
    EXPECT_EQ(s.options.quadratureOrderChord, 20);
    EXPECT_EQ(s.options.chordwiseReference, ChordwiseReference::MidChord);
}

TEST(ModelFile, DefaultsWhenBasisAndSweepsAreOmitted) {
    const PlateModelSpec s = parsePlateModelText(withMaterial(kPlanform), "model.toml");
    const flexfold::PlateModelOptions defaults;
    EXPECT_EQ(s.planform.leadingEdgeSweep_rad, 0.0);
    EXPECT_EQ(s.planform.trailingEdgeSweep_rad, 0.0);
    EXPECT_EQ(s.options.basis, BasisKind::Polynomial);
    EXPECT_EQ(s.options.spanwiseFunctions, defaults.spanwiseFunctions);
    EXPECT_EQ(s.options.chordwiseFunctions, defaults.chordwiseFunctions);
    EXPECT_EQ(s.options.quadratureOrderSpan, 0);
    EXPECT_EQ(s.options.chordwiseReference, ChordwiseReference::LeadingEdge);
}

TEST(ModelFile, TipChordGivesTheTrailingEdgeSweep) {
    const PlateModelSpec s = parsePlateModelText(withMaterial(R"(
[planform]
span_m = 0.2
root_chord_m = 0.5
tip_chord_m = 0.3
leading_edge_sweep_deg = 10
)"),
                                                 "model.toml");
    EXPECT_NEAR(s.planform.tipChord(), 0.3, 1e-14);
    EXPECT_NEAR(s.planform.trailingEdgeY(0.2), 0.2 * std::tan(10 * kDeg) + 0.3, 1e-14);
}

TEST(ModelFile, ExampleModelFilesLoad) {
    const std::string dir = std::string(FLEXFOLD_SOURCE_DIR) + "/examples/models/";
    const PlateModelSpec s3 = flexfold::loadPlateModelFile(dir + "section3-outer-plate.toml");
    EXPECT_DOUBLE_EQ(s3.planform.span_m, 0.2);
    EXPECT_DOUBLE_EQ(s3.planform.rootChord_m, 0.4);
    EXPECT_DOUBLE_EQ(s3.material.youngsModulus_Pa, 10e9);
    const PlateModelSpec s4 = flexfold::loadPlateModelFile(dir + "section4-outer-plate.toml");
    // Root chord at the fold hinge of the paper's Section 4 wing.
    EXPECT_NEAR(s4.planform.rootChord_m, 0.8 - 0.4 * (std::tan(27 * kDeg) + std::tan(4 * kDeg)),
                1e-7);
    EXPECT_NEAR(s4.planform.leadingEdgeSweep_rad, 27 * kDeg, 1e-15);
    EXPECT_NEAR(s4.planform.trailingEdgeSweep_rad, -4 * kDeg, 1e-15);
    const PlateModelSpec al =
        flexfold::loadPlateModelFile(dir + "square-aluminium-cantilever.toml");
    EXPECT_DOUBLE_EQ(al.material.density_kg_m3, 2700);
    EXPECT_DOUBLE_EQ(al.planform.span_m, al.planform.rootChord_m);
}

// The README's table of the paper's plates (`flexfold modes MODEL.toml`):
// the example model files' first six frequencies [Hz] and the Section 4
// plate's lambda, each to the digits printed there (half a unit of the last).
TEST(ModelFile, ExamplePlatesGiveTheReadmeFrequencies) {
    const std::string dir = std::string(FLEXFOLD_SOURCE_DIR) + "/examples/models/";
    struct Row {
        const char* file;
        bool lambda;
        double value[6];
        int decimals[6];
    };
    const Row rows[] = {
        {"section4-outer-plate.toml",
         false,
         {21.986, 31.785, 54.330, 91.632, 131.54, 144.44},
         {3, 3, 3, 3, 2, 2}},
        {"section4-outer-plate.toml",
         true,
         {3.6520, 5.2796, 9.0244, 15.221, 21.850, 23.992},
         {4, 4, 4, 3, 3, 3}},
        {"section3-outer-plate.toml",
         false,
         {21.030, 32.220, 61.306, 114.85, 131.49, 148.54},
         {3, 3, 3, 2, 2, 2}},
    };
    for (const Row& row : rows) {
        const PlateModelSpec spec = flexfold::loadPlateModelFile(dir + row.file);
        const flexfold::PlateModel pm(spec.planform, spec.material, spec.options);
        std::printf("%s, %s:", row.file, row.lambda ? "lambda" : "Hz");
        for (int i = 0; i < 6; ++i) {
            const double v = row.lambda ? pm.getLambda(i) : pm.getNaturalFrequency_Hz(i);
            std::printf(" %.*f", row.decimals[i] + 1, v);
            EXPECT_NEAR(v, row.value[i], 0.5 * std::pow(10.0, -row.decimals[i]) * (1 + 1e-9))
                << row.file << (row.lambda ? " lambda " : " f ") << i + 1;
        }
        std::printf("\n");
    }
    // "The paper's 3.49 Hz is the Section 3 plate's lambda_1 = 3.493".
    const PlateModelSpec s3 = flexfold::loadPlateModelFile(dir + "section3-outer-plate.toml");
    const flexfold::PlateModel pm3(s3.planform, s3.material, s3.options);
    std::printf("section3-outer-plate.toml: lambda_1 = %.4f\n", pm3.getLambda(0));
    EXPECT_NEAR(pm3.getLambda(0), 3.493, 0.5e-3);
}

// The modes JSON: every key against the model it was made from.
TEST(ModelFile, PlateModesJsonHoldsTheModelAndItsFirstModes) {
    const std::string path =
        std::string(FLEXFOLD_SOURCE_DIR) + "/examples/models/section4-outer-plate.toml";
    const PlateModelSpec spec = flexfold::loadPlateModelFile(path);
    const flexfold::PlateModel pm(spec.planform, spec.material, spec.options);
    const nlohmann::json j = nlohmann::json::parse(flexfold::plateModesJson(spec, pm, path, 3));
    EXPECT_EQ(j.at("model_file"), path);
    EXPECT_EQ(j.at("description"), spec.description);
    const nlohmann::json& pf = j.at("planform");
    EXPECT_EQ(pf.at("span_m").get<double>(), spec.planform.span_m);
    EXPECT_EQ(pf.at("root_chord_m").get<double>(), spec.planform.rootChord_m);
    EXPECT_EQ(pf.at("tip_chord_m").get<double>(), spec.planform.tipChord());
    EXPECT_NEAR(pf.at("leading_edge_sweep_deg").get<double>(), 27, 1e-12);
    EXPECT_NEAR(pf.at("trailing_edge_sweep_deg").get<double>(), -4, 1e-12);
    EXPECT_EQ(pf.at("area_m2").get<double>(), spec.planform.area());
    const nlohmann::json& mat = j.at("material");
    EXPECT_EQ(mat.at("youngs_modulus_Pa").get<double>(), spec.material.youngsModulus_Pa);
    EXPECT_EQ(mat.at("poisson_ratio").get<double>(), spec.material.poissonRatio);
    EXPECT_EQ(mat.at("density_kg_m3").get<double>(), spec.material.density_kg_m3);
    EXPECT_EQ(mat.at("thickness_m").get<double>(), spec.material.thickness_m);
    EXPECT_EQ(mat.at("flexural_rigidity_N_m").get<double>(), spec.material.flexuralRigidity());
    EXPECT_EQ(mat.at("areal_density_kg_m2").get<double>(), spec.material.arealDensity());
    const nlohmann::json& basis = j.at("basis");
    EXPECT_EQ(basis.at("kind"), flexfold::toString(spec.options.basis));
    EXPECT_EQ(basis.at("spanwise").get<int>(), spec.options.spanwiseFunctions);
    EXPECT_EQ(basis.at("chordwise").get<int>(), spec.options.chordwiseFunctions);
    EXPECT_EQ(basis.at("functions").get<int>(), pm.getNumBasisFunctions());
    EXPECT_EQ(basis.at("chordwise_reference"), flexfold::toString(spec.options.chordwiseReference));
    EXPECT_EQ(j.at("quadrature").at("span").get<int>(), pm.getQuadratureOrderSpan());
    EXPECT_EQ(j.at("quadrature").at("chord").get<int>(), pm.getQuadratureOrderChord());
    EXPECT_EQ(j.at("mass_kg").get<double>(), pm.getMass_kg());
    EXPECT_EQ(j.at("center_of_mass_m")[0].get<double>(), pm.getCenterOfMass()(0));
    EXPECT_EQ(j.at("center_of_mass_m")[1].get<double>(), pm.getCenterOfMass()(1));
    ASSERT_EQ(j.at("frequencies_Hz").size(), 3u);
    ASSERT_EQ(j.at("lambda").size(), 3u);
    ASSERT_EQ(j.at("omega_rad_s").size(), 3u);
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(j.at("frequencies_Hz")[i].get<double>(), pm.getNaturalFrequency_Hz(i));
        EXPECT_EQ(j.at("lambda")[i].get<double>(), pm.getLambda(i));
        EXPECT_EQ(j.at("omega_rad_s")[i].get<double>(), pm.getNaturalFrequency_rad_s(i));
    }
    // A number of modes outside 1..basis size is refused.
    EXPECT_THROW(flexfold::plateModesJson(spec, pm, path, 0), std::invalid_argument);
    EXPECT_THROW(flexfold::plateModesJson(spec, pm, path, pm.getNumModes() + 1),
                 std::invalid_argument);
}

// Other readers pick the plate tables out of a larger document.
TEST(ModelFile, PlateTablesCanBeReadFromALargerDocument) {
    const toml::table root = flexfold::internal::parseTomlString(R"(
[scenario]
duration_s = 10
[wing.outer.planform]
span_m = 0.3
root_chord_m = 0.6
[wing.outer.material]
youngs_modulus_Pa = 1e9
poisson_ratio = 0.2
density_kg_m3 = 1000
thickness_m = 0.001
[wing.outer.basis]
spanwise = 4
)",
                                                                 "wing.toml");
    const PlateModelSpec s =
        flexfold::internal::readPlateModelSpec(root, "wing.toml", "wing.outer");
    EXPECT_DOUBLE_EQ(s.planform.span_m, 0.3);
    EXPECT_DOUBLE_EQ(s.material.poissonRatio, 0.2);
    EXPECT_EQ(s.options.spanwiseFunctions, 4);
    try {
        flexfold::internal::readPlateModelSpec(root, "wing.toml", "wing.inner");
        ADD_FAILURE();
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("missing required table [wing.inner]"));
    }
}

// ------------------------------------------------------- TOML helpers ----

TEST(TomlRead, EditDistanceAndNearestKey) {
    using flexfold::internal::editDistance;
    EXPECT_EQ(editDistance("", ""), 0u);
    EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
    EXPECT_EQ(editDistance("span_m", "span_m"), 0u);
    EXPECT_EQ(editDistance("spn_m", "span_m"), 1u);
    EXPECT_EQ(flexfold::internal::nearestKey("thicknes", {"thickness_m", "density_kg_m3"}),
              "thickness_m");
    EXPECT_EQ(flexfold::internal::nearestKey("x", {}), "");
}

TEST(TomlRead, RangeDescriptions) {
    using flexfold::internal::Range;
    EXPECT_EQ(Range::positive().describe(), "> 0");
    EXPECT_EQ(Range::open(-1, 0.5).describe(), "-1 < value < 0.5");
    EXPECT_EQ(Range::closed(1, 3).describe(), "1 <= value <= 3");
    EXPECT_FALSE(Range::positive().contains(0.0));
    EXPECT_FALSE(Range::positive().contains(std::nan("")));
    EXPECT_TRUE(Range::closed(1, 3).contains(3.0));
}

TEST(TomlRead, GenericGettersCheckTypeAndRange) {
    const toml::table root = flexfold::internal::parseTomlString(R"(
[run]
steps = 10
rate = 2.5
name = "abc"
flag = true
)",
                                                                 "run.toml");
    flexfold::internal::TableReader r(root, "run.toml", "run");
    EXPECT_EQ(r.getInt("steps", 1, 100), 10);
    EXPECT_DOUBLE_EQ(r.getDouble("rate", flexfold::internal::Range::positive(), "1/s"), 2.5);
    EXPECT_EQ(r.getString("name", {"abc", "def"}), "abc");
    EXPECT_TRUE(r.getBool("flag", false));
    EXPECT_EQ(r.getInt("missing", 7, 1, 100), 7);
    EXPECT_NO_THROW(r.checkKnownKeys());
    try {
        r.getInt("rate", 1, 10);
        ADD_FAILURE();
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("run.toml:4: [run] rate = 2.5: wrong type: a "
                                        "floating-point number; expected an integer 1..10"));
    }
}

// ----------------------------------------------------------- bad files ----

TEST(ModelFileBadInput, UnknownKeysSuggestTheNearestKnownKey) {
    expectRefused(R"(
[planform]
span_m = 0.2
root_chord_m = 0.4
[material]
youngs_modulus_Pa = 10e9
poisson_ratio = 0.3
density_kg_m3 = 1600
thicknes_m = 0.002
)",
                  {"[material] unknown key 'thicknes_m'", "did you mean 'thickness_m'?"});
    expectRefused(withMaterial(R"(
[planform]
span = 0.2
root_chord_m = 0.4
)"),
                  {"[planform]", "'span'", "did you mean 'span_m'?"});
    expectRefused(withMaterial(std::string(kPlanform) + "[basis]\nkinds = \"beam\"\n"),
                  {"[basis] unknown key 'kinds'", "did you mean 'kind'?"});
    expectRefused(withMaterial(std::string(kPlanform) + "[materials]\nx = 1\n"),
                  {"unknown table [materials]", "did you mean 'material'?"});
    expectRefused(withMaterial(std::string("descripton = \"x\"\n") + kPlanform),
                  {"unknown key 'descripton'", "did you mean 'description'?"});
}

TEST(ModelFileBadInput, WrongTypesAreRefused) {
    expectRefused(withMaterial(R"(
[planform]
span_m = "0.2 m"
root_chord_m = 0.4
)"),
                  {"model.toml:3: [planform] span_m = '0.2 m'", "wrong type: a string",
                   "expected a number > 0 [m]"});
    expectRefused(withMaterial(std::string(kPlanform) + "[basis]\nspanwise = 6.5\n"),
                  {"[basis] spanwise = 6.5", "wrong type", "expected an integer 1..32"});
    expectRefused(withMaterial(std::string(kPlanform) + "[basis]\nkind = 3\n"),
                  {"[basis] kind = 3", "wrong type: an integer", "\"polynomial\", \"beam\""});
    expectRefused(std::string("material = 3\n") + kPlanform,
                  {"[material] must be a table, but is an integer"});
}

TEST(ModelFileBadInput, MissingRequiredKeysAndTablesAreRefused) {
    expectRefused(withMaterial("[planform]\nspan_m = 0.2\n"),
                  {"[planform] missing required key 'root_chord_m'", "a number > 0 [m]"});
    expectRefused(kPlanform, {"missing required table [material]"});
    expectRefused(std::string(kPlanform) + "[material]\nyoungs_modulus_Pa = 1e9\n",
                  {"[material] missing required key 'poisson_ratio'", "-1 < value < 0.5"});
}

TEST(ModelFileBadInput, OutOfRangeValuesNameTheAllowedRange) {
    auto material = [](const std::string& key, const std::string& value) {
        std::string m = kMaterial;
        const size_t at = m.find(key + " = ");
        const size_t end = m.find('\n', at);
        return std::string(kPlanform) + m.substr(0, at) + key + " = " + value + m.substr(end);
    };
    expectRefused(material("thickness_m", "0"),
                  {"[material] thickness_m = 0: out of range; allowed: a number > 0 [m]"});
    expectRefused(material("thickness_m", "-0.002"), {"thickness_m = -0.002", "> 0"});
    expectRefused(material("youngs_modulus_Pa", "-1e9"),
                  {"youngs_modulus_Pa", "out of range", "> 0 [Pa]"});
    expectRefused(material("density_kg_m3", "0.0"), {"density_kg_m3 = 0.0", "> 0 [kg/m^3]"});
    expectRefused(material("density_kg_m3", "nan"), {"density_kg_m3 = nan", "out of range"});
    expectRefused(material("poisson_ratio", "0.5"),
                  {"poisson_ratio = 0.5", "allowed: a number -1 < value < 0.5"});
    expectRefused(material("poisson_ratio", "-1"), {"poisson_ratio = -1", "-1 < value < 0.5"});
    expectRefused(withMaterial("[planform]\nspan_m = 0\nroot_chord_m = 0.4\n"),
                  {"[planform] span_m = 0", "> 0 [m]"});
    expectRefused(withMaterial("[planform]\nspan_m = 0.2\nroot_chord_m = -0.4\n"),
                  {"root_chord_m = -0.4", "> 0 [m]"});
    expectRefused(withMaterial(std::string(kPlanform) + "leading_edge_sweep_deg = 90\n"),
                  {"leading_edge_sweep_deg = 90", "-90 < value < 90 [deg]"});
}

TEST(ModelFileBadInput, InconsistentPlanformsAreRefused) {
    expectRefused(withMaterial(std::string(kPlanform) + "leading_edge_sweep_deg = 70\n"),
                  {"leading_edge_sweep_deg = 70", "edges cross at x = 0.145", "tip chord"});
    expectRefused(withMaterial(std::string(kPlanform) + "tip_chord_m = 0.0\n"),
                  {"tip_chord_m = 0.0", "> 0 [m]"});
    expectRefused(
        withMaterial(std::string(kPlanform) + "tip_chord_m = 0.3\ntrailing_edge_sweep_deg = 2\n"),
        {"either trailing_edge_sweep_deg or tip_chord_m, not both"});
}

TEST(ModelFileBadInput, BadBasisValuesAreRefused) {
    auto basis = [](const std::string& lines) {
        return withMaterial(std::string(kPlanform) + "[basis]\n" + lines + "\n");
    };
    expectRefused(basis("kind = \"polynomal\""),
                  {"[basis] kind = 'polynomal'", "did you mean \"polynomial\"?"});
    expectRefused(basis("spanwise = 0"),
                  {"[basis] spanwise = 0: out of range; allowed: an integer 1..32"});
    expectRefused(basis("chordwise = 33"), {"chordwise = 33", "1..32"});
    expectRefused(
        basis("spanwise = 6\nquadrature_span = 5"),
        {"quadrature_span = 5", "too coarse for spanwise = 6", "0 (automatic) or 8..400"});
    expectRefused(basis("quadrature_chord = -1"), {"quadrature_chord = -1", "0..400"});
    expectRefused(basis("chordwise_reference = \"trailing_edge\""),
                  {"chordwise_reference = 'trailing_edge'", "\"leading_edge\", \"mid_chord\""});
}

TEST(ModelFileBadInput, SyntaxErrorsAndMissingFilesAreRefused) {
    expectRefused("[planform\nspan_m = 0.2\n", {"model.toml:1:", "TOML syntax error"});
    expectRefused(withMaterial(std::string(kPlanform) + "span_m = 0.3\n"),
                  {"TOML syntax error"});  // duplicate key
    try {
        flexfold::loadPlateModelFile("/nonexistent/plate.toml");
        ADD_FAILURE();
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("/nonexistent/plate.toml: cannot open the file"));
    }
}

TEST(ModelFile, MembraneForeshorteningKeysAreRead) {
    const auto spec = flexfold::parsePlateModelText(
        "[planform]\nspan_m = 0.3\nroot_chord_m = 0.3\n[material]\nyoungs_modulus_Pa = 1e10\n"
        "poisson_ratio = 0.3\ndensity_kg_m3 = 1600\nthickness_m = 0.002\n"
        "[basis]\nforeshortening = \"membrane\"\nin_plane_spanwise = 6\nin_plane_chordwise = "
        "5\nmembrane_modes = 4\n",
        "membrane.toml");
    EXPECT_EQ(spec.options.foreshortening, flexfold::ForeshorteningModel::Membrane);
    EXPECT_EQ(spec.options.inPlaneSpanwiseFunctions, 6);
    EXPECT_EQ(spec.options.inPlaneChordwiseFunctions, 5);
    EXPECT_EQ(spec.options.membraneModes, 4);
    try {
        flexfold::parsePlateModelText(
            "[planform]\nspan_m = 0.3\nroot_chord_m = 0.3\n[material]\nyoungs_modulus_Pa = 1e10\n"
            "poisson_ratio = 0.3\ndensity_kg_m3 = 1600\nthickness_m = "
            "0.002\n[basis]\nforeshortening = \"shell\"\n",
            "bad.toml");
        FAIL() << "an unknown foreshortening model was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("foreshortening"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("membrane"), std::string::npos) << e.what();
    }
}
