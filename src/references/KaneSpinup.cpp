#include "flexfold/references/KaneSpinup.h"

#include "element/internal/SpinHub.h"
#include "flexfold/util/AtomicWrite.h"
#include "flexfold/util/Gnuplot.h"
#include "references/internal/SpinupRun.h"
#include "util/Require.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace flexfold {

using namespace SimTK;

namespace {

using internal::checkModes;
using internal::makeHub;
using internal::num;
using internal::require;

}  // namespace

std::shared_ptr<const PlateModel> KaneBeam::makePlateModel() const {
    for (auto [v, name] : {std::pair<double, const char*>{length_m, "length_m"},
                           {bendingStiffness_N_m2, "bendingStiffness_N_m2"},
                           {massPerLength_kg_m, "massPerLength_kg_m"},
                           {chord_m, "chord_m"},
                           {thickness_m, "thickness_m"}})
        require(std::isfinite(v) && v > 0,
                std::string("KaneBeam: ") + name + " = " + num(v) + " must be positive");
    require(
        spanwiseFunctions >= 3 && spanwiseFunctions <= PlateModelOptions::kMaxFunctionsPerDirection,
        "KaneBeam: spanwiseFunctions = " + std::to_string(spanwiseFunctions) +
            " is outside the allowed range [3, " +
            std::to_string(PlateModelOptions::kMaxFunctionsPerDirection) + "]");
    Material mat;
    mat.poissonRatio = 0;
    mat.thickness_m = thickness_m;
    // D c = EI with D = E h³/12 (ν = 0); ρ h c = m.
    mat.youngsModulus_Pa =
        12 * bendingStiffness_N_m2 / (chord_m * thickness_m * thickness_m * thickness_m);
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
            "spin-up: the final spin rate Omega_s = " + num(Os) +
                " rad/s is outside the allowed range (0, 1000]");
    require(
        std::isfinite(Ts) && Ts > 0 && Ts <= 1e4,
        "spin-up: the spin-up time T_s = " + num(Ts) + " s is outside the allowed range (0, 1e4]");
    require(
        std::isfinite(duration_s) && duration_s > 0 && duration_s <= 1e4,
        "spin-up: the duration " + num(duration_s) + " s is outside the allowed range (0, 1e4]");
    require(std::isfinite(accuracy) && accuracy > 0 && accuracy <= 0.1,
            "spin-up: the direct model's integrator accuracy " + num(accuracy) +
                " is outside the allowed range (0, 0.1]");
    require(std::isfinite(integration.accuracy) && integration.accuracy > 0 &&
                integration.accuracy <= 0.1,
            "spin-up: the integration accuracy " + num(integration.accuracy) +
                " is outside the allowed range (0, 0.1]");
    try {
        integration.validate();
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("spin-up: ") + e.what());
    }
    require(
        std::isfinite(reportInterval_s) && reportInterval_s > 0 && reportInterval_s <= duration_s,
        "spin-up: the report interval " + num(reportInterval_s) +
            " s is outside the allowed range (0, " + num(duration_s) + "] (the duration)");
    require(
        duration_s / reportInterval_s <= 1e7,
        "spin-up: the report interval " + num(reportInterval_s) + " s gives more than 1e7 samples");
    require(fidelity != Fidelity::Rigid,
            "spin-up: fidelity 'rigid' has no tip deflection; allowed: linear, nonlinear");
    require(numModes >= 1,
            "spin-up: numModes = " + std::to_string(numModes) + " must be at least 1");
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
    return internal::runSystemSpinup(
        o, system, internal::makeSpinupSample(plate, hub, L, yTip),
        [&](const State&) { return model->getNaturalFrequency_rad_s(0); });
}

void writeSpinupCsv(const SpinupResult& r, const std::string& path) {
    std::ostringstream os;
    os.precision(12);
    if (r.interrupted) os << "# partial: " << r.stopReason << "\n";
    os << "t_s,tip_deflection_m,hub_angle_rad,hub_rate_rad_s\n";
    for (const SpinupSample& s : r.history)
        os << s.t_s << ',' << s.tipDeflection_m << ',' << s.hubAngle_rad << ',' << s.hubRate_rad_s
           << '\n';
    writeFileAtomically(path, os.str());
}

PlotOutcome plotSpinup(const SpinupResult& r, const std::string& csvPath,
                       const std::string& pngPath, const std::string& title) {
    std::string t = title;
    std::replace(t.begin(), t.end(), '\'', ' ');
    std::ostringstream g;
    g << "set datafile separator ','\nset grid\nset key left bottom\n"
      << "set title '" << t << (r.diverged ? " (diverged)" : "") << "'\n"
      << "set xlabel 't [s]'\nset ylabel 'tip deflection [m]'\nset y2label 'hub rate [rad/s]'\n"
      << "set y2tics\nset ytics nomirror\n"
      << "plot " << gnuplotQuote(csvPath)
      << " skip 1 using 1:2 with lines lw 2 title 'tip deflection', " << gnuplotQuote(csvPath)
      << " skip 1 using 1:4 axes x1y2 with lines dt 2 title 'hub rate'";
    return plotWithGnuplot(g.str(), pngPath);
}

}  // namespace flexfold
