// study = "frequencies" (paper Table 1, Fig. 6): the whole wing linearised
// about its equilibrium at each fold angle; per case the frequencies,
// lambda, growth rates and mode shapes; results.csv, the table beside the
// paper's and the frequencies against the fold angle.
#include "studies/internal/StudyParts.h"

#include "flexfold/element/Linearization.h"
#include "flexfold/util/Gnuplot.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace flexfold {
namespace internal {

using namespace SimTK;

namespace {

// Paper Table 1 (Hz): [angle 0, 20, 40][mode 1..4]: linear, nonlinear, FE.
const double kPaperLinear[3][4] = {
    {3.49, 10.57, 16.71, 22.80}, {3.52, 10.51, 15.90, 22.10}, {3.63, 10.12, 15.76, 21.57}};
const double kPaperNonlinear[3][4] = {
    {3.49, 9.94, 14.64, 25.9}, {3.53, 9.80, 14.05, 25.11}, {3.77, 9.61, 12.75, 23.43}};
const double kPaperFE[3][4] = {
    {3.52, 10.39, 14.20, 25.92}, {3.58, 10.01, 13.52, 25.00}, {3.85, 9.56, 12.20, 23.54}};

class FrequenciesStudy : public Study {
public:
    StudyKind getKind() const override { return StudyKind::Frequencies; }

    std::vector<Fidelity> getDefaultFidelities() const override {
        return {Fidelity::Rigid, Fidelity::Linear, Fidelity::Nonlinear};
    }

    void readTable(const toml::table& root, const StudySpec& spec) override {
        TableReader r(root, spec.fileName, "frequencies");
        std::vector<std::string> keys = FoldAngleCases::getKeys();
        keys.push_back("reported_modes");
        checkKeysAndAngleUnits(root, r, keys);
        angles_.read(root, r);
        reportedModes_ = r.getInt("reported_modes", 4, 1, 64);
        if (spec.base.gravity)
            throw std::invalid_argument(
                spec.fileName + ": the base scenario '" + spec.base.fileName +
                "' has gravity on; the frequencies study linearises about the "
                "unloaded equilibrium: use a scenario with [gravity] enabled = false");
    }

    std::vector<StudyCase> makeCases(const StudySpec& spec) const override {
        return angles_.makeCases(spec);
    }

    std::string describeSameId(const StudyCase& first, const StudyCase& second) const override {
        return FoldAngleCases::describeSameId("frequencies", first, second);
    }

    void addCaseParameters(const StudyCase& c, Json& j) const override {
        j["fold_angle_deg"] = c.foldAngle_rad / kDeg;
    }

    Json runCase(const StudySpec& spec, const StudyCase& c, const CaseRunContext&) const override;

    std::string describeResult(const Json& j) const override {
        std::string line = ", f =";
        const Json& fr = j["frequencies_Hz"];
        for (size_t k = 0; k < fr.size(); ++k)
            line += " " + formatWith(fr[k].get<double>(), "%.3f");
        return line + " Hz";
    }

    void writeOutputs(const StudySpec& spec, StudyOutputs& out) const override;

private:
    /** How much of a mode is hinge rotation, 0..1: the tip displacement from
     * the hinge angles (angle x span outboard of the hinge) against that
     * plus the plate's largest deflection (grid), in metres. */
    double calcHingeShare(const StudySpec& spec, const PlateModel& plate, int nEta,
                          const std::vector<double>& v) const;

