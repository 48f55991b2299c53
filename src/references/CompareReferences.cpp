// The compare-references study (see include/flexfold/references/CompareReferences.h
// and docs/reference-models.md, section 5): every model on the same scenarios,
// timed, against converged references. The options, the loop over the
// requested scenarios (references/internal/CompareScenario.h, one type per
// scenario in src/references/*Comparison.cpp) and the outputs.
#include "flexfold/references/CompareReferences.h"

#include "flexfold/references/DirectModel.h"
#include "flexfold/references/RigidSegmentPlate.h"
#include "flexfold/util/AtomicWrite.h"
#include "flexfold/util/Gnuplot.h"
#include "references/internal/CompareScenario.h"
#include "util/Require.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <stdexcept>

namespace flexfold {

using namespace SimTK;

namespace {

using internal::kNaN;
using internal::num;
using internal::require;

void requireRange(double v, double lo, double hi, bool loOpen, const std::string& what) {
    const bool ok = std::isfinite(v) && (loOpen ? v > lo : v >= lo) && v <= hi;
    require(ok, "compare-references: " + what + " = " + num(v) + " is outside the allowed range " +
                    (loOpen ? "(" : "[") + num(lo) + ", " + num(hi) + "]");
}

void requireInts(const std::vector<int>& v, int lo, int hi, size_t minCount,
                 const std::string& what) {
    require(v.size() >= minCount, "compare-references: " + what + " needs at least " +
                                      std::to_string(minCount) + " value(s); " +
                                      std::to_string(v.size()) + " given");
    std::set<int> seen;
    for (int n : v) {
        require(n >= lo && n <= hi, "compare-references: " + what + " value " + std::to_string(n) +
                                        " is outside the allowed range [" + std::to_string(lo) +
                                        ", " + std::to_string(hi) + "]");
        require(seen.insert(n).second,
                "compare-references: " + what + " value " + std::to_string(n) + " is repeated");
    }
}

}  // namespace

// ---------------------------------------------------------------- options ----

const std::vector<std::string>& compareReferencesScenarios() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> v;
        for (const auto& s : internal::getCompareScenarios()) v.push_back(s->getName());
        return v;
    }();
    return names;
}

std::shared_ptr<const PlateModel> makeCompareReferencesPlate(int spanwise,
                                                             ForeshorteningModel foreshortening) {
    require(spanwise >= 3 && spanwise <= PlateModelOptions::kMaxFunctionsPerDirection,
            "makeCompareReferencesPlate: spanwiseFunctions = " + std::to_string(spanwise) +
                " is outside the allowed range [3, " +
                std::to_string(PlateModelOptions::kMaxFunctionsPerDirection) + "]");
    Material m;
    m.youngsModulus_Pa = 70e9;
    m.poissonRatio = 0.3;
    m.thickness_m = 0.002;
    m.density_kg_m3 = 2700;
    PlateModelOptions o;
    o.spanwiseFunctions = spanwise;
    o.chordwiseFunctions = std::max(1, spanwise * 4 / 5);
    o.foreshortening = foreshortening;
    return std::make_shared<PlateModel>(Planform::rectangle(1.0, 0.5), m, o);
}

CompareReferencesOptions& CompareReferencesOptions::makeQuick() {
    spinupDuration_s = std::min(spinupDuration_s, 8.0);
    swingDuration_s = std::min(swingDuration_s, 2.0);
    foldDuration_s = std::min(foldDuration_s, 2.0);
    segments = {4, 8, 16};
    modes = {3};
    gridStrips = {2, 4};
    ritzFunctions = {6};
    calculixMeshes = {6};
    return *this;
}

