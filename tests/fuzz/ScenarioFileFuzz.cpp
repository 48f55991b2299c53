/** @file
 * libFuzzer target for flexfold's scenario file reader, flexfold::parseScenarioText
 * (include/flexfold/Scenario.h),
 * and through it the shared TOML helpers of src/internal/TomlRead.cpp and
 * toml++ itself (compiled header-only into the fuzz build, so the parser is
 * instrumented too).
 *
 * The contract checked is that of ReaderChecks.h: accepted with every
 * invariant holding, or refused with std::invalid_argument naming the file.
 * Anything else aborts, and libFuzzer saves the input as crash-<sha1>; so do
 * sanitizer reports, crashes and hangs (run with -timeout=5).
 *
 * Relative model paths resolve against examples/scenarios/ of the source
 * tree, so that the seeds' "../models/section4-wing.toml" is found.
 *
 * Build and run: scripts/run-fuzz.sh (docs/robustness.md).
 */
#include "ReaderChecks.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    const flexfold::fuzz::CheckResult r = flexfold::fuzz::checkScenarioText(
        text, "fuzz-scenario.toml", FLEXFOLD_SOURCE_DIR "/examples/scenarios");
    if (r.outcome == flexfold::fuzz::Outcome::Failure) {
        std::fprintf(stderr, "\n==flexfold-fuzz== FAILURE: %s\n", r.detail.c_str());
        std::fflush(stderr);
        std::abort();
    }
    return 0;
}
