// Studies (include/flexfold/Studies.h): study-file errors by message, shards
// + merge = one unsharded run, an interrupted study leaves nothing that looks
// complete, and the studies' physics against independent results (plate
// Ritz frequencies, the two-panel servo pendulum in closed form, the modal
// single-DOF steady state).
#include "flexfold/studies/ModeShapePoses.h"
#include "flexfold/studies/Studies.h"
#include "studies/internal/Study.h"

#include "support/SmallWing.h"
#include "support/TestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using flexfold::Fidelity;
using ::testing::HasSubstr;

namespace {

const std::string kModel = flexfold::test::smallWingModelToml(5, 4);

const std::string kScenario = flexfold::test::studyBaseScenarioToml();

std::string readText(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
}

void writeText(const std::string& p, const std::string& t) {
    std::ofstream out(p, std::ios::binary);
    out << t;
}

/** A progress callback writing each report's line to `out`. */
std::function<void(const flexfold::ProgressReport&)> linesTo(std::ostream& out) {
    return [&out](const flexfold::ProgressReport& p) { out << p.detail << '\n'; };
}

class StudiesTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = (fs::temp_directory_path() /
                ("flexfold-studies-" + std::to_string(::getpid()) + "-" + info->name()))
                   .string();
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        writeText(dir_ + "/wing.toml", kModel);
        writeText(dir_ + "/base.toml", kScenario);
    }
    void TearDown() override { fs::remove_all(dir_); }
    flexfold::StudySpec parse(const std::string& text) {
        return flexfold::parseStudyText(text, dir_ + "/study.toml", dir_);
    }
    std::string errorOf(const std::string& text) {
        try {
            parse(text);
        } catch (const std::invalid_argument& e) {
            return e.what();
        }
        return "(no error)";
    }
    std::string dir_;
};

const char* kTorque = R"(
study = "torque-sweep"
scenario = "base.toml"
[torque]
frequencies_Hz = [0.5, 2.0]
amplitudes_N_m = [0.04]
end_s = 0.1
window_start_s = 0.05
)";

// ------------------------------------------------------------- errors --

TEST_F(StudiesTest, UnknownStudyNamesTheValueTheNearestAndTheAllowed) {
    const std::string e = errorOf("study = \"torque-swep\"\nscenario = \"base.toml\"\n");
    EXPECT_THAT(e, HasSubstr("study.toml"));
    EXPECT_THAT(e, HasSubstr("study"));
    EXPECT_THAT(e, HasSubstr("torque-swep"));
    EXPECT_THAT(e, HasSubstr("did you mean 'torque-sweep'"));
    EXPECT_THAT(e, HasSubstr("allowed: torque-sweep, frequencies, excitation, compare"));
}

TEST_F(StudiesTest, MissingStudyKeyIsRefused) {
    EXPECT_THAT(errorOf("scenario = \"base.toml\"\n"), HasSubstr("missing required key 'study'"));
}

TEST_F(StudiesTest, BadAngleUnitsAreRefused) {
    const std::string e = errorOf(
        "study = \"frequencies\"\nscenario = \"base.toml\"\n[frequencies]\nfold_angles_rad = [0.0, "
        "0.35]\n"
        "root_hinge = \"locked\"\nfold_hinge = \"locked\"\n");
    EXPECT_THAT(e, HasSubstr("fold_angles_rad"));
    EXPECT_THAT(e, HasSubstr("bad angle unit"));
    EXPECT_THAT(e, HasSubstr("fold_angles_deg"));
}

TEST_F(StudiesTest, OutOfRangeAngleIsRefused) {
    const std::string e = errorOf(
        "study = \"frequencies\"\nscenario = \"base.toml\"\n[frequencies]\nfold_angles_deg = [0.0, "
        "400.0]\n"
        "root_hinge = \"locked\"\nfold_hinge = \"locked\"\n");
    EXPECT_THAT(e, HasSubstr("fold_angles_deg"));
    EXPECT_THAT(e, HasSubstr("400"));
    EXPECT_THAT(e, HasSubstr("-180 <= value <= 180"));
}

TEST_F(StudiesTest, NegativeDurationIsRefused) {
    const std::string e = errorOf(std::string(kTorque) + "duration_s = -5.0\n");
    // duration_s after a table belongs to the table: put it at the top.
    const std::string e2 = errorOf("duration_s = -5.0\n" + std::string(kTorque));
    EXPECT_THAT(e2, HasSubstr("duration_s"));
    EXPECT_THAT(e2, HasSubstr("-5"));
    EXPECT_THAT(e2, HasSubstr("> 0"));
    EXPECT_THAT(e, HasSubstr("duration_s"));  // unknown key of [torque], nearest suggested
}

TEST_F(StudiesTest, MissingModelAndScenarioFilesAreRefused) {
    const std::string e = errorOf("model = \"no-such-wing.toml\"\n" + std::string(kTorque));
    EXPECT_THAT(e, HasSubstr("model"));
    EXPECT_THAT(e, HasSubstr("no-such-wing.toml"));
    EXPECT_THAT(e, HasSubstr("does not exist"));
    const std::string e2 = errorOf("study = \"compare\"\nscenario = \"nope.toml\"\n");
    EXPECT_THAT(e2, HasSubstr("scenario"));
    EXPECT_THAT(e2, HasSubstr("nope.toml"));
    EXPECT_THAT(e2, HasSubstr("does not exist"));
    EXPECT_THAT(errorOf("study = \"compare\"\n"), HasSubstr("missing required key 'scenario'"));
}

