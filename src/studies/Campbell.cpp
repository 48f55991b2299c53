#include "flexfold/studies/Campbell.h"

#include "element/internal/SpinHub.h"
#include "flexfold/element/Linearization.h"
#include "flexfold/util/AtomicWrite.h"
#include "flexfold/util/Gnuplot.h"
#include "util/LineFit.h"
#include "util/Require.h"

#include <nlohmann/json.hpp>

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

using internal::checkModes;
using internal::makeHub;
using internal::num;
using internal::require;

}  // namespace

// ------------------------------------------------------------- Campbell ----

void CampbellOptions::validate() const {
    require(!fidelities.empty(), "Campbell: no fidelity given; allowed: linear, nonlinear");
    for (Fidelity f : fidelities)
        require(f != Fidelity::Rigid,
                "Campbell: fidelity 'rigid' has no elastic modes to linearise; allowed: linear, "
                "nonlinear");
    require(std::isfinite(maxSpinRatio) && maxSpinRatio > 0 && maxSpinRatio <= 100,
            "Campbell: the largest spin ratio Omega_max/omega0 = " + num(maxSpinRatio) +
                " is outside the allowed range (0, 100]");
    require(numPoints >= 2 && numPoints <= 10000, "Campbell: number of points " +
                                                      std::to_string(numPoints) +
                                                      " is outside the allowed range [2, 10000]");
    require(numModes >= 1,
            "Campbell: numModes = " + std::to_string(numModes) + " must be at least 1");
}

CampbellResult runCampbell(std::shared_ptr<const PlateModel> model,
                           const CampbellOptions& options) {
    require(model != nullptr, "Campbell: the plate model is null");
    options.validate();
    for (Fidelity f : options.fidelities) checkModes(*model, f, options.numModes, "Campbell");
    CampbellResult r;
    r.axis = options.axis;
    r.omega0_rad_s = model->getNaturalFrequency_rad_s(0);
    const Vec3 axis = options.axis == SpinAxis::HingeLine ? Vec3(0, 1, 0) : Vec3(0, 0, 1);
    for (int i = 0; i < options.numPoints; ++i)
        r.spinRate_rad_s.push_back(options.maxSpinRatio * r.omega0_rad_s * i /
                                   (options.numPoints - 1));
    const int total = options.numPoints * int(options.fidelities.size());
    int done = 0;
    for (Fidelity fid : options.fidelities) {
        CampbellCurve c;
        c.fidelity = fid;
        for (double Omega : r.spinRate_rad_s) {
            if (options.control.stopRequested()) break;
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
            ++done;
            options.control.progress(
                "campbell", done, total,
                std::to_string(done) + "/" + std::to_string(total) + " linearisations");
        }
        r.curves.push_back(std::move(c));
        if (options.control.stopRequested()) break;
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
        r.stopReason = options.control.stopReason() + " after " + std::to_string(done) + " of " +
                       std::to_string(total) + " linearisations";
    }
    return r;
}

namespace {

// Whether spin rate O is among those a slope over Ω ≤ maxRatio·ω0 fits.
bool inSlopeRange(const CampbellResult& r, double O, double maxRatio) {
    return O <= maxRatio * r.omega0_rad_s * (1 + 1e-9);
}

}  // namespace

