#pragma once
/** @file
 * RunControl: how the caller of a long computation (a scenario run, a study,
 * a Campbell sweep, a spin-up, compare-references) asks it to stop and hears
 * how far it got. Every long computation takes one in its options; the
 * computation polls stopRequested() at safe points (a report, a case) and
 * stops there with its partial results marked, and calls progress() as it
 * goes.
 */
#include <csignal>
#include <functional>
#include <iosfwd>
#include <string>

namespace flexfold {

/** One progress report: `done` of `total` (any unit: seconds simulated,
 * points, cases), with a line of detail written by the computation. */
struct ProgressReport {
    std::string task;    ///< what is running ("run", "campbell", "study", ...)
    double done = 0;     ///< how far (same unit as total)
    double total = 0;    ///< where it ends (> 0)
    std::string detail;  ///< e.g. "t = 2.000 s of 8.000 s"
    /** done / total, in [0, 1] (0 when total is not positive). */
    double fraction() const;
};

class RunControl {
public:
    /** A stop request: the computation stops at its next safe point when
     * *stopFlag is non-zero (the signal number for SIGINT / SIGTERM, as a
     * signal handler sets it). May be null: never stop. */
    const volatile std::sig_atomic_t* stopFlag = nullptr;
    /** Called with each progress report; may be empty. */
    std::function<void(const ProgressReport&)> onProgress;

    bool stopRequested() const { return stopFlag != nullptr && *stopFlag != 0; }
    /** "interrupted by SIGINT" / "interrupted by SIGTERM" / "interrupted by a
     * signal"; "" when no stop was requested. */
    std::string stopReason() const;
    /** Sends a report to onProgress (if set). */
    void progress(const ProgressReport& report) const;
    void progress(const std::string& task, double done, double total,
                  const std::string& detail) const;
};

/** A progress printer for RunControl::onProgress: one line per report,
 * "flexfold <task>: NN%  <detail>  (wall W s)". On a terminal each line
 * overwrites the last (carriage return) and the final one ends the line; to
 * a file or a pipe every report is a line of its own. `terminal` says which
 * (e.g. isatty(STDERR_FILENO)). */
std::function<void(const ProgressReport&)> makeProgressPrinter(std::ostream& out, bool terminal);

}  // namespace flexfold