TEST_F(StudiesTest, TablesOfOtherStudiesUnknownKeysAndBadFidelitiesAreRefused) {
    EXPECT_THAT(
        errorOf(
            "study = \"compare\"\nscenario = \"base.toml\"\n[torque]\nfrequencies_Hz = [1.0]\n"),
        HasSubstr("this table is for study = \"torque-sweep\""));
    EXPECT_THAT(
        errorOf("study = \"compare\"\nscenario = \"base.toml\"\nfidelitys = [\"linear\"]\n"),
        HasSubstr("fidelities"));
    EXPECT_THAT(
        errorOf("study = \"compare\"\nscenario = \"base.toml\"\nfidelities = [\"linearr\"]\n"),
        HasSubstr("not one of: rigid, linear, nonlinear"));
    EXPECT_THAT(
        errorOf(
            "study = \"compare\"\nscenario = \"base.toml\"\n[compare]\noutputs = [\"w_tipp_m\"]\n"),
        HasSubstr("did you mean 'w_tip_m'"));
    EXPECT_THAT(errorOf(std::string(kTorque) + "window_start_s = 0.3\n"),
                HasSubstr("window_start_s"));
}

// Each kind reads its own table: a key of another kind there is unknown,
// named with the table (= the kind) and the known keys.
TEST_F(StudiesTest, IntegratorTableOverridesTheScenarios) {
    const std::string head =
        "study = \"compare\"\nscenario = \"base.toml\"\n[compare]\noutputs = [\"w_tip_m\"]\n";
    // The base scenario names no integrator: the default.
    const flexfold::StudySpec d = parse(head);
    EXPECT_EQ(d.base.integration.method, flexfold::ScenarioSpec().integration.method);
    const flexfold::StudySpec rk =
        parse(head + "[integrator]\nmethod = \"rk-merson\"\naccuracy = 1e-8\n");
    EXPECT_EQ(rk.base.integration.method, "rk-merson");
    EXPECT_EQ(rk.base.integration.accuracy, 1e-8);
    // Without a method, the scenario's goes on and the key changes only itself.
    const flexfold::StudySpec ga = parse(head + "[integrator]\nspectral_radius = 0.5\n");
    EXPECT_EQ(ga.base.integration.method, d.base.integration.method);
    EXPECT_EQ(ga.base.integration.spectralRadius, 0.5);
    EXPECT_EQ(ga.base.integration.accuracy, d.base.integration.accuracy);
    const std::string e = errorOf(head + "[integrator]\nmethod = \"rk3\"\nspectral_radius = 0.5\n");
    EXPECT_THAT(e, HasSubstr("study.toml"));
    EXPECT_THAT(e, HasSubstr("spectral_radius"));
    EXPECT_THAT(errorOf(head + "[integrator]\nmethodd = \"rk3\"\n"), HasSubstr("methodd"));
}

TEST_F(StudiesTest, EachKindsTableRefusesTheKeysOfAnother) {
    const std::string fold =
        "fold_angles_deg = [0.0]\nroot_hinge = \"locked\"\n"
        "fold_hinge = \"locked\"\n";
    const struct {
        const char* study;
        const char* table;
        std::string keys;
        const char* foreignKey;
    } cases[] = {
        {"torque-sweep", "torque", "frequencies_Hz = [1.0]\n", "fold_angles_deg"},
        {"torque-sweep", "torque", "frequencies_Hz = [1.0]\n", "reference"},
        {"frequencies", "frequencies", fold, "amplitude"},
        {"frequencies", "frequencies", fold, "window_start_s"},
        {"excitation", "excitation", fold, "reported_modes"},
        {"excitation", "excitation", fold, "amplitudes_N_m"},
        {"compare", "compare", "", "frequencies_Hz"},
        {"compare", "compare", "", "root_hinge"},
    };
    for (const auto& c : cases) {
        const std::string e =
            errorOf(std::string("study = \"") + c.study + "\"\nscenario = \"base.toml\"\n[" +
                    c.table + "]\n" + c.keys + c.foreignKey + " = 1.0\n");
        EXPECT_THAT(e,
                    HasSubstr(std::string("[") + c.table + "] unknown key '" + c.foreignKey + "'"))
            << c.study;
        EXPECT_THAT(e, HasSubstr("Known keys here")) << c.study;
    }
}

TEST_F(StudiesTest, TheReaderMakesTheKindNamedByTheFile) {
    const std::string fold =
        "fold_angles_deg = [0.0]\nroot_hinge = \"locked\"\n"
        "fold_hinge = \"locked\"\n";
    const std::pair<flexfold::StudyKind, std::string> files[] = {
        {flexfold::StudyKind::TorqueSweep, kTorque},
        {flexfold::StudyKind::Frequencies,
         "study = \"frequencies\"\nscenario = \"base.toml\"\n[frequencies]\n" + fold},
        {flexfold::StudyKind::Excitation,
         "study = \"excitation\"\nscenario = \"base.toml\"\n[excitation]\n" + fold},
        {flexfold::StudyKind::Compare, "study = \"compare\"\nscenario = \"base.toml\"\n"}};
    for (const auto& [kind, text] : files) {
        const flexfold::StudySpec spec = parse(text);
        EXPECT_EQ(spec.getKind(), kind) << text;
        EXPECT_EQ(flexfold::studyKindFromString(flexfold::toString(kind)), kind);
        EXPECT_EQ(flexfold::internal::getStudyKindEntry(kind).make()->getKind(), kind);
        // Every case.json says which kind made it.
        for (const auto& c : flexfold::makeStudyCases(spec))
            EXPECT_EQ(flexfold::internal::makeCaseHeader(spec, c).at("study"),
                      flexfold::toString(kind));
    }
    EXPECT_EQ(flexfold::internal::getStudyKinds().size(), 4u);
    EXPECT_THAT([] { flexfold::StudySpec().getKind(); },
                ::testing::ThrowsMessage<std::logic_error>(HasSubstr("no study read")));
    flexfold::StudyOptions o;
    o.outDir = dir_ + "/never";
    EXPECT_THAT([&] { flexfold::runStudy(flexfold::StudySpec(), o); },
                ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("no study read")));
}

