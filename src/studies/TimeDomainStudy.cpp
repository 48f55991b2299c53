// The time-domain case shared by the torque sweep, the excitation and the
// compare studies (studies/internal/StudyParts.h): a ScenarioRun recorded at
// the report interval into timeseries.csv and measured into case.json.
#include "studies/internal/StudyParts.h"

#include "flexfold/util/AtomicWrite.h"
#include "util/Require.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

namespace flexfold {
namespace internal {

using namespace SimTK;

namespace {

enum Col { kT, kTh1, kTh2, kTh1d, kTh2d, kW, kWd, kX, kY, kZ, kEta1, kNumCols };

/** JSON number that is valid JSON: NaN and infinities become null. */
Json finiteOrNull(double v) {
    return std::isfinite(v) ? Json(v) : Json(nullptr);
}

struct Diverged : std::runtime_error {
    using std::runtime_error::runtime_error;
};
struct Stopped : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/** The samples of one case, recorded at the report interval (preallocated:
 * no allocation per sample beyond the plate's modal-rate query). */
struct CaseRecording {
    const MultibodySystem* system = nullptr;
    const FoldingWing* wing = nullptr;
    std::vector<double> phiTip;  // mode shapes at the tip point [kg^-1/2]
    std::vector<std::vector<double>> cols = std::vector<std::vector<double>>(kNumCols);
    double limit_m = 0, duration_s = 0;
    bool diverged = false, interrupted = false;
    std::string label;
    StudyProgress* progress = nullptr;
    int nextMark = 1;
    std::chrono::steady_clock::time_point wallStart;

