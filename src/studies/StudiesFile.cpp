// Study files (TOML): the common part of the reader (the base scenario and
// its overrides, the fidelities, the fingerprint), which makes the kind's
// part from the registry (studies/internal/Study.h) by the file's `study`;
// the cases, shards. The kinds are in src/studies/*Study.cpp, the runner in
// src/studies/Studies.cpp. Format: docs/studies.md.
#include "flexfold/studies/Studies.h"
#include "studies/internal/Study.h"

#include "io/internal/TomlRead.h"
#include "util/Require.h"
#include "wing/internal/IntegratorTable.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <unordered_map>

namespace flexfold {

using internal::Range;
using internal::TableReader;

namespace {

using internal::formatNumber;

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

// Tables of the other studies are refused by name.
void refuseOtherTables(const TableReader& top, StudyKind kind) {
    for (const internal::StudyKindEntry& e : internal::getStudyKinds())
        if (e.kind != kind && top.has(e.table))
            top.fail(e.table, std::string("this table is for study = \"") + e.name +
                                  "\", not for study = \"" + toString(kind) + "\"");
}

}  // namespace

const char* toString(StudyKind kind) {
    return internal::getStudyKindEntry(kind).name;
}

StudyKind studyKindFromString(const std::string& name) {
    std::vector<std::string> names;
    for (const internal::StudyKindEntry& e : internal::getStudyKinds()) {
        if (name == e.name) return e.kind;
        names.push_back(e.name);
    }
    std::string allowed;
    for (const std::string& n : names) allowed += (allowed.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown study '" + name + "' (did you mean '" +
                                internal::nearestKey(name, names) + "'?); allowed: " + allowed);
}

StudyKind StudySpec::getKind() const {
    if (!kindPart) throw std::logic_error("StudySpec: no study read (kindPart is null)");
    return kindPart->getKind();
}

StudySpec parseStudyText(const std::string& text, const std::string& fileName,
                         const std::string& baseDir) {
    const toml::table root = internal::parseTomlString(text, fileName);
    StudySpec sp;
    sp.fileName = fileName;
    TableReader top(root, fileName, "");
    std::vector<std::string> topKeys = {
        "study",      "description", "scenario",          "model",         "fidelities",
        "duration_s", "modes",       "report_interval_s", "damping_ratio", "integrator"};
    for (const internal::StudyKindEntry& e : internal::getStudyKinds()) topKeys.push_back(e.table);
    internal::checkKeysAndAngleUnits(root, top, topKeys);
    if (!top.has("study"))
        throw std::invalid_argument(
            fileName +
            ": missing required key 'study' (allowed: torque-sweep, frequencies, "
            "excitation, compare)");
    const std::string kindName = top.getFreeString("study", "");
    StudyKind kind = StudyKind::TorqueSweep;
    try {
        kind = studyKindFromString(kindName);
    } catch (const std::invalid_argument& e) {
        top.fail("study", e.what());
    }
    refuseOtherTables(top, kind);
    std::unique_ptr<internal::Study> study = internal::getStudyKindEntry(kind).make();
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
    std::string fingerprintText = text + '\0' + internal::readTextFile(scenPath);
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
    fingerprintText += '\0' + internal::readTextFile(sp.base.modelFile);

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
    internal::readIntegratorTable(root, fileName, sp.base.duration_s, sp.base.integration,
                                  sp.base.maxEnergyGrowth);
    sp.base.frames.enabled = false;
    sp.base.writeCsv = false;

    // Fidelities.
    const std::vector<std::string> allFid = {"rigid", "linear", "nonlinear"};
    sp.fidelities = study->getDefaultFidelities();
    if (top.has("fidelities")) {
        std::vector<std::string> fids;
        const toml::array* a = root.get("fidelities")->as_array();
        if (!a || a->empty())
            top.fail("fidelities", "expected a non-empty array of: rigid, linear, nonlinear");
        for (size_t i = 0; i < a->size(); ++i) {
            const auto* s = a->get(i)->as_string();
            if (!s || std::find(allFid.begin(), allFid.end(), s->get()) == allFid.end())
                top.fail("fidelities", "element " + std::to_string(i + 1) +
                                           " is not one of: rigid, linear, nonlinear");
            if (std::find(fids.begin(), fids.end(), s->get()) != fids.end())
                top.fail("fidelities", "'" + s->get() + "' is listed twice");
            fids.push_back(s->get());
        }
        sp.fidelities.clear();
        for (const std::string& f : fids) sp.fidelities.push_back(fidelityFromString(f));
    }

    study->readTable(root, sp);
    sp.kindPart = std::move(study);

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
    return parseStudyText(internal::readTextFile(path), path, base);
}

// ------------------------------------------------------------------ cases --

std::vector<StudyCase> makeStudyCases(const StudySpec& spec) {
    if (!spec.kindPart) throw std::invalid_argument("study: no study read (kindPart is null)");
    std::vector<StudyCase> cases = spec.kindPart->makeCases(spec);
    for (size_t i = 0; i < cases.size(); ++i) {
        cases[i].index = int(i);
        cases[i].scenario.fidelity = cases[i].fidelity;
    }
    // Two cases with one id would share (and race on) one cases/<id> folder:
    // a repeated value, or values equal to the id's 6 significant digits.
    // One pass with a map (a sweep may have many cases).
    std::unordered_map<std::string, size_t> firstWithId;
    for (size_t i = 0; i < cases.size(); ++i) {
        const auto [it, fresh] = firstWithId.emplace(cases[i].id, i);
        if (!fresh) {
            const size_t k = it->second;
            throw std::invalid_argument(spec.fileName + ": " +
                                        spec.kindPart->describeSameId(cases[k], cases[i]) +
                                        " give the same case '" + cases[i].id + "' (cases " +
                                        std::to_string(k + 1) + " and " + std::to_string(i + 1) +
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