TEST(StudyShardTest, ParsesAndRefuses) {
    const flexfold::StudyShard s = flexfold::StudyShard::parse("2/3");
    EXPECT_EQ(s.index, 2);
    EXPECT_EQ(s.count, 3);
    EXPECT_TRUE(s.contains(1));
    EXPECT_TRUE(s.contains(4));
    EXPECT_FALSE(s.contains(0));
    for (const char* bad : {"3/2", "0/4", "a/b", "2", "-1/3", "1/0"}) {
        try {
            flexfold::StudyShard::parse(bad);
            ADD_FAILURE() << bad << " accepted";
        } catch (const std::invalid_argument& e) {
            EXPECT_THAT(std::string(e.what()), HasSubstr(std::string("'") + bad + "'"));
            EXPECT_THAT(std::string(e.what()), HasSubstr("1 <= i <= n"));
        }
    }
    // A shard built by hand is checked by runStudy (count 0 divided by zero).
    for (const auto& [i, n] : {std::pair<int, int>{1, 0}, {3, 2}, {0, 4}}) {
        flexfold::StudyOptions o;
        o.outDir = "never-written";
        o.shard.index = i;
        o.shard.count = n;
        EXPECT_THAT([&] { flexfold::runStudy(flexfold::StudySpec(), o); },
                    ::testing::ThrowsMessage<std::invalid_argument>(
                        HasSubstr("study: shard " + std::to_string(i) + "/" + std::to_string(n) +
                                  " is out of range")));
    }
    EXPECT_FALSE(fs::exists("never-written"));
}

// ----------------------------------------------------- shards and merge --

TEST_F(StudiesTest, ShardsMergedEqualTheUnshardedRun) {
    const flexfold::StudySpec spec = parse("duration_s = 0.12\n" + std::string(kTorque));
    const auto cases = flexfold::makeStudyCases(spec);
    ASSERT_EQ(cases.size(), 4u);
    flexfold::StudyOptions all;
    all.outDir = dir_ + "/all";
    all.threads = 2;
    const flexfold::StudyRunResult ra = flexfold::runStudy(spec, all);
    ASSERT_TRUE(ra.complete);
    for (int i = 1; i <= 2; ++i) {
        flexfold::StudyOptions o;
        o.outDir = dir_ + "/shard" + std::to_string(i);
        o.threads = 1;
        o.shard = flexfold::StudyShard::parse(std::to_string(i) + "/2");
        const flexfold::StudyRunResult r = flexfold::runStudy(spec, o);
        EXPECT_TRUE(r.complete);
        EXPECT_EQ(r.casesRun, 2);
        EXPECT_FALSE(fs::exists(o.outDir + "/results.csv")) << "a shard writes no study results";
    }
    // Merging an incomplete set is refused, naming the missing case.
    try {
        flexfold::mergeStudyShards(spec, {dir_ + "/shard1"}, dir_ + "/partial-merge");
        ADD_FAILURE() << "merge of one shard of two accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(std::string(e.what()), HasSubstr("is in none of the shard folders"));
    }
    const flexfold::StudyRunResult rm =
        flexfold::mergeStudyShards(spec, {dir_ + "/shard1", dir_ + "/shard2"}, dir_ + "/merged");
    EXPECT_TRUE(rm.complete);
    EXPECT_EQ(readText(dir_ + "/all/results.csv"), readText(dir_ + "/merged/results.csv"));
    EXPECT_GT(readText(dir_ + "/all/results.csv").size(), 100u);
    for (const auto& c : cases) {
        const std::string a = readText(dir_ + "/all/cases/" + c.id + "/timeseries.csv");
        EXPECT_GT(a.size(), 1000u) << c.id;
        EXPECT_EQ(a, readText(dir_ + "/merged/cases/" + c.id + "/timeseries.csv")) << c.id;
    }
    // A shard of another study is refused.
    const flexfold::StudySpec other =
        parse("duration_s = 0.12\n" + std::string(kTorque) + "divergence_limit_m = 0.1\n");
    try {
        flexfold::mergeStudyShards(other, {dir_ + "/shard1", dir_ + "/shard2"}, dir_ + "/other");
        ADD_FAILURE() << "merge of another study's shards accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(std::string(e.what()), HasSubstr("made from other inputs"));
    }
}

TEST_F(StudiesTest, DefaultWindowAfterTheRunNamesItsValue) {
    // duration 0.3 s, no end_s: the drive ends at 0.3 s and the window would start there.
    const std::string e = errorOf(
        "study = \"torque-sweep\"\nscenario = \"base.toml\"\n[torque]\nfrequencies_Hz = [1.0]\n");
    EXPECT_THAT(e, HasSubstr("window_start_s is not set and its default, end_s = 0.3 s"));
    EXPECT_THAT(e, HasSubstr("duration_s = 0.3 s"));
    EXPECT_THAT(
        errorOf(
            "study = \"torque-sweep\"\nscenario = \"base.toml\"\n[torque]\nfrequencies_Hz = [1.0]\n"
            "window_start_s = 0.4\n"),
        HasSubstr("window_start_s = 0.4"));
}

