// The flexfold program under environment faults: an output folder on a
// full filesystem (a 300 kB tmpfs) or a read-only one, and progress lines
// written to a file (not a terminal).
#include "support/ScratchDir.h"
#include "support/ScratchMount.h"
#include "support/TestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

using testing::HasSubstr;

namespace {
// The tests' folders, removed at exit.
const flexfold::test::ScratchDir scratch("flexfold-cli-environment-");

// A short rigid-fidelity run of the Section 4 wing on servos (no frames).
std::string writeScenario(const std::string& dir) {
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/short.toml";
    std::ofstream(path) << "model = \"" FLEXFOLD_SOURCE_DIR
                           "/examples/models/section4-wing.toml\"\n"
                        << "fidelity = \"rigid\"\nmodes = 6\nduration_s = 0.3\n"
                        << "report_interval_s = 0.001\n"
                        << "[integrator]\nmethod = \"rk-merson\"\naccuracy = 1e-6\n"
                        << "[hinges.root]\nmode = \"servo\"\nangle_deg = 0.0\n"
                        << "stiffness_N_m_rad = 200.0\n"
                        << "[hinges.fold]\nmode = \"servo\"\nangle_deg = 5.0\n"
                        << "stiffness_N_m_rad = 10.0\n"
                        << "[frames]\nenabled = false\n";
    return path;
}
}  // namespace

TEST(CliEnvironment, RunOnAFullFilesystemSaysSoAndLeavesNoTemporaryFile) {
    const std::string work = scratch.freshDir("fullrun");
    const std::string scenario = writeScenario(work);
    flexfold::test::ScratchMount m(work + "/out", 300);
    if (!m.mounted) GTEST_SKIP() << "cannot mount a tmpfs here (needs root and CAP_SYS_ADMIN)";
    // The run itself works (its files need about 50 kB) ...
    const auto ok = flexfold::test::runCli("run '" + scenario + "' --out '" + m.dir + "/a'");
    ASSERT_EQ(ok.exitCode, 0) << ok.err;
    // ... and fails cleanly when the filesystem is full.
    flexfold::test::fillUp(m.dir, 8);
    const auto r = flexfold::test::runCli("run '" + scenario + "' --out '" + m.dir + "/b'");
    EXPECT_NE(r.exitCode, 0);
    EXPECT_THAT(r.err, HasSubstr("No space left on device"));
    for (const std::string d : {m.dir, m.dir + "/a", m.dir + "/b"})
        if (std::filesystem::exists(d))
            EXPECT_THAT(flexfold::test::temporaryFilesIn(d), testing::IsEmpty()) << d;
}

TEST(CliEnvironment, RunIntoAReadOnlyFolderSaysSo) {
    const std::string work = scratch.freshDir("rorun");
    const std::string scenario = writeScenario(work);
    flexfold::test::ScratchMount m(work + "/out", 300);
    std::filesystem::create_directories(m.dir + "/run");
    bool readOnly = false;
    if (m.mounted)
        readOnly = m.makeReadOnly();
    else if (::geteuid() != 0)
        readOnly = ::chmod((m.dir + "/run").c_str(), 0555) == 0;
    if (!readOnly) GTEST_SKIP() << "cannot make a read-only folder here";
    const auto r = flexfold::test::runCli("run '" + scenario + "' --out '" + m.dir + "/run'");
    EXPECT_NE(r.exitCode, 0);
    EXPECT_THAT(r.err,
                testing::AnyOf(HasSubstr("Read-only file system"), HasSubstr("Permission denied")));
    EXPECT_THAT(flexfold::test::temporaryFilesIn(m.dir + "/run"), testing::IsEmpty());
    if (!m.mounted) ::chmod((m.dir + "/run").c_str(), 0755);
}

TEST(CliEnvironment, ProgressToAFileIsOneLineEach) {
    const std::string out = scratch.freshDir("spinup-progress");
    // runCli sends stderr to a file: not a terminal.
    const auto r = flexfold::test::runCli("spinup --duration 3 --out '" + out + "'");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.err.find('\r'), std::string::npos) << "carriage return in: " << r.err;
    const auto lines = std::count(r.err.begin(), r.err.end(), '\n');
    EXPECT_GE(lines, 3) << r.err;
    EXPECT_THAT(r.err, HasSubstr("flexfold spinup:   5%  t = 0.15 s of 3 s"));
    EXPECT_THAT(r.err, HasSubstr("flexfold spinup: 100%  t = 3.00 s of 3 s"));
}
