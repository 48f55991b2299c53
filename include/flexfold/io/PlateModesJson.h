#pragma once
/** @file
 * The JSON report of a plate model's Ritz modes (`flexfold modes --json`):
 * the model file's planform, material, basis and quadrature, the plate's
 * mass and centre of mass, and the first modes' frequencies.
 */
#include "flexfold/element/PlateModel.h"
#include "flexfold/io/ModelFile.h"

#include <string>

namespace flexfold {

/** The JSON text (two-space indent) of `model`, built from `spec` (read from
 * modelFile): keys model_file, description, planform (span_m, root_chord_m,
 * tip_chord_m, leading_edge_sweep_deg, trailing_edge_sweep_deg, area_m2),
 * material (youngs_modulus_Pa, poisson_ratio, density_kg_m3, thickness_m,
 * flexural_rigidity_N_m, areal_density_kg_m2), basis (kind, spanwise,
 * chordwise, functions, chordwise_reference), quadrature (span, chord),
 * mass_kg, center_of_mass_m, and frequencies_Hz, lambda and omega_rad_s of
 * the first numModes modes. Keys in alphabetical order, non-finite numbers
 * as null. Throws std::invalid_argument unless 1 <= numModes <=
 * model.getNumModes(). */
std::string plateModesJson(const PlateModelSpec& spec, const PlateModel& model,
                           const std::string& modelFile, int numModes);

}  // namespace flexfold