TEST_F(StudiesTest, ExcitationIsASineWhateverTheBasesModalLoad) {
    // A base scenario with its own modal load (a phase): the excitation study's
    // load is p sin(2 pi F t) on the study's mode.
    writeText(dir_ + "/loaded.toml",
              std::string(kScenario) +
                  "[loads.modal]\nmode = 2\nkind = \"sine\"\namplitude = 3.0\n"
                  "frequency_Hz = 7.0\nphase_deg = 90.0\nstart_s = 0.1\n");
    const flexfold::StudySpec spec = parse(R"(
study = "excitation"
scenario = "loaded.toml"
[excitation]
fold_angles_deg = [0.0]
root_hinge = "locked"
fold_hinge = "locked"
amplitude = 0.5
frequency_Hz = 10.0
)");
    const auto cases = flexfold::makeStudyCases(spec);
    ASSERT_EQ(cases.size(), 2u);
    for (const auto& c : cases) {
        EXPECT_EQ(c.scenario.modalLoadMode, 0);
        EXPECT_EQ(c.scenario.modalLoad.phase_rad, 0.0) << c.id;
        EXPECT_EQ(c.scenario.modalLoad.start_s, 0.0);
        EXPECT_DOUBLE_EQ(c.scenario.modalLoad(0.01), 0.5 * std::sin(2 * M_PI * 10.0 * 0.01))
            << c.id;
    }
}

TEST_F(StudiesTest, CasesWithTheSameIdAreRefusedNamingTheValues) {
    // A repeated value, or one equal to the id's 6 digits, would make two cases
    // share (and race on) one cases/<id> folder.
    const std::string dupFreq =
        "study = \"torque-sweep\"\nscenario = \"base.toml\"\n[torque]\n"
        "frequencies_Hz = [0.5, 2.0, 0.5000001]\nend_s = 0.1\nwindow_start_s = 0.05\n";
    EXPECT_THAT(
        [&] { flexfold::makeStudyCases(parse(dupFreq)); },
        ::testing::ThrowsMessage<std::invalid_argument>(::testing::AllOf(
            HasSubstr("frequencies_Hz 0.5 and 0.5000001"), HasSubstr("'linear_f0.5Hz_A0.04Nm'"))));
    const std::string dupAmp =
        "study = \"torque-sweep\"\nscenario = \"base.toml\"\n[torque]\n"
        "frequencies_Hz = [0.5]\namplitudes_N_m = [0.04, 0.04]\nend_s = 0.1\n";
    EXPECT_THAT(
        [&] { flexfold::makeStudyCases(parse(dupAmp)); },
        ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("amplitudes_N_m 0.04 and 0.04")));
    const std::string dupAngle =
        "study = \"frequencies\"\nscenario = \"base.toml\"\n[frequencies]\n"
        "fold_angles_deg = [20.0, 20.0]\nroot_hinge = \"locked\"\nfold_hinge = \"locked\"\n";
    EXPECT_THAT(
        [&] { flexfold::makeStudyCases(parse(dupAngle)); },
        ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("fold_angles_deg 20 and 20")));
    flexfold::StudyOptions o;
    o.outDir = dir_ + "/dup";
    EXPECT_THROW(flexfold::runStudy(parse(dupFreq), o), std::invalid_argument);
    EXPECT_EQ(flexfold::makeStudyCases(parse(kTorque)).size(), 4u);  // distinct values still run
}

// ----------------------------------------------------------- interrupt --

void expectNothingLooksComplete(const std::string& out) {
    const nlohmann::json s = nlohmann::json::parse(readText(out + "/summary.json"));
    EXPECT_FALSE(s.at("complete").get<bool>());
    EXPECT_FALSE(fs::exists(out + "/results.csv"));
    for (const auto& e : fs::recursive_directory_iterator(out)) {
        const std::string name = e.path().filename().string();
        EXPECT_EQ(name.find(".tmp."), std::string::npos) << e.path();
        if (name == "case.json") {
            const nlohmann::json c = nlohmann::json::parse(readText(e.path().string()));
            if (c.at("complete").get<bool>())
                continue;  // finished before the signal: a real result
            const std::string csv = readText(e.path().parent_path().string() + "/timeseries.csv");
            EXPECT_EQ(csv.rfind("# partial: interrupted", 0), 0u) << e.path();
        }
    }
}

TEST_F(StudiesTest, InterruptedStudyLeavesNoPartialFileThatLooksComplete) {
    const flexfold::StudySpec spec = parse(kTorque);
    volatile std::sig_atomic_t flag = SIGINT;
    flexfold::StudyOptions o;
    o.outDir = dir_ + "/out";
    o.threads = 2;
    o.control.stopFlag = &flag;
    std::ostringstream progress;
    o.control.onProgress = linesTo(progress);
    const flexfold::StudyRunResult r = flexfold::runStudy(spec, o);
    EXPECT_FALSE(r.complete);
    EXPECT_TRUE(r.interrupted);
    EXPECT_EQ(progress.str().find(": start "), std::string::npos)
        << "no case started: " << progress.str();
    expectNothingLooksComplete(o.outDir);
    try {
        flexfold::mergeStudyShards(spec, {o.outDir}, dir_ + "/merged");
        ADD_FAILURE() << "merge of an interrupted run accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(std::string(e.what()), HasSubstr("incomplete"));
    }
}

