// The study runner: cases on a thread pool, per-case files, the study
// outputs (results.csv, plots, summary.json), shards and their merge.
// Study files: src/StudiesFile.cpp. Format and outputs: docs/studies.md.
#include "flexfold/studies/Studies.h"
#include "flexfold/util/AtomicWrite.h"

#include "flexfold/element/Linearization.h"
#include "flexfold/util/Gnuplot.h"

#include <nlohmann/json.hpp>
#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace flexfold {

using namespace SimTK;
using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

namespace {

const double kDeg = Pi / 180.0;

std::string fmt(double v, const char* f = "%.10g") {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
}

/** JSON number that is valid JSON: NaN and infinities become null. */
Json num(double v) {
    return std::isfinite(v) ? Json(v) : Json(nullptr);
}

const std::vector<std::string> kColumns = {
    "t_s",     "theta1_deg",    "theta2_deg", "theta1_dot_deg_s", "theta2_dot_deg_s",
    "w_tip_m", "w_tip_dot_m_s", "tip_x_m",    "tip_y_m",          "tip_z_m",
    "eta1"};
enum Col { kT, kTh1, kTh2, kTh1d, kTh2d, kW, kWd, kX, kY, kZ, kEta1, kNumCols };

// ------------------------------------------------------------- progress --

class Progress {
public:
    explicit Progress(std::ostream* os) : os_(os) {}
    void line(const std::string& s) {
        if (!os_) return;
        std::lock_guard<std::mutex> lock(m_);
        *os_ << s << '\n' << std::flush;
    }

private:
    std::ostream* os_;
    std::mutex m_;
};

// --------------------------------------------------- time-domain sampling --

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
    const volatile std::sig_atomic_t* interrupt = nullptr;
    bool diverged = false, interrupted = false;
    std::string label;
    Progress* progress = nullptr;
    int nextMark = 1;
    std::chrono::steady_clock::time_point wallStart;