void CompareReferencesOptions::validate() const {
    requireRange(spinupFinalRate_rad_s, 0, 1000, true, "the spin-up's final rate Omega_s [rad/s]");
    requireRange(spinupTime_s, 0, 1e4, true, "the spin-up time T_s [s]");
    requireRange(spinupDuration_s, 0, 1e4, true, "the spin-up duration [s]");
    require(
        std::isfinite(swingTorque_N_m) && swingTorque_N_m != 0 && std::abs(swingTorque_N_m) <= 1e6,
        "compare-references: the swing torque = " + num(swingTorque_N_m) +
            " N m must be finite, non-zero and at most 1e6 in magnitude");
    requireRange(swingFrequency_Hz, 0, 100, true, "the swing torque's frequency [Hz]");
    requireRange(swingDuration_s, 0, 1e4, true, "the swing duration [s]");
    requireInts(modes, 3, 12, 1, "modes");
    requireInts(segments, 2, 512, 3, "segments");
    requireInts(gridStrips, 1, 24, 0, "grid strips");
    requireInts(ritzFunctions, 3, 12, 0, "Ritz functions");
    requireInts(calculixMeshes, 2, 64, 0, "CalculiX meshes");
    std::string allowed;
    for (const std::string& n : compareReferencesScenarios())
        allowed += (allowed.empty() ? "" : ", ") + n;
    require(!scenarios.empty(), "compare-references: no scenario given; allowed: " + allowed);
    std::set<std::string> seenScenarios;
    for (const std::string& s : scenarios) {
        const auto& all = compareReferencesScenarios();
        require(std::find(all.begin(), all.end(), s) != all.end(),
                "compare-references: scenario '" + s + "' is not one of: " + allowed);
        require(seenScenarios.insert(s).second,
                "compare-references: scenario '" + s + "' is repeated");
    }
    requireRange(spinMaxRatio, 0, 2, true, "the largest spin ratio Omega/omega0");
    require(spinPoints >= 2 && spinPoints <= 21,
            "compare-references: spin points = " + std::to_string(spinPoints) +
                " is outside the allowed range [2, 21]");
    require(spinModes >= 5 && spinModes <= 12,
            "compare-references: spin modes = " + std::to_string(spinModes) +
                " is outside the allowed range [5, 12]");
    require(std::isfinite(foldTorque_N_m) && foldTorque_N_m != 0 && std::abs(foldTorque_N_m) <= 1e6,
            "compare-references: the fold torque = " + num(foldTorque_N_m) +
                " N m must be finite, non-zero and at most 1e6 in magnitude");
    requireRange(foldFrequency_Hz, 0, 100, true, "the fold torque's frequency [Hz]");
    requireRange(foldDuration_s, 0, 1e4, true, "the fold duration [s]");
    requireRange(foldRootAngle_rad, -Pi / 2, Pi / 2, false, "the fold scenario's root angle [rad]");
    requireRange(foldInnerSpan_m, 0, 100, true, "the fold scenario's inner span [m]");
    requireRange(accuracy, 0, 0.01, true, "the direct model's integrator accuracy");
    for (const auto& [io, what] :
         {std::pair<const IntegrationOptions*, const char*>{&integration, "integration"},
          {&referenceIntegration, "reference integration"}}) {
        requireRange(io->accuracy, 0, 0.01, true, std::string("the ") + what + " accuracy");
        try {
            io->validate();
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument("compare-references: " + std::string(what) + ": " +
                                        e.what());
        }
    }
    requireRange(reportInterval_s, 0, 1, true, "the report interval [s]");
    requireRange(targetError, 0, 0.5, true, "the target error");
    require(repeats >= 1 && repeats <= 50,
            "compare-references: repeats = " + std::to_string(repeats) +
                " is outside the allowed range [1, 50]");
    bool tooManySamples = false;
    for (const auto& s : internal::getCompareScenarios()) {
        const double duration = s->getDuration_s(*this);
        if (duration <= 0) continue;
        const std::string name = s->getName();
        require(std::find(scenarios.begin(), scenarios.end(), name) == scenarios.end() ||
                    reportInterval_s <= duration,
                "compare-references: the report interval " + num(reportInterval_s) +
                    " s is longer than the " + name + " duration " + num(duration) + " s");
        tooManySamples = tooManySamples || duration / reportInterval_s > 1e6;
    }
    require(!tooManySamples, "compare-references: the report interval " + num(reportInterval_s) +
                                 " s gives more than 1e6 samples");
}

