// The benchmark set of issue 24 (docs/integration.md, "The benchmark set"):
// every integration method of flexfold::integrationMethodNames() at
// accuracies 1e-2 ... 1e-8 (--accuracies) on seven models, in one process, one run:
//   flagship  examples/scenarios/fold-0-40-0.toml through the scenario runner
//             (frames off), the file's [integrator] settings with the method
//             and accuracy replaced; reference RK-Merson 1e-9 (the target's)
//   spinup    compare-references' Kane spin-up (its default options; nonlinear
//             FlexiblePlate, 4 modes; flexfold::runSpinup)
//   swing     compare-references' torque-driven swing (references/internal/SwingRun.h)
//   fold      compare-references' two-hinge fold, FoldingWing (references/internal/FoldRun.h)
//   lift      the tall driven closed-loop lift carrying a linear plate deck
//             (element/internal/LiftLinkage.h)
//   spinning  a free body spinning and tumbling with a damped nonlinear plate,
//             no external force: the drift of its angular momentum is printed
//   pendulum  the ten-link Ball-joint chain with a plate fin of
//             examples/ExampleComposePendulum.cpp (element/internal/PendulumChainFin.h)
// For each run: wall time (the least of --repeats; with repeats, 9 at least
// for a run under 0.1 s), steps, evaluations of the
// accelerations (SystemStepper::getNumRealizations: realize(Acceleration)
// plus generalized-alpha's fast-path evaluations; for swing and fold, whose
// builders count them, the whole System's realize(Acceleration) calls, without
// the fast path; the spin-up's builder gives none: -1), and the RMS
// and max error of the tip-deflection history at the reports against the
// model's reference (RK-Merson 1e-10 unless said), relative to the
// reference's peak |w|. Then the ratios of the targets, computed from
// this run (see printRatios). A method that refuses a model is printed with
// its reason; one that fails (at 1e-4 or tighter) or runs over --max-wall is
// printed as such and not run at tighter accuracies.
//
// --quick: accuracies 1e-4 and 1e-6, the runs shortened (flagship 1 s,
// spin-up 2 s, swing and fold 1 s, the rest 0.25 s), one repeat, --max-wall 5 s
// unless given (about a minute).
//
//   build/bench/BenchmarkSetBench [--quick] [--models a,b] [--methods a,b] [--accuracies a,b] [--repeats N]
//                                 [--max-wall S] [--csv FILE] [--plot FILE.png]
//   build/bench/BenchmarkSetBench --from-csv FILE [--models a,b] [--plot FILE.png]
// (--from-csv: no runs; the ratios and the plot of a CSV this program wrote.)
//
// Not a timed test: the figures are ratios measured in the same run.
#include "element/internal/LiftLinkage.h"
#include "element/internal/PendulumChainFin.h"
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/integration/SystemStepper.h"
#include "flexfold/references/CompareReferences.h"
#include "flexfold/references/KaneSpinup.h"
#include "flexfold/util/AtomicWrite.h"
#include "flexfold/util/Gnuplot.h"
#include "flexfold/wing/FoldingWing.h"
#include "flexfold/wing/Scenario.h"
#include "references/internal/FoldRun.h"
#include "references/internal/SwingRun.h"

#include "SimTKsimbody.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace SimTK;
using flexfold::IntegrationOptions;
using flexfold::SystemStepper;
namespace fi = flexfold::internal;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// The outcome of one run.
struct Run {
    std::string status = "ok";  // ok, failed, refused, timeout, skipped, reference
    std::string why;
    double wall = 0;
    long steps = -1, realizations = -1;
    std::vector<double> t, w;  // the tip deflection at the reports
    double momentumDrift = kNaN;
    double rms = kNaN, max = kNaN;  // relative to the reference's peak
};

// The wall-time budget of one run [s] (--max-wall).
double gMaxWall = 120;
bool gMaxWallGiven = false;

std::string firstLine(const std::exception& e) {
    std::string why = e.what();
    why = why.substr(0, std::min<size_t>(why.find('\n'), 160));
    return why;
}

// Records the tip deflection at every report.
class TipReporter : public PeriodicEventReporter {
public:
    TipReporter(double dt, std::function<double(const State&)> tip, Run* r)
        : PeriodicEventReporter(dt), tip_(std::move(tip)), r_(r) {}
    void handleEvent(const State& s) const override {
        r_->t.push_back(s.getTime());
        r_->w.push_back(tip_(s));
    }

private:
    std::function<double(const State&)> tip_;
    Run* r_;
};

