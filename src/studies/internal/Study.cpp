// The registry of study kinds and what the kinds share with the runner
// (studies/internal/Study.h).
#include "studies/internal/Study.h"

#include "flexfold/util/AtomicWrite.h"
#include "flexfold/util/Gnuplot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace flexfold {
namespace internal {

const std::vector<StudyKindEntry>& getStudyKinds() {
    static const std::vector<StudyKindEntry> kinds = {
        {StudyKind::TorqueSweep, "torque-sweep", "torque", &makeTorqueSweepStudy},
        {StudyKind::Frequencies, "frequencies", "frequencies", &makeFrequenciesStudy},
        {StudyKind::Excitation, "excitation", "excitation", &makeExcitationStudy},
        {StudyKind::Compare, "compare", "compare", &makeCompareStudy}};
    return kinds;
}

const StudyKindEntry& getStudyKindEntry(StudyKind kind) {
    for (const StudyKindEntry& e : getStudyKinds())
        if (e.kind == kind) return e;
    throw std::logic_error("study kind " + std::to_string(int(kind)) + " is not registered");
}

std::string formatWith(double v, const char* f) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

std::string formatCaseIdNumber(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", std::abs(v));
    return (v < 0 ? "m" : "") + std::string(b);
}

std::string readTextFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
}

double calcLargestDeflection(const PlateModel& plate, const std::vector<double>& shape,
                             int numEta) {
    double largest = 0;
    for (int iu = 0; iu <= 10; ++iu)
        for (int iv = 0; iv <= 10; ++iv) {
            double x, y;
            plate.getPlanform().mapToPlane(iu / 10.0, iv / 10.0, x, y);
            double w = 0;
            for (int i = 0; i < numEta; ++i) w += plate.evalMode(i, x, y).w * shape[size_t(i)];
            largest = std::max(largest, std::abs(w));
        }
    return largest;
}

std::string getFidelityColor(Fidelity fidelity) {
    return fidelity == Fidelity::Rigid    ? "'#2ca02c'"
           : fidelity == Fidelity::Linear ? "'#d62728'"
                                          : "'#1f77b4'";
}

StudyProgress::StudyProgress(const RunControl& control, std::string task, int numCases)
    : control_(control), task_(std::move(task)), numCases_(numCases) {}

void StudyProgress::line(const std::string& text) {
    std::lock_guard<std::mutex> lock(mutex_);
    control_.progress(task_, casesDone_, numCases_, text);
}

std::string StudyOutputs::getCaseCsv(const StudyCase& c) const {
    return dir_ + "/cases/" + c.id + "/timeseries.csv";
}

void StudyOutputs::writeFile(const std::string& name, const std::string& text) const {
    writeFileAtomically(dir_ + "/" + name, text);
}

void StudyOutputs::plot(const std::string& body, const std::string& png, int width, int height) {
    const PlotOutcome o = plotWithGnuplot(body, png, width, height);
    if (o.written) result_.plots.push_back(png);
    result_.notes.push_back(o.message);
}

Json makeCaseHeader(const StudySpec& spec, const StudyCase& c) {
    Json j;
    j["case"] = c.id;
    j["index"] = c.index;
    j["study"] = toString(spec.getKind());
    j["fingerprint"] = spec.fingerprint;
    j["fidelity"] = toString(c.fidelity);
    j["modes"] = c.scenario.numModes;
    spec.kindPart->addCaseParameters(c, j);
    return j;
}

}  // namespace internal
}  // namespace flexfold