// ------------------------------------------------------------------ study ----

CompareReferencesResult runCompareReferences(const CompareReferencesOptions& o) {
    o.validate();
    std::vector<const internal::CompareScenario*> requested;
    bool calculixUsed = false;
    for (const auto& s : internal::getCompareScenarios())
        if (std::find(o.scenarios.begin(), o.scenarios.end(), s->getName()) != o.scenarios.end()) {
            requested.push_back(s.get());
            calculixUsed = calculixUsed || s->usesCalculix();
        }
    internal::CompareRun run(o, calculixUsed);
    for (const internal::CompareScenario* s : requested) run.total += s->countRuns(run);
    CompareReferencesResult res;
    try {
        for (const internal::CompareScenario* s : requested) s->run(run, res);
    } catch (const internal::RunsStopped& e) {
        res.interrupted = true;
        res.stopReason = std::string(e.what()) + " after " + std::to_string(run.getDone()) +
                         " of " + std::to_string(run.total) + " runs";
        return res;
    }
    o.control.progress("compare-references", run.total, run.total, "done");
    return res;
}

// ---------------------------------------------------------------- output ----

namespace {
std::string csvField(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}
std::string csvNumber(double v) {
    if (!std::isfinite(v)) return "";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.8g", v);
    return buf;
}
nlohmann::ordered_json jsonNumber(double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}
nlohmann::ordered_json integrationJson(const IntegrationOptions& io) {
    nlohmann::ordered_json j = {{"method", io.method},
                                {"accuracy", io.accuracy},
                                {"constraint_tolerance", io.constraintTolerance},
                                {"max_step_s", io.maxStep_s}};
    if (io.method == "generalized-alpha") j["spectral_radius"] = io.spectralRadius;
    return j;
}
}  // namespace

void writeCompareReferencesCsv(const CompareReferencesResult& r, const std::string& path) {
    std::ostringstream os;
    if (r.interrupted) os << "# partial: " << r.stopReason << '\n';
    os << "scenario,model,resolution,size,dof,time_s,steps,peak_error,history_error,diverged,in_"
          "reference,note\n";
    for (const CompareRow& row : r.rows)
        os << row.scenario << ',' << csvField(row.model) << ',' << csvField(row.resolution) << ','
           << row.size << ',' << row.dof << ',' << csvNumber(row.time_s) << ',' << row.steps << ','
           << csvNumber(row.peakError) << ',' << csvNumber(row.historyError) << ','
           << (row.diverged ? 1 : 0) << ',' << (row.inReference ? 1 : 0) << ','
           << csvField(row.note) << '\n';
    writeFileAtomically(path, os.str());
}

