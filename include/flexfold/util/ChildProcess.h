#pragma once
/** @file
 * The one way the project runs another program (ccx, ffmpeg, gnuplot):
 * posix_spawn of a program with its arguments (no shell) in a chosen working
 * directory, standard input from /dev/null, a file or a given text, standard
 * output and error into a log file or captured, waited for with an optional
 * timeout and a stop request (RunControl::stopFlag) polled while waiting.
 * posix_spawn and not fork: the callers are threaded (study cases and their
 * plots run on several threads).
 *
 *     ChildProcessOptions o;
 *     o.program = "ccx";
 *     o.arguments = {"-i", "job"};
 *     o.workingDirectory = dir;
 *     o.logFile = dir + "/ccx.log";
 *     o.timeout_s = 600;
 *     const ChildProcessResult r = runChildProcess(o);
 *     if (!r.succeeded()) throw std::runtime_error(r.message);
 *
 * Paths in the options (program, files) are taken relative to the caller's
 * working directory, not the child's. A program that can be killed (a
 * timeout or a stop flag is given) runs in a process group of its own and
 * the kill (SIGKILL) reaches that whole group, its own children too; any
 * other program stays in the caller's group, so a terminal's Ctrl-C reaches
 * it as it reaches the caller. The child is always waited for: none is left
 * behind as a zombie.
 *
 * runChildProcess throws std::invalid_argument for bad options (what, which
 * value, what is allowed) and nothing else: a program that is not found,
 * cannot be started, fails, is killed by a signal, exceeds its timeout or is
 * stopped is reported in the result, whose message names the program, its
 * arguments and the reason.
 */
#include "flexfold/util/RunControl.h"

#include <optional>
#include <string>
#include <vector>

namespace flexfold {

/** What to run and how. */
struct ChildProcessOptions {
    /** A path (with a '/') or a name looked up on PATH (findProgram). */
    std::string program;
    /** argv[1], argv[2], ... (argv[0] is the program as given). */
    std::vector<std::string> arguments;
    /** Where the program runs; "": the caller's working directory. */
    std::string workingDirectory;
    /** Standard input from this file; "" (and no stdinText): /dev/null. */
    std::string stdinFile;
    /** Standard input with exactly this text (then end of file). */
    std::optional<std::string> stdinText;
    /** Standard output and error both into this file (created or
     * truncated); "": see captureOutput. */
    std::string logFile;
    /** Without a log file: true collects standard output and error into
     * ChildProcessResult::output, false leaves them the caller's. */
    bool captureOutput = false;
    /** "NAME=value" entries set for the program on top of the caller's
     * environment. */
    std::vector<std::string> environment;
    /** Wall-clock limit [s], >= 0; the program is killed when it is
     * exceeded. 0: no limit. */
    double timeout_s = 0;
    /** control.stopFlag is polled while waiting; a stop request kills the
     * program. No progress is reported. */
    RunControl control;
};

/** How a program ended and what it said. */
struct ChildProcessResult {
    enum class Ending {
        Exited,          ///< exited by itself, with exitCode
        KilledBySignal,  ///< killed by `signal` (not by runChildProcess)
        TimedOut,        ///< killed after timeout_s
        Stopped,         ///< killed on a stop request
        NotStarted       ///< not found, not started or not waited for (errorNumber)
    };
    Ending ending = Ending::NotStarted;
    int exitCode = -1;    ///< Exited: the exit status, 0 to 255
    int signal = 0;       ///< KilledBySignal: the signal number
    int errorNumber = 0;  ///< NotStarted: the errno of the failure
    double wallTime_s = 0;
    /** Standard output and error, interleaved as written (captureOutput). */
    std::string output;
    /** The command line and how it ended, e.g. "/bin/false: exited with code
     * 1", "sleep 10: exceeded the timeout of 0.2 s and was killed",
     * "nosuch -v: not found on PATH". */
    std::string message;

    /** Exited with code 0. */
    bool succeeded() const { return ending == Ending::Exited && exitCode == 0; }
};

/** Runs the program and waits for it to end. Throws std::invalid_argument
 * for an empty program, a timeout that is negative or not finite, both
 * stdinFile and stdinText, both logFile and captureOutput, or an environment
 * entry without "NAME=". */
ChildProcessResult runChildProcess(const ChildProcessOptions& options);

/** The path of the program `name` as it would be run: `name` itself if it
 * contains a '/' and is an executable file, else the first executable file
 * `name` in the folders of PATH (/usr/bin:/bin when PATH is unset); "" if
 * there is none. */
std::string findProgram(const std::string& name);

/** The command line as a shell would read it (arguments with spaces or
 * quotes single-quoted), for messages. */
std::string formatCommandLine(const std::string& program,
                              const std::vector<std::string>& arguments);

}  // namespace flexfold