    FoldAngleCases angles_;
    int reportedModes_ = 4;  // roots reported per case
};

double FrequenciesStudy::calcHingeShare(const StudySpec& spec, const PlateModel& plate, int nEta,
                                        const std::vector<double>& v) const {
    const double a2 = plate.getPlanform().span_m;
    double a1 = 0;
    for (const RigidPanel& pn : spec.base.wing.innerPanels) a1 += pn.planform.span_m;
    std::vector<double> reach;  // the listed hinge coordinates: root (if servo), fold (if servo)
    if (angles_.rootHinge.mode == StudyHinge::Mode::Servo) reach.push_back(a1 + a2);
    if (angles_.foldHinge.mode == StudyHinge::Mode::Servo) reach.push_back(a2);
    double hinge = 0;
    for (size_t i = size_t(nEta), hk = 0; i < v.size(); ++i, ++hk)
        hinge += std::abs(v[i]) * (hk < reach.size() ? reach[hk] : a2);
    const double plateMax = calcLargestDeflection(plate, v, nEta);
    return hinge + plateMax > 0 ? hinge / (hinge + plateMax) : 0.0;
}

Json FrequenciesStudy::runCase(const StudySpec& spec, const StudyCase& c,
                               const CaseRunContext&) const {
    Json j = makeCaseHeader(spec, c);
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
    const PlateModel& pm = wing.getOuterPlate().getPlateModel();
    if (plates.empty() && rigid.empty()) {
        j["status"] = "complete";
        j["note"] = "no coordinates: rigid plate and every hinge locked";
    } else {
        const LinearizationResult L = linearize(run.getSystem(), s0, plates, rigid);
        for (size_t k = 0; k < L.frequencies_Hz.size() && int(k) < reportedModes_; ++k) {
            freq.push_back(L.frequencies_Hz[k]);
            growth.push_back(L.growthRate[k]);
            lambda.push_back(
                calcPlateLambda(spec.base.wing.outerPlate, 2 * Pi * L.frequencies_Hz[k]));
            const std::vector<double>& v = L.modeShape[k];
            Json eta = Json::array(), hinges = Json::array();
            for (int i = 0; i < nEta; ++i) eta.push_back(v[size_t(i)]);
            for (size_t i = size_t(nEta); i < v.size(); ++i) hinges.push_back(v[i]);
            shapes.push_back({{"eta", eta}, {"hinge_rad", hinges}});
            hingeShare.push_back(calcHingeShare(spec, pm, nEta, v));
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
    for (int i = 0; i < std::min(reportedModes_, pm.getNumModes()); ++i)
        j["outer_plate_ritz_frequencies_Hz"].push_back(pm.getNaturalFrequency_Hz(i));
    j["wall_time_s"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return j;
}

void FrequenciesStudy::writeOutputs(const StudySpec& spec, StudyOutputs& out) const {
    const std::vector<StudyCase>& cases = out.getCases();
    const std::vector<double>& angles = angles_.foldAngles_rad;
    const int M = reportedModes_;
    std::ostringstream csv;
    csv << "case,fidelity,fold_angle_deg";
    for (int k = 1; k <= M; ++k) csv << ",f" << k << "_Hz";
    for (int k = 1; k <= M; ++k) csv << ",lambda" << k;
    for (int k = 1; k <= M; ++k) csv << ",hinge_share" << k;
    csv << '\n';
    for (size_t i = 0; i < cases.size(); ++i) {
        const Json& j = out.getCaseJson(i);
        csv << cases[i].id << ',' << j["fidelity"].get<std::string>() << ','
            << formatWith(cases[i].foldAngle_rad / kDeg);
        for (const char* key : {"frequencies_Hz", "lambda", "hinge_displacement_share"})
            for (int k = 0; k < M; ++k)
                csv << ','
                    << (k < int(j[key].size()) ? formatWith(j[key][size_t(k)].get<double>())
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
    for (size_t ai = 0; ai < angles.size(); ++ai) {
        const double deg = angles[ai] / kDeg;
        int pa = std::abs(deg) < 1e-9        ? 0
                 : std::abs(deg - 20) < 1e-9 ? 1
                 : std::abs(deg - 40) < 1e-9 ? 2
                                             : -1;
        for (int k = 0; k < M; ++k) {
            md << "| " << formatWith(deg, "%g") << " deg | " << k + 1 << " |";
            for (Fidelity f : spec.fidelities)
                for (size_t i = 0; i < cases.size(); ++i)
                    if (cases[i].fidelity == f && cases[i].foldAngle_rad == angles[ai]) {
                        const Json& j = out.getCaseJson(i);
                        if (k < int(j["frequencies_Hz"].size()))
                            md << ' '
                               << formatWith(j["frequencies_Hz"][size_t(k)].get<double>(), "%.2f")
                               << " (" << formatWith(j["lambda"][size_t(k)].get<double>(), "%.3f")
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
    out.writeFile("table1_comparison.md", md.str());
    // Frequencies against fold angle.
    std::ostringstream g;
    g << "set grid\nset key outside right\nset xlabel 'fold angle [deg]'\n"
         "set ylabel 'natural frequency [Hz]'\nset logscale y\nset xrange [-2:"
      << formatWith(angles.back() / kDeg + 2)
      << "]\nset title 'Whole-wing natural frequencies about the equilibrium (servo hinges)'\n";
    for (Fidelity fid : spec.fidelities) {
        g << "$" << toString(fid) << " << EOD\n";
        for (size_t i = 0; i < cases.size(); ++i)
            if (cases[i].fidelity == fid) {
                const Json& f = out.getCaseJson(i)["frequencies_Hz"];
                g << formatWith(cases[i].foldAngle_rad / kDeg);
                for (int k = 0; k < M; ++k)
                    g << ' '
                      << (k < int(f.size()) ? formatWith(f[size_t(k)].get<double>())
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
            g << (n++ ? ", " : "") << "$" << toString(spec.fidelities[fi]) << " using 1:" << 2 + k
              << " with linespoints pt " << 5 + 2 * int(fi) << " lc rgb "
              << getFidelityColor(spec.fidelities[fi]) << " dt " << int(fi) + 1 << " title "
              << gnuplotQuote(k == 0 ? std::string(toString(spec.fidelities[fi]))
                                     : std::string(""));
    for (int k = 0; k < 4; ++k)
        g << ", $paper using 1:" << k + 2 << " with points pt 4 ps 1.8 lc rgb 'black' title "
          << gnuplotQuote(k == 0 ? "paper Table 1, nonlinear" : "");
    g << "\n";
    out.writeFile("results.csv", csv.str());
    out.plot(g.str(), out.getDir() + "/plots/frequencies.png", 1100, 700);
}

}  // namespace

std::unique_ptr<Study> makeFrequenciesStudy() {
    return std::make_unique<FrequenciesStudy>();
}

}  // namespace internal
}  // namespace flexfold
