#pragma once
/** @file
 * The flexfold command-line program's subcommands.
 *
 * Each subcommand lives in its own src/cli/XxxCommand.cpp and provides a
 * function that adds a CLI11 subcommand (options + callback) to the app. Two
 * ways to hook it into main():
 *  - declare it here and call it from main.cpp (the built-in ones), or
 *  - without touching this file or main.cpp, register it from its own .cpp:
 *        static const flexfold::cli::CommandRegistration
 *            registerCampbell("campbell", &addCampbellCommand);
 *    main() adds every registered command, ordered by name.
 *
 * Callbacks report bad input (files, values, options) by throwing
 * std::invalid_argument (exit code 2) and runtime failures by throwing any
 * other std::exception (exit code 1); main() prints "flexfold: error: <what>"
 * on stderr. Normal output goes to stdout only.
 */
#include <CLI/CLI.hpp>

#include <string>

namespace flexfold {
namespace cli {

/** Exit codes of the flexfold program. */
enum ExitCode : int {
    kExitOk = 0,
    kExitRuntimeFailure = 1,  ///< a run failed (integrator, solver, I/O)
    kExitBadInput = 2         ///< bad command line, model file or value
    // 128 + N: stopped by signal N (130 SIGINT, 143 SIGTERM), see cli/Interrupt.h
};

/** A function that adds one subcommand to the app. */
using AddCommandFunction = void (*)(CLI::App& app);

/** `flexfold modes MODEL.toml [--modes N] [--json]`: Ritz frequencies of a
 * plate model file (src/cli/ModesCommand.cpp). */
void addModesCommand(CLI::App& app);

/** Registers a subcommand from its own translation unit (see above). */
struct CommandRegistration {
    CommandRegistration(const char* name, AddCommandFunction add);
};

/** Adds every registered subcommand to app, ordered by name (used by main). */
void addRegisteredCommands(CLI::App& app);

}  // namespace cli
}  // namespace flexfold
