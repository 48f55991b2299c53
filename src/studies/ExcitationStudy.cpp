// study = "excitation" (paper Figs. 7-9): p sin(2 pi F t) on one Ritz
// coordinate of the outer plate at each fold angle; per fold angle the tip
// point's displacement in the three global directions.
#include "studies/internal/StudyParts.h"

#include "flexfold/util/Gnuplot.h"

#include <limits>
#include <sstream>

namespace flexfold {
namespace internal {

namespace {

class ExcitationStudy : public TimeDomainStudy {
public:
    StudyKind getKind() const override { return StudyKind::Excitation; }

    std::vector<Fidelity> getDefaultFidelities() const override {
        return {Fidelity::Linear, Fidelity::Nonlinear};
    }

    void readTable(const toml::table& root, const StudySpec& spec) override;
    std::vector<StudyCase> makeCases(const StudySpec& spec) const override;

    std::string describeSameId(const StudyCase& first, const StudyCase& second) const override {
        return FoldAngleCases::describeSameId("excitation", first, second);
    }

    void addCaseParameters(const StudyCase& c, Json& j) const override {
        j["fold_angle_deg"] = c.foldAngle_rad / kDeg;
    }

    void writeOutputs(const StudySpec& spec, StudyOutputs& out) const override;

private:
    FoldAngleCases angles_;
    // p sin(2 pi F t) on Ritz mode mode_ (0-based).
    double amplitude_ = 1;  // N kg^-1/2 (generalized force on eta)
    double frequency_Hz_ = 10;
    int mode_ = 0;
};

void ExcitationStudy::readTable(const toml::table& root, const StudySpec& spec) {
    TableReader r(root, spec.fileName, "excitation");
    std::vector<std::string> keys = FoldAngleCases::getKeys();
    for (const char* k :
         {"amplitude", "frequency_Hz", "mode", "window_start_s", "divergence_limit_m"})
        keys.push_back(k);
    checkKeysAndAngleUnits(root, r, keys);
    angles_.read(root, r);
    amplitude_ = r.getDouble("amplitude", 1.0, Range::any(), "N kg^-1/2");
    frequency_Hz_ = r.getDouble("frequency_Hz", 10.0, Range::positive(), "Hz");
    mode_ = r.getInt("mode", 1, 1, spec.base.numModes) - 1;
    readWindowStart(r, spec);
    readDivergenceLimit(r, spec);
    for (Fidelity f : spec.fidelities)
        if (f == Fidelity::Rigid)
            throw std::invalid_argument(spec.fileName +
                                        ": fidelities: 'rigid' has no modal coordinate to excite; "
                                        "allowed for study = \"excitation\": linear, nonlinear");
}

std::vector<StudyCase> ExcitationStudy::makeCases(const StudySpec& spec) const {
    std::vector<StudyCase> cases = angles_.makeCases(spec);
    for (StudyCase& c : cases) {
        c.scenario.hasModalLoad = true;
        c.scenario.modalLoadMode = mode_;
        c.scenario.modalLoad = TimeSignal();  // p sin(2 pi F t): no phase of the base's modal load
        c.scenario.modalLoad.kind = TimeSignal::Kind::Sine;
        c.scenario.modalLoad.amplitude = amplitude_;
        c.scenario.modalLoad.frequency_Hz = frequency_Hz_;
        c.scenario.modalLoad.start_s = 0;
        c.scenario.modalLoad.end_s = std::numeric_limits<double>::infinity();
    }
    return cases;
}

void ExcitationStudy::writeOutputs(const StudySpec&, StudyOutputs& out) const {
    const std::vector<StudyCase>& cases = out.getCases();
    std::ostringstream csv;
    csv << "case,fidelity,fold_angle_deg,status,amp_X_m,amp_Y_m,amp_Z_m,dominant_X_Hz,dominant_"
           "Y_Hz,dominant_Z_Hz,"
           "window_max_abs_w_tip_m\n";
    for (size_t i = 0; i < cases.size(); ++i) {
        const Json& j = out.getCaseJson(i);
        csv << cases[i].id << ',' << j["fidelity"].get<std::string>() << ','
            << formatWith(cases[i].foldAngle_rad / kDeg) << ',' << j["status"].get<std::string>();
        for (const char* key :
             {"window_tip_displacement_amplitude_m", "window_tip_dominant_frequency_Hz"})
            for (int k = 0; k < 3; ++k)
                csv << ','
                    << (j.contains(key) ? formatWith(j[key][size_t(k)].get<double>())
                                        : std::string());
        csv << ',' << formatWith(j["window_max_abs_w_tip_m"].get<double>()) << '\n';
    }
    for (double a : angles_.foldAngles_rad) {
        std::ostringstream g;
        g << "set datafile separator ','\nset datafile columnheaders\nset grid\nset key top "
             "right\nset xlabel 't [s]'\n"
          << "set multiplot layout 3,1 title "
          << gnuplotQuote("Tip point under p sin(2 pi F t), p = " + formatWith(amplitude_, "%g") +
                          ", F = " + formatWith(frequency_Hz_, "%g") + " Hz, fold " +
                          formatWith(a / kDeg, "%g") + " deg")
          << "\n";
        const char* axis[3] = {"X (spanwise)", "Y (forward)", "Z (up)"};
        for (int k = 0; k < 3; ++k) {
            g << "set ylabel " << gnuplotQuote(std::string("tip ") + axis[k] + " displacement [mm]")
              << "\nplot ";
            int n = 0;
            for (size_t i = 0; i < cases.size(); ++i)
                if (cases[i].foldAngle_rad == a) {
                    const double x0 = out.getCaseJson(i)["initial_tip_m"][size_t(k)].get<double>();
                    g << (n++ ? ", " : "") << gnuplotQuote(out.getCaseCsv(cases[i]))
                      << " using 1:(($" << 8 + k << "-(" << formatWith(x0)
                      << "))*1000) with lines lc rgb " << getFidelityColor(cases[i].fidelity)
                      << " title " << gnuplotQuote(toString(cases[i].fidelity));
                }
            g << "\n";
        }
        g << "unset multiplot\n";
        out.plot(g.str(),
                 out.getDir() + "/plots/excitation_fold" + formatWith(a / kDeg, "%g") + "deg.png",
                 1100, 1000);
    }
    out.writeFile("results.csv", csv.str());
}

}  // namespace

std::unique_ptr<Study> makeExcitationStudy() {
    return std::make_unique<ExcitationStudy>();
}

}  // namespace internal
}  // namespace flexfold
