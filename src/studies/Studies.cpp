// The study runner, written once for every kind: cases on a thread pool,
// per-case folders and case.json, the study outputs (the kind's, then
// summary.json), shards and their merge. The kinds are in
// src/studies/*Study.cpp (studies/internal/Study.h), study files in
// src/studies/StudiesFile.cpp. Format and outputs: docs/studies.md.
#include "flexfold/studies/Studies.h"
#include "studies/internal/Study.h"

#include "flexfold/util/AtomicWrite.h"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <complex>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace flexfold {

using namespace SimTK;
using internal::Json;
namespace fs = std::filesystem;

namespace {

/** Runs a case and writes its files, case.json last; false if it was not
 * started (stop requested). */
bool runCase(const StudySpec& spec, const StudyCase& c, const std::string& outDir, int numCases,
             internal::StudyProgress& progress) {
    const std::string kind = toString(spec.getKind());
    const std::string label =
        "[" + std::to_string(c.index + 1) + "/" + std::to_string(numCases) + " " + c.id + "]";
    if (progress.getControl().stopRequested()) return false;  // no files, no "start" line
    progress.line(kind + ": start " + label);
    internal::CaseRunContext context;
    context.dir = outDir + "/cases/" + c.id;
    context.label = label;
    context.progress = &progress;
    fs::create_directories(context.dir);
    const Json j = spec.kindPart->runCase(spec, c, context);
    writeFileAtomically(context.dir + "/case.json", j.dump(2) + "\n");
    progress.countCase();
    progress.line(kind + ": done  " + label + " " + j.value("status", "?") +
                  spec.kindPart->describeResult(j) + " (wall " +
                  internal::formatWith(j.value("wall_time_s", 0.0), "%.1f") + " s)");
    return true;
}

Json loadCaseJson(const std::string& dir, const StudyCase& c) {
    const std::string p = dir + "/cases/" + c.id + "/case.json";
    if (!fs::is_regular_file(p))
        throw std::invalid_argument(dir + ": case '" + c.id + "' is missing (no " + p + ")");
    Json j;
    try {
        j = Json::parse(internal::readTextFile(p));
    } catch (const std::exception& e) {
        throw std::invalid_argument(p + ": not a readable case file (" + e.what() + ")");
    }
    return j;
}

/** The study outputs of a complete set of cases in outDir: the kind's
 * (results.csv, tables, plots), then the cases' case.json in the summary. */
void writeStudyOutputs(const StudySpec& spec, const std::vector<StudyCase>& cases,
                       const std::string& outDir, StudyRunResult& r, Json& summary) {
    std::vector<Json> caseJson;
    for (const StudyCase& c : cases) caseJson.push_back(loadCaseJson(outDir, c));
    const std::string dir = fs::absolute(outDir).lexically_normal().string();
    fs::create_directories(dir + "/plots");
    internal::StudyOutputs out(dir, cases, caseJson, r, summary);
    spec.kindPart->writeOutputs(spec, out);
    Json results = Json::array();
    for (const Json& j : caseJson) results.push_back(j);
    summary["cases"] = results;
}

Json summaryHead(const StudySpec& spec, const StudyShard& shard) {
    Json s;
    s["study"] = toString(spec.getKind());
    s["study_file"] = spec.fileName;
    s["description"] = spec.description;
    s["fingerprint"] = spec.fingerprint;
    s["scenario"] = spec.base.fileName;
    s["model"] = spec.base.modelFile;
    s["modes"] = spec.base.numModes;
    s["duration_s"] = spec.base.duration_s;
    s["shard"] = std::to_string(shard.index) + "/" + std::to_string(shard.count);
    return s;
}

}  // namespace

// ---------------------------------------------------------------- public --

double calcDominantFrequency(const std::vector<double>& x, double dt_s) {
    if (!(dt_s > 0) || !std::isfinite(dt_s))
        throw std::invalid_argument("calcDominantFrequency: dt = " + internal::formatWith(dt_s) +
                                    " s; allowed: finite, > 0");
    const size_t n = x.size();
    if (n < 8) return 0;
    double mean = 0;
    for (double v : x) mean += v;
    mean /= double(n);
    size_t nfft = 1;
    while (nfft < 4 * n) nfft <<= 1;
    std::vector<double> buf(nfft, 0.0);
    double energy = 0;
    for (size_t i = 0; i < n; ++i) {
        const double w = 0.5 - 0.5 * std::cos(2 * Pi * double(i) / double(n - 1));
        buf[i] = (x[i] - mean) * w;
        energy += buf[i] * buf[i];
    }
    if (!(energy > 0)) return 0;
    Eigen::FFT<double> fft;
    std::vector<std::complex<double>> spec;
    fft.fwd(spec, buf);
    size_t best = 1;
    for (size_t k = 1; k < nfft / 2; ++k)
        if (std::abs(spec[k]) > std::abs(spec[best])) best = k;
    double shift = 0;
    if (best > 0 && best + 1 < nfft / 2) {
        const double a = std::abs(spec[best - 1]), b = std::abs(spec[best]),
                     c = std::abs(spec[best + 1]);
        const double den = a - 2 * b + c;
        if (den != 0) shift = 0.5 * (a - c) / den;
    }
    return (double(best) + shift) / (double(nfft) * dt_s);
}

