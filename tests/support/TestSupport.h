#pragma once
// Helpers shared by the test programs (header-only, test code only):
//  - an independent Gauss-Legendre rule, so that the tests' own quadratures
//    of continuum energies and integrals do not reuse the library's;
//  - running the built `flexfold` program (FLEXFOLD_CLI) and capturing its
//    exit code, stdout and stderr;
//  - per-process temporary paths (CTest runs tests in parallel);
//  - FLEXFOLD_REQUIRE_TOOL: a test that needs an external program (ccx,
//    ffmpeg) skips with the reason when it is missing on a developer's
//    machine, and fails instead in CI (CI=true) and under
//    scripts/run-tests.sh (FLEXFOLD_REQUIRE_TOOLS=1).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace flexfold {
namespace test {

/** Gauss-Legendre nodes x and weights w on [0, 1], n points (Newton on P_n). */
inline void gaussLegendre01(int n, std::vector<double>& x, std::vector<double>& w) {
    const double pi = 3.14159265358979323846;
    x.assign(size_t(n), 0);
    w.assign(size_t(n), 0);
    for (int i = 0; i < n; ++i) {
        double z = std::cos(pi * (i + 0.75) / (n + 0.5)), dp = 0;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1, p1 = z;
            for (int k = 2; k <= n; ++k) {
                const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (z * p1 - p0) / (z * z - 1);
            const double dz = p1 / dp;
            z -= dz;
            if (std::abs(dz) < 1e-15) break;
        }
        x[size_t(i)] = 0.5 * (1 - z);
        w[size_t(i)] = 1.0 / ((1 - z * z) * dp * dp);
    }
}

/** The whole content of a file ("" if it cannot be read). */
inline std::string readAll(const std::string& path) {
    std::ifstream in(path);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/** A temporary path unique to this process. */
inline std::string tempPath(const std::string& name) {
    return ::testing::TempDir() + "flexfold_test_" + std::to_string(getpid()) + "_" + name;
}

/** True when a missing tool must fail a test rather than skip it: the
 * environment has CI=true or FLEXFOLD_REQUIRE_TOOLS set to anything but 0. */
inline bool toolsAreRequired() {
    const char* ci = std::getenv("CI");
    const char* req = std::getenv("FLEXFOLD_REQUIRE_TOOLS");
    return (ci && std::strcmp(ci, "true") == 0) || (req && *req && std::strcmp(req, "0") != 0);
}

struct CliRun {
    int exitCode = -1;  ///< -1: did not exit normally (or could not start)
    std::string out, err;
};

#ifdef FLEXFOLD_CLI
/** Runs `flexfold ARGS` (ARGS already quoted for the shell). */
inline CliRun runCli(const std::string& args) {
    const std::string errFile = tempPath("stderr.txt");
    const std::string cmd =
        std::string("\"") + FLEXFOLD_CLI + "\" " + args + " 2>\"" + errFile + "\"";
    CliRun r;
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return r;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
    const int status = pclose(p);
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.err = readAll(errFile);
    std::remove(errFile.c_str());
    return r;
}
#endif

}  // namespace test
}  // namespace flexfold

/** In a TEST body: unless `available`, skip with `reason` (a stream
 * expression), or fail when tools are required (toolsAreRequired()). */
#define FLEXFOLD_REQUIRE_TOOL(available, reason)                                             \
    do {                                                                                     \
        if (!(available)) {                                                                  \
            if (::flexfold::test::toolsAreRequired())                                        \
                FAIL() << reason                                                             \
                       << " (a skip is a failure when CI=true or FLEXFOLD_REQUIRE_TOOLS=1)"; \
            GTEST_SKIP() << reason;                                                          \
        }                                                                                    \
    } while (0)
