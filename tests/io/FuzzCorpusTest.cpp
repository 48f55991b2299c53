/** @file
 * The fuzzing regression corpus (tests/fuzz/corpus/) as a normal test: every
 * file goes through the same reader entry point and the same contract as the
 * libFuzzer targets (tests/fuzz/ReaderChecks.h): it is accepted with every
 * invariant holding, or refused with std::invalid_argument naming the file;
 * never a crash, never another exception type. Under the sanitizer build
 * (scripts/run-sanitized-tests.sh) this also replays, under ASan and UBSan,
 * every input the fuzzers ever found.
 *
 * One folder per reader: corpus/model (parsePlateModelText), corpus/wing
 * (parseFoldingWingText), corpus/scenario (parseScenarioText, relative model
 * paths resolved against examples/scenarios/). File names state the expected
 * outcome where it is known: "valid-*" must be accepted, "invalid-*" refused;
 * other names (copies of the examples, fuzzer finds) may go either way.
 */
#include "fuzz/ReaderChecks.h"

#include "flexfold/io/ModelFile.h"
#include "flexfold/wing/Scenario.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;
using flexfold::fuzz::CheckResult;
using flexfold::fuzz::Outcome;

namespace {

const fs::path kSource(FLEXFOLD_SOURCE_DIR);
const fs::path kCorpus = kSource / "tests" / "fuzz" / "corpus";
const std::string kScenarioBase = (kSource / "examples" / "scenarios").string();

using TextCheck = std::function<CheckResult(const std::string& text, const std::string& name)>;

struct Reader {
    std::string folder;
    TextCheck checkText;
    /** The file entry point: throws what the reader throws. */
    std::function<void(const std::string& path)> loadFile;
};

std::vector<Reader> readers() {
    return {
        {"model", flexfold::fuzz::checkModelText,
         [](const std::string& p) { flexfold::loadPlateModelFile(p); }},
        {"wing", flexfold::fuzz::checkWingText,
         [](const std::string& p) { flexfold::loadFoldingWingFile(p); }},
        {"scenario",
         [](const std::string& t, const std::string& n) {
             return flexfold::fuzz::checkScenarioText(t, n, kScenarioBase);
         },
         nullptr},  // loadScenarioFile resolves models against the corpus folder
    };
}

std::vector<fs::path> filesIn(const fs::path& dir) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
}

std::string readBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

bool startsWith(const std::string& s, const std::string& prefix) {
    return s.compare(0, prefix.size(), prefix) == 0;
}

const char* name(Outcome o) {
    return o == Outcome::Accepted ? "accepted" : o == Outcome::Refused ? "refused" : "FAILURE";
}

}  // namespace

TEST(FuzzCorpus, HasSeedsForEveryReader) {
    for (const Reader& r : readers()) {
        SCOPED_TRACE(r.folder);
        ASSERT_TRUE(fs::is_directory(kCorpus / r.folder)) << kCorpus / r.folder;
        int valid = 0, invalid = 0;
        for (const auto& f : filesIn(kCorpus / r.folder)) {
            valid += startsWith(f.filename().string(), "valid-");
            invalid += startsWith(f.filename().string(), "invalid-");
        }
        EXPECT_GE(valid, 2);
        EXPECT_GE(invalid, 10);
    }
}

TEST(FuzzCorpus, EveryFileIsAcceptedOrRefusedWithInvalidArgument) {
    for (const Reader& r : readers()) {
        for (const auto& f : filesIn(kCorpus / r.folder)) {
            const std::string base = f.filename().string();
            SCOPED_TRACE(r.folder + "/" + base);
            const CheckResult c = r.checkText(readBytes(f), base);
            EXPECT_NE(c.outcome, Outcome::Failure) << c.detail;
            if (startsWith(base, "valid-")) {
                EXPECT_EQ(c.outcome, Outcome::Accepted) << c.detail;
            }
            if (startsWith(base, "invalid-")) {
                EXPECT_EQ(c.outcome, Outcome::Refused) << "unexpectedly accepted";
            }
        }
    }
}

// The file entry points read the same bytes: same outcome, and a refusal
// names the path.
TEST(FuzzCorpus, LoadingTheFileGivesTheSameOutcome) {
    for (const Reader& r : readers()) {
        if (!r.loadFile) continue;
        for (const auto& f : filesIn(kCorpus / r.folder)) {
            const std::string base = f.filename().string();
            SCOPED_TRACE(r.folder + "/" + base);
            const CheckResult c = r.checkText(readBytes(f), base);
            Outcome fromFile = Outcome::Failure;
            try {
                r.loadFile(f.string());
                fromFile = Outcome::Accepted;
            } catch (const std::invalid_argument& e) {
                fromFile = Outcome::Refused;
                EXPECT_NE(std::string(e.what()).find(f.string()), std::string::npos) << e.what();
            } catch (const std::exception& e) {
                ADD_FAILURE() << "the file reader threw " << typeid(e).name() << ": " << e.what();
            }
            EXPECT_EQ(fromFile, c.outcome)
                << "text: " << name(c.outcome) << ", file: " << name(fromFile);
        }
    }
}

