// The compare-references study (see include/flexfold/CompareReferences.h and
// docs/reference-models.md, section 5): every model on the same scenarios,
// timed, against converged references.
#include "flexfold/references/CompareReferences.h"

#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/SystemStepper.h"
#include "flexfold/references/CalculixDriver.h"
#include "flexfold/references/DirectModel.h"
#include "flexfold/references/RigidSegmentGrid.h"
#include "flexfold/references/RigidSegmentPlate.h"
#include "flexfold/util/AtomicWrite.h"
#include "flexfold/util/Gnuplot.h"
#include "flexfold/wing/FoldingWing.h"
#include "flexfold/wing/Scenario.h"
#include "references/internal/CalculixFrequencies.h"
#include "references/internal/SpinupRun.h"
#include "util/LineFit.h"
#include "util/Require.h"
#include "wing/internal/ScheduleMotion.h"

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

namespace flexfold {

using namespace SimTK;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Runs f `repeats` times; returns the last result and the median wall time.
template <class F>
auto timed(int repeats, F f, double& time_s) {
    std::vector<double> times;
    decltype(f()) r{};
    for (int k = 0; k < repeats; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        r = f();
        times.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    time_s = median(times);
    return r;
}

using internal::fitLine;

// ------------------------------------------------------------- histories ----

// A sampled run: time, tip deflection in F, tip location in Ground.
struct Track {
    std::vector<double> t, w;
    std::vector<Vec3> p;
    long steps = 0;
    bool diverged = false;
    std::string note;
};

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

double peakAbs(const std::vector<double>& w) {
    double m = 0;
    for (double v : w) m = std::max(m, std::abs(v));
    return m;
}

// Errors of `h` against `ref`: of the peak |w| and the largest difference
// (of w, or of the Ground location when both have it), relative to the
// reference's peak |w|. A run that stopped early gets NaN.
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

// The timed chain runs are the reference runs when they are integrated as
// the reference asks or tighter (the chains have no constraint, so the
// constraint tolerance does not matter).
bool timedRunsServeAsReference(const CompareReferencesOptions& o) {
    const IntegrationOptions &a = o.integration, &b = o.referenceIntegration;
    return a.method == b.method && a.accuracy <= b.accuracy && a.maxStep_s == b.maxStep_s &&
           (a.method != "generalized-alpha" || a.spectralRadius == b.spectralRadius);
}

// Runs added for the reference of a time-history scenario: the two finest
// chains at the reference integration, unless the timed runs serve.
int referenceRuns(const CompareReferencesOptions& o) {
    return timedRunsServeAsReference(o) ? 0 : 2;
}

// Runs the chains of `segments` (ascending) with run(n, integration) at the
// models' integration, timed, and adds their rows, measured against the
// Richardson extrapolation of the two finest chains run at the reference
// integration (which it returns).
template <class Step, class Run>
Track runSegmentChains(const std::string& scenario, const std::vector<int>& segments,
                       const CompareReferencesOptions& o, bool useGround, int extraDof, Step step,
                       Run run, std::vector<CompareRow>& rows) {
    const int n = int(segments.size());
    std::vector<Track> tracks;
    std::vector<CompareRow> segRows;
    for (int k : segments) {
        step(scenario + ": rigid segments, " + std::to_string(k) + " segments");
        CompareRow row;
        tracks.push_back(timed(
            o.repeats, [&] { return run(k, o.integration); }, row.time_s));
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
        step(scenario + ": reference chain, " + std::to_string(segments[n - 2]) + " segments" +
             how);
        coarse = run(segments[n - 2], o.referenceIntegration);
        step(scenario + ": reference chain, " + std::to_string(segments[n - 1]) + " segments" +
             how);
        fine = run(segments[n - 1], o.referenceIntegration);
    }
    Track ref = richardson(coarse, segments[n - 2], fine, segments[n - 1]);
    for (int i = 0; i < n; ++i) {
        measure(tracks[i], ref, useGround, segRows[i]);
        segRows[i].inReference = i >= n - 2;
        rows.push_back(segRows[i]);
    }
    return ref;
}

// ---------------------------------------------------------------- swing ----

class HingeTorque : public Force::Custom::Implementation {
public:
    HingeTorque(const MobilizedBody& body, double tau0, double f)
        : body_(body), tau0_(tau0), f_(f) {}
    void calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&,
                   Vector& mobilityForces) const override {
        body_.applyOneMobilityForce(s, MobilizerUIndex(0),
                                    tau0_ * std::sin(2 * Pi * f_ * s.getTime()), mobilityForces);
    }
    Real calcPotentialEnergy(const State&) const override { return 0; }

private:
    MobilizedBody body_;
    double tau0_, f_;
};

const Rotation& pinOnY() {
    static const Rotation R(UnitVec3(0, 1, 0), ZAxis);
    return R;
}

struct SwingSetup {
    KaneBeam beam;
    double tau0, f, duration, dt;
    double accuracy;                 // the direct model's
    IntegrationOptions integration;  // the Simbody models'
};

// The models' integration for a FlexiblePlate run: its constraint tolerance
// defaults to 1e-2 × the accuracy.
IntegrationOptions withPlateConstraintTolerance(IntegrationOptions io) {
    if (io.constraintTolerance == 0) io.constraintTolerance = 1e-2 * io.accuracy;
    return io;
}

// The report times k dt and the end (as DirectModel::simulate: a last
// partial interval is run, not dropped).
std::vector<double> reportTimes(const SwingSetup& w) {
    const long n = std::max(1L, long(std::ceil(w.duration / w.dt - 1e-9)));
    std::vector<double> t;
    for (long k = 1; k <= n; ++k) t.push_back(std::min(w.duration, k * w.dt));
    return t;
}

using TrackSample = std::function<void(const State&, Track&)>;

// Adds to `system`, before its topology is realized, the reporter that
// samples h at the report times (on the states the stepper interpolates
// there, so that reports do not cut the steps).
void addTrackReporter(MultibodySystem& system, const SwingSetup& w, Track& h,
                      const TrackSample& sample) {
    std::vector<double> times = reportTimes(w);
    h.t.reserve(times.size() + 1);
    h.w.reserve(times.size() + 1);
    h.p.reserve(times.size() + 1);
    system.addEventReporter(new internal::ReportTimesReporter(
        std::move(times), [&h, sample](const State& st) { sample(st, h); }));
}

// Steps a Simbody system from s to the end of the run, sampling h at the
// start (the reporter of addTrackReporter samples the rest).
void stepSystem(const MultibodySystem& system, const State& s, const SwingSetup& w,
                const IntegrationOptions& integration, const TrackSample& sample, Track& h) {
    SystemStepper stepper(system, integration);
    stepper.initialize(s);
    sample(stepper.getState(), h);
    internal::advanceSystemTo(stepper, w.duration, "swing: ");
    if (h.t.back() < w.duration * (1 - 1e-12)) sample(stepper.getState(), h);
    h.steps = stepper.getNumStepsTaken();
}

// The FlexiblePlate and direct-model runs of every time-history scenario:
// for each (FlexiblePlate, then the direct model), linear at the largest mode
// count, then nonlinear at each mode count.
template <class Run>
void forEachModeRun(const std::vector<int>& modes, Run&& run) {
    for (bool direct : {false, true}) {
        run(Fidelity::Linear, modes.back(), direct);
        for (int m : modes) run(Fidelity::Nonlinear, m, direct);
    }
}

Track swingFlexiblePlate(const SwingSetup& w, const std::shared_ptr<const PlateModel>& model,
                         Fidelity fid, int modes) {
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Pin hub(matter.Ground(), Transform(pinOnY()),
                           Body::Rigid(MassProperties(0, Vec3(0), Inertia(0))),
                           Transform(pinOnY()));
    Force::Custom(forces, new HingeTorque(hub, w.tau0, w.f));
    FlexiblePlateOptions po;
    po.fidelity = fid;
    po.numModes = fid == Fidelity::Rigid ? 1 : modes;  // (ignored by the rigid fidelity)
    FlexiblePlate plate(forces, hub, model, po);
    const double L = w.beam.length_m, yc = 0.5 * w.beam.chord_m;
    const TrackSample sample = [&](const State& st, Track& h) {
        h.t.push_back(st.getTime());
        h.w.push_back(plate.calcDeflection(st, L, yc));
        h.p.push_back(plate.findPointLocationInGround(st, L, yc));
    };
    Track h;
    addTrackReporter(system, w, h, sample);
    const State s = system.realizeTopology();
    stepSystem(system, s, w, withPlateConstraintTolerance(w.integration), sample, h);
    return h;
}

// A Kane-beam segment chain of n segments on `hub`, driven by the swing's
// hinge torque; records the tip point (L, chord/2) as the other mechanisms do.
Track runSegmentChain(MultibodySystem& system, GeneralForceSubsystem& forces, MobilizedBody& hub,
                      const SwingSetup& w, int n, const IntegrationOptions& integration) {
    Force::Custom(forces, new HingeTorque(hub, w.tau0, w.f));
    const RigidSegmentPlate chain(forces, hub, RigidSegmentBeam::fromKaneBeam(w.beam), n);
    const double L = w.beam.length_m, yc = 0.5 * w.beam.chord_m;
    const TrackSample sample = [&](const State& st, Track& h) {
        const Vec3 p_F = chain.findPointLocationInFrame(st, L, yc);
        h.t.push_back(st.getTime());
        h.w.push_back(p_F[2]);
        h.p.push_back(hub.getBodyTransform(st) * p_F);
    };
    Track h;
    addTrackReporter(system, w, h, sample);
    State s = system.realizeTopology();
    system.prescribe(s);  // the fold's prescribed root hinge; nothing in the swing
    stepSystem(system, s, w, integration, sample, h);
    return h;
}

Track swingSegments(const SwingSetup& w, int n, const IntegrationOptions& integration) {
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Pin hub(matter.Ground(), Transform(pinOnY()),
                           Body::Rigid(MassProperties(0, Vec3(0), Inertia(0))),
                           Transform(pinOnY()));
    return runSegmentChain(system, forces, hub, w, n, integration);
}

Track swingDirect(const SwingSetup& w, const std::shared_ptr<const PlateModel>& model, Fidelity fid,
                  int modes) {
    DirectModelOptions o;
    o.fidelity = fid;
    o.numModes = modes;
    const double tau0 = w.tau0, f = w.f;
    const DirectModel dm(model, DirectHinge::freeWithTorque([tau0, f](double t) {
                             return tau0 * std::sin(2 * Pi * f * t);
                         }),
                         o);
    DirectState s = dm.makeState(0);
    const double L = w.beam.length_m, yc = 0.5 * w.beam.chord_m;
    Track h;
    const long n = std::lround(w.duration / w.dt);
    h.t.reserve(n + 1);
    h.w.reserve(n + 1);
    h.p.reserve(n + 1);
    const DirectRunStats st =
        dm.simulate(s, w.duration, w.accuracy, w.dt, [&](const DirectState& ds) {
            h.t.push_back(ds.time_s);
            h.w.push_back(dm.calcDeflection(ds, L, yc));
            h.p.push_back(dm.findPointLocationInGround(ds, L, yc));
            return true;
        });
    h.steps = st.numSteps;
    return h;
}

// ----------------------------------------------------------------- fold ----

struct FoldSetup {
    SwingSetup run;      // the Kane beam, τ0, f, duration, report interval, integration
    RigidPanel inner;    // beam-like inner panel
    AngleSchedule root;  // θ1(t)
};

FoldSetup makeFoldSetup(const CompareReferencesOptions& o, const KaneBeam& beam) {
    FoldSetup f{{beam, o.foldTorque_N_m, o.foldFrequency_Hz, o.foldDuration_s, o.reportInterval_s,
                 o.accuracy, o.integration},
                RigidPanel(),
                AngleSchedule()};
    f.inner.planform = Planform::rectangle(o.foldInnerSpan_m, beam.chord_m);
    f.inner.thickness_m = beam.thickness_m;
    f.inner.density_kg_m3 = beam.massPerLength_kg_m / (beam.chord_m * beam.thickness_m);
    const double T = o.foldDuration_s;
    f.root = AngleSchedule({0, 0.5 * T, T}, {0, o.foldRootAngle_rad, 0});
    return f;
}

Track foldWing(const FoldSetup& w, const std::shared_ptr<const PlateModel>& model, Fidelity fid,
               int modes) {
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    FoldingWingGeometry g;
    g.innerPanels = {w.inner};
    g.outerPlate = model;
    FoldingWingOptions wo;
    wo.plate.fidelity = fid;
    wo.plate.numModes = fid == Fidelity::Rigid ? 1 : modes;
    wo.decorate = false;
    const double tau0 = w.run.tau0, f = w.run.f;
    wo.hinges = {HingeActuation::prescribed(w.root), HingeActuation::free([tau0, f](double t) {
                     return tau0 * std::sin(2 * Pi * f * t);
                 })};
    const FoldingWing wing(forces, matter.updGround(), Transform(), g, wo);
    const TrackSample sample = [&](const State& st, Track& h) {
        h.t.push_back(st.getTime());
        h.w.push_back(wing.calcTipDeflection(st));
        h.p.push_back(wing.findTipLocationInGround(st));
    };
    Track h;
    addTrackReporter(system, w.run, h, sample);
    State s = system.realizeTopology();
    wing.setInitialState(s);
    stepSystem(system, s, w.run, withPlateConstraintTolerance(w.run.integration), sample, h);
    return h;
}

Track foldSegments(const FoldSetup& w, int n, const IntegrationOptions& integration) {
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Pin inner(matter.Ground(), Transform(pinOnY()),
                             Body::Rigid(w.inner.calcMassProperties()), Transform(pinOnY()));
    Motion::Custom(inner, new internal::ScheduleMotion(w.root));
    const double a1 = w.inner.planform.span_m;
    MobilizedBody::Pin hub(inner, Transform(pinOnY(), Vec3(a1, 0, 0)),
                           Body::Rigid(MassProperties(0, Vec3(0), Inertia(0))),
                           Transform(pinOnY()));
    return runSegmentChain(system, forces, hub, w.run, n, integration);
}

Track foldDirect(const FoldSetup& w, const std::shared_ptr<const PlateModel>& model, Fidelity fid,
                 int modes) {
    DirectModelOptions o;
    o.fidelity = fid;
    o.numModes = fid == Fidelity::Rigid ? 0 : modes;
    const MassProperties mp = w.inner.calcMassProperties();
    DirectInnerPanel in;
    in.mass_kg = mp.getMass();
    in.centerOfMass_m = mp.getMassCenter();
    in.inertiaAboutHinge_kg_m2 = mp.getInertia().getMoments()[1];
    in.foldHinge_m = Vec3(w.inner.planform.span_m, 0, 0);
    const AngleSchedule root = w.root;
    const double tau0 = w.run.tau0, f = w.run.f;
    const DirectModel dm(
        model, in,
        DirectHinge::prescribed([root](double t) { return root.getAngle(t); },
                                [root](double t) { return root.getRate(t); },
                                [root](double t) { return root.getAcceleration(t); }),
        DirectHinge::freeWithTorque(
            [tau0, f](double t) { return tau0 * std::sin(2 * Pi * f * t); }),
        o);
    DirectState s = dm.makeState(0);
    const double L = w.run.beam.length_m, yc = 0.5 * w.run.beam.chord_m;
    Track h;
    const DirectRunStats st =
        dm.simulate(s, w.run.duration, w.run.accuracy, w.run.dt, [&](const DirectState& ds) {
            h.t.push_back(ds.time_s);
            h.w.push_back(dm.calcDeflection(ds, L, yc));
            h.p.push_back(dm.findPointLocationInGround(ds, L, yc));
            return true;
        });
    h.steps = st.numSteps;
    return h;
}

// ------------------------------------------------------ spin frequencies ----

// Rotating-frame frequencies [rad/s], ascending (0 for a real root pair),
// of the direct model about the steady spin Ω about the hinge line: central
// differences of its accelerations in (η, η̇), eigenvalues of the first-order
// system.
std::vector<double> directSpinFrequencies(const std::shared_ptr<const PlateModel>& plate,
                                          Fidelity fid, int modes, double omega) {
    DirectModelOptions o;
    o.fidelity = fid;
    o.numModes = modes;
    const DirectModel dm(plate, DirectHinge::steady(omega), o);
    const DirectState s0 = dm.makeState(0);
    const int n = dm.getNumCoordinates(), m = dm.getNumModes();
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * m, 2 * m);
    A.topRightCorner(m, m).setIdentity();
    std::vector<double> q, u, ap(n), am(n);
    const double h = 1e-7;
    for (int j = 0; j < 2 * m; ++j) {
        for (int sign : {1, -1}) {
            q = s0.q;
            u = s0.u;
            (j < m ? q[1 + j] : u[1 + j - m]) += sign * h;
            dm.calcAccelerations(s0.time_s, q.data(), u.data(), sign > 0 ? ap.data() : am.data());
        }
        for (int i = 0; i < m; ++i) A(m + i, j) = (ap[1 + i] - am[1 + i]) / (2 * h);
    }
    const Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
    std::vector<double> w;
    int real = 0;
    for (int k = 0; k < 2 * m; ++k) {
        const double im = es.eigenvalues()[k].imag();
        if (im > 1e-9 * std::max(1.0, std::abs(es.eigenvalues()[k].real())))
            w.push_back(im);
        else if (std::abs(im) <= 1e-9 * std::max(1.0, std::abs(es.eigenvalues()[k].real())))
            ++real;
    }
    for (int k = 0; k < real / 2; ++k) w.push_back(0);
    std::sort(w.begin(), w.end());
    return w;
}

