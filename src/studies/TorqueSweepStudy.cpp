// study = "torque-sweep" (paper Figs. 2-5): tau = A sin(2 pi f t) on the fold
// hinge for t <= end_s, per drive frequency, amplitude and fidelity; per
// (f, A) a page of time histories and phase portraits, and with several
// amplitudes the peak response after the drive against the amplitude.
#include "studies/internal/StudyParts.h"

#include "flexfold/util/Gnuplot.h"
#include "util/Require.h"

#include <algorithm>
#include <sstream>

namespace flexfold {
namespace internal {

namespace {

class TorqueSweepStudy : public TimeDomainStudy {
public:
    StudyKind getKind() const override { return StudyKind::TorqueSweep; }

    std::vector<Fidelity> getDefaultFidelities() const override {
        return {Fidelity::Linear, Fidelity::Nonlinear};
    }

    void readTable(const toml::table& root, const StudySpec& spec) override;
    std::vector<StudyCase> makeCases(const StudySpec& spec) const override;

    std::string describeSameId(const StudyCase& first, const StudyCase& second) const override {
        return second.frequency_Hz != first.frequency_Hz
                   ? "[torque] frequencies_Hz " + formatNumber(first.frequency_Hz) + " and " +
                         formatNumber(second.frequency_Hz)
                   : "[torque] amplitudes_N_m " + formatNumber(first.amplitude_N_m) + " and " +
                         formatNumber(second.amplitude_N_m);
    }

    void addCaseParameters(const StudyCase& c, Json& j) const override {
        j["drive_frequency_Hz"] = c.frequency_Hz;
        j["drive_amplitude_N_m"] = c.amplitude_N_m;
    }

    void writeOutputs(const StudySpec& spec, StudyOutputs& out) const override;

private:
    void writeAmplitudeSweep(const StudySpec& spec, StudyOutputs& out) const;

