// The "frequencies" scenario of compare-references: the first five clamped
// frequencies of the plate of makeCompareReferencesPlate against a 14 x 11
// Ritz basis: smaller Ritz bases, rigid-segment grids and CalculiX S8R meshes
// (CompareReferences.h).
#include "flexfold/references/RigidSegmentGrid.h"
#include "references/internal/CalculixFrequencies.h"
#include "references/internal/CompareScenario.h"
#include "util/LineFit.h"
#include "util/Require.h"

#include "SimTKsimbody.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace flexfold {
namespace internal {

using namespace SimTK;

namespace {

// The frequencies compared.
constexpr int kFrequencies = 5;

// The errors of the frequencies w against ref: of the first, and the largest
// relative error of the first kFrequencies; NaN and the note `few` when w has
// fewer.
void setErrors(const std::vector<double>& w, const std::vector<double>& ref, const char* few,
               CompareRow& row) {
    if (int(w.size()) < kFrequencies) {
        row.peakError = row.historyError = kNaN;
        row.note = few;
        return;
    }
    double e = 0;
    for (int k = 0; k < kFrequencies; ++k) e = std::max(e, std::abs(w[k] - ref[k]) / ref[k]);
    row.peakError = std::abs(w[0] - ref[0]) / ref[0];
    row.historyError = e;
}

class FrequencyComparison : public CompareScenario {
public:
    std::string getName() const override { return "frequencies"; }
    bool usesCalculix() const override { return true; }
    int countRuns(const CompareRun& run) const override {
        const CompareReferencesOptions& o = run.options;
        return 1 + int(o.ritzFunctions.size()) + int(o.gridStrips.size()) +
               (run.calculix ? int(o.calculixMeshes.size()) : 0);
    }
    void run(CompareRun& run, CompareReferencesResult& res) const override {
        const CompareReferencesOptions& o = run.options;
        const std::string S = getName();
        run.step(S + ": Ritz reference (14 x 11)");
        const std::shared_ptr<const PlateModel> refPlate = makeCompareReferencesPlate(14);
        std::vector<double> ref(kFrequencies);
        for (int k = 0; k < kFrequencies; ++k) ref[k] = refPlate->getNaturalFrequency_rad_s(k);
        res.references.push_back(S +
                                 ": Ritz values of a 14 x 11 polynomial basis, 1 m x 0.5 m x 2 mm "
                                 "aluminium plate (nu = 0.3), first five: " +
                                 num(ref[0] / (2 * Pi)) + ", " + num(ref[1] / (2 * Pi)) + ", " +
                                 num(ref[2] / (2 * Pi)) + ", " + num(ref[3] / (2 * Pi)) + ", " +
                                 num(ref[4] / (2 * Pi)) + " Hz");
        for (int nb : o.ritzFunctions) {
            run.step(S + ": Ritz " + std::to_string(nb));
            CompareRow row;
            const auto plate = timed(
                o.repeats, [&] { return makeCompareReferencesPlate(nb); }, row.time_s);
            std::vector<double> w(kFrequencies);
            for (int k = 0; k < kFrequencies; ++k) w[k] = plate->getNaturalFrequency_rad_s(k);
            row.scenario = S;
            row.model = "Ritz";
            row.resolution =
                std::to_string(nb) + "x" + std::to_string(std::max(1, nb * 4 / 5)) + " functions";
            row.size = row.dof = plate->getNumModes();
            setErrors(w, ref, "", row);
            row.note = "the modes FlexiblePlate and the direct model use";
            res.rows.push_back(row);
        }
        const RigidSegmentGridPlate gp = RigidSegmentGridPlate::fromPlateModel(*refPlate);
        for (int ny : o.gridStrips) {
            const int nx = 2 * ny;
            run.step(S + ": segment grid " + std::to_string(nx) + " x " + std::to_string(ny));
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
            row.scenario = S;
            row.model = "segment grid";
            row.resolution = std::to_string(nx) + "x" + std::to_string(ny);
            row.size = row.dof = nx * ny;
            setErrors(w, ref, "fewer than five modes", row);
            res.rows.push_back(row);
        }
        run.noteCalculixSkipped(res);
        if (run.calculix) {
            for (int ne : o.calculixMeshes) {
                const int nc = std::max(2, ne / 2);
                run.step(S + ": CalculiX S8R " + std::to_string(ne) + " x " + std::to_string(nc));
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
                row.scenario = S;
                row.model = "CalculiX S8R";
                row.resolution = std::to_string(ne) + "x" + std::to_string(nc) + " elements";
                row.size = ne * nc;
                row.dof = nodes * 6;
                setErrors(w, ref, "fewer than five out-of-plane modes", row);
                row.note = row.note.empty() ? "wall time includes the ccx process" : row.note;
                res.rows.push_back(row);
            }
        }
        // Grid of equal accuracy against the cheapest Ritz basis: e and t
        // fitted as powers of the strips.
        std::vector<double> x, le, lt;
        for (const CompareRow& r : res.rows)
            if (r.scenario == S && r.model == "segment grid" && std::isfinite(r.historyError) &&
                r.time_s > 0) {
                x.push_back(std::log(std::sqrt(r.size / 2.0)));
                le.push_back(std::log(r.historyError));
                lt.push_back(std::log(r.time_s));
            }
        // The cheapest Ritz basis: the smallest, whatever the order of the options.
        const CompareRow* ritz = nullptr;
        for (const CompareRow& r : res.rows)
            if (r.scenario == S && r.model == "Ritz" && r.time_s > 0 &&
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
                res.ratios.push_back(
                    {S + ": segment grid at " + num(100 * e) + "% / Ritz (" + r.resolution + ")",
                     t / r.time_s, detail});
            }
        }
    }
};

}  // namespace

std::unique_ptr<const CompareScenario> makeFrequencyComparison() {
    return std::make_unique<FrequencyComparison>();
}

}  // namespace internal
}  // namespace flexfold