// Steps `system` from s to T; times it; stops at the wall budget.
void integrate(const MultibodySystem& system, const State& s, double T,
               const IntegrationOptions& io, Run& out) {
    const auto c0 = std::chrono::steady_clock::now();
    auto wall = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
    };
    std::unique_ptr<SystemStepper> st;
    try {
        st = std::make_unique<SystemStepper>(system, io);
        st->setInternalStepLimit(100);
        st->initialize(s);
    } catch (const std::invalid_argument& e) {
        out.status = "refused";
        out.why = firstLine(e);
        return;
    } catch (const std::exception& e) {
        out.status = "failed";
        out.why = firstLine(e);
        return;
    }
    try {
        while (st->getTime() < T * (1 - 1e-12) && !st->isSimulationOver()) {
            st->stepTo(T);
            if (wall() > gMaxWall) {
                out.status = "timeout";
                char b[96];
                std::snprintf(b, sizeof b, "over --max-wall %g s at t = %.4g s", gMaxWall,
                              st->getTime());
                out.why = b;
                break;
            }
        }
        if (out.status == "ok" && st->isSimulationOver()) {
            out.status = "failed";
            out.why = st->getTerminationReason();
        }
    } catch (const std::exception& e) {
        out.status = "failed";
        out.why = firstLine(e);
    }
    out.wall = wall();
    out.steps = st->getNumStepsTaken();
    out.realizations = st->getNumRealizations();
}

// Runs f, mapping a refusal (std::invalid_argument) and other errors.
template <class F>
Run guarded(F f) {
    Run r;
    try {
        f(r);
    } catch (const std::invalid_argument& e) {
        r.status = "refused";
        r.why = firstLine(e);
    } catch (const std::exception& e) {
        r.status = "failed";
        r.why = firstLine(e);
    }
    return r;
}

bool gQuick = false;

flexfold::CompareReferencesOptions compareOptions() {
    flexfold::CompareReferencesOptions o;  // compare-references' defaults
    if (gQuick) {
        o.spinupDuration_s = 2;
        o.swingDuration_s = 1;
        o.foldDuration_s = 1;
    }
    return o;
}

// ------------------------------------------------------------ the models --

double flagshipDuration() {
    return gQuick ? 1.0 : 8.0;  // the file's 8 s; --quick: its first second
}

Run runFlagship(const IntegrationOptions& io) {
    flexfold::ScenarioSpec spec = flexfold::loadScenarioFile(
        std::string(FLEXFOLD_SOURCE_DIR) + "/examples/scenarios/fold-0-40-0.toml");
    spec.frames.enabled = false;
    spec.duration_s = flagshipDuration();
    IntegrationOptions use = spec.integration;  // the file's settings ...
    use.method = io.method;                     // ... with the method and accuracy replaced
    use.accuracy = io.accuracy;
    spec.integration = use;  // the runner's constraint check follows the accuracy
    return guarded([&](Run& r) {
        flexfold::ScenarioRun run(spec);
        const flexfold::FoldingWing* wing = &run.getWing();
        run.updSystem().addEventReporter(new TipReporter(
            spec.reportInterval_s, [wing](const State& s) { return wing->calcTipDeflection(s); },
            &r));
        const State s0 = run.getInitialState();
        integrate(run.getSystem(), s0, spec.duration_s, use, r);
    });
}

Run runSpinupModel(const IntegrationOptions& io) {
    const flexfold::CompareReferencesOptions c = compareOptions();
    flexfold::SpinupOptions so;
    so.profile.finalRate_rad_s = c.spinupFinalRate_rad_s;
    so.profile.spinupTime_s = c.spinupTime_s;
    so.duration_s = c.spinupDuration_s;
    so.reportInterval_s = c.reportInterval_s;
    so.fidelity = flexfold::Fidelity::Nonlinear;
    so.numModes = 4;
    so.integration = io;
    return guarded([&](Run& r) {
        const auto c0 = std::chrono::steady_clock::now();
        const flexfold::SpinupResult res = flexfold::runSpinup(so);
        r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
        r.steps = res.numSteps;
        if (res.diverged || res.interrupted) {
            r.status = "failed";
            r.why = res.stopReason;
        }
        for (const flexfold::SpinupSample& smp : res.history) {
            r.t.push_back(smp.t_s);
            r.w.push_back(smp.tipDeflection_m);
        }
    });
}

Run fromTrack(const fi::Track& h, Run& r) {
    r.wall = h.stepping_s;
    r.steps = h.steps;
    r.realizations = h.realizations;
    r.t = h.t;
    r.w = h.w;
    if (h.diverged) {
        r.status = "failed";
        r.why = h.note;
    }
    return r;
}