// The checked-in examples are the readers' main use (the corpus holds copies
// as fuzzing seeds): every model file is a plate or a folding-wing model, and
// every scenario is accepted.
TEST(FuzzCorpus, ExampleFilesAreAccepted) {
    int n = 0;
    for (const auto& f : filesIn(kSource / "examples" / "models")) {
        if (f.extension() != ".toml") continue;
        ++n;
        const std::string text = readBytes(f), base = f.filename().string();
        const CheckResult plate = flexfold::fuzz::checkModelText(text, base);
        const CheckResult wing = flexfold::fuzz::checkWingText(text, base);
        EXPECT_TRUE(plate.outcome == Outcome::Accepted || wing.outcome == Outcome::Accepted)
            << f << ": as a plate model: " << plate.detail << "; as a wing: " << wing.detail;
    }
    EXPECT_GE(n, 3);
    for (const auto& f : filesIn(kScenarioBase)) {
        if (f.extension() != ".toml") continue;
        const CheckResult c =
            flexfold::fuzz::checkScenarioText(readBytes(f), f.filename().string(), kScenarioBase);
        EXPECT_EQ(c.outcome, Outcome::Accepted) << f << ": " << c.detail;
    }
}

// The messages of some refusals, so that the corpus also pins down that each
// is refused for the right reason (not an unrelated earlier error).
TEST(FuzzCorpus, RefusalsGiveTheReason) {
    const std::vector<std::pair<std::string, std::string>> expected = {
        {"model/invalid-empty.toml", "missing required table [planform]"},
        {"model/invalid-nan.toml", "thickness_m = nan: out of range"},
        {"model/invalid-inf.toml", "span_m = inf: out of range"},
        {"model/invalid-negative-density.toml", "density_kg_m3 = -1600.0: out of range"},
        {"model/invalid-duplicate-key.toml", "TOML syntax error"},
        {"model/invalid-unicode-keys.toml", "unknown key 'spän_m'"},
        {"model/invalid-tomlpp-unreachable-bare-key.toml", "non-ASCII character outside"},
        {"model/invalid-wrong-type-string.toml", "span_m = '0.2 m': wrong type: a string"},
        {"model/invalid-tomlpp-formatter-small-float-array.toml",
         "root_chord_m = [ 0.4, 0.01 ]: wrong type"},
        {"model/invalid-tomlpp-formatter-int64-min-array.toml",
         "= [ -9223372036854775808 ]: wrong type"},
        {"model/invalid-tomlpp-formatter-inline-table.toml",
         "root_chord_m = { ... }: wrong type: a table"},
        {"model/invalid-int64-max.toml", "out of range; allowed: an integer 1..32"},
        {"model/invalid-crossing-edges.toml", "edges cross"},
        {"model/invalid-misspelt-key.toml", "did you mean 'thickness_m'"},
        {"model/invalid-quadrature-too-coarse.toml", "too coarse"},
        {"model/invalid-tomlpp-unreachable-issue190.toml", "unknown key 's'"},
        {"model/invalid-tomlpp-unreachable-escape.toml", "invalid escape sequence"},
        {"model/invalid-nonascii-in-literal-string.toml",
         "non-ASCII character in a literal string"},
        {"wing/invalid-chords-do-not-meet.toml", "must equal the inner panel's tip chord"},
        {"wing/invalid-mass-unphysical-inertia.toml", "not a physical inertia"},
        {"scenario/invalid-support-on-root-edge.toml", "on the clamped root edge x = 0"},
        {"scenario/invalid-spring-outside-plate.toml", "is outside the outer plate"},
        {"scenario/invalid-supports-not-array-of-tables.toml", "array of tables [[supports]]"},
        {"wing/invalid-inner-angle-in-rad.toml", "angles in flexfold files are in degrees"},
        {"scenario/invalid-model-missing-file.toml", "does not exist"},
        {"scenario/invalid-model-is-a-directory.toml", "not a regular file"},
        {"scenario/invalid-model-is-dev-zero.toml", "not a regular file"},
        {"scenario/invalid-report-interval-longer-than-run.toml", "longer than the run"},
        {"scenario/invalid-schedule-outside-stops.toml", "outside the hinge stops"},
        {"scenario/invalid-more-modes-than-basis.toml",
         "modes = 500: out of range; allowed: an integer 1..64"},
        {"scenario/invalid-point-load-outside-plate.toml", "outside the outer plate"},
    };
    for (const auto& [file, needle] : expected) {
        SCOPED_TRACE(file);
        const fs::path p = kCorpus / file;
        ASSERT_TRUE(fs::exists(p));
        const std::string folder = file.substr(0, file.find('/'));
        const std::string base = p.filename().string();
        const std::string text = readBytes(p);
        const CheckResult c = folder == "model" ? flexfold::fuzz::checkModelText(text, base)
                              : folder == "wing"
                                  ? flexfold::fuzz::checkWingText(text, base)
                                  : flexfold::fuzz::checkScenarioText(text, base, kScenarioBase);
        ASSERT_EQ(c.outcome, Outcome::Refused) << c.detail;
        EXPECT_NE(c.detail.find(needle), std::string::npos) << c.detail;
    }
}
