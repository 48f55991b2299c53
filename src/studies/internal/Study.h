#pragma once
// The study kinds behind a StudySpec: one type per kind (TorqueSweepStudy,
// FrequenciesStudy, ExcitationStudy, CompareStudy), each reading its own
// table of the study file, making its cases, running a case and writing the
// study's outputs. The common part (base scenario and its overrides,
// fidelities, fingerprint, case folders, shards and merge) is written once,
// in StudiesFile.cpp and Studies.cpp, and calls a kind through this
// interface. The kinds are found by name in a registry (getStudyKinds).
// Format and outputs: docs/studies.md.
#include "flexfold/studies/Studies.h"
#include "flexfold/util/RunControl.h"
#include "io/internal/TomlRead.h"

#include <nlohmann/json.hpp>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace flexfold {
namespace internal {

using Json = nlohmann::ordered_json;

/** The study's progress lines, from any worker thread: each line is one
 * report to the RunControl (task: the kind's name; done and total: cases of
 * this run), one at a time. */
class StudyProgress {
public:
    StudyProgress(const RunControl& control, std::string task, int numCases);
    void line(const std::string& text);
    /** Counts a finished case. */
    void countCase() { ++casesDone_; }
    const RunControl& getControl() const { return control_; }

private:
    const RunControl& control_;
    std::string task_;
    int numCases_;
    std::atomic<int> casesDone_{0};
    std::mutex mutex_;
};

/** What a case runs with. */
struct CaseRunContext {
    std::string dir;    ///< OUT/cases/<id>, created
    std::string label;  ///< "[k/n id]" for progress lines
    StudyProgress* progress = nullptr;
};

/** What a kind writes the study outputs with: the cases and their case.json,
 * the output folder, the plots and notes of the run and its summary. */
class StudyOutputs {
public:
    StudyOutputs(std::string dir, const std::vector<StudyCase>& cases,
                 const std::vector<Json>& caseJson, StudyRunResult& result, Json& summary)
        : dir_(std::move(dir)),
          cases_(cases),
          caseJson_(caseJson),
          result_(result),
          summary_(summary) {}
    /** The output folder, absolute. */
    const std::string& getDir() const { return dir_; }
    const std::vector<StudyCase>& getCases() const { return cases_; }
    /** case.json of case i. */
    const Json& getCaseJson(size_t i) const { return caseJson_[i]; }
    Json& updSummary() { return summary_; }
    /** OUT/cases/<id>/timeseries.csv of a case. */
    std::string getCaseCsv(const StudyCase& c) const;
    /** Writes DIR/name atomically. */
    void writeFile(const std::string& name, const std::string& text) const;
    /** Draws `body` (a gnuplot script) into `png` [w x h px], noting the
     * outcome; a missing gnuplot is a note, not an error. */
    void plot(const std::string& body, const std::string& png, int width = 1200, int height = 900);

private:
    std::string dir_;
    const std::vector<StudyCase>& cases_;
    const std::vector<Json>& caseJson_;
    StudyRunResult& result_;
    Json& summary_;
};

/** One kind of study. */
class Study {
public:
    virtual ~Study() = default;
    virtual StudyKind getKind() const = 0;
    /** The fidelities of a study file that lists none. */
    virtual std::vector<Fidelity> getDefaultFidelities() const = 0;
    /** Reads the kind's table of the study file `root` (its fileName in
     * spec) into this; spec holds the common part read so far (the base
     * scenario with the overrides, the fidelities). Throws
     * std::invalid_argument naming the file, key and what is allowed. */
    virtual void readTable(const toml::table& root, const StudySpec& spec) = 0;
    /** The cases in the study's order; index and scenario.fidelity are set
     * by the caller (makeStudyCases). */
    virtual std::vector<StudyCase> makeCases(const StudySpec& spec) const = 0;
    /** The values that gave two cases one id, for the message, e.g.
     * "[torque] frequencies_Hz 0.5 and 0.5000001". */
    virtual std::string describeSameId(const StudyCase& first, const StudyCase& second) const = 0;
    /** Adds the case's own parameters to its case.json. */
    virtual void addCaseParameters(const StudyCase& c, Json& caseJson) const = 0;
    /** Runs a case and writes its files but case.json; returns case.json
     * (from the common header on), complete or not. */
    virtual Json runCase(const StudySpec& spec, const StudyCase& c,
                         const CaseRunContext& context) const = 0;
    /** The result part of a case's "done" progress line. */
    virtual std::string describeResult(const Json& caseJson) const = 0;
    /** Writes results.csv and the kind's tables and plots. */
    virtual void writeOutputs(const StudySpec& spec, StudyOutputs& out) const = 0;
};

/** A kind in the registry: its name (the study file's `study`), its table
 * and how to make one. */
struct StudyKindEntry {
    StudyKind kind;
    const char* name;
    const char* table;
    std::unique_ptr<Study> (*make)();
};

/** Every kind, in the order of StudyKind. */
const std::vector<StudyKindEntry>& getStudyKinds();
const StudyKindEntry& getStudyKindEntry(StudyKind kind);

std::unique_ptr<Study> makeTorqueSweepStudy();
std::unique_ptr<Study> makeFrequenciesStudy();
std::unique_ptr<Study> makeExcitationStudy();
std::unique_ptr<Study> makeCompareStudy();

/** The common first part of a case.json. */
Json makeCaseHeader(const StudySpec& spec, const StudyCase& c);

/** Degrees to radians. */
const double kDeg = SimTK::Pi / 180.0;

/** The whole text of a file ("" if it cannot be read). */
std::string readTextFile(const std::string& path);

/** The largest |w| = |sum_i phi_i(x, y) eta_i| of a plate shape on an 11 x 11
 * grid of its planform [m] (eta: the first numEta entries of shape). */
double calcLargestDeflection(const PlateModel& plate, const std::vector<double>& shape, int numEta);

/** A number in a case id: "0.8" -> "0.8", "-20" -> "m20" (6 digits). */
std::string formatCaseIdNumber(double v);

/** Gnuplot line colour of a fidelity. */
std::string getFidelityColor(Fidelity fidelity);

/** v printed with the printf format f. */
std::string formatWith(double v, const char* f = "%.10g");

}  // namespace internal
}  // namespace flexfold