const std::shared_ptr<const flexfold::PlateModel>& kaneModel() {
    static const std::shared_ptr<const flexfold::PlateModel> m =
        flexfold::KaneBeam().makePlateModel();
    return m;
}

Run runSwingModel(const IntegrationOptions& io) {
    const flexfold::CompareReferencesOptions c = compareOptions();
    const fi::SwingSetup w{flexfold::KaneBeam(),
                           c.swingTorque_N_m,
                           c.swingFrequency_Hz,
                           c.swingDuration_s,
                           c.reportInterval_s,
                           c.accuracy,
                           io};
    return guarded([&](Run& r) {
        fromTrack(fi::swingFlexiblePlate(w, kaneModel(), flexfold::Fidelity::Nonlinear, 4), r);
    });
}

Run runFoldModel(const IntegrationOptions& io) {
    flexfold::CompareReferencesOptions c = compareOptions();
    c.integration = io;
    const fi::FoldSetup f = fi::makeFoldSetup(c, flexfold::KaneBeam());
    return guarded([&](Run& r) {
        fromTrack(fi::foldWing(f, kaneModel(), flexfold::Fidelity::Nonlinear, 4), r);
    });
}

double liftDuration() {
    return gQuick ? 0.25 : 2.0;
}

Run runLift(const IntegrationOptions& io) {
    return guarded([&](Run& r) {
        fi::LiftLinkage lift;
        const flexfold::FlexiblePlate* plate = lift.plate.get();
        const double x = lift.tipX, y = lift.tipY;
        lift.system.addEventReporter(new TipReporter(
            0.01, [plate, x, y](const State& s) { return plate->calcDeflection(s, x, y); }, &r));
        const State s = lift.initial();
        integrate(lift.system, s, liftDuration(), io, r);
    });
}

double spinningDuration() {
    return gQuick ? 0.25 : 2.0;
}

// A 2 kg body (inertia 0.02, 0.01, 0.025 kg m^2) on a Free mobilizer, no
// gravity, with a nonlinear plate (0.4 x 0.3 m, 2 mm, 4 modes, 2 % modal
// damping) clamped to it, spinning at (0.7, -1.1, 2.3) rad/s and drifting,
// the plate started bent. The angular momentum about Ground's origin is a
// constant of the motion; the largest |H - H0| / |H0| over the reports is
// the run's momentum drift.
Run runSpinning(const IntegrationOptions& io) {
    return guarded([&](Run& r) {
        MultibodySystem system;
        SimbodyMatterSubsystem matter(system);
        GeneralForceSubsystem forces(system);
        MobilizedBody::Free body(
            matter.Ground(), Transform(),
            Body::Rigid(MassProperties(2.0, Vec3(0), Inertia(0.02, 0.01, 0.025))), Transform());
        const flexfold::Planform pf = flexfold::Planform::rectangle(0.4, 0.3);
        flexfold::PlateModelOptions pmo;
        pmo.spanwiseFunctions = 4;
        pmo.chordwiseFunctions = 3;
        const auto model =
            std::make_shared<const flexfold::PlateModel>(pf, flexfold::Material(), pmo);
        flexfold::FlexiblePlateOptions po;
        po.fidelity = flexfold::Fidelity::Nonlinear;
        po.numModes = 4;
        po.dampingRatio = {0.02};
        flexfold::FlexiblePlate plate(forces, body, model, po);
        const double x = pf.span_m, y = pf.leadingEdgeY(pf.span_m) + 0.5 * pf.tipChord();
        struct Momentum {
            Vec3 H0;
            bool set = false;
            double drift = 0;
        };
        auto mom = std::make_shared<Momentum>();
        const MultibodySystem* sys = &system;
        const SimbodyMatterSubsystem* mat = &matter;
        system.addEventReporter(new TipReporter(
            0.01,
            [&plate, x, y, mom, sys, mat](const State& s) {
                sys->realize(s, Stage::Velocity);
                const Vec3 H = mat->calcSystemMomentumAboutGroundOrigin(s)[0];
                if (!mom->set) {
                    mom->H0 = H;
                    mom->set = true;
                }
                mom->drift = std::max(mom->drift, (H - mom->H0).norm() / mom->H0.norm());
                return plate.calcDeflection(s, x, y);
            },
            &r));
        State s = system.realizeTopology();
        system.realize(s, Stage::Model);
        Vector eta(4, 0.0);
        eta[0] = 0.02 * std::sqrt(model->getMass_kg()) * 0.4;
        eta[2] = -0.5 * eta[0];
        plate.setModalAmplitudes(s, eta);
        body.setUToFitAngularVelocity(s, Vec3(0.7, -1.1, 2.3));
        body.setUToFitLinearVelocity(s, Vec3(0.1, 0.2, -0.3));
        system.realize(s, Stage::Velocity);
        mom->H0 = matter.calcSystemMomentumAboutGroundOrigin(s)[0];
        mom->set = true;
        integrate(system, s, spinningDuration(), io, r);
        r.momentumDrift = mom->drift;
    });
}