StudyRunResult runStudy(const StudySpec& spec, const StudyOptions& options) {
    if (options.outDir.empty()) throw std::invalid_argument("study: no output folder given");
    if (options.threads < 0 || options.threads > 1024)
        throw std::invalid_argument("study: threads = " + std::to_string(options.threads) +
                                    " is outside the allowed range 0..1024 (0: all local cores)");
    // As StudyShard::parse allows; a count of 0 would divide by zero in contains().
    if (options.shard.count < 1 || options.shard.count > 100000 || options.shard.index < 1 ||
        options.shard.index > options.shard.count)
        throw std::invalid_argument("study: shard " + std::to_string(options.shard.index) + "/" +
                                    std::to_string(options.shard.count) +
                                    " is out of range; allowed: i/n with 1 <= i <= n <= 100000");
    const std::vector<StudyCase> cases = makeStudyCases(spec);
    std::vector<const StudyCase*> mine;
    for (const StudyCase& c : cases)
        if (options.shard.contains(c.index)) mine.push_back(&c);
    fs::create_directories(options.outDir + "/cases");
    const std::string summaryPath = options.outDir + "/summary.json";
    // A summary from an earlier run in this folder no longer describes it.
    std::error_code ec;
    fs::remove(summaryPath, ec);

    const int hw = int(std::max(1u, std::thread::hardware_concurrency()));
    const int nThreads =
        std::max(1, std::min(options.threads > 0 ? options.threads : hw, int(mine.size())));
    internal::StudyProgress progress(options.control, toString(spec.getKind()), int(mine.size()));
    progress.line(std::string(toString(spec.getKind())) + ": " + std::to_string(mine.size()) +
                  " of " + std::to_string(cases.size()) + " cases (shard " +
                  std::to_string(options.shard.index) + "/" + std::to_string(options.shard.count) +
                  ") on " + std::to_string(nThreads) + " threads -> " + options.outDir);
    const auto wall0 = std::chrono::steady_clock::now();
    std::atomic<size_t> next{0};
    std::mutex errMutex;
    std::exception_ptr firstError;
    std::atomic<bool> stop{false};
    // The cases this run started (each slot written by one worker only): a
    // case.json left in the folder by an earlier run is not this run's result.
    std::vector<char> ran(mine.size(), 0);
    auto worker = [&] {
        for (;;) {
            const size_t k = next++;
            if (k >= mine.size() || stop) return;
            try {
                ran[k] =
                    runCase(spec, *mine[k], options.outDir, int(cases.size()), progress) ? 1 : 0;
            } catch (...) {
                std::lock_guard<std::mutex> lock(errMutex);
                if (!firstError) firstError = std::current_exception();
                stop = true;
            }
        }
    };
    std::vector<std::thread> pool;
    for (int i = 0; i < nThreads; ++i) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
    if (firstError) std::rethrow_exception(firstError);

    StudyRunResult r;
    r.casesTotal = int(cases.size());
    r.summaryPath = summaryPath;
    r.interrupted = options.control.stopRequested();
    Json summary = summaryHead(spec, options.shard);
    Json done = Json::array(), missing = Json::array();
    bool allComplete = true;
    for (size_t k = 0; k < mine.size(); ++k) {
        const StudyCase* c = mine[k];
        const std::string p = options.outDir + "/cases/" + c->id + "/case.json";
        bool ok = false;
        if (ran[k] && fs::is_regular_file(p)) {
            r.caseIds.push_back(c->id);
            ++r.casesRun;
            try {
                ok = Json::parse(internal::readTextFile(p)).value("complete", false);
            } catch (const std::exception&) {
                ok = false;
            }
        }
        (ok ? done : missing).push_back(c->id);
        allComplete = allComplete && ok;
    }
    r.complete = allComplete && !r.interrupted;
    summary["complete"] = r.complete;
    if (r.interrupted) summary["interrupted"] = true;
    summary["cases_complete"] = done;
    summary["cases_incomplete_or_not_run"] = missing;
    summary["wall_time_s"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (r.complete && options.shard.count == 1) {
        writeStudyOutputs(spec, cases, options.outDir, r, summary);
        Json plots = Json::array();
        for (const auto& p : r.plots) plots.push_back(p);
        summary["plots"] = plots;
    } else {
        std::error_code e2;
        fs::remove(options.outDir + "/results.csv", e2);
    }
    writeFileAtomically(summaryPath, summary.dump(2) + "\n");
    progress.line(std::string(toString(spec.getKind())) + ": " +
                  (r.complete ? "complete" : "INCOMPLETE") + ", " + std::to_string(r.casesRun) +
                  " cases, summary " + summaryPath);
    return r;
}

StudyRunResult mergeStudyShards(const StudySpec& spec, const std::vector<std::string>& shardDirs,
                                const std::string& outDir, const RunControl& control) {
    if (shardDirs.empty()) throw std::invalid_argument("study merge: no shard folders given");
    if (outDir.empty()) throw std::invalid_argument("study merge: no output folder given");
    const std::vector<StudyCase> cases = makeStudyCases(spec);
    std::map<std::string, std::string> from;  // case id -> shard folder
    for (const std::string& d : shardDirs) {
        const std::string sp = d + "/summary.json";
        if (!fs::is_regular_file(sp))
            throw std::invalid_argument("study merge: '" + d +
                                        "' has no summary.json (not a finished study shard)");
        Json s;
        try {
            s = Json::parse(internal::readTextFile(sp));
        } catch (const std::exception& e) {
            throw std::invalid_argument("study merge: " + sp + " is not readable (" + e.what() +
                                        ")");
        }
        if (s.value("fingerprint", "") != spec.fingerprint)
            throw std::invalid_argument(
                "study merge: '" + d + "' was made from other inputs (fingerprint " +
                s.value("fingerprint", "?") + ", this study " + spec.fingerprint +
                "): same study, scenario and model files are required");
        if (!s.value("complete", false))
            throw std::invalid_argument("study merge: shard '" + d +
                                        "' is incomplete (summary.json \"complete\": false); "
                                        "rerun that shard");
        const Json& ids = s["cases_complete"];
        for (size_t k = 0; k < ids.size(); ++k) {
            const std::string cid = ids[k].get<std::string>();
            if (from.count(cid))
                throw std::invalid_argument("study merge: case '" + cid + "' is in both '" +
                                            from[cid] + "' and '" + d + "'");
            from[cid] = d;
        }
    }
    for (const StudyCase& c : cases)
        if (!from.count(c.id))
            throw std::invalid_argument("study merge: case '" + c.id +
                                        "' is in none of the shard folders (a shard is missing?)");
    internal::StudyProgress progress(control, toString(spec.getKind()), int(cases.size()));
    for (const StudyCase& c : cases) {
        const std::string src = from[c.id] + "/cases/" + c.id, dst = outDir + "/cases/" + c.id;
        if (fs::exists(dst) && fs::equivalent(src, dst)) continue;
        fs::create_directories(dst);
        for (const auto& e : fs::directory_iterator(src))
            if (e.is_regular_file() &&
                e.path().filename().string().find(".tmp.") == std::string::npos &&
                e.path().filename() != "case.json")
                writeFileAtomically(dst + "/" + e.path().filename().string(),
                                    internal::readTextFile(e.path().string()));
        // case.json last: it marks the case as present.
        writeFileAtomically(dst + "/case.json", internal::readTextFile(src + "/case.json"));
    }
    progress.line(std::string(toString(spec.getKind())) +
                  " merge: " + std::to_string(cases.size()) + " cases from " +
                  std::to_string(shardDirs.size()) + " shards -> " + outDir);
    StudyRunResult r;
    r.casesTotal = int(cases.size());
    r.casesRun = 0;
    r.complete = true;
    r.summaryPath = outDir + "/summary.json";
    Json summary = summaryHead(spec, StudyShard());
    summary["complete"] = true;
    Json done = Json::array();
    for (const StudyCase& c : cases) {
        done.push_back(c.id);
        r.caseIds.push_back(c.id);
    }
    summary["cases_complete"] = done;
    summary["cases_incomplete_or_not_run"] = Json::array();
    Json shards = Json::array();
    for (const auto& d : shardDirs) shards.push_back(d);
    summary["merged_from"] = shards;
    writeStudyOutputs(spec, cases, outDir, r, summary);
    Json plots = Json::array();
    for (const auto& p : r.plots) plots.push_back(p);
    summary["plots"] = plots;
    writeFileAtomically(r.summaryPath, summary.dump(2) + "\n");
    return r;
}

}  // namespace flexfold
