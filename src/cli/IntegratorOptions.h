#pragma once
/** @file
 * The --integrator and --spectral-radius options of the commands that run
 * Simbody models with a SystemStepper (`spinup`, `compare-references`).
 */
#include "flexfold/integration/SystemStepper.h"

#include <CLI/CLI.hpp>

#include <string>

namespace flexfold {
namespace cli {

struct IntegratorArgs {
    std::string method;         ///< one of integrationMethodNames()
    double spectralRadius = 0;  ///< rho_inf of generalized-alpha
    CLI::Option* spectralRadiusOption = nullptr;
};

/** Adds --integrator (one of integrationMethodNames(), default
 * defaults.method) and --spectral-radius (in [0, 1], default
 * defaults.spectralRadius) to `sub`; `models` says what they integrate. */
void addIntegratorOptions(CLI::App& sub, IntegratorArgs& args, const IntegrationOptions& defaults,
                          const std::string& models);

/** Sets options.method and, for generalized-alpha, options.spectralRadius;
 * throws std::invalid_argument when --spectral-radius is given with another
 * method. */
void applyIntegratorArgs(const IntegratorArgs& args, IntegrationOptions& options,
                         const std::string& command);

}  // namespace cli
}  // namespace flexfold