/** Progress stream that raises `signal` in `flag` when a line containing
 * `mark` is written: an interrupt delivered at a known point of a case. */
class RaiseOnProgressLine : public std::streambuf {
public:
    RaiseOnProgressLine(volatile std::sig_atomic_t& flag, int signal, std::string mark)
        : flag_(flag), signal_(signal), mark_(std::move(mark)) {}
    const std::string& text() const { return text_; }

protected:
    int overflow(int c) override {
        if (c == traits_type::eof()) return traits_type::not_eof(c);
        line_ += char(c);
        if (c == '\n') {
            if (line_.find(mark_) != std::string::npos) flag_ = signal_;
            text_ += line_;
            line_.clear();
        }
        return c;
    }
    std::streamsize xsputn(const char* s, std::streamsize n) override {
        for (std::streamsize i = 0; i < n; ++i) overflow(static_cast<unsigned char>(s[i]));
        return n;
    }

private:
    volatile std::sig_atomic_t& flag_;
    int signal_;
    std::string mark_, line_, text_;
};

TEST_F(StudiesTest, InterruptDuringACaseMarksItPartial) {
    // The signal arrives while the first case runs: set by the case's own
    // 25 % progress line, so the case has started and has samples to write,
    // and the next sample sees it.
    const flexfold::StudySpec spec = parse("duration_s = 3.0\n" + std::string(kTorque));
    volatile std::sig_atomic_t flag = 0;
    RaiseOnProgressLine buf(flag, SIGTERM, ": 25%");
    std::ostream progress(&buf);
    flexfold::StudyOptions o;
    o.outDir = dir_ + "/out";
    o.threads = 1;
    o.control.stopFlag = &flag;
    o.control.onProgress = linesTo(progress);
    const flexfold::StudyRunResult r = flexfold::runStudy(spec, o);
    ASSERT_EQ(int(flag), SIGTERM) << "no 25 % line: " << buf.text();
    EXPECT_FALSE(r.complete);
    EXPECT_TRUE(r.interrupted);
    EXPECT_EQ(r.casesRun, 1) << buf.text();
    ASSERT_EQ(r.caseIds.size(), 1u);
    expectNothingLooksComplete(o.outDir);
    // The case that ran is on disk, marked partial; no other case started.
    const std::string dir = o.outDir + "/cases/" + r.caseIds[0];
    const nlohmann::json c = nlohmann::json::parse(readText(dir + "/case.json"));
    EXPECT_FALSE(c.at("complete").get<bool>());
    EXPECT_EQ(readText(dir + "/timeseries.csv").rfind("# partial: interrupted", 0), 0u);
    int caseFiles = 0;
    for (const auto& e : fs::recursive_directory_iterator(o.outDir))
        caseFiles += e.path().filename() == "case.json";
    EXPECT_EQ(caseFiles, 1);
    EXPECT_EQ(buf.text().find(": start ", buf.text().find(": 25%")), std::string::npos)
        << buf.text();
}

TEST_F(StudiesTest, InterruptedRunDoesNotCountAnotherStudysCasesAsDone) {
    // A complete run of one study, then another study (same case ids) into the
    // same folder, interrupted before any case starts: the old case.json files
    // are not this run's cases.
    flexfold::StudyOptions o;
    o.outDir = dir_ + "/out";
    o.threads = 1;
    ASSERT_TRUE(
        flexfold::runStudy(parse("duration_s = 0.12\n" + std::string(kTorque)), o).complete);
    volatile std::sig_atomic_t flag = SIGINT;
    o.control.stopFlag = &flag;
    const flexfold::StudySpec other = parse("duration_s = 0.13\n" + std::string(kTorque));
    const flexfold::StudyRunResult r = flexfold::runStudy(other, o);
    EXPECT_FALSE(r.complete);
    EXPECT_EQ(r.casesRun, 0);
    EXPECT_TRUE(r.caseIds.empty());
    const nlohmann::json s = nlohmann::json::parse(readText(o.outDir + "/summary.json"));
    EXPECT_TRUE(s.at("cases_complete").empty()) << s.at("cases_complete").dump();
    EXPECT_EQ(s.at("cases_incomplete_or_not_run").size(), 4u);
}

// ------------------------------------------------------ README tables --

/** The rows of a CSV file, split at commas. */
std::vector<std::vector<std::string>> readCsvRows(const std::string& path) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(readText(path));
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> row;
        std::string cell;
        std::istringstream ls(line);
        while (std::getline(ls, cell, ',')) row.push_back(cell);
        rows.push_back(row);
    }
    return rows;
}

