#pragma once
/** @file
 * SIGINT / SIGTERM for the long-running flexfold commands (run, render,
 * campbell, spinup, compare-references, the study commands): a signal only sets a flag; the
 * computation polls it at its next safe point (a report, a linearisation),
 * stops there, writes what it has as complete files marked as partial, and
 * the command then throws Interrupted, which main() turns into exit code
 * 128 + signal number (130 for SIGINT, 143 for SIGTERM), the shell's
 * convention for a process ended by a signal.
 *
 * Use in a command's callback:
 *
 *     InterruptGuard guard;                   // handlers on, flag cleared
 *     options.control.stopFlag = guard.getFlag();  // RunControl: polls *flag != 0
 *     Result r = runSomething(options);       // stops early, files marked
 *     writeOutputs(r);                        // complete files, with a partial note
 *     guard.throwIfInterrupted("campbell");   // -> exit code 130 / 143
 *
 * or poll guard.isInterrupted() / checkInterrupt() in a loop of your own.
 * A second signal while the first is being handled ends the program at once
 * (the default action): a user who presses Ctrl-C twice means it. Files are
 * still never half-written, since every output goes through
 * writeFileAtomically (temporary name, then rename).
 *
 * The flag is the one process-wide piece of mutable state of the program,
 * as a signal handler requires; guards do not nest (the inner one throws
 * std::logic_error).
 */
#include <csignal>
#include <stdexcept>
#include <string>

namespace flexfold {
namespace cli {

/** Thrown by a command whose computation was stopped by a signal, after it
 * wrote its partial outputs. main() prints the message and exits with
 * getExitCode(). */
class Interrupted : public std::runtime_error {
public:
    Interrupted(int signalNumber, const std::string& message);
    int getSignal() const { return signal_; }
    /** 128 + the signal number: 130 (SIGINT), 143 (SIGTERM). */
    int getExitCode() const { return 128 + signal_; }

private:
    int signal_;
};

/** Installs SIGINT and SIGTERM handlers for its lifetime (restoring the
 * previous ones after) and clears the flag. */
class InterruptGuard {
public:
    InterruptGuard();
    ~InterruptGuard();
    InterruptGuard(const InterruptGuard&) = delete;
    InterruptGuard& operator=(const InterruptGuard&) = delete;

    /** The flag the handlers set to the signal number (0: none). Pass it to
     * the library as RunControl::stopFlag (the options' `control` of every
     * long computation), which stops when *flag != 0. */
    const volatile std::sig_atomic_t* getFlag() const;
    bool isInterrupted() const { return getSignal() != 0; }
    /** SIGINT, SIGTERM, or 0. */
    int getSignal() const;
    /** Throws Interrupted("<what>: interrupted by SIGINT; <detail>") if a
     * signal arrived; does nothing otherwise. */
    void throwIfInterrupted(const std::string& what, const std::string& detail = "") const;
};

/** "SIGINT", "SIGTERM", or "signal N". */
std::string signalName(int signalNumber);

}  // namespace cli
}  // namespace flexfold
