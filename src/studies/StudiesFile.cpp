// Study files (TOML): the reader, the cases, shards. The runner is
// src/Studies.cpp. Format: docs/studies.md.
#include "flexfold/studies/Studies.h"

#include "io/internal/TomlRead.h"
#include "util/Require.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace flexfold {

using internal::Range;
using internal::TableReader;

namespace {

const double kDeg = SimTK::Pi / 180.0;

using internal::formatNumber;

std::string readWholeFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
}

std::uint64_t fnv1a(const std::string& text, std::uint64_t h = 1469598103934665603ull) {
    for (unsigned char c : text) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

std::string resolve(const std::string& path, const std::string& baseDir) {
    const std::filesystem::path p(path);
    return p.is_absolute() ? path
                           : (std::filesystem::path(baseDir) / p).lexically_normal().string();
}

// Case id pieces: "0.8" -> "0.8", "-20" -> "m20".
std::string tag(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", std::abs(v));
    return (v < 0 ? "m" : "") + std::string(b);
}

const std::vector<std::string> kStudyNames = {"torque-sweep", "frequencies", "excitation",
                                              "compare"};

StudyHinge readStudyHinge(const toml::table& root, TableReader& r, const std::string& prefix) {
    StudyHinge h;
    const std::string mode = r.getString(prefix + "_hinge", "servo", {"servo", "locked"});
    h.mode = mode == "locked" ? StudyHinge::Mode::Locked : StudyHinge::Mode::Servo;
    if (h.mode == StudyHinge::Mode::Servo) {
        h.stiffness_N_m_rad =
            r.getDouble(prefix + "_stiffness_N_m_rad", Range::positive(), "N m/rad");
        h.damping_N_m_s_rad =
            r.getDouble(prefix + "_damping_N_m_s_rad", 0.0, Range::nonNegative(), "N m s/rad");
    } else {
        for (const std::string& k : {prefix + "_stiffness_N_m_rad", prefix + "_damping_N_m_s_rad"})
            if (r.has(k)) r.fail(k, "only for " + prefix + "_hinge = \"servo\"");
    }
    (void)root;
    return h;
}

// Tables of the other studies are refused by name.
void refuseOtherTables(const TableReader& top, StudyKind kind) {
    const std::pair<const char*, StudyKind> tables[] = {{"torque", StudyKind::TorqueSweep},
                                                        {"frequencies", StudyKind::Frequencies},
                                                        {"excitation", StudyKind::Excitation},
                                                        {"compare", StudyKind::Compare}};
    for (const auto& t : tables)
        if (t.second != kind && top.has(t.first))
            top.fail(t.first, std::string("this table is for study = \"") + toString(t.second) +
                                  "\", not for study = \"" + toString(kind) + "\"");
}

}  // namespace

const char* toString(StudyKind kind) {
    switch (kind) {
        case StudyKind::TorqueSweep:
            return "torque-sweep";
        case StudyKind::Frequencies:
            return "frequencies";
        case StudyKind::Excitation:
            return "excitation";
        case StudyKind::Compare:
            return "compare";
    }
    return "?";
}

StudyKind studyKindFromString(const std::string& name) {
    for (size_t i = 0; i < kStudyNames.size(); ++i)
        if (name == kStudyNames[i]) return StudyKind(i);
    throw std::invalid_argument("unknown study '" + name + "' (did you mean '" +
                                internal::nearestKey(name, kStudyNames) +
                                "'?); allowed: torque-sweep, frequencies, excitation, compare");
}