void writeCompareReferencesJson(const CompareReferencesResult& r, const CompareReferencesOptions& o,
                                const std::string& path) {
    nlohmann::ordered_json j;
    j["options"] = {{"scenarios", o.scenarios},
                    {"spinup_final_rate_rad_s", o.spinupFinalRate_rad_s},
                    {"spinup_time_s", o.spinupTime_s},
                    {"spinup_duration_s", o.spinupDuration_s},
                    {"swing_torque_N_m", o.swingTorque_N_m},
                    {"swing_frequency_Hz", o.swingFrequency_Hz},
                    {"swing_duration_s", o.swingDuration_s},
                    {"modes", o.modes},
                    {"segments", o.segments},
                    {"grid_strips", o.gridStrips},
                    {"ritz_functions", o.ritzFunctions},
                    {"calculix_meshes", o.calculixMeshes},
                    {"spin_max_ratio", o.spinMaxRatio},
                    {"spin_points", o.spinPoints},
                    {"spin_modes", o.spinModes},
                    {"fold_torque_N_m", o.foldTorque_N_m},
                    {"fold_frequency_Hz", o.foldFrequency_Hz},
                    {"fold_duration_s", o.foldDuration_s},
                    {"fold_root_angle_rad", o.foldRootAngle_rad},
                    {"fold_inner_span_m", o.foldInnerSpan_m},
                    {"calculix", o.calculix},
                    {"accuracy", o.accuracy},
                    {"integration", integrationJson(o.integration)},
                    {"reference_integration", integrationJson(o.referenceIntegration)},
                    {"report_interval_s", o.reportInterval_s},
                    {"target_error", o.targetError},
                    {"repeats", o.repeats}};
    j["rows"] = nlohmann::ordered_json::array();
    for (const CompareRow& row : r.rows)
        j["rows"].push_back({{"scenario", row.scenario},
                             {"model", row.model},
                             {"resolution", row.resolution},
                             {"size", row.size},
                             {"dof", row.dof},
                             {"time_s", jsonNumber(row.time_s)},
                             {"steps", row.steps},
                             {"peak_error", jsonNumber(row.peakError)},
                             {"history_error", jsonNumber(row.historyError)},
                             {"diverged", row.diverged},
                             {"in_reference", row.inReference},
                             {"note", row.note}});
    j["ratios"] = nlohmann::ordered_json::array();
    for (const CompareRatio& q : r.ratios)
        j["ratios"].push_back(
            {{"name", q.name}, {"value", jsonNumber(q.value)}, {"detail", q.detail}});
    j["references"] = r.references;
    j["messages"] = r.messages;
    j["spinup_reference_peak_m"] = jsonNumber(r.referencePeak_m);
    j["complete"] = !r.interrupted;
    if (r.interrupted) j["stop_reason"] = r.stopReason;
    writeFileAtomically(path, j.dump(2) + "\n");
}

PlotOutcome plotCompareReferences(const CompareReferencesResult& r, const std::string& csvPath,
                                  const std::string& pngPath) {
    std::vector<std::string> scen;
    for (const CompareRow& row : r.rows)
        if (std::find(scen.begin(), scen.end(), row.scenario) == scen.end())
            scen.push_back(row.scenario);
    std::vector<std::string> models;
    for (const CompareRow& row : r.rows)
        if (std::find(models.begin(), models.end(), row.model) == models.end())
            models.push_back(row.model);
    std::ostringstream g;
    g << "set datafile separator ','\nset logscale xy\nset format x '%g'\nset format y '%g'\nset "
         "grid\nset key top right font ',8' opaque box\n"
      << "set multiplot layout " << (scen.size() + 2) / 3 << "," << std::min<size_t>(3, scen.size())
      << " title 'flexfold compare-references: error against cost'\n";
    for (const std::string& s : scen) {
        g << "set title '" << s
          << (s == "frequencies"        ? " (max error of the first five)"
              : s == "spin-frequencies" ? " (max error, five modes, all spin rates)"
                                        : " (error over the history)")
          << "'\nset xlabel 'wall time of one run [s]'\nset ylabel 'relative error'\nplot ";
        bool first = true;
        int k = 0;
        for (const std::string& m : models) {
            ++k;
            bool any = false;
            for (const CompareRow& row : r.rows)
                any = any || (row.scenario == s && row.model == m && row.time_s > 0 &&
                              std::isfinite(row.historyError));
            if (!any) continue;
            if (!first) g << ", ";
            first = false;
            // Column 1 is the scenario, 2 the model: select the rows by both.
            g << gnuplotQuote(csvPath) << " skip 1 using ((strcol(1) eq '" << s
              << "' && strcol(2) eq '" << m << "') ? $6 : 1/0):9 with linespoints pt "
              << (k % 12) + 1 << " lc " << k << " title '" << m << "'";
        }
        if (first) g << "1/0 notitle";
        g << "\n";
    }
    g << "unset multiplot";
    return plotWithGnuplot(g.str(), pngPath, 560 * int(std::clamp<size_t>(scen.size(), 1, 3)),
                           620 * int((scen.size() + 2) / 3));
}

