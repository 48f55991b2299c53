// Accuracy against cost of every integration choice, in one process, on the
// three time-history runs users wait for:
//   fold    the flagship scenario (examples/scenarios/fold-0-40-0.toml,
//           frames off; the scenario runner's own sampling reporter active)
//   spinup  the Kane-Ryan-Banerjee spin-up, Omega_s = 6 rad/s, 20 s, 4 modes
//   swing   the torque-driven swing of compare-references (120 N m,
//           0.25 Hz, 5 s, 3 modes; its builder, references/internal/SwingRun.h)
// all nonlinear FlexiblePlate. For each choice (RK-Merson, RK3, CPodes,
// generalized-alpha at several rho_inf) and accuracy it prints wall time
// (median of --repeats runs), steps, realize(Acceleration) calls of the whole
// System, and the error of the tip history against an RK-Merson 1e-9 run:
// RMS and max over the reports (every 0.01 s), divided by the reference's
// peak |w_tip|. A choice that fails is printed as failed.
//
//   build/bench/IntegrationBench [--repeats N] [--csv FILE] [--cases fold,spinup,swing]
//                                [--quick] [--choices METHOD@ACC,...] [--lift-duration T]
// Cases also: lift (the closed-loop lift of src/element/internal/LiftLinkage.h,
// --lift-duration s, default 1) and flagship (the fold with its file's
// [integrator], steps ended at the reports). --choices replaces the list of
// choices (rho_inf 0.8; "generalized-alpha-full": every evaluation a
// realize(Acceleration)).
//
// Not a timed test: the figures are ratios measured in the same run.
#include "element/internal/LiftLinkage.h"
#include "element/internal/SpinHub.h"
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/integration/SystemStepper.h"
#include "flexfold/references/KaneSpinup.h"
#include "flexfold/wing/FoldingWing.h"
#include "flexfold/wing/Scenario.h"
#include "references/internal/SpinupRun.h"
#include "references/internal/SwingRun.h"

#include "SimTKsimbody.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

using namespace SimTK;
using flexfold::IntegrationOptions;
using flexfold::SystemStepper;

