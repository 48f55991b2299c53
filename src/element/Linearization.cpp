#include "flexfold/element/Linearization.h"

#include "util/Require.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flexfold {

using namespace SimTK;

namespace {
struct Layout {
    std::vector<const FlexiblePlate*> plates;
    std::vector<RigidCoordinate> rigid;
    int numPlateModes = 0;
    int size() const { return numPlateModes + int(rigid.size()); }
};

// Writes the configuration x = [η..., q_r...] and velocities v into s.
void setCoordinates(const MultibodySystem& system, const Layout& L, State& s,
                    const Eigen::VectorXd& x, const Eigen::VectorXd& v) {
    const SimbodyMatterSubsystem& matter = system.getMatterSubsystem();
    int off = 0;
    for (const FlexiblePlate* p : L.plates) {
        const int n = p->getNumModes();
        Vector eta(n), etad(n);
        for (int i = 0; i < n; ++i) {
            eta[i] = x[off + i];
            etad[i] = v[off + i];
        }
        p->setModalAmplitudes(s, eta);
        p->setModalRates(s, etad);
        off += n;
    }
    for (const RigidCoordinate& r : L.rigid) {
        const MobilizedBody& mb = matter.getMobilizedBody(r.body);
        s.updQ()[mb.getFirstQIndex(s) + r.which] = x[off];
        s.updU()[mb.getFirstUIndex(s) + r.which] = v[off];
        ++off;
    }
    // Prescribed motion (Motion::Steady etc.) fills its q and u.
    system.prescribe(s);
    // The plates' in-plane coordinates depend on η only; rate again after
    // rigid q's changed (they do not enter the foreshortening constraint).
    off = 0;
    for (const FlexiblePlate* p : L.plates) {
        const int n = p->getNumModes();
        Vector etad(n);
        for (int i = 0; i < n; ++i) etad[i] = v[off + i];
        p->setModalRates(s, etad);
        off += n;
    }
}

Eigen::VectorXd accelerations(const MultibodySystem& system, const Layout& L, State& s) {
    system.realize(s, Stage::Acceleration);
    const SimbodyMatterSubsystem& matter = system.getMatterSubsystem();
    Eigen::VectorXd a(L.size());
    int off = 0;
    const Vector& udot = s.getUDot();
    for (const FlexiblePlate* p : L.plates) {
        const int n = p->getNumModes();
        const EquivalentMechanism& m = p->getMechanism();
        Eigen::VectorXd zdd(n);
        for (int k = 0; k < n; ++k) {
            const MobilizedBody& mb = matter.getMobilizedBody(p->getCarrierBodies()[k]);
            zdd[k] = udot[mb.getFirstUIndex(s) + mb.getNumU(s) - 1];  // ζ is the carrier's last u
        }
        a.segment(off, n) = m.Sinv * zdd;
        off += n;
    }
    for (const RigidCoordinate& r : L.rigid) {
        const MobilizedBody& mb = matter.getMobilizedBody(r.body);
        a[off++] = udot[mb.getFirstUIndex(s) + r.which];
    }
    return a;
}
}  // namespace

