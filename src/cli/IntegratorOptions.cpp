#include "cli/IntegratorOptions.h"

#include <stdexcept>
#include <string>

namespace flexfold {
namespace cli {

void addIntegratorOptions(CLI::App& sub, IntegratorArgs& args, const IntegrationOptions& defaults,
                          const std::string& models) {
    args.method = defaults.method;
    args.spectralRadius = defaults.spectralRadius;
    sub.add_option("--integrator", args.method, "time integration of " + models)
        ->capture_default_str()
        ->check(CLI::IsMember(integrationMethodNames()));
    args.spectralRadiusOption =
        sub.add_option("--spectral-radius", args.spectralRadius,
                       "rho_inf of --integrator generalized-alpha, in [0, 1] (1: no numerical "
                       "damping)")
            ->capture_default_str()
            ->check(CLI::Validator(
                [](std::string& v) -> std::string {
                    double x = 0;
                    try {
                        x = std::stod(v);
                    } catch (const std::exception&) {
                        return "'" + v + "' is not a number";
                    }
                    return x >= 0 && x <= 1
                               ? ""
                               : "rho_inf = " + v + " is outside the allowed range [0, 1]";
                },
                "in [0, 1]"));
}

void applyIntegratorArgs(const IntegratorArgs& args, IntegrationOptions& options,
                         const std::string& command) {
    if (args.spectralRadiusOption && args.spectralRadiusOption->count() > 0 &&
        args.method != "generalized-alpha" && args.method != "auto")
        throw std::invalid_argument(command +
                                    ": --spectral-radius applies to --integrator "
                                    "generalized-alpha or auto only, not to '" +
                                    args.method + "'");
    options.method = args.method;
    if (args.method == "generalized-alpha" || args.method == "auto")
        options.spectralRadius = args.spectralRadius;
}

}  // namespace cli
}  // namespace flexfold