double pendulumDuration() {
    return gQuick ? 0.25 : 2.0;
}

Run runPendulum(const IntegrationOptions& io) {
    return guarded([&](Run& r) {
        fi::PendulumChainFin chain;
        const flexfold::FlexiblePlate* fin = chain.fin.get();
        const double x = chain.tipX, y = chain.tipY;
        chain.system.addEventReporter(new TipReporter(
            0.01, [fin, x, y](const State& s) { return fin->calcDeflection(s, x, y); }, &r));
        const State s = chain.initial();
        integrate(chain.system, s, pendulumDuration(), io, r);
    });
}

struct Model {
    std::string name;
    double referenceAccuracy;
    std::function<double()> simulated;  // [s]
    std::function<Run(const IntegrationOptions&)> run;
};

const std::vector<Model>& models() {
    static const std::vector<Model> m = {
        {"flagship", 1e-9, flagshipDuration, runFlagship},
        {"spinup", 1e-10, [] { return compareOptions().spinupDuration_s; }, runSpinupModel},
        {"swing", 1e-10, [] { return compareOptions().swingDuration_s; }, runSwingModel},
        {"fold", 1e-10, [] { return compareOptions().foldDuration_s; }, runFoldModel},
        {"lift", 1e-10, liftDuration, runLift},
        {"spinning", 1e-10, spinningDuration, runSpinning},
        {"pendulum", 1e-10, pendulumDuration, runPendulum},
    };
    return m;
}

void measureErrors(Run& r, const Run& ref) {
    double peak = 0;
    for (double w : ref.w) peak = std::max(peak, std::abs(w));
    if (r.w.size() != ref.w.size() || ref.w.empty() || !(peak > 0)) {
        r.rms = r.max = kNaN;
        if (r.status == "ok") {
            r.status = "failed";
            r.why = "reports " + std::to_string(r.w.size()) + " != reference's " +
                    std::to_string(ref.w.size());
        }
        return;
    }
    double s = 0, mx = 0;
    for (size_t i = 0; i < r.w.size(); ++i) {
        const double d = r.w[i] - ref.w[i];
        s += d * d;
        mx = std::max(mx, std::abs(d));
    }
    r.rms = std::sqrt(s / double(r.w.size())) / peak;
    r.max = mx / peak;
}

// ---------------------------------------------------------------- ratios --

struct Point {
    double accuracy, wall, err;
};

// The wall time method `pts` needs for an error of at most e: the fastest of
// its runs with err <= e, and the log-log interpolation of wall time against
// error between consecutive accuracies whose errors bracket e. Infinity when
// no run reaches e.
double timeAtError(const std::vector<Point>& pts, double e) {
    double best = INFINITY;
    for (const Point& p : pts)
        if (p.err <= e) best = std::min(best, p.wall);
    for (size_t i = 0; i + 1 < pts.size(); ++i) {
        const Point &a = pts[i], &b = pts[i + 1];
        const double lo = std::min(a.err, b.err), hi = std::max(a.err, b.err);
        if (!(lo < e && e < hi) || !(lo > 0)) continue;
        const double f = (std::log(e) - std::log(a.err)) / (std::log(b.err) - std::log(a.err));
        best =
            std::min(best, std::exp(std::log(a.wall) + f * (std::log(b.wall) - std::log(a.wall))));
    }
    return best;
}

struct Entry {
    std::string model, method;
    double accuracy;
    Run run;
    double simulated;
};

