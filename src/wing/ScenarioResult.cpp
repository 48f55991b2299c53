#include "flexfold/wing/ScenarioResult.h"

#include "flexfold/util/AtomicWrite.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>

namespace flexfold {

namespace {

using Json = nlohmann::ordered_json;

Json vec3(const SimTK::Vec3& v) {
    return Json::array({v[0], v[1], v[2]});
}

// A signal with the scenario file's keys (phase in degrees; end_s left out
// when the signal never ends).
Json signal(const TimeSignal& s, const char* amplitudeKey) {
    Json j;
    j["kind"] = s.kind == TimeSignal::Kind::None       ? "none"
                : s.kind == TimeSignal::Kind::Constant ? "constant"
                                                       : "sine";
    j[amplitudeKey] = s.amplitude;
    if (s.kind == TimeSignal::Kind::Sine) {
        j["frequency_Hz"] = s.frequency_Hz;
        j["phase_deg"] = s.phase_rad * (180 / SimTK::Pi);
    }
    j["start_s"] = s.start_s;
    if (std::isfinite(s.end_s)) j["end_s"] = s.end_s;
    return j;
}

// Every attachment of the run at outer-plate points, with the file's keys
// and, for the supports, what the run measured of them.
Json attachments(const ScenarioSpec& spec, const std::vector<ScenarioSupportRecord>& records) {
    Json masses = Json::array();
    for (const CarriedMass& m : spec.wing.outerPlate.options.carriedMasses) {
        Json j;
        j["x_m"] = m.x_m;
        j["y_m"] = m.y_m;
        j["mass_kg"] = m.mass_kg;
        j["offset_m"] = m.centreOffset_m;
        j["inertia_kg_m2"] = m.inertia_kg_m2;
        masses.push_back(j);
    }
    Json loads = Json::array();
    if (spec.hasPointLoad && !spec.pointLoad.isNone()) {
        Json j;
        j["x_m"] = spec.pointLoadPoint_m[0];
        j["y_m"] = spec.pointLoadPoint_m[1];
        j["direction"] = vec3(spec.pointLoadDirection / spec.pointLoadDirection.norm());
        j["frame"] = spec.pointLoadInGround ? "ground" : "plate";
        j["signal"] = signal(spec.pointLoad, "amplitude_N");
        loads.push_back(j);
    }
    Json supports = Json::array();
    for (size_t k = 0; k < spec.supports.size(); ++k) {
        const ScenarioSupport& s = spec.supports[k];
        Json j;
        j["x_m"] = s.x_m;
        j["y_m"] = s.y_m;
        j["kind"] = s.ball ? "ball" : "point-in-plane";
        j["on"] = toString(s.on);
        if (s.ball) {
            j["station_m"] = vec3(s.station_m);
        } else {
            j["normal"] = vec3(s.normal);
            j["height_m"] = s.height_m;
        }
        j["equations"] = s.ball ? 3 : 1;
        if (k < records.size()) {
            const ScenarioSupportRecord& r = records[k];
            j["max_position_error_m"] = r.maxPositionError_m;
            j["max_reaction_N"] = r.maxReaction_N;
            j["time_of_max_reaction_s"] = r.timeOfMaxReaction_s;
            j["final_reaction_N"] = vec3(r.finalReaction_N);
        }
        supports.push_back(j);
    }
    Json springs = Json::array();
    for (const ScenarioSpring& s : spec.springs) {
        Json j;
        j["x_m"] = s.x_m;
        j["y_m"] = s.y_m;
        j["to"] = toString(s.to);
        j["station_m"] = vec3(s.station_m);
        j["stiffness_N_m"] = s.stiffness_N_m;
        j["rest_length_m"] = s.restLength_m;
        j["damping_N_s_m"] = s.damping_N_s_m;
        springs.push_back(j);
    }
    Json a;
    a["carried_masses"] = masses;
    a["point_loads"] = loads;
    a["supports"] = supports;
    a["springs"] = springs;
    return a;
}

}  // namespace

std::string ScenarioResult::energyBalanceWarning() const {
    // The stop (max_energy_growth, 50 % by default) catches a balance that
    // runs away; this catches one that went wrong for a while (a stiff mode
    // unstable, then damped: docs/robustness.md section 2).
    constexpr double kFraction = 0.01;
    if (!(energyScale_J > 0) || !(maxAbsEnergyResidual_J > kFraction * energyScale_J) ||
        !(maxAbsEnergyResidual_J > 1e-9 * (1 + std::abs(initialEnergy_J))))
        return "";
    char b[320];
    std::snprintf(b, sizeof b,
                  "the energy balance E - E0 - W + D is off by up to %.3g J, %.3g %% of the "
                  "energy scale %.3g J (more than %g %%): the integration is not accurate; "
                  "tighten [integrator] accuracy or set max_step_s",
                  maxAbsEnergyResidual_J, 100 * maxAbsEnergyResidual_J / energyScale_J,
                  energyScale_J, 100 * kFraction);
    return b;
}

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
    e["warning"] = energyBalanceWarning();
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
    j["attachments"] = attachments(spec, supports);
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
