// What the compare-references scenarios share (references/internal/CompareScenario.h):
// the registry, the run's progress, timing, tracks and their errors, the
// segment chains and their reference, the model rows and the cost ratios.
#include "references/internal/CompareScenario.h"

#include "references/internal/CalculixFrequencies.h"
#include "util/LineFit.h"
#include "util/Require.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace flexfold {
namespace internal {

const std::vector<std::unique_ptr<const CompareScenario>>& getCompareScenarios() {
    static const std::vector<std::unique_ptr<const CompareScenario>> all = [] {
        std::vector<std::unique_ptr<const CompareScenario>> v;
        v.push_back(makeSpinupComparison());
        v.push_back(makeSwingComparison());
        v.push_back(makeFrequencyComparison());
        v.push_back(makeSpinFrequencyComparison());
        v.push_back(makeFoldComparison());
        return v;
    }();
    return all;
}

// ------------------------------------------------------------------ run ----

CompareRun::CompareRun(const CompareReferencesOptions& o, bool calculixUsed)
    : options(o),
      segments(o.segments),
      modes(o.modes),
      calculix(o.calculix && !o.calculixMeshes.empty() && calculixUsed &&
               isCalculixFound(o.calculixExecutable)),
      kane(beam.makePlateModel()) {
    std::sort(segments.begin(), segments.end());
    std::sort(modes.begin(), modes.end());
}

bool CompareRun::has(const std::string& scenario) const {
    return std::find(options.scenarios.begin(), options.scenarios.end(), scenario) !=
           options.scenarios.end();
}

void CompareRun::step(const std::string& what) {
    if (options.control.stopRequested()) throw RunsStopped(options.control.stopReason());
    options.control.progress("compare-references", done_, total, what);
    ++done_;
}

void CompareRun::noteCalculixSkipped(CompareReferencesResult& result) {
    const CompareReferencesOptions& o = options;
    if (calculix || calculixNoted_ || !o.calculix || o.calculixMeshes.empty()) return;
    calculixNoted_ = true;
    result.messages.push_back("CalculiX column skipped: ccx not found" +
                              (o.calculixExecutable.empty()
                                   ? std::string(" on PATH (install calculix-ccx)")
                                   : " at '" + o.calculixExecutable + "'"));
}

// ------------------------------------------------------------- histories ----

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Track fromSpinup(const SpinupResult& r) {
    Track h;
    for (const SpinupSample& s : r.history) {
        h.t.push_back(s.t_s);
        h.w.push_back(s.tipDeflection_m);
    }
    h.steps = r.numSteps;
    h.diverged = r.diverged;
    if (r.diverged) h.note = r.stopReason;
    return h;
}

namespace {

// w∞ = (n2² w2 − n1² w1)/(n2² − n1²), sample by sample.
Track richardson(const Track& a, double na, const Track& b, double nb) {
    Track r;
    const size_t n = std::min(a.t.size(), b.t.size());
    const double wa = na * na, wb = nb * nb, d = wb - wa;
    for (size_t k = 0; k < n; ++k) {
        r.t.push_back(b.t[k]);
        r.w.push_back((wb * b.w[k] - wa * a.w[k]) / d);
        if (!a.p.empty()) r.p.push_back((wb * b.p[k] - wa * a.p[k]) / d);
    }
    return r;
}

// The timed chain runs are the reference runs when they are integrated as
// the reference asks or tighter (the chains have no constraint, so the
// constraint tolerance does not matter).
bool timedRunsServeAsReference(const CompareReferencesOptions& o) {
    const IntegrationOptions &a = o.integration, &b = o.referenceIntegration;
    return a.method == b.method && a.accuracy <= b.accuracy && a.maxStep_s == b.maxStep_s &&
           (a.method != "generalized-alpha" || a.spectralRadius == b.spectralRadius);
}

}  // namespace

double peakAbs(const std::vector<double>& w) {
    double m = 0;
    for (double v : w) m = std::max(m, std::abs(v));
    return m;
}

void measure(const Track& h, const Track& ref, bool useGround, CompareRow& row) {
    row.steps = h.steps;
    row.diverged = h.diverged;
    row.note = h.note;
    const double peak = peakAbs(ref.w);
    if (h.diverged || h.t.size() < ref.t.size()) {
        row.peakError = row.historyError = kNaN;
        return;
    }
    double d = 0;
    for (size_t k = 0; k < ref.t.size(); ++k)
        d = std::max(d, useGround ? (h.p[k] - ref.p[k]).norm() : std::abs(h.w[k] - ref.w[k]));
    row.historyError = d / peak;
    row.peakError = useGround ? kNaN : std::abs(peakAbs(h.w) - peak) / peak;
}

int referenceRuns(const CompareReferencesOptions& o) {
    return timedRunsServeAsReference(o) ? 0 : 2;
}

// ---------------------------------------------------------------- models ----

int countTimeHistoryRuns(const CompareRun& run) {
    return int(run.segments.size()) + referenceRuns(run.options) + 2 * int(run.modes.size()) + 3;
}

Track runSegmentChains(CompareRun& run, const std::string& scenario, bool useGround, int extraDof,
                       const ChainRun& chain, std::vector<CompareRow>& rows) {
    const CompareReferencesOptions& o = run.options;
    const std::vector<int>& segments = run.segments;
    const int n = int(segments.size());
    std::vector<Track> tracks;
    std::vector<CompareRow> segRows;
    for (int k : segments) {
        run.step(scenario + ": rigid segments, " + std::to_string(k) + " segments");
        CompareRow row;
        tracks.push_back(timed(
            o.repeats, [&] { return chain(k, o.integration); }, row.time_s));
        row.scenario = scenario;
        row.model = "rigid segments";
        row.resolution = std::to_string(k) + " segments";
        row.size = k;
        row.dof = k + extraDof;
        segRows.push_back(row);
    }
    Track coarse = tracks[n - 2], fine = tracks[n - 1];
    if (referenceRuns(o) > 0) {
        const std::string how = " (" + o.referenceIntegration.describe() + ")";
        run.step(scenario + ": reference chain, " + std::to_string(segments[n - 2]) + " segments" +
                 how);
        coarse = chain(segments[n - 2], o.referenceIntegration);
        run.step(scenario + ": reference chain, " + std::to_string(segments[n - 1]) + " segments" +
                 how);
        fine = chain(segments[n - 1], o.referenceIntegration);
    }
    Track ref = richardson(coarse, segments[n - 2], fine, segments[n - 1]);
    for (int i = 0; i < n; ++i) {
        measure(tracks[i], ref, useGround, segRows[i]);
        segRows[i].inReference = i >= n - 2;
        rows.push_back(segRows[i]);
    }
    return ref;
}

std::string describeRichardson(const CompareRun& run, const std::string& scenario,
                               const std::string& what) {
    const std::vector<int>& s = run.segments;
    return scenario + ": Richardson extrapolation of the " + std::to_string(s[s.size() - 2]) +
           "- and " + std::to_string(s.back()) + "-segment " + what + " (" +
           run.options.referenceIntegration.describe();
}

void addModelRows(CompareRun& run, const std::string& scenario, const Track& ref,
                  const ModelRows& how, const ModelRun& model, CompareReferencesResult& result) {
    auto one = [&](Fidelity fid, int m, bool direct) {
        const bool rigid = fid == Fidelity::Rigid;
        const std::string name =
            rigid ? "rigid" : std::string(toString(fid)) + (direct ? " direct" : " FlexiblePlate");
        run.step(scenario + ": " + name + (rigid ? "" : ", " + std::to_string(m) + " modes"));
        CompareRow row;
        const Track h = timed(
            run.options.repeats, [&] { return model(fid, m, direct); }, row.time_s);
        row.scenario = scenario;
        row.model = name;
        row.resolution = rigid ? "-" : std::to_string(m) + " modes";
        row.size = rigid ? 0 : m;
        row.dof = row.size + how.extraDof;
        measure(h, ref, how.useGround, row);
        if (!direct && !how.plateNote.empty())
            row.note = row.note.empty() ? how.plateNote : how.plateNote + "; " + row.note;
        result.rows.push_back(row);
    };
    if (how.rigid) one(Fidelity::Rigid, 0, false);
    for (bool direct : {false, true}) {
        one(Fidelity::Linear, run.modes.back(), direct);
        for (int m : run.modes) one(Fidelity::Nonlinear, m, direct);
    }
}

// --------------------------------------------------------------- ratios ----

std::string extrapolationNote(double n, double lo, double hi, const char* what,
                              const std::string& coarsest, const std::string& finest) {
    if (n < lo * (1 - 1e-9))
        return std::string(" (extrapolated below the coarsest ") + what + ", " + coarsest + ")";
    if (n > hi * (1 + 1e-9))
        return std::string(" (extrapolated beyond the finest ") + what + ", " + finest + ")";
    return "";
}

namespace {

// Segment chain of equal accuracy: e(n) = e0 (n0/n)² from the coarsest run,
// t(n) = A n^p fitted over all runs.
struct SegmentCostModel {
    bool ok = false;
    double n0 = 0, e0 = 0, a = 0, p = 0;
    int nMax = 0;  // the finest chain run
    // Says when n lies outside the runs the fits are made of.
    std::string range(double n) const {
        return extrapolationNote(n, n0, nMax, "chain", num(n0) + " segments",
                                 std::to_string(nMax) + " segments");
    }
    double segmentsFor(double e) const { return n0 * std::sqrt(e0 / e); }
    double costFor(double e) const { return std::exp(a + p * std::log(segmentsFor(e))); }
};

SegmentCostModel fitSegments(const std::vector<CompareRow>& rows, const std::string& scenario) {
    SegmentCostModel m;
    std::vector<double> x, y;
    const CompareRow* coarsest = nullptr;
    for (const CompareRow& r : rows)
        if (r.scenario == scenario && r.model == "rigid segments" && r.time_s > 0) {
            x.push_back(std::log(double(r.size)));
            y.push_back(std::log(r.time_s));
            if (!coarsest || r.size < coarsest->size) coarsest = &r;
            m.nMax = std::max(m.nMax, r.size);
        }
    if (x.size() < 2 || !coarsest || !std::isfinite(coarsest->historyError) ||
        coarsest->historyError <= 0)
        return m;
    fitLine(x, y, m.a, m.p);
    m.n0 = coarsest->size;
    m.e0 = coarsest->historyError;
    m.ok = true;
    return m;
}

}  // namespace

void addRatios(CompareReferencesResult& res, const std::string& scenario, double target) {
    const SegmentCostModel seg = fitSegments(res.rows, scenario);
    if (!seg.ok) return;
    char detail[400];
    for (const CompareRow& r : res.rows) {
        if (r.scenario != scenario || !std::isfinite(r.historyError) || r.time_s <= 0) continue;
        if (r.model != "nonlinear FlexiblePlate" && r.model != "nonlinear direct") continue;
        const double nEq = seg.segmentsFor(r.historyError), tEq = seg.costFor(r.historyError);
        std::snprintf(
            detail, sizeof detail,
            "%s (%s) has error %.3g%% in %.4g s; the segment chain needs %.1f segments%s for it "
            "(e = %.3g%% (%g/n)^2), %.4g s (t ~ n^%.2f)",
            r.model.c_str(), r.resolution.c_str(), 100 * r.historyError, r.time_s, nEq,
            seg.range(nEq).c_str(), 100 * seg.e0, seg.n0, tEq, seg.p);
        res.ratios.push_back({scenario + ": rigid segments of equal accuracy / " + r.model + " (" +
                                  r.resolution + ")",
                              tEq / r.time_s, detail});
        if (r.historyError <= target) {
            const double nT = seg.segmentsFor(target), tT = seg.costFor(target);
            std::snprintf(detail, sizeof detail,
                          "at the target error %.3g%%: %.1f segments%s, %.4g s, against %.4g s for "
                          "%s (%s), whose "
                          "error is %.3g%%",
                          100 * target, nT, seg.range(nT).c_str(), tT, r.time_s, r.model.c_str(),
                          r.resolution.c_str(), 100 * r.historyError);
            res.ratios.push_back({scenario + ": rigid segments at " + num(100 * target) + "% / " +
                                      r.model + " (" + r.resolution + ")",
                                  tT / r.time_s, detail});
        }
    }
    // FlexiblePlate against the direct model, same modes.
    for (const CompareRow& f : res.rows) {
        if (f.scenario != scenario || f.model != "nonlinear FlexiblePlate") continue;
        for (const CompareRow& d : res.rows)
            if (d.scenario == scenario && d.model == "nonlinear direct" && d.size == f.size &&
                d.time_s > 0) {
                std::snprintf(detail, sizeof detail, "%.4g s against %.4g s, %d modes", f.time_s,
                              d.time_s, f.size);
                res.ratios.push_back({scenario + ": nonlinear FlexiblePlate / nonlinear direct (" +
                                          f.resolution + ")",
                                      f.time_s / d.time_s, detail});
            }
    }
}

}  // namespace internal
}  // namespace flexfold