LinearizationResult linearize(const MultibodySystem& system, const State& state,
                              const std::vector<const FlexiblePlate*>& plates,
                              const std::vector<RigidCoordinate>& rigid, double relativeStep) {
    Layout L;
    L.plates = plates;
    L.rigid = rigid;
    for (const FlexiblePlate* p : plates) {
        if (!p) throw std::invalid_argument("linearize: a plate pointer is null");
        L.numPlateModes += p->getNumModes();
    }
    const int n = L.size();
    if (n == 0)
        throw std::invalid_argument("linearize: no coordinates to linearise (rigid plates only?)");
    if (!(relativeStep > 0 && relativeStep < 1e-2))
        throw std::invalid_argument("linearize: relativeStep = " + internal::num(relativeStep) +
                                    " is outside the allowed range (0, 0.01)");

    // Reference coordinates.
    State s = state;
    system.prescribe(s);
    system.realize(s, Stage::Velocity);
    // Each rigid coordinate a q and u of a body of this system (else an
    // out-of-bounds read, or another body's coordinate).
    for (size_t k = 0; k < rigid.size(); ++k) {
        const SimbodyMatterSubsystem& matter = system.getMatterSubsystem();
        const RigidCoordinate& r = rigid[k];
        const std::string which = "linearize: rigid coordinate " + std::to_string(k) + ": ";
        if (!r.body.isValid() || int(r.body) >= matter.getNumBodies())
            throw std::invalid_argument(which + "body index " + std::to_string(int(r.body)) +
                                        " is not a body of the system; allowed: [0, " +
                                        std::to_string(matter.getNumBodies() - 1) + "]");
        const MobilizedBody& mb = matter.getMobilizedBody(r.body);
        const int nc = std::min(mb.getNumQ(s), mb.getNumU(s));
        if (r.which < 0 || r.which >= nc)
            throw std::invalid_argument(which + "which = " + std::to_string(r.which) + " of body " +
                                        std::to_string(int(r.body)) +
                                        " is outside the allowed range [0, " +
                                        std::to_string(nc - 1) + "] (the body's mobilizer has " +
                                        std::to_string(nc) + " coordinates)");
    }
    Eigen::VectorXd x0(n), v0(n);
    {
        int off = 0;
        for (const FlexiblePlate* p : plates) {
            const Vector eta = p->getModalAmplitudes(s), etad = p->getModalRates(s);
            for (int i = 0; i < eta.size(); ++i) {
                x0[off + i] = eta[i];
                v0[off + i] = etad[i];
            }
            off += eta.size();
        }
        const SimbodyMatterSubsystem& matter = system.getMatterSubsystem();
        for (const RigidCoordinate& r : rigid) {
            const MobilizedBody& mb = matter.getMobilizedBody(r.body);
            x0[off] = s.getQ()[mb.getFirstQIndex(s) + r.which];
            v0[off] = s.getU()[mb.getFirstUIndex(s) + r.which];
            ++off;
        }
    }
    // Step sizes: modal amplitudes scaled by sqrt(plate mass) (mass-normalised
    // units), rigid angles by 1 rad; rates by the first frequency.
    Eigen::VectorXd hx(n), hv(n);
    {
        int off = 0;
        for (const FlexiblePlate* p : plates) {
            const double sc = std::sqrt(p->getPlateModel().getMass_kg()) *
                              p->getPlateModel().getPlanform().span_m;
            const double w = p->getPlateModel().getNaturalFrequency_rad_s(0);
            for (int i = 0; i < p->getNumModes(); ++i) {
                hx[off + i] = relativeStep * sc;
                hv[off + i] = relativeStep * sc * w;
            }
            off += p->getNumModes();
        }
        for (int i = off; i < n; ++i) {
            hx[i] = relativeStep;
            hv[i] = relativeStep * 10;
        }
    }
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    A.block(0, n, n, n).setIdentity();
    for (int j = 0; j < 2 * n; ++j) {
        Eigen::VectorXd xp = x0, vp = v0, xm = x0, vm = v0;
        const double h = j < n ? hx[j] : hv[j - n];
        if (j < n) {
            xp[j] += h;
            xm[j] -= h;
        } else {
            vp[j - n] += h;
            vm[j - n] -= h;
        }
        State sp = s, sm = s;
        setCoordinates(system, L, sp, xp, vp);
        setCoordinates(system, L, sm, xm, vm);
        A.block(n, j, n, 1) =
            (accelerations(system, L, sp) - accelerations(system, L, sm)) / (2 * h);
    }
    Eigen::EigenSolver<Eigen::MatrixXd> es(A);
    if (es.info() != Eigen::Success)
        throw std::runtime_error("linearize: the eigenvalue solver failed");
    LinearizationResult r;
    r.maxRealPart = -1e300;
    struct Root {
        double f, g;
        int k;
    };
    std::vector<Root> roots;
    for (int k = 0; k < 2 * n; ++k) {
        const std::complex<double> l = es.eigenvalues()[k];
        r.maxRealPart = std::max(r.maxRealPart, l.real());
        if (l.imag() < 0) continue;                   // one per conjugate pair
        if (l.imag() == 0 && l.real() < 0) continue;  // overdamped / stable real root
        roots.push_back({l.imag() / (2 * Pi), l.real(), k});
    }
    std::sort(roots.begin(), roots.end(), [](const Root& a, const Root& b) { return a.f < b.f; });
    for (const Root& rt : roots) {
        r.frequencies_Hz.push_back(rt.f);
        r.growthRate.push_back(rt.g);
        std::vector<double> shape(L.numPlateModes);
        for (int i = 0; i < L.numPlateModes; ++i) shape[i] = std::abs(es.eigenvectors()(i, rt.k));
        r.etaShape.push_back(shape);
        int imax = 0;
        for (int i = 1; i < n; ++i)
            if (std::abs(es.eigenvectors()(i, rt.k)) > std::abs(es.eigenvectors()(imax, rt.k)))
                imax = i;
        const std::complex<double> pivot = es.eigenvectors()(imax, rt.k);
        std::vector<double> real(n, 0.0);
        if (std::abs(pivot) > 0)
            for (int i = 0; i < n; ++i) real[i] = (es.eigenvectors()(i, rt.k) / pivot).real();
        r.modeShape.push_back(real);
    }
    return r;
}

}  // namespace flexfold