// ------------------------------------------------------ foreshortening limits ----

void ForeshorteningLimitsOptions::validate() const {
    requireRange(finalRate_rad_s, 0, 1000, true, "the limits study's final rate Omega_s [rad/s]");
    require(spinupTimes_s.size() >= 2,
            "compare-references: the limits study needs at least two spin-up times; " +
                std::to_string(spinupTimes_s.size()) + " given");
    for (double t : spinupTimes_s)
        requireRange(t, 0, 1e4, true, "a spin-up time of the limits study [s]");
    requireInts(segments, 2, 512, 2, "limits segments");
    require(segments.size() == 2,
            "compare-references: the limits study takes exactly two segment counts; " +
                std::to_string(segments.size()) + " given");
    require(numModes >= 3 && numModes <= 12,
            "compare-references: the limits study's modes = " + std::to_string(numModes) +
                " is outside the allowed range [3, 12]");
    requireRange(accuracy, 0, 0.01, true, "the limits study's accuracy");
    requireRange(durationFraction, 0, 2, true, "the limits study's duration fraction");
}

ForeshorteningLimitsResult runForeshorteningLimits(const ForeshorteningLimitsOptions& o) {
    o.validate();
    ForeshorteningLimitsResult res;
    std::vector<int> segs = o.segments;
    std::sort(segs.begin(), segs.end());
    const int total = int(o.spinupTimes_s.size()) * 4;
    int done = 0;
    const KaneBeam beam;
    double sxy_fp = 0, sxy_d = 0, sxx = 0;
    try {
        for (double Ts : o.spinupTimes_s) {
            SpinupOptions so;
            so.profile.finalRate_rad_s = o.finalRate_rad_s;
            so.profile.spinupTime_s = Ts;
            so.duration_s = o.durationFraction * Ts;
            so.accuracy = o.accuracy;
            so.integration = IntegrationOptions::forMethod("rk-merson");
            so.integration.accuracy = o.accuracy;
            so.numModes = o.numModes;
            auto progress = [&](const std::string& what) {
                if (o.control.stopRequested()) throw internal::RunsStopped(o.control.stopReason());
                o.control.progress("limits", done, total, "T_s = " + num(Ts) + " s, " + what);
                ++done;
            };
            progress(std::to_string(segs[0]) + " segments");
            const double w1 = runRigidSegmentSpinup(so, segs[0]).minTipDeflection_m;
            progress(std::to_string(segs[1]) + " segments");
            const double w2 = runRigidSegmentSpinup(so, segs[1]).minTipDeflection_m;
            progress("direct model");
            const SpinupResult d = runDirectSpinup(so);
            progress("FlexiblePlate");
            const SpinupResult f = runSpinup(so);
            ForeshorteningLimitsRow row;
            const double a = double(segs[0]) * segs[0], b = double(segs[1]) * segs[1];
            row.spinupTime_s = Ts;
            row.peakAcceleration_rad_s2 = 2 * o.finalRate_rad_s / Ts;
            row.reference_m = (b * w2 - a * w1) / (b - a);
            row.correction_m = row.reference_m - w2;
            row.deflectionOverSpan = std::abs(row.reference_m) / beam.length_m;
            row.direct_m = d.diverged ? kNaN : d.minTipDeflection_m;
            row.flexiblePlate_m = f.diverged ? kNaN : f.minTipDeflection_m;
            row.directExcess =
                (std::abs(row.direct_m) - std::abs(row.reference_m)) / std::abs(row.reference_m);
            row.flexiblePlateExcess = (std::abs(row.flexiblePlate_m) - std::abs(row.reference_m)) /
                                      std::abs(row.reference_m);
            const double x2 = row.deflectionOverSpan * row.deflectionOverSpan;
            if (std::isfinite(row.directExcess) && std::isfinite(row.flexiblePlateExcess)) {
                sxx += x2 * x2;
                sxy_fp += row.flexiblePlateExcess * x2;
                sxy_d += row.directExcess * x2;
            }
            res.rows.push_back(row);
        }
    } catch (const internal::RunsStopped& e) {
        res.interrupted = true;
        res.stopReason = std::string(e.what()) + " after " + std::to_string(done) + " of " +
                         std::to_string(total) + " runs";
    }
    res.flexiblePlateCoefficient = sxx > 0 ? sxy_fp / sxx : kNaN;
    res.directCoefficient = sxx > 0 ? sxy_d / sxx : kNaN;
    for (double level : res.levels) {
        auto at = [&](double c) {
            const double x = c > 0 ? std::sqrt(level / c) : kNaN;
            return x <= 1 ? x : kNaN;
        };
        res.flexiblePlateAt.push_back(at(res.flexiblePlateCoefficient));
        res.directAt.push_back(at(res.directCoefficient));
    }
    if (!res.interrupted) o.control.progress("limits", total, total, "done");
    return res;
}