// The README's Table 1 (`flexfold frequencies
// examples/studies/frequencies-table1.toml`): the Section 4 wing on servo
// hinges at fold 0, 20, 40 deg, rigid / linear / nonlinear, the first four
// frequencies [Hz] to two decimals and lambda to three, as printed there.
// Prints the rows.
TEST_F(StudiesTest, Table1OfTheReadme) {
    const flexfold::StudySpec spec = flexfold::loadStudyFile(
        std::string(FLEXFOLD_SOURCE_DIR) + "/examples/studies/frequencies-table1.toml");
    flexfold::StudyOptions o;
    o.outDir = dir_ + "/table1";
    o.threads = 2;
    const flexfold::StudyRunResult r = flexfold::runStudy(spec, o);
    ASSERT_TRUE(r.complete);
    const auto rows = readCsvRows(o.outDir + "/results.csv");
    ASSERT_FALSE(rows.empty());
    const auto& head = rows[0];
    auto column = [&](const std::string& name) {
        const auto it = std::find(head.begin(), head.end(), name);
        EXPECT_NE(it, head.end()) << name;
        return size_t(it - head.begin());
    };
    struct Cell {
        double f, lambda;  // f < 0: no such mode ("-")
    };
    struct Expected {
        const char* fidelity;
        double fold_deg;
        Cell mode[4];
    };
    const Expected table[] = {
        {"rigid", 0, {{5.30, 0.880}, {14.04, 2.332}, {-1, 0}, {-1, 0}}},
        {"linear", 0, {{5.19, 0.862}, {13.38, 2.223}, {31.62, 5.252}, {53.69, 8.918}}},
        {"nonlinear", 0, {{5.19, 0.862}, {13.38, 2.223}, {31.62, 5.252}, {53.69, 8.918}}},
        {"rigid", 20, {{5.36, 0.890}, {13.35, 2.218}, {-1, 0}, {-1, 0}}},
        {"linear", 20, {{5.25, 0.872}, {12.75, 2.119}, {31.62, 5.252}, {53.67, 8.915}}},
        {"nonlinear", 20, {{5.25, 0.872}, {12.75, 2.119}, {31.62, 5.252}, {53.67, 8.915}}},
        {"rigid", 40, {{5.55, 0.922}, {11.83, 1.965}, {-1, 0}, {-1, 0}}},
        {"linear", 40, {{5.44, 0.904}, {11.34, 1.884}, {31.62, 5.252}, {53.63, 8.909}}},
        {"nonlinear", 40, {{5.44, 0.904}, {11.34, 1.884}, {31.62, 5.252}, {53.63, 8.909}}},
    };
    const size_t cFid = column("fidelity"), cFold = column("fold_angle_deg");
    int matched = 0;
    for (const Expected& e : table)
        for (size_t i = 1; i < rows.size(); ++i) {
            const auto& row = rows[i];
            if (row.size() <= cFold || row[cFid] != e.fidelity ||
                std::abs(std::stod(row[cFold]) - e.fold_deg) > 1e-9)
                continue;
            ++matched;
            std::printf("Table 1, %s, fold %g deg:", e.fidelity, e.fold_deg);
            for (int k = 0; k < 4; ++k) {
                const size_t cf = column("f" + std::to_string(k + 1) + "_Hz");
                const size_t cl = column("lambda" + std::to_string(k + 1));
                const size_t ch = column("hinge_share" + std::to_string(k + 1));
                const bool present = cf < row.size() && !row[cf].empty();
                if (e.mode[k].f < 0) {
                    EXPECT_FALSE(present) << e.fidelity << " " << e.fold_deg << " mode " << k + 1;
                    std::printf(" -");
                    continue;
                }
                ASSERT_TRUE(present) << e.fidelity << " " << e.fold_deg << " mode " << k + 1;
                const double f = std::stod(row[cf]), l = std::stod(row[cl]);
                std::printf(" %.3f (%.4f; hinge share %.3f)", f, l,
                            ch < row.size() && !row[ch].empty() ? std::stod(row[ch]) : -1.0);
                EXPECT_NEAR(f, e.mode[k].f, 0.5e-2 * (1 + 1e-9))
                    << e.fidelity << " " << e.fold_deg << " mode " << k + 1;
                EXPECT_NEAR(l, e.mode[k].lambda, 0.5e-3 * (1 + 1e-9))
                    << e.fidelity << " " << e.fold_deg << " mode " << k + 1;
            }
            std::printf("\n");
        }
    EXPECT_EQ(matched, 9);
}

// ------------------------------------------------------------- physics --

std::vector<double> caseFrequencies(const std::string& out, const std::string& id) {
    const nlohmann::json c = nlohmann::json::parse(readText(out + "/cases/" + id + "/case.json"));
    return c.at("frequencies_Hz").get<std::vector<double>>();
}

TEST_F(StudiesTest, LockedHingesGiveThePlatesRitzFrequencies) {
    const flexfold::StudySpec spec = parse(R"(
study = "frequencies"
scenario = "base.toml"
fidelities = ["linear", "nonlinear"]
[frequencies]
fold_angles_deg = [30.0]
root_hinge = "locked"
fold_hinge = "locked"
reported_modes = 3
)");
    flexfold::StudyOptions o;
    o.outDir = dir_ + "/out";
    ASSERT_TRUE(flexfold::runStudy(spec, o).complete);
    const flexfold::PlateModelSpec& ps = spec.base.wing.outerPlate;
    const flexfold::PlateModel plate(ps.planform, ps.material, ps.options);
    for (const char* id : {"linear_fold30deg", "nonlinear_fold30deg"}) {
        const std::vector<double> f = caseFrequencies(o.outDir, id);
        ASSERT_EQ(f.size(), 3u) << id;
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(f[size_t(k)], plate.getNaturalFrequency_Hz(k),
                        1e-4 * plate.getNaturalFrequency_Hz(k))
                << id << k;
    }
}

