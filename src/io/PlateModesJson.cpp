#include "flexfold/io/PlateModesJson.h"

#include <SimTKcommon.h>
#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>

namespace flexfold {

std::string plateModesJson(const PlateModelSpec& spec, const PlateModel& model,
                           const std::string& modelFile, int numModes) {
    if (numModes < 1 || numModes > model.getNumModes())
        throw std::invalid_argument("plateModesJson: numModes " + std::to_string(numModes) +
                                    " is out of range; allowed: 1.." +
                                    std::to_string(model.getNumModes()) + " (the basis size)");
    const double kRadToDeg = 180.0 / SimTK::Pi;
    const Planform& pf = model.getPlanform();
    const Material& mat = model.getMaterial();
    const Eigen::Vector2d com = model.getCenterOfMass();
    // nlohmann::json writes the keys in alphabetical order and a non-finite
    // number as null.
    nlohmann::json j;
    j["model_file"] = modelFile;
    j["description"] = spec.description;
    j["planform"] = {{"span_m", pf.span_m},
                     {"root_chord_m", pf.rootChord_m},
                     {"tip_chord_m", pf.tipChord()},
                     {"leading_edge_sweep_deg", pf.leadingEdgeSweep_rad * kRadToDeg},
                     {"trailing_edge_sweep_deg", pf.trailingEdgeSweep_rad * kRadToDeg},
                     {"area_m2", pf.area()}};
    j["material"] = {{"youngs_modulus_Pa", mat.youngsModulus_Pa},
                     {"poisson_ratio", mat.poissonRatio},
                     {"density_kg_m3", mat.density_kg_m3},
                     {"thickness_m", mat.thickness_m},
                     {"flexural_rigidity_N_m", mat.flexuralRigidity()},
                     {"areal_density_kg_m2", mat.arealDensity()}};
    j["basis"] = {{"kind", toString(spec.options.basis)},
                  {"spanwise", spec.options.spanwiseFunctions},
                  {"chordwise", spec.options.chordwiseFunctions},
                  {"functions", model.getNumBasisFunctions()},
                  {"chordwise_reference", toString(spec.options.chordwiseReference)}};
    j["quadrature"] = {{"span", model.getQuadratureOrderSpan()},
                       {"chord", model.getQuadratureOrderChord()}};
    j["mass_kg"] = model.getMass_kg();
    j["center_of_mass_m"] = {com(0), com(1)};
    nlohmann::json f = nlohmann::json::array(), l = nlohmann::json::array(),
                   w = nlohmann::json::array();
    for (int i = 0; i < numModes; ++i) {
        f.push_back(model.getNaturalFrequency_Hz(i));
        l.push_back(model.getLambda(i));
        w.push_back(model.getNaturalFrequency_rad_s(i));
    }
    j["frequencies_Hz"] = f;
    j["lambda"] = l;
    j["omega_rad_s"] = w;
    return j.dump(2);
}

}  // namespace flexfold
