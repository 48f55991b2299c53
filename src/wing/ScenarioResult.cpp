#include "flexfold/wing/ScenarioResult.h"

#include "flexfold/util/AtomicWrite.h"

#include <nlohmann/json.hpp>

namespace flexfold {

std::string ScenarioResult::toJson(const ScenarioSpec& spec) const {
    // ordered_json keeps the keys in the order a reader expects; non-finite
    // numbers are written as null.
    nlohmann::ordered_json j;
    j["complete"] = complete;
    if (!complete) j["failure"] = failure;
    j["scenario"] = spec.fileName;
    j["description"] = spec.description;
    j["model"] = spec.modelFile;
    j["fidelity"] = toString(spec.fidelity);
    j["modes"] = spec.numModes;
    j["damping_ratio"] = spec.dampingRatio;
    j["duration_s"] = spec.duration_s;
    j["end_time_s"] = endTime_s;
    j["integrator"] = spec.integration.method;
    j["accuracy"] = spec.integration.accuracy;
    if (spec.integration.method == "generalized-alpha" || spec.integration.method == "auto")
        j["spectral_radius"] = spec.integration.spectralRadius;
    nlohmann::ordered_json hist = nlohmann::ordered_json::array();
    for (const SystemStepper::MethodSegment& g : methodHistory) {
        nlohmann::ordered_json h;
        h["method"] = g.method;
        h["role"] = g.role;
        h["start_s"] = g.start_s;
        h["end_s"] = g.end_s;
        h["steps"] = g.steps;
        hist.push_back(h);
    }
    j["method_history"] = hist;
    j["method_switches"] = methodSwitches;
    j["method_summary"] = methodSummary;
    j["interpolate_reports"] = spec.integration.interpolateReports;
    j["steps"] = steps;
    j["realizations"] = realizations;
    j["rows"] = rows;
    j["wall_time_s"] = wallTime_s;
    j["max_abs_tip_deflection_m"] = maxAbsTipDeflection_m;
    j["time_of_max_tip_deflection_s"] = timeOfMaxTipDeflection_s;
    j["final_tip_deflection_m"] = finalTipDeflection_m;
    j["final_angles_deg"] = finalAngles_deg;
    nlohmann::ordered_json e;
    e["initial_J"] = initialEnergy_J;
    e["final_J"] = finalEnergy_J;
    e["actuator_work_J"] = actuatorWork_J;
    e["load_work_J"] = loadWork_J;
    e["damping_loss_J"] = dampingLoss_J;
    e["residual_J"] = energyResidual_J;
    e["max_abs_residual_J"] = maxAbsEnergyResidual_J;
    e["scale_J"] = energyScale_J;
    e["relative_residual"] = energyScale_J > 0 ? energyResidual_J / energyScale_J : 0.0;
    j["energy"] = e;
    const PlateValidity& v = plateValidity;
    nlohmann::ordered_json pv;
    pv["verdict"] = toString(v.verdict);
    pv["message"] = v.message;
    pv["time_s"] = timeOfWorstValidity_s;
    pv["max_deflection_m"] = v.maxDeflection_m;
    pv["deflection_ratio"] = v.deflectionRatio;
    pv["strain_energy_J"] = v.strainEnergy_J;
    pv["energy_deflection_ratio"] = v.energyDeflectionRatio;
    pv["constraint_error_m"] = v.constraintError_m;
    pv["constraint_error_ratio"] = v.constraintErrorRatio;
    pv["estimated_peak_error"] = v.estimatedPeakError;
    j["plate_validity"] = pv;
    const auto put = [&j](const char* key, const auto& value) {
        if (value) j[key] = *value;
    };
    put("frames", render.frames);
    put("frames_folder", render.framesFolder);
    put("video_mp4", render.videoMp4);
    put("video_gif", render.videoGif);
    put("contact_sheet", render.contactSheet);
    return j.dump(2) + "\n";
}

void ScenarioResult::writeSummary(const std::string& outDir, const ScenarioSpec& spec) const {
    writeFileAtomically(outDir + "/summary.json", toJson(spec));
}

}  // namespace flexfold