void printRatios(const std::vector<Entry>& rows, const std::vector<std::string>& modelNames) {
    std::printf("\n== Ratios (from this run) ==\n");
    std::printf(
        "Time at equal error: a method's wall time for an RMS error of at most E (the fastest of "
        "its runs reaching E, or log-log interpolation between consecutive accuracies).\n");
    const std::vector<double> levels = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6};
    for (const std::string& m : modelNames) {
        std::map<std::string, std::vector<Point>> curves;
        std::vector<std::string> order;
        for (const Entry& r : rows) {
            if (r.model != m || r.run.status == "reference") continue;
            if (!curves.count(r.method)) order.push_back(r.method);
            auto& c = curves[r.method];
            if (r.run.status == "ok" && std::isfinite(r.run.rms))
                c.push_back({r.accuracy, r.run.wall, r.run.rms});
        }
        std::printf("%s:\n", m.c_str());
        double worstAuto = 0;
        bool anyAuto = false;
        for (double E : levels) {
            std::string best;
            double tBest = INFINITY;
            for (const std::string& meth : order) {
                if (meth == "auto") continue;
                const double t = timeAtError(curves[meth], E);
                if (t < tBest) {
                    tBest = t;
                    best = meth;
                }
            }
            if (!std::isfinite(tBest)) {
                std::printf("  RMS error %.0e of the peak: no fixed method reached it\n", E);
                continue;
            }
            std::printf("  RMS error %.0e of the peak: best fixed %s %.4g s;", E, best.c_str(),
                        tBest);
            for (const std::string& meth : order) {
                if (meth == best) continue;
                const double t = timeAtError(curves[meth], E);
                if (std::isfinite(t))
                    std::printf(" %s %.3gx", meth.c_str(), t / tBest);
                else
                    std::printf(" %s -", meth.c_str());
                if (meth == "auto" && std::isfinite(t)) {
                    anyAuto = true;
                    worstAuto = std::max(worstAuto, t / tBest);
                }
            }
            std::printf("\n");
        }
        if (curves.count("auto"))
            std::printf("  auto / best fixed at equal error: worst %s (target <= 1.3)\n",
                        anyAuto ? std::to_string(worstAuto).c_str() : "n/a");
    }
    // The flagship's target: 50x real time within 0.05 % RMS of its peak
    // against RK-Merson 1e-9.
    double bestRtf = 0;
    const Entry* bestRow = nullptr;
    for (const Entry& r : rows)
        if (r.model == "flagship" && r.run.status == "ok" && r.run.rms <= 5e-4 &&
            r.simulated / r.run.wall > bestRtf) {
            bestRtf = r.simulated / r.run.wall;
            bestRow = &r;
        }
    if (bestRow)
        std::printf(
            "flagship: best real-time factor within 0.05 %% RMS of the peak (vs RK-Merson 1e-9): "
            "%.1fx (%s at %.0e, RMS %.4f %%, %.3f s for %.3g s); target 50x\n",
            bestRtf, bestRow->method.c_str(), bestRow->accuracy, 100 * bestRow->run.rms,
            bestRow->run.wall, bestRow->simulated);
    else if (std::find(modelNames.begin(), modelNames.end(), "flagship") != modelNames.end())
        std::printf("flagship: no run within 0.05 %% RMS of the peak\n");
    for (const Entry& r : rows)
        if (r.model == "flagship" && r.run.status == "ok")
            std::printf("  flagship %-18s %.0e: %6.1fx real time, RMS %.4f %% of the peak\n",
                        r.method.c_str(), r.accuracy, r.simulated / r.run.wall, 100 * r.run.rms);
}

// ------------------------------------------------------------ the outputs --

std::string csvField(std::string s) {
    std::replace(s.begin(), s.end(), ',', ';');
    std::replace(s.begin(), s.end(), '"', '\'');
    std::replace(s.begin(), s.end(), '\n', ' ');
    return s;
}

std::string num(double v) {
    if (!std::isfinite(v)) return "nan";
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}

std::string makeCsv(const std::vector<Entry>& rows) {
    std::ostringstream os;
    os << "model,method,accuracy,status,wall_s,steps,realizations,rms_error,max_error,"
          "simulated_s,momentum_drift,note\n";
    for (const Entry& r : rows)
        os << r.model << ',' << r.method << ',' << num(r.accuracy) << ',' << r.run.status << ','
           << num(r.run.wall) << ',' << r.run.steps << ',' << r.run.realizations << ','
           << num(r.run.rms) << ',' << num(r.run.max) << ',' << num(r.simulated) << ','
           << num(r.run.momentumDrift) << ',' << csvField(r.run.why) << '\n';
    return os.str();
}

std::string blockName(const std::string& model, const std::string& method) {
    std::string n = "$d_" + model + "_" + method;
    for (size_t i = 2; i < n.size(); ++i)
        if (!std::isalnum(static_cast<unsigned char>(n[i]))) n[i] = '_';
    return n;
}