TEST_F(StudiesTest, RigidFidelityIsTheTwoPanelServoPendulum) {
    const double k1 = 40, k2 = 3, fold = 35;
    const flexfold::StudySpec spec = parse(R"(
study = "frequencies"
scenario = "base.toml"
fidelities = ["rigid"]
[frequencies]
fold_angles_deg = [35.0]
root_hinge = "servo"
root_stiffness_N_m_rad = 40.0
fold_hinge = "servo"
fold_stiffness_N_m_rad = 3.0
reported_modes = 2
)");
    flexfold::StudyOptions o;
    o.outDir = dir_ + "/out";
    ASSERT_TRUE(flexfold::runStudy(spec, o).complete);
    // Two laminae hinged along parallel lines: with s the outer span coordinate,
    // |v|^2 = a1^2 t1'^2 + s^2 (t1' + t2')^2 + 2 a1 s cos(t2) t1' (t1' + t2').
    const double rho_h = 1600 * 0.002, a1 = 0.4, a2 = 0.2, b = 0.4;
    const double m1 = rho_h * a1 * b, m2 = rho_h * a2 * b, c = std::cos(fold * M_PI / 180);
    Eigen::Matrix2d M, K;
    M << m1 * a1 * a1 / 3 + m2 * (a1 * a1 + a2 * a2 / 3 + a1 * a2 * c),
        m2 * (a2 * a2 / 3 + a1 * a2 * c / 2), m2 * (a2 * a2 / 3 + a1 * a2 * c / 2),
        m2 * a2 * a2 / 3;
    K << k1, 0, 0, k2;
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> es(K, M);
    const std::vector<double> f = caseFrequencies(o.outDir, "rigid_fold35deg");
    ASSERT_EQ(f.size(), 2u);
    for (int k = 0; k < 2; ++k) {
        const double expected = std::sqrt(es.eigenvalues()[k]) / (2 * M_PI);
        EXPECT_NEAR(f[size_t(k)], expected, 1e-5 * expected) << k;
    }
}

TEST_F(StudiesTest, ExcitationAmplitudeIsTheModalSteadyState) {
    // Hinges locked: mode 1 alone is forced (mass-normalised modes,
    // diagonal stiffness), |eta1| = p / sqrt((w1^2 - W^2)^2 + (2 zeta w1 W)^2);
    // at fold 0 the tip moves along -Z by w = phi1(tip) eta1.
    const double p = 1.0, F = 10.0, zeta = 0.05;
    const flexfold::StudySpec spec = parse(R"(
study = "excitation"
scenario = "base.toml"
fidelities = ["linear", "nonlinear"]
duration_s = 1.5
report_interval_s = 0.0005
damping_ratio = 0.05
[excitation]
fold_angles_deg = [0.0]
amplitude = 1.0
frequency_Hz = 10.0
window_start_s = 1.2
root_hinge = "locked"
fold_hinge = "locked"
)");
    flexfold::StudyOptions o;
    o.outDir = dir_ + "/out";
    ASSERT_TRUE(flexfold::runStudy(spec, o).complete);
    const flexfold::PlateModelSpec& ps = spec.base.wing.outerPlate;
    const flexfold::PlateModel plate(ps.planform, ps.material, ps.options);
    const double w1 = plate.getNaturalFrequency_rad_s(0), W = 2 * M_PI * F;
    const double eta = p / std::sqrt(std::pow(w1 * w1 - W * W, 2) + std::pow(2 * zeta * w1 * W, 2));
    const double expected = std::abs(plate.evalMode(0, 0.2, 0.2).w) * eta;
    for (const char* id : {"linear_fold0deg", "nonlinear_fold0deg"}) {
        const nlohmann::json c =
            nlohmann::json::parse(readText(o.outDir + "/cases/" + id + "/case.json"));
        const auto amp = c.at("window_tip_displacement_amplitude_m").get<std::vector<double>>();
        EXPECT_NEAR(amp[2], expected, 0.01 * expected) << id;
        EXPECT_LT(amp[1], 1e-3 * expected) << id;  // nothing along the chord
        EXPECT_NEAR(c.at("window_tip_dominant_frequency_Hz")[2].get<double>(), F, 0.2) << id;
    }
}