// Rotating-frame frequencies [rad/s] of FlexiblePlate (runCampbell) at the
// spin rates omegas (evenly spaced from 0), per rate the first ones ascending.
std::vector<std::vector<double>> flexiblePlateSpinFrequencies(
    const std::shared_ptr<const PlateModel>& plate, Fidelity fid, int modes,
    const std::vector<double>& omegas) {
    CampbellOptions co;
    co.axis = SpinAxis::HingeLine;
    co.fidelities = {fid};
    co.maxSpinRatio = omegas.back() / plate->getNaturalFrequency_rad_s(0);
    co.numPoints = int(omegas.size());
    co.numModes = modes;
    const CampbellResult r = runCampbell(plate, co);
    std::vector<std::vector<double>> w;
    for (const std::vector<double>& f : r.curves.at(0).frequencies_Hz) {
        w.emplace_back();
        for (double v : f) w.back().push_back(2 * Pi * v);
    }
    return w;
}

// --------------------------------------------------------------- ratios ----

// Says when a fitted resolution n lies outside the runs [lo, hi] the fit is
// made of (what: "chain" or "grid"; coarsest / finest: those runs' names).
std::string extrapolationNote(double n, double lo, double hi, const char* what,
                              const std::string& coarsest, const std::string& finest) {
    if (n < lo * (1 - 1e-9))
        return std::string(" (extrapolated below the coarsest ") + what + ", " + coarsest + ")";
    if (n > hi * (1 + 1e-9))
        return std::string(" (extrapolated beyond the finest ") + what + ", " + finest + ")";
    return "";
}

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