flexfold::PlotOutcome makePlot(const std::vector<Entry>& rows,
                               const std::vector<std::string>& modelNames, const std::string& png) {
    std::ostringstream g;
    // One data block per (model, method): wall time, RMS error [% of peak].
    std::map<std::string, std::vector<std::string>> methodsOf;
    for (const std::string& m : modelNames) {
        for (const Entry& r : rows) {
            if (r.model != m || r.run.status != "ok" || !(r.run.rms > 0)) continue;
            auto& v = methodsOf[m];
            if (std::find(v.begin(), v.end(), r.method) == v.end()) v.push_back(r.method);
        }
        for (const std::string& meth : methodsOf[m]) {
            g << blockName(m, meth) << " << EOD\n";
            for (const Entry& r : rows)
                if (r.model == m && r.method == meth && r.run.status == "ok" && r.run.rms > 0)
                    g << num(r.run.wall) << ' ' << num(100 * r.run.rms) << ' ' << num(r.accuracy)
                      << '\n';
            g << "EOD\n";
        }
    }
    // One colour per method, the same in every panel (the order of first
    // appearance in the rows, which is integrationMethodNames()'s).
    std::vector<std::string> allMethods;
    for (const Entry& r : rows)
        if (std::find(allMethods.begin(), allMethods.end(), r.method) == allMethods.end())
            allMethods.push_back(r.method);
    auto colour = [&](const std::string& meth) {
        return int(std::find(allMethods.begin(), allMethods.end(), meth) - allMethods.begin()) + 1;
    };
    const int n = int(modelNames.size());
    const int cols = n <= 3 ? n : (n <= 4 ? 2 : (n <= 6 ? 3 : 4));
    const int lines = (n + cols - 1) / cols;
    g << "set multiplot layout " << lines << "," << cols
      << " title 'flexfold benchmark set: tip RMS error against wall time'\n"
      << "set logscale xy\nset grid\nset key top right font ',8'\nset format y '%g'\n"
      << "set xlabel 'wall time [s]'\nset ylabel 'RMS error, % of peak'\n";
    for (const std::string& m : modelNames) {
        g << "set title " << flexfold::gnuplotQuote(m) << "\n";
        const auto& meths = methodsOf[m];
        if (meths.empty()) {
            g << "set label 1 'no successful run' at graph 0.3, 0.5\nplot [1:10][1:10] NaN "
                 "notitle\nunset label 1\n";
            continue;
        }
        g << "plot ";
        for (size_t i = 0; i < meths.size(); ++i)
            g << (i ? ", " : "") << blockName(m, meths[i]) << " using 1:2 with linespoints lt "
              << colour(meths[i]) << " pt 7 ps 0.6 title " << flexfold::gnuplotQuote(meths[i]);
        g << "\n";
    }
    g << "unset multiplot\n";
    return flexfold::plotWithGnuplot(g.str(), png, 380 * cols, 330 * lines + 40);
}

// The rows of a CSV this program wrote (--from-csv); throws naming the file
// and line of a malformed row.
std::vector<Entry> readCsv(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read " + path);
    std::string line;
    std::getline(in, line);
    std::vector<Entry> rows;
    int n = 1;
    auto number = [&](const std::string& v) {
        if (v == "nan") return kNaN;
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (end == v.c_str() || *end)
            throw std::runtime_error(path + ":" + std::to_string(n) + ": '" + v +
                                     "' is not a number");
        return x;
    };
    while (std::getline(in, line)) {
        ++n;
        if (line.empty()) continue;
        std::vector<std::string> f;
        std::stringstream ss(line);
        std::string e;
        while (std::getline(ss, e, ',')) f.push_back(e);
        if (line.back() == ',') f.push_back("");
        if (f.size() != 12)
            throw std::runtime_error(path + ":" + std::to_string(n) + ": " +
                                     std::to_string(f.size()) + " fields, not 12");
        Entry r;
        r.model = f[0];
        r.method = f[1];
        r.accuracy = number(f[2]);
        r.run.status = f[3];
        r.run.wall = number(f[4]);
        r.run.steps = long(number(f[5]));
        r.run.realizations = long(number(f[6]));
        r.run.rms = number(f[7]);
        r.run.max = number(f[8]);
        r.simulated = number(f[9]);
        r.run.momentumDrift = number(f[10]);
        r.run.why = f[11];
        rows.push_back(r);
    }
    return rows;
}

[[noreturn]] void usage(const char* argv0, const std::string& why) {
    std::fprintf(stderr,
                 "error: %s\nusage: %s [--quick] [--models a,b] [--methods a,b] [--accuracies a,b] [--repeats N] "
                 "[--max-wall S] [--csv FILE] [--plot FILE.png] [--from-csv FILE]\n",
                 why.c_str(), argv0);
    std::exit(2);
}