// The largest displacement a posed mode shows is 12 % of the outer span, as
// ModeShapePoses.h defines it: for the plate part, the deflection
// sum_i phi_i(x, y) eta_i on its grid; for a rigid wing, a hinge angle times
// the whole span outboard of the root. The shape keeps its signs.
TEST_F(StudiesTest, ModeShapesArePosedAtTheirDisplayedAmplitude) {
    const flexfold::StudySpec spec = parse(flexfold::test::smallWingModeShapeStudyToml());
    flexfold::StudyOptions o;
    o.outDir = dir_ + "/out";
    ASSERT_TRUE(flexfold::runStudy(spec, o).complete);
    const flexfold::PlateModelSpec& ps = spec.base.wing.outerPlate;
    const flexfold::PlateModel plate(ps.planform, ps.material, ps.options);
    const double a2 = ps.planform.span_m, target = 0.12 * a2;
    double reach = a2;
    for (const auto& p : spec.base.wing.innerPanels) reach += p.planform.span_m;
    for (const flexfold::StudyCase& c : flexfold::makeStudyCases(spec)) {
        const nlohmann::json j =
            nlohmann::json::parse(readText(o.outDir + "/cases/" + c.id + "/case.json"));
        const flexfold::ModeShapePoses modes(spec, c, o.outDir);
        // Rigid: the root hinge is the only coordinate.
        const int n = c.fidelity == Fidelity::Rigid ? 1 : 2;
        ASSERT_EQ(modes.getNumModes(), n) << c.id;
        const flexfold::FoldingWing& wing = modes.getWing();
        for (int k = 0; k < n; ++k) {
            EXPECT_DOUBLE_EQ(modes.getFrequency_Hz(k), j["frequencies_Hz"][k].get<double>());
            const SimTK::State s = modes.calcPosedState(k);
            const std::vector<double> hinge = j["mode_shapes"][k]["hinge_rad"];
            const std::vector<double> eta = j["mode_shapes"][k]["eta"];
            ASSERT_EQ(hinge.size(), 1u);  // the root servo; the fold hinge is locked
            // The servo holds the root at 0 (no gravity in a frequencies study).
            const double root = wing.getHingeAngle(s, 0);
            const double scale = root / hinge[0];
            EXPECT_GT(scale, 0) << c.id << k;
            double wmax = 0;
            if (c.fidelity != Fidelity::Rigid) {
                const SimTK::Vector posedEta = wing.getOuterPlate().getModalAmplitudes(s);
                ASSERT_EQ(size_t(posedEta.size()), eta.size());
                for (size_t i = 0; i < eta.size(); ++i)
                    EXPECT_NEAR(posedEta[int(i)], scale * eta[i], 1e-9 * scale)
                        << c.id << k << " eta " << i;
                for (int iu = 0; iu <= 10; ++iu)
                    for (int iv = 0; iv <= 10; ++iv) {
                        double x, y;
                        plate.getPlanform().mapToPlane(iu / 10.0, iv / 10.0, x, y);
                        double w = 0;
                        for (int i = 0; i < posedEta.size(); ++i)
                            w += plate.evalMode(i, x, y).w * posedEta[i];
                        wmax = std::max(wmax, std::abs(w));
                    }
            }
            EXPECT_NEAR(std::max(wmax, std::abs(root) * reach), target, 1e-9 * target) << c.id << k;
        }
        EXPECT_THAT([&] { modes.calcPosedState(n); },
                    ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("out of range")));
    }
    const flexfold::StudySpec torque = parse(kTorque);
    EXPECT_THAT(
        [&] { flexfold::ModeShapePoses(torque, flexfold::makeStudyCases(torque)[0], o.outDir); },
        ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("has no mode shapes")));
}

TEST_F(StudiesTest, CliRefusesAStudyOfAnotherKindAndRunsAFrequenciesStudy) {
    writeText(dir_ + "/torque.toml", kTorque);
    const flexfold::test::CliRun bad =
        flexfold::test::runCli("compare '" + dir_ + "/torque.toml' --out '" + dir_ + "/x'");
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_THAT(bad.err, HasSubstr("study = \"torque-sweep\" cannot be run by `flexfold compare`"));
    const flexfold::test::CliRun badShard = flexfold::test::runCli(
        "torque-sweep '" + dir_ + "/torque.toml' --out '" + dir_ + "/x' --shard 5/4");
    EXPECT_EQ(badShard.exitCode, 2);
    EXPECT_THAT(badShard.err, HasSubstr("--shard '5/4'"));
    writeText(dir_ + "/freq.toml", R"(
study = "frequencies"
scenario = "base.toml"
fidelities = ["linear"]
[frequencies]
fold_angles_deg = [0.0, 20.0]
root_hinge = "locked"
fold_hinge = "servo"
fold_stiffness_N_m_rad = 5.0
reported_modes = 2
)");
    const flexfold::test::CliRun ok = flexfold::test::runCli(
        "frequencies '" + dir_ + "/freq.toml' --out '" + dir_ + "/f' --no-render --threads 1");
    EXPECT_EQ(ok.exitCode, 0) << ok.err;
    EXPECT_THAT(ok.out, HasSubstr("frequencies: complete, 2 of 2 cases"));
    EXPECT_THAT(ok.err, HasSubstr("done  [2/2 linear_fold20deg]"));
    const nlohmann::json sum = nlohmann::json::parse(readText(dir_ + "/f/summary.json"));
    EXPECT_TRUE(sum.at("complete").get<bool>());
    const std::string csv = readText(dir_ + "/f/results.csv");
    EXPECT_THAT(csv, HasSubstr("linear_fold0deg,linear,0,"));
    EXPECT_THAT(readText(dir_ + "/f/table1_comparison.md"), HasSubstr("| 20 deg | 2 |"));
    // Root locked, no gravity: the fold angle cannot change the frequencies.
    const auto f0 = caseFrequencies(dir_ + "/f", "linear_fold0deg"),
               f20 = caseFrequencies(dir_ + "/f", "linear_fold20deg");
    ASSERT_EQ(f0.size(), 2u);
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(f0[size_t(k)], f20[size_t(k)], 1e-6 * f0[size_t(k)]);
}

TEST(DominantFrequencyTest, FindsASineBetweenBins) {
    std::vector<double> x;
    const double dt = 0.01, f = 3.37;
    for (int i = 0; i < 700; ++i)
        x.push_back(0.3 + std::sin(2 * M_PI * f * i * dt) +
                    0.2 * std::sin(2 * M_PI * 11.0 * i * dt));
    EXPECT_NEAR(flexfold::calcDominantFrequency(x, dt), f, 0.02);
    EXPECT_EQ(flexfold::calcDominantFrequency(std::vector<double>(100, 2.0), dt), 0.0);
    EXPECT_THROW(flexfold::calcDominantFrequency(x, 0.0), std::invalid_argument);
    EXPECT_THAT([&] { flexfold::calcDominantFrequency(x, HUGE_VAL); },
                ::testing::ThrowsMessage<std::invalid_argument>(
                    HasSubstr("dt = inf s; allowed: finite, > 0")));
}

}  // namespace