// ----------------------------------------------------------- the plate ----

double maxRelativeError(const std::vector<double>& w, const std::vector<double>& ref, int n) {
    double e = 0;
    for (int k = 0; k < n; ++k) e = std::max(e, std::abs(w[k] - ref[k]) / ref[k]);
    return e;
}

}  // namespace

// ---------------------------------------------------------------- options ----

const std::vector<std::string>& compareReferencesScenarios() {
    static const std::vector<std::string> names = {"spinup", "swing", "frequencies",
                                                   "spin-frequencies", "fold"};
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
    const std::pair<const char*, double> runs[] = {
        {"spinup", spinupDuration_s}, {"swing", swingDuration_s}, {"fold", foldDuration_s}};
    for (const auto& [name, duration] : runs)
        require(std::find(scenarios.begin(), scenarios.end(), name) == scenarios.end() ||
                    reportInterval_s <= duration,
                "compare-references: the report interval " + num(reportInterval_s) +
                    " s is longer than the " + name + " duration " + num(duration) + " s");
    require(spinupDuration_s / reportInterval_s <= 1e6 &&
                swingDuration_s / reportInterval_s <= 1e6 &&
                foldDuration_s / reportInterval_s <= 1e6,
            "compare-references: the report interval " + num(reportInterval_s) +
                " s gives more than 1e6 samples");
}