double calcStiffeningSlope(const CampbellResult& r, int curve, double maxRatio) {
    require(curve >= 0 && curve < int(r.curves.size()),
            "calcStiffeningSlope: curve " + std::to_string(curve) +
                " is outside the allowed range [0, " + std::to_string(int(r.curves.size()) - 1) +
                "]");
    require(std::isfinite(maxRatio) && maxRatio > 0,
            "calcStiffeningSlope: maxRatio = " + num(maxRatio) +
                " is outside the allowed range (0, inf)");
    const CampbellCurve& c = r.curves[curve];
    std::vector<double> x, y;
    for (size_t i = 0; i < r.spinRate_rad_s.size(); ++i) {
        const double O = r.spinRate_rad_s[i];
        if (!inSlopeRange(r, O, maxRatio) || c.frequencies_Hz[i].empty()) continue;
        const double f = c.frequencies_Hz[i][0], g = c.growthRate_1_s[i][0];
        const double w = 2 * Pi * f;
        x.push_back(O * O);
        y.push_back(f > 0 ? w * w : -g * g);
    }
    require(x.size() >= 2, "calcStiffeningSlope: fewer than two points with Omega <= " +
                               num(maxRatio) + " omega0");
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
            os << ',' << toString(c.fidelity) << "_f" << k << "_Hz," << toString(c.fidelity)
               << "_growth" << k << "_1_s";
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

PlotOutcome plotCampbell(const CampbellResult& r, const std::string& csvPath,
                         const std::string& pngPath, int numRoots) {
    require(numRoots >= 1,
            "plotCampbell: numRoots = " + std::to_string(numRoots) +
                " is outside the allowed range [1, ...) (more than the result has draws them all)");
    const int nr = maxRoots(r);
    numRoots = std::max(1, std::min(numRoots, nr));
    std::ostringstream g;
    g << "set datafile separator ','\n"
      << "set multiplot layout 2,1 title 'Campbell diagram: spin about the "
      << (r.axis == SpinAxis::HingeLine ? "hinge line" : "plate normal")
      << ", omega0 = " << num(r.omega0_rad_s) << " rad/s'\n"
      << "set grid\nset key outside right top\nset xlabel 'Omega / omega0'\nset ylabel 'frequency "
         "in the rotating frame [Hz]'\n"
      << "plot ";
    const char* dash[] = {"1", "2"};
    bool first = true;
    for (size_t c = 0; c < r.curves.size(); ++c) {
        const int base = 3 + int(c) * (1 + 2 * nr);
        for (int k = 0; k < numRoots; ++k) {
            if (!first) g << ", ";
            first = false;
            g << gnuplotQuote(csvPath) << " skip 1 using 2:" << base + 1 + 2 * k
              << " with linespoints dt " << dash[c % 2] << " lc " << k + 1 << " pt " << 6 + int(c)
              << " title '" << toString(r.curves[c].fidelity) << " f" << k + 1 << "'";
        }
    }
    g << "\nset ylabel 'largest growth rate [1/s] (> 0: unstable)'\nplot ";
    for (size_t c = 0; c < r.curves.size(); ++c) {
        const int base = 3 + int(c) * (1 + 2 * nr);
        if (c) g << ", ";
        g << gnuplotQuote(csvPath) << " skip 1 using 2:" << base << " with linespoints dt "
          << dash[c % 2] << " title '" << toString(r.curves[c].fidelity) << "'";
    }
    g << "\nunset multiplot";
    return plotWithGnuplot(g.str(), pngPath);
}

std::string campbellResultJson(const CampbellResult& result, const CampbellOptions& options,
                               const std::string& modelFile, const CsvPlotFiles& files) {
    // nlohmann::json writes the keys in alphabetical order and a non-finite
    // number as null.
    nlohmann::json j;
    j["model_file"] = modelFile;
    j["axis"] = toString(result.axis);
    j["fidelity"] = options.fidelities.size() == 1 ? toString(options.fidelities[0]) : "all";
    j["omega0_rad_s"] = result.omega0_rad_s;
    j["omega_rad_s"] = result.spinRate_rad_s;
    // The slope needs two points in the range calcStiffeningSlope fits by default.
    const bool hasSlope = result.spinRate_rad_s.size() >= 2 &&
                          inSlopeRange(result, result.spinRate_rad_s[1], kStiffeningSlopeMaxRatio);
    nlohmann::json curves = nlohmann::json::array();
    for (size_t c = 0; c < result.curves.size(); ++c) {
        nlohmann::json cj;
        cj["fidelity"] = toString(result.curves[c].fidelity);
        cj["frequencies_Hz"] = result.curves[c].frequencies_Hz;
        cj["growth_rate_1_s"] = result.curves[c].growthRate_1_s;
        if (hasSlope) cj["stiffening_slope"] = calcStiffeningSlope(result, int(c));
        curves.push_back(cj);
    }
    if (result.curves.size() == 1) {
        j["frequencies_Hz"] = result.curves[0].frequencies_Hz;
        j["growth_rate_1_s"] = result.curves[0].growthRate_1_s;
    }
    j["curves"] = curves;
    j["csv"] = files.csvPath;
    j["plot"] = files.plot.written ? nlohmann::json(files.pngPath) : nlohmann::json(nullptr);
    j["plot_message"] = files.plot.message;
    return j.dump(2);
}

}  // namespace flexfold