StudySpec parseStudyText(const std::string& text, const std::string& fileName,
                         const std::string& baseDir) {
    const toml::table root = internal::parseTomlString(text, fileName);
    StudySpec sp;
    sp.fileName = fileName;
    TableReader top(root, fileName, "");
    const std::vector<std::string> topKeys = {
        "study",  "description",       "scenario",      "model",  "fidelities",  "duration_s",
        "modes",  "report_interval_s", "damping_ratio", "torque", "frequencies", "excitation",
        "compare"};
    internal::checkKeysAndAngleUnits(root, top, topKeys);
    if (!top.has("study"))
        throw std::invalid_argument(
            fileName +
            ": missing required key 'study' (allowed: torque-sweep, frequencies, "
            "excitation, compare)");
    const std::string kindName = top.getFreeString("study", "");
    try {
        sp.kind = studyKindFromString(kindName);
    } catch (const std::invalid_argument& e) {
        top.fail("study", e.what());
    }
    refuseOtherTables(top, sp.kind);
    sp.description = top.getFreeString("description", "");

    // The base scenario, and the model override.
    if (!top.has("scenario"))
        throw std::invalid_argument(
            fileName +
            ": missing required key 'scenario' (the base scenario file, relative "
            "to the study file's folder)");
    const std::string scen = top.getFreeString("scenario", "");
    if (scen.empty()) top.fail("scenario", "empty; expected the path of a scenario file");
    const std::string scenPath = resolve(scen, baseDir);
    if (const std::string why = internal::inputFileProblem(scenPath); !why.empty())
        top.fail("scenario", "the scenario file '" + scenPath + "' " + why);
    std::string fingerprintText = text + '\0' + readWholeFile(scenPath);
    sp.base = loadScenarioFile(scenPath);
    if (top.has("model")) {
        const std::string model = top.getFreeString("model", "");
        if (model.empty())
            top.fail("model", "empty; expected the path of a folding-wing model file");
        const std::string modelPath = resolve(model, baseDir);
        if (const std::string why = internal::inputFileProblem(modelPath); !why.empty())
            top.fail("model", "the model file '" + modelPath + "' " + why);
        sp.base.modelFile = modelPath;
        sp.base.wing = loadFoldingWingFile(modelPath);
    }
    fingerprintText += '\0' + readWholeFile(sp.base.modelFile);

    // Overrides of the base scenario.
    if (top.has("duration_s"))
        sp.base.duration_s = top.getDouble("duration_s", Range::positive(), "s");
    if (top.has("report_interval_s"))
        sp.base.reportInterval_s = top.getDouble("report_interval_s", Range::positive(), "s");
    if (sp.base.reportInterval_s > sp.base.duration_s)
        top.fail(top.has("report_interval_s") ? "report_interval_s" : "duration_s",
                 "the report interval " + formatNumber(sp.base.reportInterval_s) +
                     " s is longer than the run (" + formatNumber(sp.base.duration_s) +
                     " s); allowed: report_interval_s <= duration_s");
    {
        const PlateModelOptions& o = sp.base.wing.outerPlate.options;
        const int maxModes = std::min(o.spanwiseFunctions * o.chordwiseFunctions, kMaxPlateModes);
        if (top.has("modes")) sp.base.numModes = top.getInt("modes", 1, maxModes);
        if (sp.base.numModes > maxModes)
            throw std::invalid_argument(
                fileName + ": the scenario's modes = " + std::to_string(sp.base.numModes) +
                " is more than the " + std::to_string(maxModes) +
                " Ritz modes of the model's basis; set modes (allowed: 1.." +
                std::to_string(maxModes) + ")");
    }
    if (top.has("damping_ratio"))
        sp.base.dampingRatio = top.getDouble("damping_ratio", Range{0.0, 10.0, false, true}, "");
    sp.base.frames.enabled = false;
    sp.base.writeCsv = false;

    // Fidelities.
    const std::vector<std::string> allFid = {"rigid", "linear", "nonlinear"};
    const std::vector<std::string> defaults =
        sp.kind == StudyKind::Frequencies || sp.kind == StudyKind::Compare
            ? allFid
            : std::vector<std::string>{"linear", "nonlinear"};
    std::vector<std::string> fids = defaults;
    if (top.has("fidelities")) {
        const toml::array* a = root.get("fidelities")->as_array();
        if (!a || a->empty())
            top.fail("fidelities", "expected a non-empty array of: rigid, linear, nonlinear");
        fids.clear();
        for (size_t i = 0; i < a->size(); ++i) {
            const auto* s = a->get(i)->as_string();
            if (!s || std::find(allFid.begin(), allFid.end(), s->get()) == allFid.end())
                top.fail("fidelities", "element " + std::to_string(i + 1) +
                                           " is not one of: rigid, linear, nonlinear");
            if (std::find(fids.begin(), fids.end(), s->get()) != fids.end())
                top.fail("fidelities", "'" + s->get() + "' is listed twice");
            fids.push_back(s->get());
        }
    }
    for (const std::string& f : fids) sp.fidelities.push_back(fidelityFromString(f));
    const double T = sp.base.duration_s;

    switch (sp.kind) {
        case StudyKind::TorqueSweep: {
            TableReader r(root, fileName, "torque");
            internal::checkKeysAndAngleUnits(root, r,
                                             {"frequencies_Hz", "amplitudes_N_m", "end_s",
                                              "window_start_s", "divergence_limit_m"});
            sp.driveFrequencies_Hz = internal::readNumberArray(root, r, "frequencies_Hz",
                                                               Range::positive(), "Hz", 1, 1000);
            sp.driveAmplitudes_N_m =
                r.has("amplitudes_N_m")
                    ? internal::readNumberArray(root, r, "amplitudes_N_m", Range::positive(), "N m",
                                                1, 1000)
                    : std::vector<double>{0.04};
            sp.driveEnd_s = r.getDouble("end_s", std::min(30.0, T), Range::positive(), "s");
            if (sp.driveEnd_s > T)
                r.fail("end_s", "after the end of the run; allowed: 0 < end_s <= duration_s = " +
                                    formatNumber(T) + " s");
            sp.windowStart_s =
                r.getDouble("window_start_s", sp.driveEnd_s, Range::nonNegative(), "s");
            if (!(sp.windowStart_s < T) &&
                !r.has("window_start_s"))  // the default: no value in the file to name
                throw std::invalid_argument(
                    fileName + ": [torque] window_start_s is not set and its default, end_s = " +
                    formatNumber(sp.driveEnd_s) + " s" +
                    (r.has("end_s") ? "" : " (min(30 s, duration_s))") +
                    ", is not before the end of the run; set window_start_s (allowed: 0 <= "
                    "window_start_s < duration_s = " +
                    formatNumber(T) + " s) or end_s < duration_s");
            if (!(sp.windowStart_s < T))
                r.fail(
                    "window_start_s",
                    "not before the end of the run; allowed: 0 <= window_start_s < duration_s = " +
                        formatNumber(T) + " s");
            sp.divergenceLimit_m =
                r.getDouble("divergence_limit_m", sp.base.wing.outerPlate.planform.span_m,
                            Range::positive(), "m");
            break;
        }
        case StudyKind::Frequencies:
        case StudyKind::Excitation: {
            const bool freq = sp.kind == StudyKind::Frequencies;
            TableReader r(root, fileName, freq ? "frequencies" : "excitation");
            std::vector<std::string> keys = {
                "fold_angles_deg",        "root_hinge", "root_stiffness_N_m_rad",
                "root_damping_N_m_s_rad", "fold_hinge", "fold_stiffness_N_m_rad",
                "fold_damping_N_m_s_rad"};
            if (freq)
                keys.push_back("reported_modes");
            else
                for (const char* k :
                     {"amplitude", "frequency_Hz", "mode", "window_start_s", "divergence_limit_m"})
                    keys.push_back(k);
            internal::checkKeysAndAngleUnits(root, r, keys);
            std::vector<double> a = internal::readNumberArray(
                root, r, "fold_angles_deg", Range::closed(-180, 180), "deg", 1, 1000);
            for (double x : a) sp.foldAngles_rad.push_back(x * kDeg);
            sp.rootHinge = readStudyHinge(root, r, "root");
            sp.foldHinge = readStudyHinge(root, r, "fold");
            if (freq) {
                sp.reportedModes = r.getInt("reported_modes", 4, 1, 64);
                if (sp.base.gravity)
                    throw std::invalid_argument(
                        fileName + ": the base scenario '" + sp.base.fileName +
                        "' has gravity on; the frequencies study linearises about the "
                        "unloaded equilibrium: use a scenario with [gravity] enabled = false");
            } else {
                sp.excitationAmplitude = r.getDouble("amplitude", 1.0, Range::any(), "N kg^-1/2");
                sp.excitationFrequency_Hz =
                    r.getDouble("frequency_Hz", 10.0, Range::positive(), "Hz");
                sp.excitationMode = r.getInt("mode", 1, 1, sp.base.numModes) - 1;
                sp.windowStart_s = r.getDouble("window_start_s", 0.0, Range::nonNegative(), "s");
                if (!(sp.windowStart_s < T))
                    r.fail("window_start_s",
                           "not before the end of the run; allowed: 0 <= window_start_s < "
                           "duration_s = " +
                               formatNumber(T) + " s");
                sp.divergenceLimit_m =
                    r.getDouble("divergence_limit_m", sp.base.wing.outerPlate.planform.span_m,
                                Range::positive(), "m");
            }
            break;
        }
        case StudyKind::Compare: {
            TableReader r = TableReader::optional(root, fileName, "compare");
            internal::checkKeysAndAngleUnits(
                root, r, {"outputs", "reference", "window_start_s", "divergence_limit_m"});
            const std::vector<std::string> columns = {
                "theta1_deg",    "theta2_deg", "theta1_dot_deg_s", "theta2_dot_deg_s", "w_tip_m",
                "w_tip_dot_m_s", "tip_x_m",    "tip_y_m",          "tip_z_m",          "eta1"};
            sp.compareOutputs = {"w_tip_m", "tip_z_m", "theta2_deg"};
            if (r.has("outputs")) {
                const toml::node* n = root.at_path("compare.outputs").node();
                const toml::array* a = n ? n->as_array() : nullptr;
                std::string allowed;
                for (const auto& c : columns) allowed += (allowed.empty() ? "" : ", ") + c;
                if (!a || a->empty())
                    r.fail("outputs", "expected a non-empty array of: " + allowed);
                sp.compareOutputs.clear();
                for (size_t i = 0; i < a->size(); ++i) {
                    const auto* s = a->get(i)->as_string();
                    if (!s || std::find(columns.begin(), columns.end(), s->get()) == columns.end())
                        r.fail("outputs",
                               "element " + std::to_string(i + 1) +
                                   (s ? " '" + s->get() + "' (did you mean '" +
                                            internal::nearestKey(s->get(), columns) + "'?)"
                                      : std::string()) +
                                   " is not an output; allowed: " + allowed);
                    sp.compareOutputs.push_back(s->get());
                }
            }
            sp.reference = fidelityFromString(
                r.getString("reference", "nonlinear", {"rigid", "linear", "nonlinear"}));
            if (std::find(sp.fidelities.begin(), sp.fidelities.end(), sp.reference) ==
                sp.fidelities.end())
                r.fail("reference", "not among the study's fidelities");
            sp.windowStart_s = r.getDouble("window_start_s", 0.0, Range::nonNegative(), "s");
            if (!(sp.windowStart_s < T))
                r.fail(
                    "window_start_s",
                    "not before the end of the run; allowed: 0 <= window_start_s < duration_s = " +
                        formatNumber(T) + " s");
            sp.divergenceLimit_m =
                r.getDouble("divergence_limit_m", sp.base.wing.outerPlate.planform.span_m,
                            Range::positive(), "m");
            break;
        }
    }
    if (sp.kind != StudyKind::Frequencies && sp.kind != StudyKind::Compare)
        for (Fidelity f : sp.fidelities)
            if (f == Fidelity::Rigid && sp.kind == StudyKind::Excitation)
                throw std::invalid_argument(
                    fileName +
                    ": fidelities: 'rigid' has no modal coordinate to excite; "
                    "allowed for study = \"excitation\": linear, nonlinear");
    char fp[32];
    std::snprintf(fp, sizeof fp, "%016llx",
                  static_cast<unsigned long long>(fnv1a(fingerprintText)));
    sp.fingerprint = fp;
    return sp;
}

