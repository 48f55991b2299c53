// study = "compare": one scenario in several fidelities; per output the
// RMS and peak difference to the reference fidelity over the window, both
// dominant frequencies, and the outputs overlaid.
#include "studies/internal/StudyParts.h"

#include "flexfold/util/Gnuplot.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace flexfold {
namespace internal {

namespace {

/** The columns of a CSV file (lines starting with '#' skipped). */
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

class CompareStudy : public TimeDomainStudy {
public:
    StudyKind getKind() const override { return StudyKind::Compare; }

    std::vector<Fidelity> getDefaultFidelities() const override {
        return {Fidelity::Rigid, Fidelity::Linear, Fidelity::Nonlinear};
    }

    void readTable(const toml::table& root, const StudySpec& spec) override;

    std::vector<StudyCase> makeCases(const StudySpec& spec) const override {
        std::vector<StudyCase> cases;
        for (Fidelity fid : spec.fidelities) {
            StudyCase c;
            c.fidelity = fid;
            c.id = toString(fid);
            c.scenario = spec.base;
            cases.push_back(std::move(c));
        }
        return cases;
    }

    // Fidelities are listed once, so no two cases share an id.
    std::string describeSameId(const StudyCase& first, const StudyCase&) const override {
        return "fidelities '" + first.id + "'";
    }

    void addCaseParameters(const StudyCase&, Json&) const override {}

    void writeOutputs(const StudySpec& spec, StudyOutputs& out) const override;

private:
    std::vector<std::string> outputs_;  // timeseries.csv column names
    Fidelity reference_ = Fidelity::Nonlinear;
};

void CompareStudy::readTable(const toml::table& root, const StudySpec& spec) {
    TableReader r = TableReader::optional(root, spec.fileName, "compare");
    checkKeysAndAngleUnits(root, r,
                           {"outputs", "reference", "window_start_s", "divergence_limit_m"});
    const std::vector<std::string> columns(getTimeSeriesColumns().begin() + 1,
                                           getTimeSeriesColumns().end());  // not t_s
    outputs_ = {"w_tip_m", "tip_z_m", "theta2_deg"};
    if (r.has("outputs")) {
        const toml::node* n = root.at_path("compare.outputs").node();
        const toml::array* a = n ? n->as_array() : nullptr;
        std::string allowed;
        for (const auto& c : columns) allowed += (allowed.empty() ? "" : ", ") + c;
        if (!a || a->empty()) r.fail("outputs", "expected a non-empty array of: " + allowed);
        outputs_.clear();
        for (size_t i = 0; i < a->size(); ++i) {
            const auto* s = a->get(i)->as_string();
            if (!s || std::find(columns.begin(), columns.end(), s->get()) == columns.end())
                r.fail("outputs", "element " + std::to_string(i + 1) +
                                      (s ? " '" + s->get() + "' (did you mean '" +
                                               nearestKey(s->get(), columns) + "'?)"
                                         : std::string()) +
                                      " is not an output; allowed: " + allowed);
            outputs_.push_back(s->get());
        }
    }
    reference_ =
        fidelityFromString(r.getString("reference", "nonlinear", {"rigid", "linear", "nonlinear"}));
    if (std::find(spec.fidelities.begin(), spec.fidelities.end(), reference_) ==
        spec.fidelities.end())
        r.fail("reference", "not among the study's fidelities");
    readWindowStart(r, spec);
    readDivergenceLimit(r, spec);
}

void CompareStudy::writeOutputs(const StudySpec& spec, StudyOutputs& out) const {
    const std::vector<StudyCase>& cases = out.getCases();
    const std::vector<std::string>& columns = getTimeSeriesColumns();
    size_t ref = 0;
    for (size_t i = 0; i < cases.size(); ++i)
        if (cases[i].fidelity == reference_) ref = i;
    std::vector<Table> tabs;
    for (const StudyCase& c : cases) tabs.push_back(readCsv(out.getCaseCsv(c)));
    std::ostringstream csv;
    csv << "output,fidelity,reference,rms_difference,peak_difference,rms_reference,dominant_"
           "frequency_Hz,"
           "reference_dominant_frequency_Hz,compared_until_s\n";
    const double dt = spec.base.reportInterval_s;
    Json diffs = Json::array();
    for (const std::string& output : outputs_) {
        const Table& R = tabs[ref];
        const int rc = R.col(output);
        for (size_t i = 0; i < cases.size(); ++i) {
            const Table& X = tabs[i];
            const int xc = X.col(output);
            if (rc < 0 || xc < 0) continue;
            const size_t n = std::min(R.cols[0].size(), X.cols[0].size());
            double s2 = 0, peak = 0, r2 = 0;
            size_t m = 0;
            std::vector<double> xs, rs;
            for (size_t k = 0; k < n; ++k) {
                if (R.cols[0][k] < windowStart_s - 1e-9) continue;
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
            csv << output << ',' << toString(cases[i].fidelity) << ',' << toString(reference_)
                << ',' << formatWith(rms) << ',' << formatWith(peak) << ',' << formatWith(rmsRef)
                << ',' << formatWith(fx) << ',' << formatWith(fr) << ',' << formatWith(until)
                << '\n';
            diffs.push_back({{"output", output},
                             {"fidelity", toString(cases[i].fidelity)},
                             {"reference", toString(reference_)},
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
          << gnuplotQuote(output) << "\nset title "
          << gnuplotQuote(spec.base.fileName + ": " + output + " in every fidelity") << "\nplot ";
        const int col =
            1 + int(std::find(columns.begin(), columns.end(), output) - columns.begin());
        for (size_t i = 0; i < cases.size(); ++i)
            g << (i ? ", " : "") << gnuplotQuote(out.getCaseCsv(cases[i])) << " using 1:" << col
              << " with lines lc rgb " << getFidelityColor(cases[i].fidelity) << " dt " << i + 1
              << " title " << gnuplotQuote(toString(cases[i].fidelity));
        g << "\n";
        out.plot(g.str(), out.getDir() + "/plots/compare_" + output + ".png", 1100, 600);
    }
    out.updSummary()["differences"] = diffs;
    out.writeFile("results.csv", csv.str());
}

}  // namespace

std::unique_ptr<Study> makeCompareStudy() {
    return std::make_unique<CompareStudy>();
}

}  // namespace internal
}  // namespace flexfold