    std::vector<double> driveFrequencies_Hz_;
    std::vector<double> driveAmplitudes_N_m_;
    double driveEnd_s_ = 30;  // the drive acts for t <= driveEnd_s_
};

void TorqueSweepStudy::readTable(const toml::table& root, const StudySpec& spec) {
    const std::string& fileName = spec.fileName;
    const double T = spec.base.duration_s;
    TableReader r(root, fileName, "torque");
    checkKeysAndAngleUnits(
        root, r,
        {"frequencies_Hz", "amplitudes_N_m", "end_s", "window_start_s", "divergence_limit_m"});
    driveFrequencies_Hz_ =
        readNumberArray(root, r, "frequencies_Hz", Range::positive(), "Hz", 1, 1000);
    driveAmplitudes_N_m_ =
        r.has("amplitudes_N_m")
            ? readNumberArray(root, r, "amplitudes_N_m", Range::positive(), "N m", 1, 1000)
            : std::vector<double>{0.04};
    driveEnd_s_ = r.getDouble("end_s", std::min(30.0, T), Range::positive(), "s");
    if (driveEnd_s_ > T)
        r.fail("end_s", "after the end of the run; allowed: 0 < end_s <= duration_s = " +
                            formatNumber(T) + " s");
    windowStart_s = r.getDouble("window_start_s", driveEnd_s_, Range::nonNegative(), "s");
    if (!(windowStart_s < T) && !r.has("window_start_s"))  // the default: no value in the file
        throw std::invalid_argument(
            fileName + ": [torque] window_start_s is not set and its default, end_s = " +
            formatNumber(driveEnd_s_) + " s" + (r.has("end_s") ? "" : " (min(30 s, duration_s))") +
            ", is not before the end of the run; set window_start_s (allowed: 0 <= "
            "window_start_s < duration_s = " +
            formatNumber(T) + " s) or end_s < duration_s");
    if (!(windowStart_s < T))
        r.fail("window_start_s",
               "not before the end of the run; allowed: 0 <= window_start_s < duration_s = " +
                   formatNumber(T) + " s");
    readDivergenceLimit(r, spec);
}

std::vector<StudyCase> TorqueSweepStudy::makeCases(const StudySpec& spec) const {
    std::vector<StudyCase> cases;
    for (double f : driveFrequencies_Hz_)
        for (double A : driveAmplitudes_N_m_)
            for (Fidelity fid : spec.fidelities) {
                StudyCase c;
                c.fidelity = fid;
                c.frequency_Hz = f;
                c.amplitude_N_m = A;
                c.id = std::string(toString(fid)) + "_f" + formatCaseIdNumber(f) + "Hz_A" +
                       formatCaseIdNumber(A) + "Nm";
                c.scenario = spec.base;
                ScenarioHinge& fold = c.scenario.hinges.back();
                if (fold.actuation.mode == HingeActuation::Mode::Locked ||
                    fold.actuation.mode == HingeActuation::Mode::Prescribed)
                    throw std::invalid_argument(
                        spec.fileName + ": the base scenario's fold hinge is " +
                        toString(fold.actuation.mode) +
                        "; a torque sweep drives it: use mode = \"free\" or \"servo\"");
                // The phase is the base scenario's (0 unless its fold torque is a sine with
                // a phase).
                const double phase =
                    fold.torque.kind == TimeSignal::Kind::Sine ? fold.torque.phase_rad : 0.0;
                fold.torque.kind = TimeSignal::Kind::Sine;
                fold.torque.amplitude = A;
                fold.torque.frequency_Hz = f;
                fold.torque.phase_rad = phase;
                fold.torque.start_s = 0;
                fold.torque.end_s = driveEnd_s_;
                cases.push_back(std::move(c));
            }
    return cases;
}

void TorqueSweepStudy::writeOutputs(const StudySpec& spec, StudyOutputs& out) const {
    const std::vector<StudyCase>& cases = out.getCases();
    std::ostringstream csv;
    csv << "case,fidelity,drive_frequency_Hz,drive_amplitude_N_m,status,end_time_s,max_abs_w_"
           "tip_m,"
           "window_max_abs_w_tip_m,window_rms_w_tip_m,window_dominant_frequency_Hz,max_abs_"
           "fold_rate_rad_s,"
           "max_fold_rate_over_omega1\n";
    for (size_t i = 0; i < cases.size(); ++i) {
        const Json& j = out.getCaseJson(i);
        csv << cases[i].id << ',' << j["fidelity"].get<std::string>() << ','
            << formatWith(cases[i].frequency_Hz) << ',' << formatWith(cases[i].amplitude_N_m) << ','
            << j["status"].get<std::string>() << ',' << formatWith(j["end_time_s"].get<double>())
            << ',' << formatWith(j["max_abs_w_tip_m"].get<double>()) << ','
            << formatWith(j["window_max_abs_w_tip_m"].get<double>()) << ','
            << formatWith(j["window_rms_w_tip_m"].get<double>()) << ','
            << formatWith(j["window_dominant_frequency_w_tip_Hz"].get<double>()) << ','
            << formatWith(j["max_abs_fold_rate_rad_s"].get<double>()) << ','
            << formatWith(j["max_fold_rate_over_omega1"].get<double>()) << '\n';
    }
    // Figs. 2-5: per (f, A) a 2x2 page.
    const double T = spec.base.duration_s, t0 = windowStart_s;
    for (double f : driveFrequencies_Hz_)
        for (double A : driveAmplitudes_N_m_) {
            std::vector<const StudyCase*> sel;
            for (const StudyCase& c : cases)
                if (c.frequency_Hz == f && c.amplitude_N_m == A) sel.push_back(&c);
            std::ostringstream g;
            g << "set datafile separator ','\nset datafile columnheaders\nset key top "
                 "right\nset grid\n"
              << "set multiplot layout 2,2 title "
              << gnuplotQuote("tau2 = " + formatWith(A, "%g") + " sin(2 pi " + formatWith(f, "%g") +
                              " Hz t), t <= " + formatWith(driveEnd_s_, "%g") +
                              " s: transverse deflection at the tip mid-chord")
              << "\n";
            auto plotAll = [&](const std::string& cols, const std::string& xr) {
                g << xr << "plot ";
                for (size_t k = 0; k < sel.size(); ++k)
                    g << (k ? ", " : "") << gnuplotQuote(out.getCaseCsv(*sel[k])) << " using "
                      << cols << " with lines lc rgb " << getFidelityColor(sel[k]->fidelity)
                      << " title " << gnuplotQuote(toString(sel[k]->fidelity));
                g << "\n";
            };
            g << "set title '(a) time history'\nset xlabel 't [s]'\nset ylabel 'w_{tip} "
                 "[mm]'\n";
            plotAll("1:($6*1000)", "set xrange [0:" + formatWith(T) + "]\n");
            g << "set title '(b) " << formatWith(t0, "%g") << "-" << formatWith(T, "%g") << " s'\n";
            plotAll("1:($6*1000)", "set xrange [" + formatWith(t0) + ":" + formatWith(T) + "]\n");
            g << "set autoscale x\nset xlabel 'w_{tip} [mm]'\nset ylabel 'dw_{tip}/dt "
                 "[mm/s]'\n";
            int panel = 0;
            for (const StudyCase* c : sel) {
                if (panel == 2) break;
                g << "set title "
                  << gnuplotQuote(std::string(panel == 0 ? "(c) " : "(d) ") + "phase portrait, " +
                                  toString(c->fidelity) + ", t >= " + formatWith(t0, "%g") + " s")
                  << "\nplot " << gnuplotQuote(out.getCaseCsv(*c))
                  << " using ($1 >= " << formatWith(t0) << " ? $6*1000 : 1/0):($7*1000)"
                  << " with lines lc rgb " << getFidelityColor(c->fidelity) << " notitle\n";
                ++panel;
            }
            g << "unset multiplot\n";
            out.plot(g.str(), out.getDir() + "/plots/torque_f" + formatWith(f, "%g") + "Hz_A" +
                                  formatWith(A, "%g") + "Nm.png");
        }
    if (driveAmplitudes_N_m_.size() > 1) writeAmplitudeSweep(spec, out);
    out.writeFile("results.csv", csv.str());
}

// The peak response after the drive against the amplitude, per frequency.
void TorqueSweepStudy::writeAmplitudeSweep(const StudySpec& spec, StudyOutputs& out) const {
    const std::vector<StudyCase>& cases = out.getCases();
    std::ostringstream d;
    d << "f_Hz,A_N_m";
    for (Fidelity fid : spec.fidelities)
        d << ',' << toString(fid) << "_window_max_mm," << toString(fid) << "_rate_ratio";
    d << '\n';
    for (double f : driveFrequencies_Hz_)
        for (double A : driveAmplitudes_N_m_) {
            d << formatWith(f) << ',' << formatWith(A);
            for (Fidelity fid : spec.fidelities)
                for (size_t i = 0; i < cases.size(); ++i)
                    if (cases[i].frequency_Hz == f && cases[i].amplitude_N_m == A &&
                        cases[i].fidelity == fid) {
                        const Json& j = out.getCaseJson(i);
                        const bool div = j["status"] == "diverged";
                        d << ','
                          << (div ? std::string("nan")
                                  : formatWith(j["window_max_abs_w_tip_m"].get<double>() * 1e3))
                          << ',' << formatWith(j["max_fold_rate_over_omega1"].get<double>());
                    }
            d << '\n';
        }
    out.writeFile("amplitude_sweep.csv", d.str());
    const std::string sweepCsv = out.getDir() + "/amplitude_sweep.csv";
    std::ostringstream g;
    g << "set datafile separator ','\nset datafile columnheaders\nset grid\nset logscale "
         "xy\nset key outside right\n"
         "set xlabel 'drive amplitude [N m]'\nset ylabel 'max |w_{tip}| after the drive "
         "[mm] (diverged: missing)'\n"
         "set title 'Torque sweep: bounded response after the drive; missing points "
         "diverged'\nplot ";
    int k = 0;
    for (double f : driveFrequencies_Hz_)
        for (size_t fi = 0; fi < spec.fidelities.size(); ++fi) {
            g << (k++ ? ", " : "") << gnuplotQuote(sweepCsv) << " using ($1 == " << formatWith(f)
              << " ? $2 : 1/0):" << 3 + 2 * fi << " with linespoints dt "
              << (spec.fidelities[fi] == Fidelity::Linear ? 2 : 1) << " title "
              << gnuplotQuote(formatWith(f, "%g") + " Hz " + toString(spec.fidelities[fi]));
        }
    g << "\n";
    out.plot(g.str(), out.getDir() + "/plots/amplitude_sweep.png", 1100, 700);
}

}  // namespace

std::unique_ptr<Study> makeTorqueSweepStudy() {
    return std::make_unique<TorqueSweepStudy>();
}

}  // namespace internal
}  // namespace flexfold