// ------------------------------------------------------------------ study ----

CompareReferencesResult runCompareReferences(const CompareReferencesOptions& o) {
    o.validate();
    CompareReferencesResult res;
    auto has = [&](const char* s) {
        return std::find(o.scenarios.begin(), o.scenarios.end(), s) != o.scenarios.end();
    };
    std::vector<int> segs = o.segments, modes = o.modes;
    std::sort(segs.begin(), segs.end());
    std::sort(modes.begin(), modes.end());
    const int nSeg = int(segs.size()), nMod = int(modes.size());
    const bool ccx = o.calculix && !o.calculixMeshes.empty() &&
                     (has("frequencies") || has("spin-frequencies")) &&
                     internal::isCalculixFound(o.calculixExecutable);
    int total = 0, done = 0;
    const int nRef = referenceRuns(o);
    if (has("spinup")) total += nSeg + nRef + 2 * nMod + 3;
    if (has("swing")) total += nSeg + nRef + 2 * nMod + 3;
    if (has("frequencies"))
        total += 1 + int(o.ritzFunctions.size()) + int(o.gridStrips.size()) +
                 (ccx ? int(o.calculixMeshes.size()) : 0);
    if (has("spin-frequencies"))
        total += 3 * std::max<int>(1, int(o.ritzFunctions.size())) + 3 +
                 (ccx ? int(o.calculixMeshes.size()) : 0);
    if (has("fold")) total += nSeg + nRef + 2 * nMod + 3;
    auto step = [&](const std::string& what) {
        o.control.progress("compare-references", done, total, what);
        ++done;
    };
    const KaneBeam beam;
    const std::shared_ptr<const PlateModel> kane = beam.makePlateModel();

    // ---------------------------------------------------------- spin-up --
    if (has("spinup")) {
        SpinupOptions so;
        so.beam = beam;
        so.profile.finalRate_rad_s = o.spinupFinalRate_rad_s;
        so.profile.spinupTime_s = o.spinupTime_s;
        so.duration_s = o.spinupDuration_s;
        so.accuracy = o.accuracy;
        so.integration = o.integration;
        so.reportInterval_s = o.reportInterval_s;
        const Track ref = runSegmentChains(
            "spinup", segs, o, false, 0, step,
            [&](int n, const IntegrationOptions& io) {
                SpinupOptions chain = so;
                chain.integration = io;
                return fromSpinup(runRigidSegmentSpinup(chain, n));
            },
            res.rows);
        double refMin = 0, tMin = 0;
        for (size_t k = 0; k < ref.t.size(); ++k)
            if (ref.w[k] < refMin) {
                refMin = ref.w[k];
                tMin = ref.t[k];
            }
        res.referencePeak_m = refMin;
        res.references.push_back("spinup: Richardson extrapolation of the " +
                                 std::to_string(segs[nSeg - 2]) + "- and " +
                                 std::to_string(segs[nSeg - 1]) + "-segment histories (" +
                                 o.referenceIntegration.describe() + "); peak " + num(refMin) +
                                 " m at t = " + num(tMin) +
                                 " s (|w|/L = " + num(std::abs(refMin) / beam.length_m) + ")");
        {
            step("spinup: rigid plate");
            CompareRow row;
            row.scenario = "spinup";
            row.model = "rigid";
            row.resolution = "-";
            row.peakError = row.historyError = 1;  // w ≡ 0
            row.time_s = 0;
            row.note = "no deflection (w = 0): not run";
            res.rows.push_back(row);
        }
        auto runFp = [&](Fidelity fid, int m, bool direct) {
            const std::string model =
                std::string(toString(fid)) + (direct ? " direct" : " FlexiblePlate");
            step("spinup: " + model + ", " + std::to_string(m) + " modes");
            SpinupOptions mo = so;
            mo.fidelity = fid;
            mo.numModes = m;
            CompareRow row;
            const SpinupResult r = timed(
                o.repeats, [&] { return direct ? runDirectSpinup(mo) : runSpinup(mo); },
                row.time_s);
            row.scenario = "spinup";
            row.model = model;
            row.resolution = std::to_string(m) + " modes";
            row.size = row.dof = m;
            measure(fromSpinup(r), ref, false, row);
            res.rows.push_back(row);
        };
        forEachModeRun(modes, runFp);
        addRatios(res, "spinup", o.targetError);
    }

    // ------------------------------------------------------------ swing --
    if (has("swing")) {
        const SwingSetup sw{beam,
                            o.swingTorque_N_m,
                            o.swingFrequency_Hz,
                            o.swingDuration_s,
                            o.reportInterval_s,
                            o.accuracy,
                            o.integration};
        const Track ref = runSegmentChains(
            "swing", segs, o, true, 1, step,
            [&](int n, const IntegrationOptions& io) { return swingSegments(sw, n, io); },
            res.rows);
        res.references.push_back(
            "swing: Richardson extrapolation of the " + std::to_string(segs[nSeg - 2]) + "- and " +
            std::to_string(segs[nSeg - 1]) + "-segment tip locations in Ground (" +
            o.referenceIntegration.describe() + "); peak |w| in F " + num(peakAbs(ref.w)) + " m");
        auto run = [&](Fidelity fid, int m, bool direct) {
            const std::string model =
                fid == Fidelity::Rigid
                    ? "rigid"
                    : std::string(toString(fid)) + (direct ? " direct" : " FlexiblePlate");
            step("swing: " + model +
                 (fid == Fidelity::Rigid ? "" : ", " + std::to_string(m) + " modes"));
            CompareRow row;
            const Track h = timed(
                o.repeats,
                [&] {
                    return direct ? swingDirect(sw, kane, fid, m)
                                  : swingFlexiblePlate(sw, kane, fid, m);
                },
                row.time_s);
            row.scenario = "swing";
            row.model = model;
            row.resolution = fid == Fidelity::Rigid ? "-" : std::to_string(m) + " modes";
            row.size = fid == Fidelity::Rigid ? 0 : m;
            row.dof = row.size + 1;
            measure(h, ref, true, row);
            res.rows.push_back(row);
        };
        run(Fidelity::Rigid, 0, false);
        forEachModeRun(modes, run);
        addRatios(res, "swing", o.targetError);
    }

    // ------------------------------------------------------ frequencies --
    if (has("frequencies")) {
        const int nf = 5;
        step("frequencies: Ritz reference (14 x 11)");
        const std::shared_ptr<const PlateModel> refPlate = makeCompareReferencesPlate(14);
        std::vector<double> ref(nf);
        for (int k = 0; k < nf; ++k) ref[k] = refPlate->getNaturalFrequency_rad_s(k);
        res.references.push_back(
            "frequencies: Ritz values of a 14 x 11 polynomial basis, 1 m x 0.5 m x 2 mm "
            "aluminium plate (nu = 0.3), first five: " +
            num(ref[0] / (2 * Pi)) + ", " + num(ref[1] / (2 * Pi)) + ", " + num(ref[2] / (2 * Pi)) +
            ", " + num(ref[3] / (2 * Pi)) + ", " + num(ref[4] / (2 * Pi)) + " Hz");
        for (int nb : o.ritzFunctions) {
            step("frequencies: Ritz " + std::to_string(nb));
            CompareRow row;
            const auto plate = timed(
                o.repeats, [&] { return makeCompareReferencesPlate(nb); }, row.time_s);
            std::vector<double> w(nf);
            for (int k = 0; k < nf; ++k) w[k] = plate->getNaturalFrequency_rad_s(k);
            row.scenario = "frequencies";
            row.model = "Ritz";
            row.resolution =
                std::to_string(nb) + "x" + std::to_string(std::max(1, nb * 4 / 5)) + " functions";
            row.size = row.dof = plate->getNumModes();
            row.peakError = std::abs(w[0] - ref[0]) / ref[0];
            row.historyError = maxRelativeError(w, ref, nf);
            row.note = "the modes FlexiblePlate and the direct model use";
            res.rows.push_back(row);
        }
        const RigidSegmentGridPlate gp = RigidSegmentGridPlate::fromPlateModel(*refPlate);
        for (int ny : o.gridStrips) {
            const int nx = 2 * ny;
            step("frequencies: segment grid " + std::to_string(nx) + " x " + std::to_string(ny));
            CompareRow row;
            const std::vector<double> w = timed(
                o.repeats,
                [&] {
                    MultibodySystem sys;
                    SimbodyMatterSubsystem matter(sys);
                    GeneralForceSubsystem forces(sys);
                    MobilizedBody ground = matter.Ground();
                    const RigidSegmentGrid grid(forces, ground, gp, nx, ny);
                    State s = sys.realizeTopology();
                    sys.realize(s, Stage::Position);
                    return grid.calcClampedFrequencies_rad_s(s);
                },
                row.time_s);
            row.scenario = "frequencies";
            row.model = "segment grid";
            row.resolution = std::to_string(nx) + "x" + std::to_string(ny);
            row.size = row.dof = nx * ny;
            if (int(w.size()) >= nf) {
                row.peakError = std::abs(w[0] - ref[0]) / ref[0];
                row.historyError = maxRelativeError(w, ref, nf);
            } else {
                row.peakError = row.historyError = kNaN;
                row.note = "fewer than five modes";
            }
            res.rows.push_back(row);
        }
        if (o.calculix && !o.calculixMeshes.empty() && !ccx)
            res.messages.push_back("CalculiX column skipped: ccx not found" +
                                   (o.calculixExecutable.empty()
                                        ? std::string(" on PATH (install calculix-ccx)")
                                        : " at '" + o.calculixExecutable + "'"));
        if (ccx) {
            for (int ne : o.calculixMeshes) {
                const int nc = std::max(2, ne / 2);
                step("frequencies: CalculiX S8R " + std::to_string(ne) + " x " +
                     std::to_string(nc));
                CompareRow row;
                int nodes = 0;
                const std::vector<double> w = timed(
                    o.repeats,
                    [&] {
                        return internal::calcCalculixOutOfPlaneFrequencies(
                            refPlate->getPlanform(), refPlate->getMaterial(), ne, nc, 12,
                            o.calculixExecutable, nodes);
                    },
                    row.time_s);
                row.scenario = "frequencies";
                row.model = "CalculiX S8R";
                row.resolution = std::to_string(ne) + "x" + std::to_string(nc) + " elements";
                row.size = ne * nc;
                row.dof = nodes * 6;
                if (int(w.size()) >= nf) {
                    row.peakError = std::abs(w[0] - ref[0]) / ref[0];
                    row.historyError = maxRelativeError(w, ref, nf);
                } else {
                    row.peakError = row.historyError = kNaN;
                    row.note = "fewer than five out-of-plane modes";
                }
                row.note = row.note.empty() ? "wall time includes the ccx process" : row.note;
                res.rows.push_back(row);
            }
        }
        // Grid of equal accuracy against the cheapest Ritz basis: e and t
        // fitted as powers of the strips.
        std::vector<double> x, le, lt;
        for (const CompareRow& r : res.rows)
            if (r.scenario == "frequencies" && r.model == "segment grid" &&
                std::isfinite(r.historyError) && r.time_s > 0) {
                x.push_back(std::log(std::sqrt(r.size / 2.0)));
                le.push_back(std::log(r.historyError));
                lt.push_back(std::log(r.time_s));
            }
        // The cheapest Ritz basis: the smallest, whatever the order of the options.
        const CompareRow* ritz = nullptr;
        for (const CompareRow& r : res.rows)
            if (r.scenario == "frequencies" && r.model == "Ritz" && r.time_s > 0 &&
                (!ritz || r.size < ritz->size))
                ritz = &r;
        if (x.size() >= 2 && ritz) {
            double ae, pe, at, pt;
            fitLine(x, le, ae, pe);
            fitLine(x, lt, at, pt);
            if (pe < 0) {
                const CompareRow& r = *ritz;
                const double e = std::max(r.historyError, o.targetError);
                const double lny = (std::log(e) - ae) / pe, t = std::exp(at + pt * lny);
                const double nyMin = std::exp(*std::min_element(x.begin(), x.end()));
                const double nyMax = std::exp(*std::max_element(x.begin(), x.end()));
                const std::string range = extrapolationNote(std::exp(lny), nyMin, nyMax, "grid",
                                                            num(2 * nyMin) + " x " + num(nyMin),
                                                            num(2 * nyMax) + " x " + num(nyMax));
                char detail[400];
                std::snprintf(detail, sizeof detail,
                              "a %.1f x %.1f grid%s reaches %.3g%% (error ~ n_y^%.2f, time ~ "
                              "n_y^%.2f): %.4g s "
                              "against %.4g s for the Ritz basis (%.3g%%)",
                              2 * std::exp(lny), std::exp(lny), range.c_str(), 100 * e, pe, pt, t,
                              r.time_s, 100 * r.historyError);
                res.ratios.push_back({"frequencies: segment grid at " + num(100 * e) +
                                          "% / Ritz (" + r.resolution + ")",
                                      t / r.time_s, detail});
            }
        }
    }

    // ------------------------------------------------- spin frequencies --
    if (has("spin-frequencies")) {
        const int nf = 5;
        const std::string S = "spin-frequencies";
        step(S + ": Ritz reference at rest (14 x 11)");
        const std::shared_ptr<const PlateModel> refPlate = makeCompareReferencesPlate(14);
        const double w0 = refPlate->getNaturalFrequency_rad_s(0);
        std::vector<double> omegas, rest(nf);
        for (int k = 0; k < o.spinPoints; ++k)
            omegas.push_back(o.spinMaxRatio * w0 * k / (o.spinPoints - 1));
        for (int i = 0; i < nf; ++i) rest[i] = refPlate->getNaturalFrequency_rad_s(i);
        struct SpinRun {
            CompareRow row;
            std::vector<std::vector<double>> w;  // w[spin rate][mode] [rad/s]
        };
        std::vector<SpinRun> runs;
        auto addRun = [&](const std::string& model, const std::string& resolution, int size,
                          int dof, double time_s, std::vector<std::vector<double>> w,
                          const std::string& note) {
            SpinRun r;
            r.row.scenario = S;
            r.row.model = model;
            r.row.resolution = resolution;
            r.row.size = size;
            r.row.dof = dof;
            r.row.time_s = time_s;
            r.row.note = note;
            r.w = std::move(w);
            runs.push_back(std::move(r));
        };
        std::vector<int> bases = o.ritzFunctions.empty() ? std::vector<int>{8} : o.ritzFunctions;
        std::sort(bases.begin(), bases.end());
        auto basisName = [](int nb) {
            return std::to_string(nb) + "x" + std::to_string(std::max(1, nb * 4 / 5));
        };
        auto runPlate = [&](int nb, Fidelity fid, ForeshorteningModel fs) {
            const std::string model = std::string(toString(fid)) + " FlexiblePlate" +
                                      (fs == ForeshorteningModel::Membrane ? " (membrane)" : "");
            step(S + ": " + model + ", " + basisName(nb));
            int m = 0;
            double t = 0;
            auto w = timed(
                o.repeats,
                [&] {
                    const auto plate = makeCompareReferencesPlate(nb, fs);
                    m = std::min(o.spinModes, plate->getNumModes());
                    return flexiblePlateSpinFrequencies(plate, fid, m, omegas);
                },
                t);
            addRun(model, std::to_string(m) + " modes of " + basisName(nb), m, m, t, std::move(w),
                   "runCampbell (linearize); time includes the plate's precomputation");
        };
        auto runDirect = [&](int nb, Fidelity fid) {
            const std::string model = std::string(toString(fid)) + " direct";
            step(S + ": " + model + ", " + basisName(nb));
            int m = 0;
            double t = 0;
            auto w = timed(
                o.repeats,
                [&] {
                    const auto plate = makeCompareReferencesPlate(nb);
                    m = std::min(o.spinModes, plate->getNumModes());
                    std::vector<std::vector<double>> r;
                    for (double om : omegas) r.push_back(directSpinFrequencies(plate, fid, m, om));
                    return r;
                },
                t);
            addRun(model, std::to_string(m) + " modes of " + basisName(nb), m, m, t, std::move(w),
                   "central differences of the accelerations (fibre-wise foreshortening)");
        };
        for (int nb : bases) {
            runPlate(nb, Fidelity::Nonlinear, ForeshorteningModel::FibreWise);
            runPlate(nb, Fidelity::Nonlinear, ForeshorteningModel::Membrane);
            runDirect(nb, Fidelity::Nonlinear);
        }
        runPlate(bases.back(), Fidelity::Linear, ForeshorteningModel::FibreWise);
        runDirect(bases.back(), Fidelity::Linear);
        if (o.calculix && !o.calculixMeshes.empty() && !ccx && !has("frequencies"))
            res.messages.push_back("CalculiX column skipped: ccx not found" +
                                   (o.calculixExecutable.empty()
                                        ? std::string(" on PATH (install calculix-ccx)")
                                        : " at '" + o.calculixExecutable + "'"));
        int refRun = -1;
        if (ccx) {
            std::vector<int> meshes = o.calculixMeshes;
            std::sort(meshes.begin(), meshes.end());
            CalculixOptions co;
            co.executable = o.calculixExecutable;
            for (int ne : meshes) {
                const int nc = std::max(2, ne / 2);
                step(S + ": CalculiX S8R graded " + std::to_string(ne) + " x " +
                     std::to_string(nc) + ", " + std::to_string(omegas.size()) + " spin rates");
                // Graded towards the clamped root and the free edges (the
                // meshes of docs/calculix.md): the membrane prestress
                // concentrates at the clamped corners.
                const FeMeshOptions mesh = FeMeshOptions::graded(ne, nc);
                int nodes = 0;
                double t = 0;
                auto w = timed(
                    o.repeats,
                    [&] {
                        std::vector<std::vector<double>> r;
                        for (double om : omegas) {
                            const FeFrequencyResult fe =
                                CalculixDriver(co).calcFrequenciesUnderSpin(
                                    refPlate->getPlanform(), refPlate->getMaterial(), 12, mesh,
                                    SpinAxis::HingeLine, om);
                            r.emplace_back();
                            for (size_t k = 0; k < fe.omega_rad_s.size(); ++k)
                                if (fe.isOutOfPlane(int(k))) r.back().push_back(fe.omega_rad_s[k]);
                            nodes = int(fe.mesh.nodes.size());
                        }
                        return r;
                    },
                    t);
                addRun("CalculiX S8R graded",
                       std::to_string(ne) + "x" + std::to_string(nc) + " elements", ne * nc,
                       6 * nodes, t, std::move(w),
                       "NLGEOM + CENTRIF, then PERTURBATION *FREQUENCY; wall time includes the ccx "
                       "processes");
                refRun = int(runs.size()) - 1;
            }
        }
        std::string refWhat;
        if (refRun < 0) {
            for (size_t k = 0; k < runs.size(); ++k)
                if (runs[k].row.model == "nonlinear FlexiblePlate (membrane)")
                    refRun = int(k);  // the largest basis
            refWhat = "the membrane FlexiblePlate on the " + basisName(bases.back()) +
                      " basis (no CalculiX: not an independent reference)";
        } else {
            refWhat = "the finest CalculiX mesh (" + runs[refRun].row.resolution + ")";
        }
        runs[refRun].row.inReference = true;
        const std::vector<std::vector<double>>& src = runs[refRun].w;
        std::vector<std::vector<double>> ref(omegas.size(), std::vector<double>(nf));
        bool refOk = true;
        for (const auto& v : src) refOk = refOk && int(v.size()) >= nf;
        if (refOk)
            for (size_t j = 0; j < omegas.size(); ++j)
                for (int i = 0; i < nf; ++i)
                    ref[j][i] = std::sqrt(std::max(
                        0.0, rest[i] * rest[i] + src[j][i] * src[j][i] - src[0][i] * src[0][i]));
        const size_t J = omegas.size() - 1;
        const double k1ref =
            refOk ? (ref[J][0] * ref[J][0] - ref[0][0] * ref[0][0]) / (omegas[J] * omegas[J])
                  : kNaN;
        for (SpinRun& r : runs) {
            bool ok = refOk;
            for (const auto& v : r.w) ok = ok && int(v.size()) >= nf;
            if (!ok) {
                r.row.peakError = r.row.historyError = kNaN;
                r.row.note = "fewer than five frequencies";
            } else {
                double e = 0;
                for (size_t j = 0; j < omegas.size(); ++j)
                    for (int i = 0; i < nf; ++i)
                        e = std::max(e, std::abs(r.w[j][i] - ref[j][i]) / ref[j][i]);
                const double k1 =
                    (r.w[J][0] * r.w[J][0] - r.w[0][0] * r.w[0][0]) / (omegas[J] * omegas[J]);
                r.row.historyError = e;
                r.row.peakError = std::abs(k1 - k1ref) / std::abs(k1ref);
                char b[160];
                std::snprintf(b, sizeof b, "; k1 = %.4f; f1 at Omega/omega0 = %g: %.5g Hz", k1,
                              o.spinMaxRatio, r.w[J][0] / (2 * Pi));
                r.row.note += b;
            }
            res.rows.push_back(r.row);
        }
        std::string desc =
            S + ": about the hinge line at Omega/omega0 = 0.." + num(o.spinMaxRatio) + " (" +
            std::to_string(o.spinPoints) + " rates, omega0 = " + num(w0) +
            " rad/s); omega_ref^2 = (Ritz 14 x 11 at rest)^2 + the spin shift of " + refWhat;
        if (refOk) {
            desc += "; k1 = " + num(k1ref) + "; first five at the largest rate: ";
            for (int i = 0; i < nf; ++i)
                desc += num(ref[J][i] / (2 * Pi)) + (i + 1 < nf ? ", " : " Hz");
        }
        res.references.push_back(desc);
    }

    // ------------------------------------------------------------- fold --
    if (has("fold")) {
        const FoldSetup fw = makeFoldSetup(o, beam);
        const Track ref = runSegmentChains(
            "fold", segs, o, true, 1, step,
            [&](int n, const IntegrationOptions& io) { return foldSegments(fw, n, io); }, res.rows);
        res.references.push_back(
            "fold: Richardson extrapolation of the " + std::to_string(segs[nSeg - 2]) + "- and " +
            std::to_string(segs[nSeg - 1]) + "-segment tip locations in Ground (" +
            o.referenceIntegration.describe() + "; inner panel " + num(o.foldInnerSpan_m) +
            " m, root angle 0 -> " + num(o.foldRootAngle_rad) + " rad -> 0, fold torque " +
            num(o.foldTorque_N_m) + " sin(2 pi " + num(o.foldFrequency_Hz) +
            " t) N m); peak |w| in F " + num(peakAbs(ref.w)) + " m");
        auto run = [&](Fidelity fid, int m, bool direct) {
            const std::string model =
                fid == Fidelity::Rigid
                    ? "rigid"
                    : std::string(toString(fid)) + (direct ? " direct" : " FlexiblePlate");
            step("fold: " + model +
                 (fid == Fidelity::Rigid ? "" : ", " + std::to_string(m) + " modes"));
            CompareRow row;
            const Track h = timed(
                o.repeats,
                [&] { return direct ? foldDirect(fw, kane, fid, m) : foldWing(fw, kane, fid, m); },
                row.time_s);
            row.scenario = "fold";
            row.model = model;
            row.resolution = fid == Fidelity::Rigid ? "-" : std::to_string(m) + " modes";
            row.size = fid == Fidelity::Rigid ? 0 : m;
            row.dof = row.size + 1;  // the free fold hinge (the root is prescribed)
            measure(h, ref, true, row);
            if (!direct) row.note = row.note.empty() ? "FoldingWing" : "FoldingWing; " + row.note;
            res.rows.push_back(row);
        };
        run(Fidelity::Rigid, 0, false);
        forEachModeRun(modes, run);
        addRatios(res, "fold", o.targetError);
    }
    o.control.progress("compare-references", total, total, "done");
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
        row.flexiblePlateExcess =
            (std::abs(row.flexiblePlate_m) - std::abs(row.reference_m)) / std::abs(row.reference_m);
        const double x2 = row.deflectionOverSpan * row.deflectionOverSpan;
        if (std::isfinite(row.directExcess) && std::isfinite(row.flexiblePlateExcess)) {
            sxx += x2 * x2;
            sxy_fp += row.flexiblePlateExcess * x2;
            sxy_d += row.directExcess * x2;
        }
        res.rows.push_back(row);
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
    o.control.progress("limits", total, total, "done");
    return res;
}

void writeForeshorteningLimitsCsv(const ForeshorteningLimitsResult& r, const std::string& path) {
    std::ostringstream os;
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
    writeFileAtomically(path, j.dump(2) + "\n");
}

}  // namespace flexfold