std::vector<std::string> splitList(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string e;
    while (std::getline(ss, e, ','))
        if (!e.empty()) out.push_back(e);
    return out;
}

std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& e : v) s += (s.empty() ? "" : ", ") + e;
    return s;
}

}  // namespace

int main(int argc, char** argv) {
    int repeats = 3;
    std::string csv, png, modelList, methodList, fromCsv, accuracyList;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) usage(argv[0], a + " needs a value");
            return argv[++i];
        };
        if (a == "--quick")
            gQuick = true;
        else if (a == "--models")
            modelList = value();
        else if (a == "--methods")
            methodList = value();
        else if (a == "--accuracies")
            accuracyList = value();
        else if (a == "--csv")
            csv = value();
        else if (a == "--plot")
            png = value();
        else if (a == "--from-csv")
            fromCsv = value();
        else if (a == "--repeats") {
            const std::string v = value();
            char* end = nullptr;
            const long n = std::strtol(v.c_str(), &end, 10);
            if (end == v.c_str() || *end || n < 1 || n > 50)
                usage(argv[0], "--repeats " + v + " is not an integer in [1, 50]");
            repeats = int(n);
        } else if (a == "--max-wall") {
            const std::string v = value();
            char* end = nullptr;
            const double s = std::strtod(v.c_str(), &end);
            if (end == v.c_str() || *end || !(s > 0 && s <= 1e5))
                usage(argv[0], "--max-wall " + v + " s is outside (0, 1e5]");
            gMaxWall = s;
            gMaxWallGiven = true;
        } else
            usage(argv[0], "unknown option '" + a + "'");
    }
    std::vector<std::string> modelNames, allModels;
    for (const Model& m : models()) allModels.push_back(m.name);
    modelNames = modelList.empty() ? allModels : splitList(modelList);
    for (const std::string& m : modelNames)
        if (std::find(allModels.begin(), allModels.end(), m) == allModels.end())
            usage(argv[0], "--models: '" + m + "' is not one of " + joined(allModels));
    const std::vector<std::string>& allMethods = flexfold::integrationMethodNames();
    const std::vector<std::string> methods =
        methodList.empty() ? allMethods : splitList(methodList);
    for (const std::string& m : methods)
        if (std::find(allMethods.begin(), allMethods.end(), m) == allMethods.end())
            usage(argv[0], "--methods: '" + m + "' is not one of " + joined(allMethods));
    std::vector<double> accuracies =
        gQuick ? std::vector<double>{1e-4, 1e-6}
               : std::vector<double>{1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8};
    if (!accuracyList.empty()) {
        accuracies.clear();
        for (const std::string& v : splitList(accuracyList)) {
            char* end = nullptr;
            const double x = std::strtod(v.c_str(), &end);
            if (end == v.c_str() || *end || !(x >= 1e-14 && x <= 1))
                usage(argv[0], "--accuracies: '" + v + "' is not a number in [1e-14, 1]");
            accuracies.push_back(x);
        }
        std::sort(accuracies.begin(), accuracies.end(), std::greater<double>());
    }
    if (gQuick) repeats = std::min(repeats, 1);
    if (gQuick && !gMaxWallGiven) gMaxWall = 5;

    if (!fromCsv.empty()) {
        // No runs: the ratios and the plot of an earlier run's CSV.
        std::vector<Entry> rows;
        try {
            rows = readCsv(fromCsv);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "error: %s\n", e.what());
            return 1;
        }
        std::vector<std::string> present;
        for (const std::string& m : modelNames)
            for (const Entry& r : rows)
                if (r.model == m) {
                    present.push_back(m);
                    break;
                }
        printRatios(rows, present);
        if (!png.empty()) {
            const flexfold::PlotOutcome p = makePlot(rows, present, png);
            std::printf("plot: %s\n", p.message.c_str());
            if (!p.written) return 1;
        }
        return 0;
    }
    const int total = int(modelNames.size() * (1 + methods.size() * accuracies.size()));
    int done = 0;
    std::vector<Entry> rows;
    const auto start = std::chrono::steady_clock::now();
    std::printf("benchmark set%s: models %s; methods %s; accuracies", gQuick ? " (--quick)" : "",
                joined(modelNames).c_str(), joined(methods).c_str());
    for (double a : accuracies) std::printf(" %.0e", a);
    std::printf(
        "; wall time the least of %d run(s) (9 for a run under 0.1 s; a run over 2 s is not repeated); "
        "--max-wall %g s\n",
        repeats, gMaxWall);
    std::printf("%-9s %-18s %8s | %9s %8s %9s | %10s %10s | %s\n", "model", "method", "accuracy",
                "wall_s", "steps", "realize", "rms/peak", "max/peak", "note");
    auto progress = [&](const std::string& what) {
        ++done;
        const double el =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::fprintf(stderr, "[%d/%d, %.0f s] %s\n", done, total, el, what.c_str());
    };
    for (const Model& model : models()) {
        if (std::find(modelNames.begin(), modelNames.end(), model.name) == modelNames.end())
            continue;
        const double simulated = model.simulated();
        IntegrationOptions ro;
        ro.method = "rk-merson";
        ro.accuracy = model.referenceAccuracy;
        progress(model.name + " reference");
        Run ref = model.run(ro);
        const bool refOk = ref.status == "ok";
        ref.why = (refOk ? "reference" : "reference FAILED: " + ref.why);
        std::printf("%-9s %-18s %8.0e | %9.3f %8ld %9ld | %10s %10s | %s\n", model.name.c_str(),
                    "rk-merson", ro.accuracy, ref.wall, ref.steps, ref.realizations, "-", "-",
                    ref.why.c_str());
        std::fflush(stdout);
        if (refOk) ref.status = "reference";
        rows.push_back({model.name, "rk-merson", ro.accuracy, ref, simulated});
        for (const std::string& method : methods) {
            std::string stop;  // why the tighter accuracies are not run
            for (double acc : accuracies) {
                char what[96];
                std::snprintf(what, sizeof what, "%s %s %.0e", model.name.c_str(), method.c_str(),
                              acc);
                progress(what);
                Run o;
                if (!refOk) {
                    o.status = "skipped";
                    o.why = "no reference";
                } else if (!stop.empty()) {
                    o.status = "skipped";
                    o.why = stop;
                } else {
                    IntegrationOptions io = IntegrationOptions::forMethod(method);
                    io.accuracy = acc;
                    // With repeats, a run under 0.1 s is repeated 9 times at
                    // least: a 10 ms run's wall time varies by 30 % here.
                    std::vector<double> walls;
                    auto times = [&] {
                        return repeats > 1 && !walls.empty() && walls[0] < 0.1
                                   ? std::max(repeats, 9)
                                   : repeats;
                    };
                    for (int k = 0; k < times(); ++k) {
                        o = model.run(io);
                        walls.push_back(o.wall);
                        if (o.status != "ok" || o.wall > 2) break;
                    }
                    // The least of the repeats: the work is deterministic (the
                    // same steps every time) and a shared machine only adds
                    // to it, in bursts that a median of consecutive runs
                    // does not remove (1.5x seen here on whole models).
                    o.wall = *std::min_element(walls.begin(), walls.end());
                    if (o.status == "ok") measureErrors(o, ref);
                    char b[160];
                    if (o.status == "refused")
                        stop = "refused at " + num(acc);
                    else if (o.status != "ok" && acc <= 1e-4) {
                        // (a failure at a looser accuracy, 1e-2 or 1e-3, is
                        // the method's limit there, not a reason to skip 1e-4)
                        std::snprintf(b, sizeof b, "%s at %.0e", o.status.c_str(), acc);
                        stop = b;
                    } else if (o.wall > gMaxWall) {
                        std::snprintf(b, sizeof b, "the run at %.0e took %.3g s > --max-wall", acc,
                                      o.wall);
                        stop = b;
                    }
                }
                std::string note = o.status == "ok" ? "" : o.status + ": " + o.why;
                if (std::isfinite(o.momentumDrift)) {
                    char b[64];
                    std::snprintf(b, sizeof b, "%sangular momentum drift %.2e",
                                  note.empty() ? "" : "; ", o.momentumDrift);
                    note += b;
                }
                std::printf("%-9s %-18s %8.0e | %9.3f %8ld %9ld | %9.4f%% %9.4f%% | %s\n",
                            model.name.c_str(), method.c_str(), acc, o.wall, o.steps,
                            o.realizations, 100 * o.rms, 100 * o.max, note.c_str());
                std::fflush(stdout);
                rows.push_back({model.name, method, acc, o, simulated});
            }
        }
        if (!csv.empty()) flexfold::writeFileAtomically(csv, makeCsv(rows));  // so far
    }
    printRatios(rows, modelNames);
    if (!csv.empty()) {
        flexfold::writeFileAtomically(csv, makeCsv(rows));
        std::printf("wrote %s\n", csv.c_str());
    }
    if (!png.empty()) {
        const flexfold::PlotOutcome p = makePlot(rows, modelNames, png);
        std::printf("plot: %s\n", p.message.c_str());
        if (!p.written) return 1;
    }
    return 0;
}