namespace {

struct History {
    std::vector<double> t, w;
};

// Records w_tip at every report.
class TipReporter : public PeriodicEventReporter {
public:
    TipReporter(double dt, std::function<double(const State&)> tip, History* h)
        : PeriodicEventReporter(dt), tip_(std::move(tip)), h_(h) {}
    void handleEvent(const State& s) const override {
        h_->t.push_back(s.getTime());
        h_->w.push_back(tip_(s));
    }

private:
    std::function<double(const State&)> tip_;
    History* h_;
};

struct Outcome {
    bool ok = false;
    std::string why;
    double wall = 0;
    long steps = 0, realizations = 0;
    History h;
};

// The first line of an exception's message, at most 120 characters.
std::string firstLine(const std::exception& e) {
    const std::string why = e.what();
    return why.substr(0, std::min<size_t>(why.find('\n'), 120));
}

// Advances system from s to T with the stepper; times it.
void integrate(const MultibodySystem& system, const State& s, double T,
               const IntegrationOptions& io, Outcome& out) {
    SystemStepper st(system, io);
    const int before = system.getNumRealizationsOfThisStage(Stage::Acceleration);
    const auto c0 = std::chrono::steady_clock::now();
    try {
        st.initialize(s);
        while (st.getTime() < T * (1 - 1e-12) && !st.isSimulationOver()) st.stepTo(T);
        out.ok = !st.isSimulationOver();
        if (!out.ok) out.why = st.getTerminationReason();
    } catch (const std::exception& e) {
        out.ok = false;
        out.why = firstLine(e);
    }
    out.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
    out.steps = st.getNumStepsTaken();
    out.realizations = system.getNumRealizationsOfThisStage(Stage::Acceleration) - before;
}

// The source tree (FLEXFOLD_SOURCE_DIR, set by bench/CMakeLists.txt).
std::string sourceDir() {
    return FLEXFOLD_SOURCE_DIR;
}

Outcome runFold(const IntegrationOptions& io) {
    flexfold::ScenarioSpec spec =
        flexfold::loadScenarioFile(sourceDir() + "/examples/scenarios/fold-0-40-0.toml");
    spec.frames.enabled = false;
    flexfold::ScenarioRun run(spec);
    Outcome out;
    const flexfold::FoldingWing* wing = &run.getWing();
    run.updSystem().addEventReporter(new TipReporter(
        spec.reportInterval_s, [wing](const State& s) { return wing->calcTipDeflection(s); },
        &out.h));
    const State s0 = run.getInitialState();
    integrate(run.getSystem(), s0, spec.duration_s, io, out);
    return out;
}

Outcome runSpinup(const IntegrationOptions& io) {
    flexfold::SpinupOptions o;
    o.profile.finalRate_rad_s = 6;
    o.numModes = 4;
    const auto model = o.beam.makePlateModel();
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Pin hub = flexfold::internal::makeHub(matter, Vec3(0, -1, 0));
    flexfold::FlexiblePlateOptions po;
    po.fidelity = flexfold::Fidelity::Nonlinear;
    po.numModes = o.numModes;
    flexfold::FlexiblePlate plate(forces, hub, model, po);
    Motion::Custom(hub, new flexfold::internal::PrescribedSpinupMotion(o.profile));
    Outcome out;
    const double L = o.beam.length_m, y = 0.5 * o.beam.chord_m;
    system.addEventReporter(new TipReporter(
        o.reportInterval_s,
        [&plate, L, y](const State& s) { return plate.calcDeflection(s, L, y); }, &out.h));
    State s = system.realizeTopology();
    integrate(system, s, o.duration_s, io, out);
    return out;
}

// The closed-loop lift (src/element/internal/LiftLinkage.h): a parallelogram
// of 2.5 m bars driven by a Motion, the deck sweeping metres, a linear plate
// with 4 modes on it; the tip deflection in the plate frame, every 0.01 s.
double gLiftDuration = 1.0;
Outcome runLift(const IntegrationOptions& io) {
    flexfold::internal::LiftLinkage lift;
    Outcome out;
    const flexfold::FlexiblePlate* plate = lift.plate.get();
    const double x = lift.tipX, y = lift.tipY;
    lift.system.addEventReporter(new TipReporter(
        0.01, [plate, x, y](const State& s) { return plate->calcDeflection(s, x, y); }, &out.h));
    const State s = lift.initial();
    integrate(lift.system, s, gLiftDuration, io, out);
    return out;
}

// Four nonlinear plates (0.2 x 0.4 m, 2 mm, 6 modes) each on its own Pin
// from Ground, released from 0.3-0.45 rad under gravity, 1 s: 24
// foreshortening equations, the case the fast accelerations are for; the
// first plate's tip deflection.
Outcome runPins(const IntegrationOptions& io) {
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    Force::UniformGravity(forces, matter, Vec3(0, 0, -9.81));
    flexfold::PlateModelOptions pmo;
    pmo.basis = flexfold::BasisKind::Polynomial;
    pmo.spanwiseFunctions = 6;
    pmo.chordwiseFunctions = 5;
    const auto model = std::make_shared<const flexfold::PlateModel>(
        flexfold::Planform::rectangle(0.2, 0.4), flexfold::Material(), pmo);
    flexfold::FlexiblePlateOptions po;
    po.fidelity = flexfold::Fidelity::Nonlinear;
    po.numModes = 6;
    std::vector<MobilizedBody::Pin> pins;
    std::vector<std::unique_ptr<flexfold::FlexiblePlate>> plates;
    const Rotation R_x(UnitVec3(1, 0, 0), ZAxis);
    for (int i = 0; i < 4; ++i) {
        pins.emplace_back(matter.Ground(), Transform(R_x, Vec3(0, 0.5 * i, 0)),
                          Body::Rigid(MassProperties(0.1, Vec3(0), Inertia(1e-4))), Transform(R_x));
        plates.push_back(std::make_unique<flexfold::FlexiblePlate>(forces, pins.back(), model, po));
    }
    Outcome out;
    const flexfold::FlexiblePlate* p0 = plates.front().get();
    system.addEventReporter(new TipReporter(
        0.01, [p0](const State& s) { return p0->calcDeflection(s, 0.2, 0.2); }, &out.h));
    State s = system.realizeTopology();
    for (int i = 0; i < 4; ++i) pins[size_t(i)].setQ(s, 0.3 + 0.05 * i);
    integrate(system, s, 1.0, io, out);
    return out;
}

// The flagship as its scenario file integrates it (the file's [integrator]:
// generalized-alpha 1e-7, steps ended at the reports); io.accuracy replaces
// the file's only for another method.
Outcome runFlagship(const IntegrationOptions& io) {
    flexfold::ScenarioSpec spec =
        flexfold::loadScenarioFile(sourceDir() + "/examples/scenarios/fold-0-40-0.toml");
    IntegrationOptions use = io;
    if (io.method == "generalized-alpha") {
        use = spec.integration;
        use.accuracy = io.accuracy;
        use.fastAccelerations = io.fastAccelerations;
    }
    return runFold(use);
}

// The swing of compare-references, run by its own builder; the wall time is
// that of the stepping.
Outcome runSwing(const IntegrationOptions& io) {
    namespace fi = flexfold::internal;
    const fi::SwingSetup w{flexfold::KaneBeam(), 120, 0.25, 5.0, 0.01, 1e-6, io};
    Outcome out;
    try {
        const fi::Track h =
            fi::swingFlexiblePlate(w, w.beam.makePlateModel(), flexfold::Fidelity::Nonlinear, 3);
        out.ok = true;
        out.wall = h.stepping_s;
        out.steps = h.steps;
        out.realizations = h.realizations;
        out.h.t = h.t;
        out.h.w = h.w;
    } catch (const std::exception& e) {
        out.why = firstLine(e);
    }
    return out;
}

struct Choice {
    std::string method;
    double rho;
    std::vector<double> accuracies;
    std::string label() const {
        if (method != "generalized-alpha") return method.substr(0, 20);
        char b[48];
        std::snprintf(b, sizeof b, "gen-alpha rho %.2g", rho);
        return b;
    }
};

void errors(const History& h, const History& ref, double& rms, double& mx) {
    double peak = 0;
    for (double w : ref.w) peak = std::max(peak, std::abs(w));
    const size_t n = std::min(h.w.size(), ref.w.size());
    double s = 0;
    mx = 0;
    for (size_t i = 0; i < n; ++i) {
        const double d = h.w[i] - ref.w[i];
        s += d * d;
        mx = std::max(mx, std::abs(d));
    }
    rms = n ? std::sqrt(s / double(n)) / peak : NAN;
    mx = n ? mx / peak : NAN;
    if (h.w.size() != ref.w.size()) rms = mx = NAN;
}

}  // namespace