void writeForeshorteningLimitsCsv(const ForeshorteningLimitsResult& r, const std::string& path) {
    std::ostringstream os;
    if (r.interrupted) os << "# partial: " << r.stopReason << '\n';
    os << "spinup_time_s,peak_acceleration_rad_s2,reference_m,correction_m,deflection_over_span,"
          "direct_m,"
          "flexibleplate_m,direct_excess,flexibleplate_excess\n";
    for (const ForeshorteningLimitsRow& row : r.rows)
        os << csvNumber(row.spinupTime_s) << ',' << csvNumber(row.peakAcceleration_rad_s2) << ','
           << csvNumber(row.reference_m) << ',' << csvNumber(row.correction_m) << ','
           << csvNumber(row.deflectionOverSpan) << ',' << csvNumber(row.direct_m) << ','
           << csvNumber(row.flexiblePlate_m) << ',' << csvNumber(row.directExcess) << ','
           << csvNumber(row.flexiblePlateExcess) << '\n';
    writeFileAtomically(path, os.str());
}

void writeForeshorteningLimitsJson(const ForeshorteningLimitsResult& r, const std::string& path) {
    nlohmann::ordered_json j;
    j["rows"] = nlohmann::ordered_json::array();
    for (const ForeshorteningLimitsRow& row : r.rows)
        j["rows"].push_back({{"spinup_time_s", row.spinupTime_s},
                             {"peak_acceleration_rad_s2", row.peakAcceleration_rad_s2},
                             {"reference_m", row.reference_m},
                             {"correction_m", row.correction_m},
                             {"deflection_over_span", row.deflectionOverSpan},
                             {"direct_m", jsonNumber(row.direct_m)},
                             {"flexibleplate_m", jsonNumber(row.flexiblePlate_m)},
                             {"direct_excess", jsonNumber(row.directExcess)},
                             {"flexibleplate_excess", jsonNumber(row.flexiblePlateExcess)}});
    j["excess_model"] = "excess = a (w/L)^2, least squares through the origin";
    j["flexibleplate_coefficient"] = jsonNumber(r.flexiblePlateCoefficient);
    j["direct_coefficient"] = jsonNumber(r.directCoefficient);
    j["levels"] = r.levels;
    nlohmann::ordered_json fp = nlohmann::ordered_json::array(),
                           d = nlohmann::ordered_json::array();
    for (size_t k = 0; k < r.levels.size(); ++k) {
        fp.push_back(jsonNumber(r.flexiblePlateAt[k]));
        d.push_back(jsonNumber(r.directAt[k]));
    }
    j["flexibleplate_deflection_over_span_at_levels"] = fp;
    j["direct_deflection_over_span_at_levels"] = d;
    j["complete"] = !r.interrupted;
    if (r.interrupted) j["stop_reason"] = r.stopReason;
    writeFileAtomically(path, j.dump(2) + "\n");
}

}  // namespace flexfold