    void reserve(size_t n) {
        for (auto& c : cols) c.reserve(n);
    }
    void sample(const State& s) {
        const double t = s.getTime();
        if (!cols[kT].empty() && t <= cols[kT].back()) return;
        if (interrupt && *interrupt) {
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
            throw Diverged("diverged: |w_tip| = " + fmt(std::abs(w), "%.4g") +
                           " m exceeds the divergence limit " + fmt(limit_m, "%.4g") + " m");
        }
        while (progress && nextMark <= 3 && t >= duration_s * nextMark / 4.0) {
            const double wall =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
            progress->line("  " + label + ": " + std::to_string(25 * nextMark) +
                           "%  t = " + fmt(t, "%.2f") + " s  (wall " + fmt(wall, "%.1f") + " s)");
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
    std::string text;
    if (!stopLine.empty()) text += stopLine + "\n";
    text += head + "\n";
    for (size_t c = 0; c < kColumns.size(); ++c)
        text += kColumns[c] + (c + 1 < kColumns.size() ? "," : "\n");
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

Json caseHeader(const StudySpec& spec, const StudyCase& c) {
    Json j;
    j["case"] = c.id;
    j["index"] = c.index;
    j["study"] = toString(spec.kind);
    j["fingerprint"] = spec.fingerprint;
    j["fidelity"] = toString(c.fidelity);
    j["modes"] = c.scenario.numModes;
    if (spec.kind == StudyKind::TorqueSweep) {
        j["drive_frequency_Hz"] = c.frequency_Hz;
        j["drive_amplitude_N_m"] = c.amplitude_N_m;
    }
    if (spec.kind == StudyKind::Frequencies || spec.kind == StudyKind::Excitation)
        j["fold_angle_deg"] = c.foldAngle_rad / kDeg;
    return j;
}

// ---------------------------------------------------------- run one case --

struct CaseContext {
    const StudySpec* spec;
    std::string outDir;
    Progress* progress;
    const volatile std::sig_atomic_t* interrupt;
    int total;
};

/** Runs a time-domain case; returns its case.json (complete or not). */
Json runTimeCase(const CaseContext& ctx, const StudyCase& c, const std::string& label) {
    const StudySpec& spec = *ctx.spec;
    Json j = caseHeader(spec, c);
    const std::string dir = ctx.outDir + "/cases/" + c.id;
    fs::create_directories(dir);

    ScenarioRun run(c.scenario);
    auto rec = std::make_shared<CaseRecording>();
    rec->system = &run.getSystem();
    rec->wing = &run.getWing();
    rec->limit_m = spec.divergenceLimit_m;
    rec->duration_s = c.scenario.duration_s;
    rec->interrupt = ctx.interrupt;
    rec->label = label;
    rec->progress = ctx.progress;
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
        o.control.stopFlag = ctx.interrupt;
        res = run.run(o);
        if (!res.complete) {
            if (rec->diverged)
                status = "diverged";
            else if (rec->interrupted || (ctx.interrupt && *ctx.interrupt))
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
        stopLine = "# stopped: " + why + " at t = " + fmt(tEnd, "%.6g") + " s";
    else if (!complete)
        stopLine = "# partial: " + status + ": " + why + " at t = " + fmt(tEnd, "%.6g") + " s";
    const std::string head =
        "# flexfold " + std::string(toString(spec.kind)) + " " + spec.fileName + ", case " + c.id +
        ": fidelity " + toString(c.fidelity) + ", " + std::to_string(c.scenario.numModes) +
        " modes; angles in degrees; w_tip along the outer plate's z_F; tip in Ground";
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
    j["window_start_s"] = spec.windowStart_s;
    const WindowStats ws = windowStats(T, rec->cols[kW], spec.windowStart_s, dt);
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
            const WindowStats w3 = windowStats(T, d, spec.windowStart_s, dt);
            amp.push_back(w3.halfRange);
            dom.push_back(w3.dominant_Hz);
        }
        j["window_tip_displacement_amplitude_m"] = amp;  // X, Y, Z: half peak-to-peak
        j["window_tip_dominant_frequency_Hz"] = dom;
    }
    j["energy_residual_J"] = num(res.energyResidual_J);
    j["energy_scale_J"] = num(res.energyScale_J);
    return j;
}

/** Runs a frequencies case (linearisation about the equilibrium). */
Json runFrequencyCase(const CaseContext& ctx, const StudyCase& c) {
    const StudySpec& spec = *ctx.spec;
    Json j = caseHeader(spec, c);
    const auto wall0 = std::chrono::steady_clock::now();
    ScenarioRun run(c.scenario);
    const State& s0 = run.getInitialState();
    const FoldingWing& wing = run.getWing();
    std::vector<const FlexiblePlate*> plates;
    if (c.fidelity != Fidelity::Rigid) plates.push_back(&wing.getOuterPlate());
    const std::vector<RigidCoordinate> rigid = wing.getHingeCoordinates();
    Json freq = Json::array(), growth = Json::array(), lambda = Json::array(),
         shapes = Json::array(), hingeShare = Json::array();
    const int nEta = plates.empty() ? 0 : wing.getOuterPlate().getNumModes();
    if (plates.empty() && rigid.empty()) {
        j["status"] = "complete";
        j["note"] = "no coordinates: rigid plate and every hinge locked";
    } else {
        const LinearizationResult L = linearize(run.getSystem(), s0, plates, rigid);
        for (size_t k = 0; k < L.frequencies_Hz.size() && int(k) < spec.reportedModes; ++k) {
            freq.push_back(L.frequencies_Hz[k]);
            growth.push_back(L.growthRate[k]);
            lambda.push_back(
                calcPlateLambda(spec.base.wing.outerPlate, 2 * Pi * L.frequencies_Hz[k]));
            const std::vector<double>& v = L.modeShape[k];
            Json eta = Json::array(), hinges = Json::array();
            for (int i = 0; i < nEta; ++i) eta.push_back(v[size_t(i)]);
            for (size_t i = size_t(nEta); i < v.size(); ++i) hinges.push_back(v[i]);
            shapes.push_back({{"eta", eta}, {"hinge_rad", hinges}});
            // How much of the mode is hinge rotation: tip displacement from the
            // hinge angles (angle x span outboard of the hinge) against the
            // plate's largest deflection (grid), in metres, 0..1.
            const double a2 = wing.getOuterPlate().getPlateModel().getPlanform().span_m;
            double a1 = 0;
            for (const RigidPanel& pn : spec.base.wing.innerPanels) a1 += pn.planform.span_m;
            std::vector<double>
                reach;  // the listed hinge coordinates: root (if servo), fold (if servo)
            if (spec.rootHinge.mode == StudyHinge::Mode::Servo) reach.push_back(a1 + a2);
            if (spec.foldHinge.mode == StudyHinge::Mode::Servo) reach.push_back(a2);
            double hinge = 0;
            for (size_t i = size_t(nEta), hk = 0; i < v.size(); ++i, ++hk)
                hinge += std::abs(v[i]) * (hk < reach.size() ? reach[hk] : a2);
            double plateMax = 0;
            if (nEta > 0) {
                const PlateModel& pmod = wing.getOuterPlate().getPlateModel();
                for (int iu = 0; iu <= 10; ++iu)
                    for (int iv = 0; iv <= 10; ++iv) {
                        double x, y;
                        pmod.getPlanform().mapToPlane(iu / 10.0, iv / 10.0, x, y);
                        double w = 0;
                        for (int i = 0; i < nEta; ++i) w += pmod.evalMode(i, x, y).w * v[size_t(i)];
                        plateMax = std::max(plateMax, std::abs(w));
                    }
            }
            hingeShare.push_back(hinge + plateMax > 0 ? hinge / (hinge + plateMax) : 0.0);
        }
        j["status"] = "complete";
        j["max_real_part_1_s"] = L.maxRealPart;
    }
    j["complete"] = true;
    j["frequencies_Hz"] = freq;
    j["lambda"] = lambda;
    j["growth_rate_1_s"] = growth;
    j["hinge_displacement_share"] = hingeShare;
    j["hinge_coordinates"] = int(rigid.size());
    j["mode_shapes"] = shapes;
    j["outer_plate_ritz_frequencies_Hz"] = Json::array();
    const PlateModel& pm = wing.getOuterPlate().getPlateModel();
    for (int i = 0; i < std::min(spec.reportedModes, pm.getNumModes()); ++i)
        j["outer_plate_ritz_frequencies_Hz"].push_back(pm.getNaturalFrequency_Hz(i));
    j["wall_time_s"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return j;
}

/** Runs a case and writes its files; false if it was not started (interrupt). */
bool runCase(const CaseContext& ctx, const StudyCase& c) {
    const std::string label =
        "[" + std::to_string(c.index + 1) + "/" + std::to_string(ctx.total) + " " + c.id + "]";
    if (ctx.interrupt && *ctx.interrupt) return false;  // not started: no files, no "start" line
    ctx.progress->line(std::string(toString(ctx.spec->kind)) + ": start " + label);
    Json j;
    if (ctx.spec->kind == StudyKind::Frequencies) {
        fs::create_directories(ctx.outDir + "/cases/" + c.id);
        j = runFrequencyCase(ctx, c);
    } else {
        j = runTimeCase(ctx, c, label);
    }
    writeFileAtomically(ctx.outDir + "/cases/" + c.id + "/case.json", j.dump(2) + "\n");
    std::string line =
        std::string(toString(ctx.spec->kind)) + ": done  " + label + " " + j.value("status", "?");
    if (ctx.spec->kind == StudyKind::Frequencies) {
        line += ", f =";
        const Json& fr = j["frequencies_Hz"];
        for (size_t k = 0; k < fr.size(); ++k) line += " " + fmt(fr[k].get<double>(), "%.3f");
        line += " Hz";
    } else {
        line += ", t_end = " + fmt(j.value("end_time_s", 0.0), "%.2f") +
                " s, max|w_tip| = " + fmt(j.value("max_abs_w_tip_m", 0.0), "%.4g") +
                " m, max fold rate / omega1 = " +
                fmt(j.value("max_fold_rate_over_omega1", 0.0), "%.3f");
    }
    line += " (wall " + fmt(j.value("wall_time_s", 0.0), "%.1f") + " s)";
    ctx.progress->line(line);
    return true;
}

// ------------------------------------------------------- study outputs --

struct Table {
    std::vector<std::string> names;
    std::vector<std::vector<double>> cols;
    int col(const std::string& n) const {
        for (size_t i = 0; i < names.size(); ++i)
            if (names[i] == n) return int(i);
        return -1;
    }
};

Table readCsv(const std::string& path) {
    Table t;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::stringstream ss(line);
        std::string cell;
        if (t.names.empty()) {
            while (std::getline(ss, cell, ',')) t.names.push_back(cell);
            t.cols.resize(t.names.size());
            continue;
        }
        size_t c = 0;
        while (std::getline(ss, cell, ',') && c < t.cols.size())
            t.cols[c++].push_back(std::strtod(cell.c_str(), nullptr));
    }
    return t;
}

std::string q(const std::string& s) {
    return gnuplotQuote(s);
}

// Paper Table 1 (Hz): [angle 0, 20, 40][mode 1..4]: linear, nonlinear, FE.
const double kPaperLinear[3][4] = {
    {3.49, 10.57, 16.71, 22.80}, {3.52, 10.51, 15.90, 22.10}, {3.63, 10.12, 15.76, 21.57}};
const double kPaperNonlinear[3][4] = {
    {3.49, 9.94, 14.64, 25.9}, {3.53, 9.80, 14.05, 25.11}, {3.77, 9.61, 12.75, 23.43}};
const double kPaperFE[3][4] = {
    {3.52, 10.39, 14.20, 25.92}, {3.58, 10.01, 13.52, 25.00}, {3.85, 9.56, 12.20, 23.54}};

Json loadCaseJson(const std::string& dir, const StudyCase& c) {
    const std::string p = dir + "/cases/" + c.id + "/case.json";
    if (!fs::is_regular_file(p))
        throw std::invalid_argument(dir + ": case '" + c.id + "' is missing (no " + p + ")");
    Json j;
    try {
        j = Json::parse(readText(p));
    } catch (const std::exception& e) {
        throw std::invalid_argument(p + ": not a readable case file (" + e.what() + ")");
    }
    return j;
}

void plotIf(StudyRunResult& r, const std::string& body, const std::string& png, int w = 1200,
            int h = 900) {
    const PlotOutcome o = plotWithGnuplot(body, png, w, h);
    if (o.written) r.plots.push_back(png);
    r.notes.push_back(o.message);
}

std::string fidColor(const std::string& f) {
    return f == "rigid" ? "'#2ca02c'" : f == "linear" ? "'#d62728'" : "'#1f77b4'";
}

void writeStudyOutputs(const StudySpec& spec, const std::vector<StudyCase>& cases,
                       const std::string& outDir, StudyRunResult& r, Json& summary) {
    std::vector<Json> cj;
    for (const StudyCase& c : cases) cj.push_back(loadCaseJson(outDir, c));
    const std::string dir = fs::absolute(outDir).lexically_normal().string();
    fs::create_directories(dir + "/plots");
    std::ostringstream csv;
    Json results = Json::array();
    auto caseCsv = [&](const StudyCase& c) { return dir + "/cases/" + c.id + "/timeseries.csv"; };

    if (spec.kind == StudyKind::TorqueSweep) {
        csv << "case,fidelity,drive_frequency_Hz,drive_amplitude_N_m,status,end_time_s,max_abs_w_"
               "tip_m,"
               "window_max_abs_w_tip_m,window_rms_w_tip_m,window_dominant_frequency_Hz,max_abs_"
               "fold_rate_rad_s,"
               "max_fold_rate_over_omega1\n";
        for (size_t i = 0; i < cases.size(); ++i) {
            const Json& j = cj[i];
            csv << cases[i].id << ',' << j["fidelity"].get<std::string>() << ','
                << fmt(cases[i].frequency_Hz) << ',' << fmt(cases[i].amplitude_N_m) << ','
                << j["status"].get<std::string>() << ',' << fmt(j["end_time_s"].get<double>())
                << ',' << fmt(j["max_abs_w_tip_m"].get<double>()) << ','
                << fmt(j["window_max_abs_w_tip_m"].get<double>()) << ','
                << fmt(j["window_rms_w_tip_m"].get<double>()) << ','
                << fmt(j["window_dominant_frequency_w_tip_Hz"].get<double>()) << ','
                << fmt(j["max_abs_fold_rate_rad_s"].get<double>()) << ','
                << fmt(j["max_fold_rate_over_omega1"].get<double>()) << '\n';
        }
        // Figs. 2-5: per (f, A) a 2x2 page.
        const double T = spec.base.duration_s, t0 = spec.windowStart_s;
        for (double f : spec.driveFrequencies_Hz)
            for (double A : spec.driveAmplitudes_N_m) {
                std::vector<const StudyCase*> sel;
                for (const StudyCase& c : cases)
                    if (c.frequency_Hz == f && c.amplitude_N_m == A) sel.push_back(&c);
                std::ostringstream g;
                g << "set datafile separator ','\nset datafile columnheaders\nset key top "
                     "right\nset grid\n"
                  << "set multiplot layout 2,2 title "
                  << q("tau2 = " + fmt(A, "%g") + " sin(2 pi " + fmt(f, "%g") +
                       " Hz t), t <= " + fmt(spec.driveEnd_s, "%g") +
                       " s: transverse deflection at the tip mid-chord")
                  << "\n";
                auto plotAll = [&](const std::string& cols, const std::string& xr) {
                    g << xr << "plot ";
                    for (size_t k = 0; k < sel.size(); ++k)
                        g << (k ? ", " : "") << q(caseCsv(*sel[k])) << " using " << cols
                          << " with lines lc rgb " << fidColor(toString(sel[k]->fidelity))
                          << " title " << q(toString(sel[k]->fidelity));
                    g << "\n";
                };
                g << "set title '(a) time history'\nset xlabel 't [s]'\nset ylabel 'w_{tip} "
                     "[mm]'\n";
                plotAll("1:($6*1000)", "set xrange [0:" + fmt(T) + "]\n");
                g << "set title '(b) " << fmt(t0, "%g") << "-" << fmt(T, "%g") << " s'\n";
                plotAll("1:($6*1000)", "set xrange [" + fmt(t0) + ":" + fmt(T) + "]\n");
                g << "set autoscale x\nset xlabel 'w_{tip} [mm]'\nset ylabel 'dw_{tip}/dt "
                     "[mm/s]'\n";
                int panel = 0;
                for (const StudyCase* c : sel) {
                    if (panel == 2) break;
                    g << "set title "
                      << q(std::string(panel == 0 ? "(c) " : "(d) ") + "phase portrait, " +
                           toString(c->fidelity) + ", t >= " + fmt(t0, "%g") + " s")
                      << "\nplot " << q(caseCsv(*c)) << " using ($1 >= " << fmt(t0)
                      << " ? $6*1000 : 1/0):($7*1000)"
                      << " with lines lc rgb " << fidColor(toString(c->fidelity)) << " notitle\n";
                    ++panel;
                }
                g << "unset multiplot\n";
                plotIf(r, g.str(),
                       dir + "/plots/torque_f" + fmt(f, "%g") + "Hz_A" + fmt(A, "%g") + "Nm.png");
            }
        if (spec.driveAmplitudes_N_m.size() > 1) {
            // Peak response after the drive against amplitude, per frequency.
            std::ostringstream d;
            d << "f_Hz,A_N_m";
            for (Fidelity fid : spec.fidelities)
                d << ',' << toString(fid) << "_window_max_mm," << toString(fid) << "_rate_ratio";
            d << '\n';
            for (double f : spec.driveFrequencies_Hz)
                for (double A : spec.driveAmplitudes_N_m) {
                    d << fmt(f) << ',' << fmt(A);
                    for (Fidelity fid : spec.fidelities)
                        for (size_t i = 0; i < cases.size(); ++i)
                            if (cases[i].frequency_Hz == f && cases[i].amplitude_N_m == A &&
                                cases[i].fidelity == fid) {
                                const bool div = cj[i]["status"] == "diverged";
                                d << ','
                                  << (div ? std::string("nan")
                                          : fmt(cj[i]["window_max_abs_w_tip_m"].get<double>() *
                                                1e3))
                                  << ',' << fmt(cj[i]["max_fold_rate_over_omega1"].get<double>());
                            }
                    d << '\n';
                }
            writeFileAtomically(dir + "/amplitude_sweep.csv", d.str());
            std::ostringstream g;
            g << "set datafile separator ','\nset datafile columnheaders\nset grid\nset logscale "
                 "xy\nset key outside right\n"
                 "set xlabel 'drive amplitude [N m]'\nset ylabel 'max |w_{tip}| after the drive "
                 "[mm] (diverged: missing)'\n"
                 "set title 'Torque sweep: bounded response after the drive; missing points "
                 "diverged'\nplot ";
            int k = 0;
            for (double f : spec.driveFrequencies_Hz)
                for (size_t fi = 0; fi < spec.fidelities.size(); ++fi) {
                    g << (k++ ? ", " : "") << q(dir + "/amplitude_sweep.csv")
                      << " using ($1 == " << fmt(f) << " ? $2 : 1/0):" << 3 + 2 * fi
                      << " with linespoints dt "
                      << (spec.fidelities[fi] == Fidelity::Linear ? 2 : 1) << " title "
                      << q(fmt(f, "%g") + " Hz " + toString(spec.fidelities[fi]));
                }
            g << "\n";
            plotIf(r, g.str(), dir + "/plots/amplitude_sweep.png", 1100, 700);
        }
    } else if (spec.kind == StudyKind::Frequencies) {
        const int M = spec.reportedModes;
        csv << "case,fidelity,fold_angle_deg";
        for (int k = 1; k <= M; ++k) csv << ",f" << k << "_Hz";
        for (int k = 1; k <= M; ++k) csv << ",lambda" << k;
        for (int k = 1; k <= M; ++k) csv << ",hinge_share" << k;
        csv << '\n';
        for (size_t i = 0; i < cases.size(); ++i) {
            const Json& j = cj[i];
            csv << cases[i].id << ',' << j["fidelity"].get<std::string>() << ','
                << fmt(cases[i].foldAngle_rad / kDeg);
            for (const char* key : {"frequencies_Hz", "lambda", "hinge_displacement_share"})
                for (int k = 0; k < M; ++k)
                    csv << ','
                        << (k < int(j[key].size()) ? fmt(j[key][size_t(k)].get<double>())
                                                   : std::string());
            csv << '\n';
        }
        // Side by side with the paper's Table 1 (markdown).
        std::ostringstream md;
        md << "| fold angle | mode |";
        for (Fidelity f : spec.fidelities) md << ' ' << toString(f) << " [Hz] (lambda) |";
        md << " paper linear | paper nonlinear | paper FE |\n|---|---|";
        for (size_t k = 0; k < spec.fidelities.size() + 3; ++k) md << "---|";
        md << '\n';
        for (size_t ai = 0; ai < spec.foldAngles_rad.size(); ++ai) {
            const double deg = spec.foldAngles_rad[ai] / kDeg;
            int pa = std::abs(deg) < 1e-9        ? 0
                     : std::abs(deg - 20) < 1e-9 ? 1
                     : std::abs(deg - 40) < 1e-9 ? 2
                                                 : -1;
            for (int k = 0; k < M; ++k) {
                md << "| " << fmt(deg, "%g") << " deg | " << k + 1 << " |";
                for (Fidelity f : spec.fidelities)
                    for (size_t i = 0; i < cases.size(); ++i)
                        if (cases[i].fidelity == f &&
                            cases[i].foldAngle_rad == spec.foldAngles_rad[ai]) {
                            const Json& j = cj[i];
                            if (k < int(j["frequencies_Hz"].size()))
                                md << ' '
                                   << fmt(j["frequencies_Hz"][size_t(k)].get<double>(), "%.2f")
                                   << " (" << fmt(j["lambda"][size_t(k)].get<double>(), "%.3f")
                                   << ") |";
                            else
                                md << " - |";
                        }
                if (pa >= 0 && k < 4)
                    md << ' ' << kPaperLinear[pa][k] << " | " << kPaperNonlinear[pa][k] << " | "
                       << kPaperFE[pa][k] << " |\n";
                else
                    md << " | | |\n";
            }
        }
        writeFileAtomically(dir + "/table1_comparison.md", md.str());
        // Frequencies against fold angle.
        std::ostringstream g;
        g << "set grid\nset key outside right\nset xlabel 'fold angle [deg]'\n"
             "set ylabel 'natural frequency [Hz]'\nset logscale y\nset xrange [-2:"
          << fmt(spec.foldAngles_rad.back() / kDeg + 2)
          << "]\nset title 'Whole-wing natural frequencies about the equilibrium (servo hinges)'\n";
        for (Fidelity fid : spec.fidelities) {
            g << "$" << toString(fid) << " << EOD\n";
            for (size_t i = 0; i < cases.size(); ++i)
                if (cases[i].fidelity == fid) {
                    g << fmt(cases[i].foldAngle_rad / kDeg);
                    for (int k = 0; k < M; ++k)
                        g << ' '
                          << (k < int(cj[i]["frequencies_Hz"].size())
                                  ? fmt(cj[i]["frequencies_Hz"][size_t(k)].get<double>())
                                  : std::string("NaN"));
                    g << '\n';
                }
            g << "EOD\n";
        }
        g << "$paper << EOD\n";
        for (int a = 0; a < 3; ++a) {
            g << (a * 20);
            for (int k = 0; k < 4; ++k) g << ' ' << kPaperNonlinear[a][k];
            g << '\n';
        }
        g << "EOD\nplot ";
        int n = 0;
        for (size_t fi = 0; fi < spec.fidelities.size(); ++fi)
            for (int k = 0; k < M; ++k)
                g << (n++ ? ", " : "") << "$" << toString(spec.fidelities[fi])
                  << " using 1:" << 2 + k << " with linespoints pt " << 5 + 2 * int(fi)
                  << " lc rgb " << fidColor(toString(spec.fidelities[fi])) << " dt " << int(fi) + 1
                  << " title "
                  << q(k == 0 ? std::string(toString(spec.fidelities[fi])) : std::string(""));
        for (int k = 0; k < 4; ++k)
            g << ", $paper using 1:" << k + 2 << " with points pt 4 ps 1.8 lc rgb 'black' title "
              << q(k == 0 ? "paper Table 1, nonlinear" : "");
        g << "\n";
        // results.csv is written before the plot (below): plot after writing.
        writeFileAtomically(dir + "/results.csv", csv.str());
        plotIf(r, g.str(), dir + "/plots/frequencies.png", 1100, 700);
    } else if (spec.kind == StudyKind::Excitation) {
        csv << "case,fidelity,fold_angle_deg,status,amp_X_m,amp_Y_m,amp_Z_m,dominant_X_Hz,dominant_"
               "Y_Hz,dominant_Z_Hz,"
               "window_max_abs_w_tip_m\n";
        for (size_t i = 0; i < cases.size(); ++i) {
            const Json& j = cj[i];
            csv << cases[i].id << ',' << j["fidelity"].get<std::string>() << ','
                << fmt(cases[i].foldAngle_rad / kDeg) << ',' << j["status"].get<std::string>();
            for (const char* key :
                 {"window_tip_displacement_amplitude_m", "window_tip_dominant_frequency_Hz"})
                for (int k = 0; k < 3; ++k)
                    csv << ','
                        << (j.contains(key) ? fmt(j[key][size_t(k)].get<double>()) : std::string());
            csv << ',' << fmt(j["window_max_abs_w_tip_m"].get<double>()) << '\n';
        }
        for (double a : spec.foldAngles_rad) {
            std::ostringstream g;
            g << "set datafile separator ','\nset datafile columnheaders\nset grid\nset key top "
                 "right\nset xlabel 't [s]'\n"
              << "set multiplot layout 3,1 title "
              << q("Tip point under p sin(2 pi F t), p = " + fmt(spec.excitationAmplitude, "%g") +
                   ", F = " + fmt(spec.excitationFrequency_Hz, "%g") + " Hz, fold " +
                   fmt(a / kDeg, "%g") + " deg")
              << "\n";
            const char* axis[3] = {"X (spanwise)", "Y (forward)", "Z (up)"};
            for (int k = 0; k < 3; ++k) {
                g << "set ylabel " << q(std::string("tip ") + axis[k] + " displacement [mm]")
                  << "\nplot ";
                int n = 0;
                for (size_t i = 0; i < cases.size(); ++i)
                    if (cases[i].foldAngle_rad == a) {
                        const double x0 = cj[i]["initial_tip_m"][size_t(k)].get<double>();
                        g << (n++ ? ", " : "") << q(caseCsv(cases[i])) << " using 1:(($" << 8 + k
                          << "-(" << fmt(x0) << "))*1000) with lines lc rgb "
                          << fidColor(toString(cases[i].fidelity)) << " title "
                          << q(toString(cases[i].fidelity));
                    }
                g << "\n";
            }
            g << "unset multiplot\n";
            plotIf(r, g.str(), dir + "/plots/excitation_fold" + fmt(a / kDeg, "%g") + "deg.png",
                   1100, 1000);
        }
    } else {  // Compare
        size_t ref = 0;
        for (size_t i = 0; i < cases.size(); ++i)
            if (cases[i].fidelity == spec.reference) ref = i;
        std::vector<Table> tabs;
        for (const StudyCase& c : cases) tabs.push_back(readCsv(caseCsv(c)));
        csv << "output,fidelity,reference,rms_difference,peak_difference,rms_reference,dominant_"
               "frequency_Hz,"
               "reference_dominant_frequency_Hz,compared_until_s\n";
        const double dt = spec.base.reportInterval_s;
        Json diffs = Json::array();
        for (const std::string& out : spec.compareOutputs) {
            const Table& R = tabs[ref];
            const int rc = R.col(out);
            for (size_t i = 0; i < cases.size(); ++i) {
                const Table& X = tabs[i];
                const int xc = X.col(out);
                if (rc < 0 || xc < 0) continue;
                const size_t n = std::min(R.cols[0].size(), X.cols[0].size());
                double s2 = 0, peak = 0, r2 = 0;
                size_t m = 0;
                std::vector<double> xs, rs;
                for (size_t k = 0; k < n; ++k) {
                    if (R.cols[0][k] < spec.windowStart_s - 1e-9) continue;
                    const double dlt = X.cols[size_t(xc)][k] - R.cols[size_t(rc)][k];
                    s2 += dlt * dlt;
                    r2 += R.cols[size_t(rc)][k] * R.cols[size_t(rc)][k];
                    peak = std::max(peak, std::abs(dlt));
                    xs.push_back(X.cols[size_t(xc)][k]);
                    rs.push_back(R.cols[size_t(rc)][k]);
                    ++m;
                }
                const double rms = m ? std::sqrt(s2 / m) : 0, rmsRef = m ? std::sqrt(r2 / m) : 0;
                const double fx = calcDominantFrequency(xs, dt), fr = calcDominantFrequency(rs, dt);
                const double until = n ? R.cols[0][n - 1] : 0;
                csv << out << ',' << toString(cases[i].fidelity) << ',' << toString(spec.reference)
                    << ',' << fmt(rms) << ',' << fmt(peak) << ',' << fmt(rmsRef) << ',' << fmt(fx)
                    << ',' << fmt(fr) << ',' << fmt(until) << '\n';
                diffs.push_back({{"output", out},
                                 {"fidelity", toString(cases[i].fidelity)},
                                 {"reference", toString(spec.reference)},
                                 {"rms_difference", rms},
                                 {"peak_difference", peak},
                                 {"rms_reference", rmsRef},
                                 {"dominant_frequency_Hz", fx},
                                 {"reference_dominant_frequency_Hz", fr},
                                 {"compared_until_s", until}});
            }
            std::ostringstream g;
            g << "set datafile separator ','\nset datafile columnheaders\nset grid\nset key top "
                 "right\nset xlabel 't [s]'\nset ylabel "
              << q(out) << "\nset title "
              << q(spec.base.fileName + ": " + out + " in every fidelity") << "\nplot ";
            const int col =
                1 + int(std::find(kColumns.begin(), kColumns.end(), out) - kColumns.begin());
            for (size_t i = 0; i < cases.size(); ++i)
                g << (i ? ", " : "") << q(caseCsv(cases[i])) << " using 1:" << col
                  << " with lines lc rgb " << fidColor(toString(cases[i].fidelity)) << " dt "
                  << i + 1 << " title " << q(toString(cases[i].fidelity));
            g << "\n";
            plotIf(r, g.str(), dir + "/plots/compare_" + out + ".png", 1100, 600);
        }
        summary["differences"] = diffs;
    }
    if (spec.kind != StudyKind::Frequencies) writeFileAtomically(dir + "/results.csv", csv.str());
    for (size_t i = 0; i < cases.size(); ++i) results.push_back(cj[i]);
    summary["cases"] = results;
}

Json summaryHead(const StudySpec& spec, const StudyShard& shard) {
    Json s;
    s["study"] = toString(spec.kind);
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
        throw std::invalid_argument("calcDominantFrequency: dt = " + fmt(dt_s) +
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

    Progress progress(options.progress);
    const int hw = int(std::max(1u, std::thread::hardware_concurrency()));
    const int nThreads =
        std::max(1, std::min(options.threads > 0 ? options.threads : hw, int(mine.size())));
    progress.line(std::string(toString(spec.kind)) + ": " + std::to_string(mine.size()) + " of " +
                  std::to_string(cases.size()) + " cases (shard " +
                  std::to_string(options.shard.index) + "/" + std::to_string(options.shard.count) +
                  ") on " + std::to_string(nThreads) + " threads -> " + options.outDir);
    const auto wall0 = std::chrono::steady_clock::now();
    CaseContext ctx{&spec, options.outDir, &progress, options.interrupt, int(cases.size())};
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
                ran[k] = runCase(ctx, *mine[k]) ? 1 : 0;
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
    r.interrupted = options.interrupt && *options.interrupt;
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
                ok = Json::parse(readText(p)).value("complete", false);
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
    progress.line(std::string(toString(spec.kind)) + ": " +
                  (r.complete ? "complete" : "INCOMPLETE") + ", " + std::to_string(r.casesRun) +
                  " cases, summary " + summaryPath);
    return r;
}

StudyRunResult mergeStudyShards(const StudySpec& spec, const std::vector<std::string>& shardDirs,
                                const std::string& outDir, std::ostream* progressStream) {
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
            s = Json::parse(readText(sp));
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
    Progress progress(progressStream);
    for (const StudyCase& c : cases) {
        const std::string src = from[c.id] + "/cases/" + c.id, dst = outDir + "/cases/" + c.id;
        if (fs::exists(dst) && fs::equivalent(src, dst)) continue;
        fs::create_directories(dst);
        for (const auto& e : fs::directory_iterator(src))
            if (e.is_regular_file() &&
                e.path().filename().string().find(".tmp.") == std::string::npos &&
                e.path().filename() != "case.json")
                writeFileAtomically(dst + "/" + e.path().filename().string(),
                                    readText(e.path().string()));
        // case.json last: it marks the case as present.
        writeFileAtomically(dst + "/case.json", readText(src + "/case.json"));
    }
    progress.line(std::string(toString(spec.kind)) + " merge: " + std::to_string(cases.size()) +
                  " cases from " + std::to_string(shardDirs.size()) + " shards -> " + outDir);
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