int main(int argc, char** argv) {
    int repeats = 1;
    std::string csv, cases = "fold,spinup,swing";
    bool quick = false;
    std::string choiceList;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc)
            repeats = std::max(1, std::atoi(argv[++i]));
        else if (!std::strcmp(argv[i], "--csv") && i + 1 < argc)
            csv = argv[++i];
        else if (!std::strcmp(argv[i], "--cases") && i + 1 < argc)
            cases = argv[++i];
        else if (!std::strcmp(argv[i], "--quick"))
            quick = true;
        else if (!std::strcmp(argv[i], "--choices") && i + 1 < argc)
            choiceList = argv[++i];
        else if (!std::strcmp(argv[i], "--lift-duration") && i + 1 < argc)
            gLiftDuration = std::atof(argv[++i]);
        else {
            std::fprintf(
                stderr,
                "usage: %s [--repeats N] [--csv FILE] [--cases fold,spinup,swing] [--quick]\n",
                argv[0]);
            return 2;
        }
    }
    std::vector<Choice> choices = {
        {"rk-merson", 0, {1e-4, 1e-6, 1e-8}},
        {"rk3", 0, {1e-4, 1e-6}},
        {"cpodes", 0, {1e-4, 1e-6}},
        {"generalized-alpha", 1.0, {1e-3, 1e-4, 1e-5}},
        {"generalized-alpha", 0.8, {1e-3, 1e-4, 1e-5, 1e-6}},
        {"generalized-alpha", 0.5, {1e-3, 1e-4, 1e-5}},
    };
    if (quick) choices = {{"rk-merson", 0, {1e-6}}, {"generalized-alpha", 0.8, {1e-4}}};
    if (!choiceList.empty()) {
        // METHOD@ACCURACY entries; "generalized-alpha-full" is generalized-alpha
        // with every evaluation a realize(Acceleration) (no fast accelerations).
        choices.clear();
        std::stringstream list(choiceList);
        std::string e;
        while (std::getline(list, e, ',')) {
            const size_t at = e.find('@');
            const std::string m = e.substr(0, at);
            const double acc = at == std::string::npos ? 1e-6 : std::atof(e.c_str() + at + 1);
            choices.push_back({m, 0.8, {acc}});
        }
    }
    struct Case {
        std::string name;
        std::function<Outcome(const IntegrationOptions&)> run;
    };
    std::vector<Case> all = {{"fold", runFold},
                             {"spinup", runSpinup},
                             {"swing", runSwing},
                             {"lift", runLift},
                             {"pins", runPins},
                             {"flagship", runFlagship}};
    std::ofstream csvOut;
    if (!csv.empty()) {
        csvOut.open(csv);
        csvOut << "case,method,rho_inf,accuracy,ok,wall_s,steps,realizations,rms_error,max_error,"
                  "wall_ref_s\n";
    }
    std::printf("%-7s %-20s %8s | %8s %7s %9s %8s | %10s %10s | %s\n", "case", "method", "accuracy",
                "wall_s", "steps", "realize", "wall/ref", "rms/peak", "max/peak", "note");
    for (const Case& c : all) {
        if (cases.find(c.name) == std::string::npos) continue;
        IntegrationOptions ro;
        ro.method = "rk-merson";
        ro.accuracy = 1e-9;
        const Outcome ref = c.run(ro);
        std::printf("%-7s %-20s %8.0e | %8.3f %7ld %9ld %8s | %10s %10s | reference%s\n",
                    c.name.c_str(), "rk-merson", 1e-9, ref.wall, ref.steps, ref.realizations, "-",
                    "-", "-", ref.ok ? "" : (" FAILED: " + ref.why).c_str());
        // The default today, timed in this run: RK-Merson at 1e-6.
        double wallDefault = 0;
        for (const Choice& ch : choices)
            for (double acc : ch.accuracies) {
                IntegrationOptions io;
                io.method = ch.method;
                if (ch.method == "generalized-alpha-full") {
                    io.method = "generalized-alpha";
                    io.fastAccelerations = false;
                }
                io.accuracy = acc;
                if (io.method == "generalized-alpha") io.spectralRadius = ch.rho;
                std::vector<double> walls;
                Outcome o;
                for (int r = 0; r < repeats; ++r) {
                    o = c.run(io);
                    walls.push_back(o.wall);
                    if (!o.ok) break;
                }
                std::sort(walls.begin(), walls.end());
                o.wall = walls[walls.size() / 2];
                if (ch.method == "rk-merson" && acc == 1e-6) wallDefault = o.wall;
                double rms = NAN, mx = NAN;
                if (o.ok) errors(o.h, ref.h, rms, mx);
                char ratio[32] = "-";
                if (wallDefault > 0)
                    std::snprintf(ratio, sizeof ratio, "%.3f", o.wall / wallDefault);
                std::printf("%-7s %-20s %8.0e | %8.3f %7ld %9ld %8s | %9.4f%% %9.4f%% | %s\n",
                            c.name.c_str(), ch.label().c_str(), acc, o.wall, o.steps,
                            o.realizations, ratio, 100 * rms, 100 * mx,
                            o.ok ? "" : ("FAILED: " + o.why).c_str());
                std::fflush(stdout);
                if (csvOut)
                    csvOut << c.name << ',' << ch.method << ','
                           << (ch.method == "generalized-alpha" ? ch.rho : NAN) << ',' << acc << ','
                           << int(o.ok) << ',' << o.wall << ',' << o.steps << ',' << o.realizations
                           << ',' << rms << ',' << mx << ',' << ref.wall << '\n';
            }
    }
    std::printf("wall/ref: wall time / the same case's RK-Merson 1e-6 wall time in this run\n");
    return 0;
}
