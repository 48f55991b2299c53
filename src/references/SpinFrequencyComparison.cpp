// The "spin-frequencies" scenario of compare-references: the first five
// frequencies of the plate under steady spin about its hinge line, the
// rotating-frame frequencies of FlexiblePlate (runCampbell), the direct model
// and CalculiX against the Ritz value at rest plus the spin shift of the
// finest CalculiX mesh (CompareReferences.h).
#include "flexfold/references/CalculixDriver.h"
#include "flexfold/references/DirectModel.h"
#include "flexfold/studies/Campbell.h"
#include "references/internal/CompareScenario.h"
#include "util/Require.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace flexfold {
namespace internal {

using namespace SimTK;

namespace {

// Rotating-frame frequencies [rad/s], ascending (0 for a real root pair),
// of the direct model about the steady spin Ω about the hinge line: central
// differences of its accelerations in (η, η̇), eigenvalues of the first-order
// system.
std::vector<double> directSpinFrequencies(const std::shared_ptr<const PlateModel>& plate,
                                          Fidelity fid, int modes, double omega) {
    DirectModelOptions o;
    o.fidelity = fid;
    o.numModes = modes;
    const DirectModel dm(plate, DirectHinge::steady(omega), o);
    const DirectState s0 = dm.makeState(0);
    const int n = dm.getNumCoordinates(), m = dm.getNumModes();
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * m, 2 * m);
    A.topRightCorner(m, m).setIdentity();
    std::vector<double> q, u, ap(n), am(n);
    const double h = 1e-7;
    for (int j = 0; j < 2 * m; ++j) {
        for (int sign : {1, -1}) {
            q = s0.q;
            u = s0.u;
            (j < m ? q[1 + j] : u[1 + j - m]) += sign * h;
            dm.calcAccelerations(s0.time_s, q.data(), u.data(), sign > 0 ? ap.data() : am.data());
        }
        for (int i = 0; i < m; ++i) A(m + i, j) = (ap[1 + i] - am[1 + i]) / (2 * h);
    }
    const Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
    std::vector<double> w;
    int real = 0;
    for (int k = 0; k < 2 * m; ++k) {
        const double im = es.eigenvalues()[k].imag();
        if (im > 1e-9 * std::max(1.0, std::abs(es.eigenvalues()[k].real())))
            w.push_back(im);
        else if (std::abs(im) <= 1e-9 * std::max(1.0, std::abs(es.eigenvalues()[k].real())))
            ++real;
    }
    for (int k = 0; k < real / 2; ++k) w.push_back(0);
    std::sort(w.begin(), w.end());
    return w;
}

// Rotating-frame frequencies [rad/s] of FlexiblePlate (runCampbell) at the
// spin rates omegas (evenly spaced from 0), per rate the first ones ascending.
std::vector<std::vector<double>> flexiblePlateSpinFrequencies(
    const std::shared_ptr<const PlateModel>& plate, Fidelity fid, int modes,
    const std::vector<double>& omegas) {
    CampbellOptions co;
    co.axis = SpinAxis::HingeLine;
    co.fidelities = {fid};
    co.maxSpinRatio = omegas.back() / plate->getNaturalFrequency_rad_s(0);
    co.numPoints = int(omegas.size());
    co.numModes = modes;
    const CampbellResult r = runCampbell(plate, co);
    std::vector<std::vector<double>> w;
    for (const std::vector<double>& f : r.curves.at(0).frequencies_Hz) {
        w.emplace_back();
        for (double v : f) w.back().push_back(2 * Pi * v);
    }
    return w;
}

class SpinFrequencyComparison : public CompareScenario {
public:
    std::string getName() const override { return "spin-frequencies"; }
    bool usesCalculix() const override { return true; }
    int countRuns(const CompareRun& run) const override {
        const CompareReferencesOptions& o = run.options;
        return 3 * std::max<int>(1, int(o.ritzFunctions.size())) + 3 +
               (run.calculix ? int(o.calculixMeshes.size()) : 0);
    }
    void run(CompareRun& run, CompareReferencesResult& res) const override {
        const CompareReferencesOptions& o = run.options;
        const int nf = 5;
        const std::string S = getName();
        run.step(S + ": Ritz reference at rest (14 x 11)");
        const std::shared_ptr<const PlateModel> refPlate = makeCompareReferencesPlate(14);
        const double w0 = refPlate->getNaturalFrequency_rad_s(0);
        std::vector<double> omegas, rest(nf);
        for (int k = 0; k < o.spinPoints; ++k)
            omegas.push_back(o.spinMaxRatio * w0 * k / (o.spinPoints - 1));
        for (int i = 0; i < nf; ++i) rest[i] = refPlate->getNaturalFrequency_rad_s(i);
        struct SpinRun {
            CompareRow row;
            std::vector<std::vector<double>> w;  // w[spin rate][mode] [rad/s]
        };
        std::vector<SpinRun> runs;
        auto addRun = [&](const std::string& model, const std::string& resolution, int size,
                          int dof, double time_s, std::vector<std::vector<double>> w,
                          const std::string& note) {
            SpinRun r;
            r.row.scenario = S;
            r.row.model = model;
            r.row.resolution = resolution;
            r.row.size = size;
            r.row.dof = dof;
            r.row.time_s = time_s;
            r.row.note = note;
            r.w = std::move(w);
            runs.push_back(std::move(r));
        };
        std::vector<int> bases = o.ritzFunctions.empty() ? std::vector<int>{8} : o.ritzFunctions;
        std::sort(bases.begin(), bases.end());
        auto basisName = [](int nb) {
            return std::to_string(nb) + "x" + std::to_string(std::max(1, nb * 4 / 5));
        };
        // An assumed-mode model on the basis of nb functions (spinModes of
        // its modes): freqs(plate, modes) gives its frequencies at every rate.
        auto runModes = [&](const std::string& model, int nb, ForeshorteningModel fs,
                            const auto& freqs, const char* note) {
            run.step(S + ": " + model + ", " + basisName(nb));
            int m = 0;
            double t = 0;
            auto w = timed(
                o.repeats,
                [&] {
                    const auto plate = makeCompareReferencesPlate(nb, fs);
                    m = std::min(o.spinModes, plate->getNumModes());
                    return freqs(plate, m);
                },
                t);
            addRun(model, std::to_string(m) + " modes of " + basisName(nb), m, m, t, std::move(w),
                   note);
        };
        using Plate = std::shared_ptr<const PlateModel>;
        auto runPlate = [&](int nb, Fidelity fid, ForeshorteningModel fs) {
            runModes(
                std::string(toString(fid)) + " FlexiblePlate" +
                    (fs == ForeshorteningModel::Membrane ? " (membrane)" : ""),
                nb, fs,
                [&](const Plate& plate, int m) {
                    return flexiblePlateSpinFrequencies(plate, fid, m, omegas);
                },
                "runCampbell (linearize); time includes the plate's precomputation");
        };
        auto runDirect = [&](int nb, Fidelity fid) {
            runModes(
                std::string(toString(fid)) + " direct", nb, ForeshorteningModel::FibreWise,
                [&](const Plate& plate, int m) {
                    std::vector<std::vector<double>> r;
                    for (double om : omegas) r.push_back(directSpinFrequencies(plate, fid, m, om));
                    return r;
                },
                "central differences of the accelerations (fibre-wise foreshortening)");
        };
        for (int nb : bases) {
            runPlate(nb, Fidelity::Nonlinear, ForeshorteningModel::FibreWise);
            runPlate(nb, Fidelity::Nonlinear, ForeshorteningModel::Membrane);
            runDirect(nb, Fidelity::Nonlinear);
        }
        runPlate(bases.back(), Fidelity::Linear, ForeshorteningModel::FibreWise);
        runDirect(bases.back(), Fidelity::Linear);
        run.noteCalculixSkipped(res);
        int refRun = -1;
        if (run.calculix) {
            std::vector<int> meshes = o.calculixMeshes;
            std::sort(meshes.begin(), meshes.end());
            CalculixOptions co;
            co.executable = o.calculixExecutable;
            for (int ne : meshes) {
                const int nc = std::max(2, ne / 2);
                run.step(S + ": CalculiX S8R graded " + std::to_string(ne) + " x " +
                         std::to_string(nc) + ", " + std::to_string(omegas.size()) + " spin rates");
                // Graded towards the clamped root and the free edges (the
                // meshes of docs/calculix.md): the membrane prestress
                // concentrates at the clamped corners.
                const FeMeshOptions mesh = FeMeshOptions::graded(ne, nc);
                int nodes = 0;
                double t = 0;
                auto w = timed(
                    o.repeats,
                    [&] {
                        std::vector<std::vector<double>> r;
                        for (double om : omegas) {
                            const FeFrequencyResult fe =
                                CalculixDriver(co).calcFrequenciesUnderSpin(
                                    refPlate->getPlanform(), refPlate->getMaterial(), 12, mesh,
                                    SpinAxis::HingeLine, om);
                            r.emplace_back();
                            for (size_t k = 0; k < fe.omega_rad_s.size(); ++k)
                                if (fe.isOutOfPlane(int(k))) r.back().push_back(fe.omega_rad_s[k]);
                            nodes = int(fe.mesh.nodes.size());
                        }
                        return r;
                    },
                    t);
                addRun("CalculiX S8R graded",
                       std::to_string(ne) + "x" + std::to_string(nc) + " elements", ne * nc,
                       6 * nodes, t, std::move(w),
                       "NLGEOM + CENTRIF, then PERTURBATION *FREQUENCY; wall time includes the ccx "
                       "processes");
                refRun = int(runs.size()) - 1;
            }
        }
        std::string refWhat;
        if (refRun < 0) {
            for (size_t k = 0; k < runs.size(); ++k)
                if (runs[k].row.model == "nonlinear FlexiblePlate (membrane)")
                    refRun = int(k);  // the largest basis
            refWhat = "the membrane FlexiblePlate on the " + basisName(bases.back()) +
                      " basis (no CalculiX: not an independent reference)";
        } else {
            refWhat = "the finest CalculiX mesh (" + runs[refRun].row.resolution + ")";
        }
        runs[refRun].row.inReference = true;
        const std::vector<std::vector<double>>& src = runs[refRun].w;
        std::vector<std::vector<double>> ref(omegas.size(), std::vector<double>(nf));
        bool refOk = true;
        for (const auto& v : src) refOk = refOk && int(v.size()) >= nf;
        if (refOk)
            for (size_t j = 0; j < omegas.size(); ++j)
                for (int i = 0; i < nf; ++i)
                    ref[j][i] = std::sqrt(std::max(
                        0.0, rest[i] * rest[i] + src[j][i] * src[j][i] - src[0][i] * src[0][i]));
        const size_t J = omegas.size() - 1;
        const double k1ref =
            refOk ? (ref[J][0] * ref[J][0] - ref[0][0] * ref[0][0]) / (omegas[J] * omegas[J])
                  : kNaN;
        for (SpinRun& r : runs) {
            bool ok = refOk;
            for (const auto& v : r.w) ok = ok && int(v.size()) >= nf;
            if (!ok) {
                r.row.peakError = r.row.historyError = kNaN;
                r.row.note = "fewer than five frequencies";
            } else {
                double e = 0;
                for (size_t j = 0; j < omegas.size(); ++j)
                    for (int i = 0; i < nf; ++i)
                        e = std::max(e, std::abs(r.w[j][i] - ref[j][i]) / ref[j][i]);
                const double k1 =
                    (r.w[J][0] * r.w[J][0] - r.w[0][0] * r.w[0][0]) / (omegas[J] * omegas[J]);
                r.row.historyError = e;
                r.row.peakError = std::abs(k1 - k1ref) / std::abs(k1ref);
                char b[160];
                std::snprintf(b, sizeof b, "; k1 = %.4f; f1 at Omega/omega0 = %g: %.5g Hz", k1,
                              o.spinMaxRatio, r.w[J][0] / (2 * Pi));
                r.row.note += b;
            }
            res.rows.push_back(r.row);
        }
        std::string desc =
            S + ": about the hinge line at Omega/omega0 = 0.." + num(o.spinMaxRatio) + " (" +
            std::to_string(o.spinPoints) + " rates, omega0 = " + num(w0) +
            " rad/s); omega_ref^2 = (Ritz 14 x 11 at rest)^2 + the spin shift of " + refWhat;
        if (refOk) {
            desc += "; k1 = " + num(k1ref) + "; first five at the largest rate: ";
            for (int i = 0; i < nf; ++i)
                desc += num(ref[J][i] / (2 * Pi)) + (i + 1 < nf ? ", " : " Hz");
        }
        res.references.push_back(desc);
    }
};

}  // namespace

std::unique_ptr<const CompareScenario> makeSpinFrequencyComparison() {
    return std::make_unique<SpinFrequencyComparison>();
}

}  // namespace internal
}  // namespace flexfold
