// The flexfold command-line program: a thin layer that parses arguments and
// hands them to the library (see Commands.h for how subcommands plug in).
#include "cli/Commands.h"
#include "cli/Interrupt.h"

#include <algorithm>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace flexfold {
namespace cli {

namespace {
std::vector<std::pair<std::string, AddCommandFunction>>& registry() {
    static std::vector<std::pair<std::string, AddCommandFunction>> commands;
    return commands;
}
}  // namespace

CommandRegistration::CommandRegistration(const char* name, AddCommandFunction add) {
    registry().emplace_back(name, add);
}

void addRegisteredCommands(CLI::App& app) {
    auto commands = registry();
    std::sort(commands.begin(), commands.end(),
              [](const auto& l, const auto& r) { return l.first < r.first; });
    for (const auto& c : commands) c.second(app);
}

}  // namespace cli
}  // namespace flexfold

int main(int argc, char** argv) {
    namespace cli = flexfold::cli;
    CLI::App app{
        "flexfold: assumed-mode flexible plates on Simbody hinge chains "
        "(folding wings)"};
    app.require_subcommand(1);
    try {
        cli::addModesCommand(app);
        cli::addRegisteredCommands(app);
    } catch (const std::exception& e) {
        std::cerr << "flexfold: error: " << e.what() << '\n';
        return cli::kExitRuntimeFailure;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
        std::cerr << "flexfold: error: " << e.what() << '\n'
                  << "Run with --help for more information.\n";
        return cli::kExitBadInput;
    } catch (const std::invalid_argument& e) {
        std::cerr << "flexfold: error: " << e.what() << '\n';
        return cli::kExitBadInput;
    } catch (const cli::Interrupted& e) {
        std::cerr << "flexfold: " << e.what() << '\n';
        return e.getExitCode();  // 130 (SIGINT), 143 (SIGTERM)
    } catch (const std::exception& e) {
        std::cerr << "flexfold: error: " << e.what() << '\n';
        return cli::kExitRuntimeFailure;
    }
    return cli::kExitOk;
}
