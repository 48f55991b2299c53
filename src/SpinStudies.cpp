#include "flexfold/SpinStudies.h"

#include "flexfold/Linearization.h"
#include "flexfold/Scenario.h"
#include "internal/Gnuplot.h"
#include "internal/LineFit.h"
#include "internal/Require.h"
#include "internal/SpinupRun.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

namespace flexfold {

using namespace SimTK;

namespace {

using internal::gnuplotQuote;
using internal::num;
using internal::require;

// A PlotOutcome from the shared gnuplot helper (internal/Gnuplot.h).
PlotOutcome plotWith(const std::string& scriptBody, const std::string& pngPath) {
    const internal::GnuplotOutcome g = internal::plotWithGnuplot(scriptBody, pngPath);
    PlotOutcome r;
    r.written = g.written;
    r.message = g.message;
    return r;
}

// Pin at F's origin whose rotation axis is `axis` (F and Ground coincide at q = 0).
MobilizedBody::Pin makeHub(SimbodyMatterSubsystem& matter, const Vec3& axis) {
    const Rotation R(UnitVec3(axis), ZAxis);  // the Pin turns about its frames' z
    return MobilizedBody::Pin(matter.Ground(), Transform(R), Body::Rigid(MassProperties(0, Vec3(0), Inertia(0))),
                              Transform(R));
}

void checkModes(const PlateModel& model, Fidelity fid, int numModes, const char* who) {
    require(fid != Fidelity::Rigid, std::string(who) +
                                        ": fidelity 'rigid' has no elastic modes; allowed: linear, nonlinear");
    const int maxModes = model.getNumModes();
    const int minModes = fid == Fidelity::Nonlinear ? 3 : 1;
    require(numModes >= minModes && numModes <= maxModes,
            std::string(who) + ": numModes = " + std::to_string(numModes) + " is outside the allowed range [" +
                std::to_string(minModes) + ", " + std::to_string(maxModes) + "] for " + toString(fid) +
                " fidelity (the upper limit is the plate model's basis size)");
}

}  // namespace

// ----------------------------------------------------------------- axis ----

SpinAxis spinAxisFromString(const std::string& name) {
    if (name == "hinge") return SpinAxis::HingeLine;
    if (name == "normal") return SpinAxis::PlateNormal;
    throw std::invalid_argument("spin axis '" + name + "' is not one of: hinge, normal");
}

const char* toString(SpinAxis axis) { return axis == SpinAxis::HingeLine ? "hinge" : "normal"; }

// ------------------------------------------------------------- Campbell ----

void CampbellOptions::validate() const {
    require(!fidelities.empty(), "Campbell: no fidelity given; allowed: linear, nonlinear");
    for (Fidelity f : fidelities)
        require(f != Fidelity::Rigid,
                "Campbell: fidelity 'rigid' has no elastic modes to linearise; allowed: linear, nonlinear");
    require(std::isfinite(maxSpinRatio) && maxSpinRatio > 0 && maxSpinRatio <= 100,
            "Campbell: the largest spin ratio Omega_max/omega0 = " + num(maxSpinRatio) +
                " is outside the allowed range (0, 100]");
    require(numPoints >= 2 && numPoints <= 10000,
            "Campbell: number of points " + std::to_string(numPoints) + " is outside the allowed range [2, 10000]");
    require(numModes >= 1, "Campbell: numModes = " + std::to_string(numModes) + " must be at least 1");
}

CampbellResult runCampbell(std::shared_ptr<const PlateModel> model, const CampbellOptions& options) {
    require(model != nullptr, "Campbell: the plate model is null");
    options.validate();
    for (Fidelity f : options.fidelities) checkModes(*model, f, options.numModes, "Campbell");
    CampbellResult r;
    r.axis = options.axis;
    r.omega0_rad_s = model->getNaturalFrequency_rad_s(0);
    const Vec3 axis = options.axis == SpinAxis::HingeLine ? Vec3(0, 1, 0) : Vec3(0, 0, 1);
    for (int i = 0; i < options.numPoints; ++i)
        r.spinRate_rad_s.push_back(options.maxSpinRatio * r.omega0_rad_s * i / (options.numPoints - 1));
    const int total = options.numPoints * int(options.fidelities.size());
    int done = 0;
    for (Fidelity fid : options.fidelities) {
        CampbellCurve c;
        c.fidelity = fid;
        for (double Omega : r.spinRate_rad_s) {
            if (options.interrupt && *options.interrupt) break;
            MultibodySystem system;
            SimbodyMatterSubsystem matter(system);
            GeneralForceSubsystem forces(system);
            MobilizedBody::Pin hub = makeHub(matter, axis);
            FlexiblePlateOptions po;
            po.fidelity = fid;
            po.numModes = options.numModes;
            FlexiblePlate plate(forces, hub, model, po);
            Motion::Steady(hub, Omega);
            State s = system.realizeTopology();
            system.realize(s, Stage::Velocity);
            const LinearizationResult lin = linearize(system, s, {&plate});
            c.frequencies_Hz.push_back(lin.frequencies_Hz);
            c.growthRate_1_s.push_back(lin.growthRate);
            if (options.progress) options.progress(++done, total);
        }
        r.curves.push_back(std::move(c));
        if (options.interrupt && *options.interrupt) break;
    }
    if (done < total) {
        // Interrupted: keep the spin rates done in every curve computed.
        size_t n = r.spinRate_rad_s.size();
        for (const CampbellCurve& c : r.curves) n = std::min(n, c.frequencies_Hz.size());
        r.spinRate_rad_s.resize(n);
        for (CampbellCurve& c : r.curves) {
            c.frequencies_Hz.resize(n);
            c.growthRate_1_s.resize(n);
        }
        r.complete = false;
        r.stopReason = "interrupted by a signal after " + std::to_string(done) + " of " + std::to_string(total) +
                       " linearisations";
    }
    return r;
}

double calcStiffeningSlope(const CampbellResult& r, int curve, double maxRatio) {
    require(curve >= 0 && curve < int(r.curves.size()),
            "calcStiffeningSlope: curve " + std::to_string(curve) + " is outside the allowed range [0, " +
                std::to_string(int(r.curves.size()) - 1) + "]");
    require(std::isfinite(maxRatio) && maxRatio > 0,
            "calcStiffeningSlope: maxRatio = " + num(maxRatio) + " is outside the allowed range (0, inf)");
    const CampbellCurve& c = r.curves[curve];
    std::vector<double> x, y;
    for (size_t i = 0; i < r.spinRate_rad_s.size(); ++i) {
        const double O = r.spinRate_rad_s[i];
        if (O > maxRatio * r.omega0_rad_s * (1 + 1e-9) || c.frequencies_Hz[i].empty()) continue;
        const double f = c.frequencies_Hz[i][0], g = c.growthRate_1_s[i][0];
        const double w = 2 * Pi * f;
        x.push_back(O * O);
        y.push_back(f > 0 ? w * w : -g * g);
    }
    require(x.size() >= 2, "calcStiffeningSlope: fewer than two points with Omega <= " + num(maxRatio) +
                               " omega0");
    double a = 0, slope = 0;
    internal::fitLine(x, y, a, slope);
    return slope;
}

namespace {
int maxRoots(const CampbellResult& r) {
    size_t m = 0;
    for (const CampbellCurve& c : r.curves)
        for (const auto& f : c.frequencies_Hz) m = std::max(m, f.size());
    return int(m);
}
}  // namespace

void writeCampbellCsv(const CampbellResult& r, const std::string& path) {
    const int nr = maxRoots(r);
    std::ostringstream os;
    os.precision(10);
    if (!r.complete) os << "# partial: " << r.stopReason << "\n";
    os << "spin_rad_s,spin_ratio";
    for (const CampbellCurve& c : r.curves) {
        os << ',' << toString(c.fidelity) << "_max_growth_1_s";
        for (int k = 1; k <= nr; ++k)
            os << ',' << toString(c.fidelity) << "_f" << k << "_Hz," << toString(c.fidelity) << "_growth" << k
               << "_1_s";
    }
    os << '\n';
    for (size_t i = 0; i < r.spinRate_rad_s.size(); ++i) {
        os << r.spinRate_rad_s[i] << ',' << r.spinRate_rad_s[i] / r.omega0_rad_s;
        for (const CampbellCurve& c : r.curves) {
            const auto& f = c.frequencies_Hz[i];
            const auto& g = c.growthRate_1_s[i];
            double gmax = -1e300;
            for (double v : g) gmax = std::max(gmax, v);
            os << ',';
            if (!g.empty()) os << gmax;
            for (int k = 0; k < nr; ++k) {
                os << ',';
                if (k < int(f.size())) os << f[k];
                os << ',';
                if (k < int(g.size())) os << g[k];
            }
        }
        os << '\n';
    }
    writeFileAtomically(path, os.str());
}

PlotOutcome plotCampbell(const CampbellResult& r, const std::string& csvPath, const std::string& pngPath,
                         int numRoots) {
    require(numRoots >= 1, "plotCampbell: numRoots = " + std::to_string(numRoots) +
                               " is outside the allowed range [1, ...) (more than the result has draws them all)");
    const int nr = maxRoots(r);
    numRoots = std::max(1, std::min(numRoots, nr));
    std::ostringstream g;
    g << "set datafile separator ','\n"
      << "set multiplot layout 2,1 title 'Campbell diagram: spin about the "
      << (r.axis == SpinAxis::HingeLine ? "hinge line" : "plate normal") << ", omega0 = " << num(r.omega0_rad_s)
      << " rad/s'\n"
      << "set grid\nset key outside right top\nset xlabel 'Omega / omega0'\nset ylabel 'frequency in the rotating frame [Hz]'\n"
      << "plot ";
    const char* dash[] = {"1", "2"};
    bool first = true;
    for (size_t c = 0; c < r.curves.size(); ++c) {
        const int base = 3 + int(c) * (1 + 2 * nr);
        for (int k = 0; k < numRoots; ++k) {
            if (!first) g << ", ";
            first = false;
            g << gnuplotQuote(csvPath) << " skip 1 using 2:" << base + 1 + 2 * k << " with linespoints dt "
              << dash[c % 2] << " lc " << k + 1 << " pt " << 6 + int(c) << " title '" << toString(r.curves[c].fidelity)
              << " f" << k + 1 << "'";
        }
    }
    g << "\nset ylabel 'largest growth rate [1/s] (> 0: unstable)'\nplot ";
    for (size_t c = 0; c < r.curves.size(); ++c) {
        const int base = 3 + int(c) * (1 + 2 * nr);
        if (c) g << ", ";
        g << gnuplotQuote(csvPath) << " skip 1 using 2:" << base << " with linespoints dt " << dash[c % 2]
          << " title '" << toString(r.curves[c].fidelity) << "'";
    }
    g << "\nunset multiplot";
    return plotWith(g.str(), pngPath);
}

// --------------------------------------------------------------- spin-up ----

std::shared_ptr<const PlateModel> KaneBeam::makePlateModel() const {
    for (auto [v, name] : {std::pair<double, const char*>{length_m, "length_m"},
                           {bendingStiffness_N_m2, "bendingStiffness_N_m2"},
                           {massPerLength_kg_m, "massPerLength_kg_m"},
                           {chord_m, "chord_m"},
                           {thickness_m, "thickness_m"}})
        require(std::isfinite(v) && v > 0, std::string("KaneBeam: ") + name + " = " + num(v) + " must be positive");
    require(spanwiseFunctions >= 3 && spanwiseFunctions <= PlateModelOptions::kMaxFunctionsPerDirection,
            "KaneBeam: spanwiseFunctions = " + std::to_string(spanwiseFunctions) +
                " is outside the allowed range [3, " +
                std::to_string(PlateModelOptions::kMaxFunctionsPerDirection) + "]");
    Material mat;
    mat.poissonRatio = 0;
    mat.thickness_m = thickness_m;
    // D c = EI with D = E h³/12 (ν = 0); ρ h c = m.
    mat.youngsModulus_Pa = 12 * bendingStiffness_N_m2 / (chord_m * thickness_m * thickness_m * thickness_m);
    mat.density_kg_m3 = massPerLength_kg_m / (chord_m * thickness_m);
    PlateModelOptions opt;
    opt.basis = BasisKind::Polynomial;
    opt.spanwiseFunctions = spanwiseFunctions;
    opt.chordwiseFunctions = 1;  // w = w(x): the plate bends exactly as a beam
    return std::make_shared<PlateModel>(Planform::rectangle(length_m, chord_m), mat, opt);
}

double SpinupProfile::angle(double t) const {
    const double Ts = spinupTime_s, Os = finalRate_rad_s;
    if (t >= Ts) return Os * (t - 0.5 * Ts);
    const double c = Ts / (2 * Pi);
    return (Os / Ts) * (0.5 * t * t + c * c * (std::cos(t / c) - 1));
}

double SpinupProfile::rate(double t) const {
    const double Ts = spinupTime_s, Os = finalRate_rad_s;
    if (t >= Ts) return Os;
    const double c = Ts / (2 * Pi);
    return (Os / Ts) * (t - c * std::sin(t / c));
}

double SpinupProfile::acceleration(double t) const {
    const double Ts = spinupTime_s, Os = finalRate_rad_s;
    if (t >= Ts) return 0;
    return (Os / Ts) * (1 - std::cos(2 * Pi * t / Ts));
}

void SpinupOptions::validate() const {
    const double Os = profile.finalRate_rad_s, Ts = profile.spinupTime_s;
    require(std::isfinite(Os) && Os > 0 && Os <= 1000,
            "spin-up: the final spin rate Omega_s = " + num(Os) + " rad/s is outside the allowed range (0, 1000]");
    require(std::isfinite(Ts) && Ts > 0 && Ts <= 1e4,
            "spin-up: the spin-up time T_s = " + num(Ts) + " s is outside the allowed range (0, 1e4]");
    require(std::isfinite(duration_s) && duration_s > 0 && duration_s <= 1e4,
            "spin-up: the duration " + num(duration_s) + " s is outside the allowed range (0, 1e4]");
    require(std::isfinite(accuracy) && accuracy > 0 && accuracy <= 0.1,
            "spin-up: the integrator accuracy " + num(accuracy) + " is outside the allowed range (0, 0.1]");
    require(std::isfinite(reportInterval_s) && reportInterval_s > 0 && reportInterval_s <= duration_s,
            "spin-up: the report interval " + num(reportInterval_s) + " s is outside the allowed range (0, " +
                num(duration_s) + "] (the duration)");
    require(duration_s / reportInterval_s <= 1e7,
            "spin-up: the report interval " + num(reportInterval_s) + " s gives more than 1e7 samples");
    require(fidelity != Fidelity::Rigid,
            "spin-up: fidelity 'rigid' has no tip deflection; allowed: linear, nonlinear");
    require(numModes >= 1, "spin-up: numModes = " + std::to_string(numModes) + " must be at least 1");
}

SpinupResult runSpinup(const SpinupOptions& o) {
    o.validate();
    const std::shared_ptr<const PlateModel> model = o.beam.makePlateModel();
    checkModes(*model, o.fidelity, o.numModes, "spin-up");
    const double L = o.beam.length_m, yTip = 0.5 * o.beam.chord_m;

    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    // Hub axis −y_F: the tip moves towards +z_F, so a lagging tip has w < 0.
    MobilizedBody::Pin hub = makeHub(matter, Vec3(0, -1, 0));
    FlexiblePlateOptions po;
    po.fidelity = o.fidelity;
    po.numModes = o.numModes;
    FlexiblePlate plate(forces, hub, model, po);
    Motion::Custom(hub, new internal::PrescribedSpinupMotion(o.profile));
    State s = system.realizeTopology();

    RungeKuttaMersonIntegrator integ(system);
    integ.setAccuracy(o.accuracy);
    integ.initialize(s);
    internal::SpinupStepper m;
    m.advanceTo = [&](double t) {
        while (integ.getTime() < t * (1 - 1e-14)) {
            integ.stepTo(t);
            if (integ.isSimulationOver() && integ.getTime() < t * (1 - 1e-14))
                throw std::runtime_error(std::string("the integrator stopped: ") +
                                         Integrator::getTerminationReasonString(integ.getTerminationReason()));
        }
    };
    m.time = [&] { return integ.getTime(); };
    m.sample = [&] {
        const State& st = integ.getState();
        SpinupSample smp;
        smp.t_s = st.getTime();
        smp.tipDeflection_m = plate.calcDeflection(st, L, yTip);
        smp.hubAngle_rad = hub.getAngle(st);
        smp.hubRate_rad_s = hub.getRate(st);
        return smp;
    };
    m.numSteps = [&] { return integ.getNumStepsTaken(); };
    return internal::runSpinupLoop(o, model->getNaturalFrequency_rad_s(0), m);
}

void writeSpinupCsv(const SpinupResult& r, const std::string& path) {
    std::ostringstream os;
    os.precision(12);
    if (r.interrupted) os << "# partial: " << r.stopReason << "\n";
    os << "t_s,tip_deflection_m,hub_angle_rad,hub_rate_rad_s\n";
    for (const SpinupSample& s : r.history)
        os << s.t_s << ',' << s.tipDeflection_m << ',' << s.hubAngle_rad << ',' << s.hubRate_rad_s << '\n';
    writeFileAtomically(path, os.str());
}

PlotOutcome plotSpinup(const SpinupResult& r, const std::string& csvPath, const std::string& pngPath,
                       const std::string& title) {
    std::string t = title;
    std::replace(t.begin(), t.end(), '\'', ' ');
    std::ostringstream g;
    g << "set datafile separator ','\nset grid\nset key left bottom\n"
      << "set title '" << t << (r.diverged ? " (diverged)" : "") << "'\n"
      << "set xlabel 't [s]'\nset ylabel 'tip deflection [m]'\nset y2label 'hub rate [rad/s]'\n"
      << "set y2tics\nset ytics nomirror\n"
      << "plot " << gnuplotQuote(csvPath) << " skip 1 using 1:2 with lines lw 2 title 'tip deflection', "
      << gnuplotQuote(csvPath) << " skip 1 using 1:4 axes x1y2 with lines dt 2 title 'hub rate'";
    return plotWith(g.str(), pngPath);
}

}  // namespace flexfold