StudySpec loadStudyFile(const std::string& path) {
    if (const std::string why = internal::inputFileProblem(path); !why.empty())
        throw std::invalid_argument(path + ": the study file " + why);
    const std::filesystem::path p(path);
    const std::string base = p.has_parent_path() ? p.parent_path().string() : std::string(".");
    return parseStudyText(readWholeFile(path), path, base);
}

// ------------------------------------------------------------------ cases --

namespace {

HingeActuation studyHingeActuation(const StudyHinge& h, double angle_rad) {
    if (h.mode == StudyHinge::Mode::Locked) return HingeActuation::locked(angle_rad);
    return HingeActuation::servo(AngleSchedule::constant(angle_rad), h.stiffness_N_m_rad,
                                 h.damping_N_m_s_rad);
}

}  // namespace

std::vector<StudyCase> makeStudyCases(const StudySpec& spec) {
    std::vector<StudyCase> cases;
    auto add = [&](StudyCase c) {
        c.index = int(cases.size());
        c.scenario.fidelity = c.fidelity;
        cases.push_back(std::move(c));
    };
    switch (spec.kind) {
        case StudyKind::TorqueSweep:
            for (double f : spec.driveFrequencies_Hz)
                for (double A : spec.driveAmplitudes_N_m)
                    for (Fidelity fid : spec.fidelities) {
                        StudyCase c;
                        c.fidelity = fid;
                        c.frequency_Hz = f;
                        c.amplitude_N_m = A;
                        c.id = std::string(toString(fid)) + "_f" + tag(f) + "Hz_A" + tag(A) + "Nm";
                        c.scenario = spec.base;
                        ScenarioHinge& fold = c.scenario.hinges.back();
                        if (fold.actuation.mode == HingeActuation::Mode::Locked ||
                            fold.actuation.mode == HingeActuation::Mode::Prescribed)
                            throw std::invalid_argument(
                                spec.fileName + ": the base scenario's fold hinge is " +
                                toString(fold.actuation.mode) +
                                "; a torque sweep drives it: use mode = \"free\" or \"servo\"");
                        // The phase is the base scenario's (0 unless its fold torque is a sine with
                        // a phase).
                        const double phase = fold.torque.kind == TimeSignal::Kind::Sine
                                                 ? fold.torque.phase_rad
                                                 : 0.0;
                        fold.torque.kind = TimeSignal::Kind::Sine;
                        fold.torque.amplitude = A;
                        fold.torque.frequency_Hz = f;
                        fold.torque.phase_rad = phase;
                        fold.torque.start_s = 0;
                        fold.torque.end_s = spec.driveEnd_s;
                        add(std::move(c));
                    }
            break;
        case StudyKind::Frequencies:
        case StudyKind::Excitation:
            for (double a : spec.foldAngles_rad)
                for (Fidelity fid : spec.fidelities) {
                    StudyCase c;
                    c.fidelity = fid;
                    c.foldAngle_rad = a;
                    c.id = std::string(toString(fid)) + "_fold" + tag(a / kDeg) + "deg";
                    c.scenario = spec.base;
                    c.scenario.hinges[0].actuation = studyHingeActuation(spec.rootHinge, 0.0);
                    c.scenario.hinges[0].torque = TimeSignal();
                    c.scenario.hinges[1].actuation = studyHingeActuation(spec.foldHinge, a);
                    c.scenario.hinges[1].torque = TimeSignal();
                    if (spec.kind == StudyKind::Excitation) {
                        c.scenario.hasModalLoad = true;
                        c.scenario.modalLoadMode = spec.excitationMode;
                        c.scenario.modalLoad =
                            TimeSignal();  // p sin(2 pi F t): no phase of the base's modal load
                        c.scenario.modalLoad.kind = TimeSignal::Kind::Sine;
                        c.scenario.modalLoad.amplitude = spec.excitationAmplitude;
                        c.scenario.modalLoad.frequency_Hz = spec.excitationFrequency_Hz;
                        c.scenario.modalLoad.start_s = 0;
                        c.scenario.modalLoad.end_s = std::numeric_limits<double>::infinity();
                    }
                    add(std::move(c));
                }
            break;
        case StudyKind::Compare:
            for (Fidelity fid : spec.fidelities) {
                StudyCase c;
                c.fidelity = fid;
                c.id = toString(fid);
                c.scenario = spec.base;
                add(std::move(c));
            }
            break;
    }
    // Two cases with one id would share (and race on) one cases/<id> folder:
    // a repeated value, or values equal to the id's 6 significant digits.
    // One pass with a map (a sweep may have many cases).
    std::unordered_map<std::string, size_t> firstWithId;
    for (size_t i = 0; i < cases.size(); ++i) {
        const auto [it, fresh] = firstWithId.emplace(cases[i].id, i);
        if (!fresh) {
            const size_t k = it->second;
            std::string what;
            if (spec.kind == StudyKind::TorqueSweep)
                what = cases[i].frequency_Hz != cases[k].frequency_Hz
                           ? "[torque] frequencies_Hz " + formatNumber(cases[k].frequency_Hz) +
                                 " and " + formatNumber(cases[i].frequency_Hz)
                           : "[torque] amplitudes_N_m " + formatNumber(cases[k].amplitude_N_m) +
                                 " and " + formatNumber(cases[i].amplitude_N_m);
            else
                what = std::string("[") + toString(spec.kind) + "] fold_angles_deg " +
                       formatNumber(cases[k].foldAngle_rad / kDeg) + " and " +
                       formatNumber(cases[i].foldAngle_rad / kDeg);
            throw std::invalid_argument(spec.fileName + ": " + what + " give the same case '" +
                                        cases[i].id + "' (cases " + std::to_string(k + 1) +
                                        " and " + std::to_string(i + 1) +
                                        "); allowed: distinct values (to 6 significant digits)");
        }
    }
    return cases;
}

StudyShard StudyShard::parse(const std::string& text) {
    const auto bad = [&](const std::string& why) {
        return std::invalid_argument("--shard '" + text + "': " + why +
                                     "; expected i/n with 1 <= i <= n <= 100000 (e.g. 2/8)");
    };
    const size_t slash = text.find('/');
    if (slash == std::string::npos) throw bad("no '/'");
    auto parseInt = [&](const std::string& s) {
        if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos)
            throw bad("'" + s + "' is not a positive integer");
        return std::stoi(s);
    };
    StudyShard sh;
    sh.index = parseInt(text.substr(0, slash));
    sh.count = parseInt(text.substr(slash + 1));
    if (sh.count < 1 || sh.count > 100000) throw bad("n is out of range");
    if (sh.index < 1 || sh.index > sh.count) throw bad("i is out of range");
    return sh;
}

double calcPlateLambda(const PlateModelSpec& plate, double omega_rad_s) {
    const double a = plate.planform.span_m;
    return omega_rad_s * a * a *
           std::sqrt(plate.material.arealDensity() / plate.material.flexuralRigidity());
}

}  // namespace flexfold
