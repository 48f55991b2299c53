#include "flexfold/references/SpinupJson.h"

#include <nlohmann/json.hpp>

namespace flexfold {

std::string spinupResultJson(const SpinupResult& result, const SpinupOptions& options,
                             const CsvPlotFiles& files) {
    // nlohmann::json writes the keys in alphabetical order and a non-finite
    // number as null.
    nlohmann::json j;
    j["omega_s_rad_s"] = options.profile.finalRate_rad_s;
    j["spinup_time_s"] = options.profile.spinupTime_s;
    j["fidelity"] = toString(options.fidelity);
    j["modes"] = options.numModes;
    j["duration_s"] = options.duration_s;
    j["accuracy"] = options.integration.accuracy;
    j["integrator"] = options.integration.method;
    if (options.integration.method == "generalized-alpha")
        j["spectral_radius"] = options.integration.spectralRadius;
    j["first_frequency_rad_s"] = result.firstFrequency_rad_s;
    j["min_tip_deflection_m"] = result.minTipDeflection_m;
    j["max_tip_deflection_m"] = result.maxTipDeflection_m;
    j["time_of_min_s"] = result.timeOfMin_s;
    j["time_of_max_s"] = result.timeOfMax_s;
    if (result.endTime_s >= options.profile.spinupTime_s - 1e-9)
        j["tip_deflection_at_spinup_end_m"] = result.tipDeflectionAtSpinupEnd_m;
    j["diverged"] = result.diverged;
    j["stop_reason"] = result.stopReason;
    j["end_time_s"] = result.endTime_s;
    j["steps"] = result.numSteps;
    j["samples"] = result.history.size();
    j["csv"] = files.csvPath;
    j["plot"] = files.plot.written ? nlohmann::json(files.pngPath) : nlohmann::json(nullptr);
    j["plot_message"] = files.plot.message;
    return j.dump(2);
}

}  // namespace flexfold