    void reserve(size_t n) {
        for (auto& c : cols) c.reserve(n);
    }
    void sample(const State& s) {
        const double t = s.getTime();
        if (!cols[kT].empty() && t <= cols[kT].back()) return;
        if (progress->getControl().stopRequested()) {
            interrupted = true;
            throw Stopped("interrupted by a signal");
        }
        system->realize(s, Stage::Velocity);
        const FlexiblePlate& plate = wing->getOuterPlate();
        const double w = wing->calcTipDeflection(s);
        double wd = 0;
        if (plate.getFidelity() != Fidelity::Rigid) {
            const Vector etad = plate.getModalRates(s);
            for (int i = 0; i < etad.size() && i < int(phiTip.size()); ++i)
                wd += phiTip[size_t(i)] * etad[i];
        }
        const Vec3 tip = wing->findTipLocationInGround(s);
        const int nh = wing->getNumHinges();
        const double th1 = nh > 1 ? wing->getHingeAngle(s, 0) : 0.0,
                     th2 = wing->getHingeAngle(s, nh - 1);
        const double th1d = nh > 1 ? wing->getHingeRate(s, 0) : 0.0,
                     th2d = wing->getHingeRate(s, nh - 1);
        double eta1 = 0;
        if (plate.getFidelity() != Fidelity::Rigid) eta1 = plate.getModalAmplitudes(s)[0];
        const double row[kNumCols] = {t,  th1 / kDeg, th2 / kDeg, th1d / kDeg, th2d / kDeg, w,
                                      wd, tip[0],     tip[1],     tip[2],      eta1};
        for (int c = 0; c < kNumCols; ++c) cols[size_t(c)].push_back(row[c]);
        if (!std::isfinite(w) || std::abs(w) > limit_m) {
            diverged = true;
            throw Diverged("diverged: |w_tip| = " + formatWith(std::abs(w), "%.4g") +
                           " m exceeds the divergence limit " + formatWith(limit_m, "%.4g") + " m");
        }
        while (nextMark <= 3 && t >= duration_s * nextMark / 4.0) {
            const double wall =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
            progress->line("  " + label + ": " + std::to_string(25 * nextMark) + "%  t = " +
                           formatWith(t, "%.2f") + " s  (wall " + formatWith(wall, "%.1f") + " s)");
            ++nextMark;
        }
    }
};

class CaseReporter : public PeriodicEventReporter {
public:
    CaseReporter(std::shared_ptr<CaseRecording> r, double interval)
        : PeriodicEventReporter(interval), r_(std::move(r)) {}
    void handleEvent(const State& s) const override { r_->sample(s); }

private:
    std::shared_ptr<CaseRecording> r_;
};

// Window statistics of a column over t >= t0.
struct WindowStats {
    double maxAbs = 0, rms = 0, halfRange = 0, mean = 0, dominant_Hz = 0;
    int n = 0;
};

WindowStats windowStats(const std::vector<double>& t, const std::vector<double>& x, double t0,
                        double dt) {
    WindowStats w;
    std::vector<double> seg;
    double lo = 1e300, hi = -1e300, s2 = 0, s1 = 0;
    for (size_t i = 0; i < t.size() && i < x.size(); ++i) {
        if (t[i] < t0 - 1e-9) continue;
        seg.push_back(x[i]);
        w.maxAbs = std::max(w.maxAbs, std::abs(x[i]));
        lo = std::min(lo, x[i]);
        hi = std::max(hi, x[i]);
        s1 += x[i];
        s2 += x[i] * x[i];
    }
    w.n = int(seg.size());
    if (w.n == 0) return w;
    w.mean = s1 / w.n;
    w.rms = std::sqrt(s2 / w.n);
    w.halfRange = 0.5 * (hi - lo);
    w.dominant_Hz = calcDominantFrequency(seg, dt);
    return w;
}

std::string csvText(const CaseRecording& r, const std::string& head, const std::string& stopLine) {
    const std::vector<std::string>& columns = getTimeSeriesColumns();
    std::string text;
    if (!stopLine.empty()) text += stopLine + "\n";
    text += head + "\n";
    for (size_t c = 0; c < columns.size(); ++c)
        text += columns[c] + (c + 1 < columns.size() ? "," : "\n");
    const size_t n = r.cols[kT].size();
    char b[32];
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < kNumCols; ++c) {
            std::snprintf(b, sizeof b, "%.10g", r.cols[size_t(c)][i]);
            text += b;
            text += c + 1 < kNumCols ? ',' : '\n';
        }
    return text;
}

}  // namespace

const std::vector<std::string>& getTimeSeriesColumns() {
    static const std::vector<std::string> columns = {
        "t_s",     "theta1_deg",    "theta2_deg", "theta1_dot_deg_s", "theta2_dot_deg_s",
        "w_tip_m", "w_tip_dot_m_s", "tip_x_m",    "tip_y_m",          "tip_z_m",
        "eta1"};
    return columns;
}

Json TimeDomainStudy::runCase(const StudySpec& spec, const StudyCase& c,
                              const CaseRunContext& context) const {
    Json j = makeCaseHeader(spec, c);
    const std::string& dir = context.dir;
    const RunControl& control = context.progress->getControl();

    ScenarioRun run(c.scenario);
    auto rec = std::make_shared<CaseRecording>();
    rec->system = &run.getSystem();
    rec->wing = &run.getWing();
    rec->limit_m = divergenceLimit_m;
    rec->duration_s = c.scenario.duration_s;
    rec->label = context.label;
    rec->progress = context.progress;
    rec->wallStart = std::chrono::steady_clock::now();
    rec->reserve(size_t(c.scenario.duration_s / c.scenario.reportInterval_s) + 4);
    const FoldingWing& wing = run.getWing();
    const PlateModel& pm = wing.getOuterPlate().getPlateModel();
    const Vec2 tipPt = wing.getTipPoint();
    for (int i = 0; i < c.scenario.numModes; ++i)
        rec->phiTip.push_back(pm.evalMode(i, tipPt[0], tipPt[1]).w);
    run.updSystem().addEventReporter(new CaseReporter(rec, c.scenario.reportInterval_s));
    const State& s0 = run.getInitialState();
    std::string status = "complete", why;
    ScenarioResult res;
    try {
        rec->sample(s0);
        ScenarioRunOptions o;
        o.control.stopFlag = control.stopFlag;
        res = run.run(o);
        if (!res.complete) {
            if (rec->diverged)
                status = "diverged";
            else if (rec->interrupted || control.stopRequested())
                status = "interrupted";
            else
                status = "failed";
            why = res.failure;
        }
    } catch (const Diverged& e) {  // at t = 0
        status = "diverged";
        why = e.what();
    } catch (const Stopped& e) {
        status = "interrupted";
        why = e.what();
    }
    // The recorder's own message is more useful than the runner's wrapper.
    if (status == "diverged") {
        const size_t p = why.find("diverged:");
        if (p != std::string::npos) why = why.substr(p);
    }
    const double tEnd = rec->cols[kT].empty() ? 0.0 : rec->cols[kT].back();
    const bool complete = status == "complete" || status == "diverged";
    std::string stopLine;
    if (status == "diverged")
        stopLine = "# stopped: " + why + " at t = " + formatWith(tEnd, "%.6g") + " s";
    else if (!complete)
        stopLine =
            "# partial: " + status + ": " + why + " at t = " + formatWith(tEnd, "%.6g") + " s";
    const std::string head = "# flexfold " + std::string(toString(getKind())) + " " +
                             spec.fileName + ", case " + c.id + ": fidelity " +
                             toString(c.fidelity) + ", " + std::to_string(c.scenario.numModes) +
                             " modes; angles in degrees; w_tip along the outer plate's z_F; tip "
                             "in Ground";
    writeFileAtomically(dir + "/timeseries.csv", csvText(*rec, head, stopLine));

    // Measured values.
    const auto& T = rec->cols[kT];
    const double dt = c.scenario.reportInterval_s;
    const double omega1 = pm.getNaturalFrequency_rad_s(0);
    double maxW = 0, tMaxW = 0, maxRate = 0;
    for (size_t i = 0; i < T.size(); ++i) {
        if (std::abs(rec->cols[kW][i]) > maxW) {
            maxW = std::abs(rec->cols[kW][i]);
            tMaxW = T[i];
        }
        maxRate = std::max(maxRate, std::abs(rec->cols[kTh2d][i]) * kDeg);
    }
    j["status"] = status;
    j["complete"] = complete;
    if (!why.empty()) j["stop_reason"] = why;
    j["end_time_s"] = tEnd;
    j["samples"] = int(T.size());
    j["wall_time_s"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - rec->wallStart).count();
    j["integrator_steps"] = res.steps;
    j["outer_plate_first_frequency_Hz"] = omega1 / (2 * Pi);
    j["max_abs_w_tip_m"] = maxW;
    j["time_of_max_abs_w_tip_s"] = tMaxW;
    j["max_abs_fold_rate_rad_s"] = maxRate;
    j["max_fold_rate_over_omega1"] = maxRate / omega1;
    j["window_start_s"] = windowStart_s;
    const WindowStats ws = windowStats(T, rec->cols[kW], windowStart_s, dt);
    j["window_max_abs_w_tip_m"] = ws.maxAbs;
    j["window_rms_w_tip_m"] = ws.rms;
    j["window_dominant_frequency_w_tip_Hz"] = ws.dominant_Hz;
    j["window_samples"] = ws.n;
    if (!T.empty()) {
        j["initial_tip_m"] = {rec->cols[kX][0], rec->cols[kY][0], rec->cols[kZ][0]};
        Json amp = Json::array(), dom = Json::array();
        for (int c3 : {kX, kY, kZ}) {
            std::vector<double> d(rec->cols[size_t(c3)]);
            for (double& x : d) x -= rec->cols[size_t(c3)][0];
            const WindowStats w3 = windowStats(T, d, windowStart_s, dt);
            amp.push_back(w3.halfRange);
            dom.push_back(w3.dominant_Hz);
        }
        j["window_tip_displacement_amplitude_m"] = amp;  // X, Y, Z: half peak-to-peak
        j["window_tip_dominant_frequency_Hz"] = dom;
    }
    j["energy_residual_J"] = finiteOrNull(res.energyResidual_J);
    j["energy_scale_J"] = finiteOrNull(res.energyScale_J);
    return j;
}

std::string TimeDomainStudy::describeResult(const Json& j) const {
    return ", t_end = " + formatWith(j.value("end_time_s", 0.0), "%.2f") +
           " s, max|w_tip| = " + formatWith(j.value("max_abs_w_tip_m", 0.0), "%.4g") +
           " m, max fold rate / omega1 = " +
           formatWith(j.value("max_fold_rate_over_omega1", 0.0), "%.3f");
}

void TimeDomainStudy::readWindowStart(TableReader& r, const StudySpec& spec) {
    const double T = spec.base.duration_s;
    windowStart_s = r.getDouble("window_start_s", 0.0, Range::nonNegative(), "s");
    if (!(windowStart_s < T))
        r.fail("window_start_s",
               "not before the end of the run; allowed: 0 <= window_start_s < duration_s = " +
                   formatNumber(T) + " s");
}

void TimeDomainStudy::readDivergenceLimit(TableReader& r, const StudySpec& spec) {
    divergenceLimit_m = r.getDouble("divergence_limit_m", spec.base.wing.outerPlate.planform.span_m,
                                    Range::positive(), "m");
}

}  // namespace internal
}  // namespace flexfold
