#pragma once
// The [integrator] table of a scenario file, and of a study file (which
// overrides its base scenario's): keys and ranges in docs/file-formats.md.
#include "flexfold/integration/SystemStepper.h"

#include <toml++/toml.h>

#include <string>

namespace flexfold {
namespace internal {

/** Reads root's optional [integrator] table over `integration` and
 * `maxEnergyGrowth`: a `method` key starts from that method's defaults
 * (IntegrationOptions::forMethod), other keys override what is given;
 * absent keys keep it. Throws std::invalid_argument naming the file, the key,
 * the value and what is allowed. */
void readIntegratorTable(const toml::table& root, const std::string& file, double duration_s,
                         IntegrationOptions& integration, double& maxEnergyGrowth);

}  // namespace internal
}  // namespace flexfold
