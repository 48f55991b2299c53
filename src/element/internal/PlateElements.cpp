#include "element/internal/PlateElements.h"

#include "element/internal/Membrane.h"

#include <stdexcept>
#include <string>

namespace flexfold {
namespace internal {

using namespace SimTK;

int PlateData::firstCarrierQ(const State& s) const {
    return matter->getMobilizedBody(carriers[0]).getFirstQIndex(s);
}
int PlateData::firstCarrierU(const State& s) const {
    return matter->getMobilizedBody(carriers[0]).getFirstUIndex(s);
}

void PlateData::readZeta(const State& s, double* z) const {
    if (n == 0) return;
    const double* q = &s.getQ()[firstCarrierQ(s)];
    for (int k = 0; k < n; ++k) z[k] = q[zOff[k]];
}

void PlateData::readZetaDot(const State& s, double* zd) const {
    if (n == 0) return;
    const double* u = &s.getU()[firstCarrierU(s)];  // q̇ = u for both mobilizers
    for (int k = 0; k < n; ++k) zd[k] = u[zOff[k]];
}

void PlateData::toModal(const double* z, double* eta) const {
    for (int i = 0; i < n; ++i) {
        double acc = 0;
        const double* row = &Sinv[i * n];
        for (int j = 0; j < n; ++j) acc += row[j] * z[j];
        eta[i] = acc;
    }
}

std::shared_ptr<const PlateData::GridCache> PlateData::getGrid(int nu, int nv) const {
    std::lock_guard<std::mutex> lock(gridMutex);
    if (grid && grid->nu == nu && grid->nv == nv) return grid;
    auto g = std::make_shared<GridCache>();
    g->nu = nu;
    g->nv = nv;
    const Planform& pf = model->getPlanform();
    const bool fs = options.fidelity == Fidelity::Nonlinear;
    const int np = nu * nv;
    g->x.resize(np);
    g->y.resize(np);
    g->phi.resize(size_t(np) * n);
    if (fs) {
        g->H1.resize(size_t(np) * n * n);
        g->H2.resize(size_t(np) * n * n);
    }
    for (int iv = 0; iv < nv; ++iv)
        for (int iu = 0; iu < nu; ++iu) {
            const int p = iv * nu + iu;
            double x, y;
            pf.mapToPlane(double(iu) / (nu - 1), double(iv) / (nv - 1), x, y);
            g->x[p] = x;
            g->y[p] = y;
            if (n == 0) continue;  // rigid fidelity: the flat planform
            std::vector<FieldValue> fv(n);
            model->evalModes(n, x, y, fv.data());
            for (int i = 0; i < n; ++i) g->phi[size_t(p) * n + i] = fv[i].w;
            if (fs) model->evalH(n, x, y, &g->H1[size_t(p) * n * n], &g->H2[size_t(p) * n * n]);
        }
    grid = g;
    return grid;
}

// ------------------------------------------------------- elastic force ----

void PlateElasticForce::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&,
                                  Vector& mobilityForces) const {
    const PlateData& d = *d_;
    const int n = d.n;
    Buf z, zd;
    d.readZeta(s, z.data());
    const bool damped = !d.options.dampingRatio.empty();
    if (damped) d.readZetaDot(s, zd.data());
    double* out = &mobilityForces[d.firstCarrierU(s)];
    for (int k = 0; k < n; ++k) {
        const double* Kr = &d.K[k * n];
        double f = 0;
        for (int j = 0; j < n; ++j) f -= Kr[j] * z[j];
        if (damped) {
            const double* Cr = &d.C[k * n];
            for (int j = 0; j < n; ++j) f -= Cr[j] * zd[j];
        }
        out[d.zOff[k]] += f;
    }
    if (!d.W.empty()) {
        // −∂V4/∂η mapped to the carriers: f_ζ = S⁻ᵀ f_η.
        const int P = numPairs(n);
        Buf eta, fe;
        d.toModal(z.data(), eta.data());
        for (int i = 0; i < n; ++i) fe[i] = 0;
        addMembraneForce(d.W.data(), P, n, eta.data(), fe.data());
        for (int k = 0; k < n; ++k) {
            double fk = 0;
            for (int i = 0; i < n; ++i) fk += d.Sinv[i * n + k] * fe[i];
            out[d.zOff[k]] += fk;
        }
    }
}

Real PlateElasticForce::calcPotentialEnergy(const State& s) const {
    const PlateData& d = *d_;
    const int n = d.n;
    Buf z;
    d.readZeta(s, z.data());
    double e = 0;
    for (int k = 0; k < n; ++k) {
        const double* Kr = &d.K[k * n];
        double f = 0;
        for (int j = 0; j < n; ++j) f += Kr[j] * z[j];
        e += z[k] * f;
    }
    double v4 = 0;
    if (!d.W.empty()) {
        Buf eta;
        d.toModal(z.data(), eta.data());
        v4 = calcMembraneEnergy(d.W.data(), numPairs(n), n, eta.data());
    }
    return 0.5 * e + v4;
}

// ------------------------------------------- foreshortening constraint ----

PlateForeshorteningConstraint::PlateForeshorteningConstraint(SimbodyMatterSubsystem& matter,
                                                             std::shared_ptr<const PlateData> d)
    : Implementation(matter, 2 * int(d->inPlane.size()), 0, 0), d_(std::move(d)) {
    if (int(d_->inPlane.size()) > kMaxInPlaneCarriers)
        throw std::logic_error(
            "PlateForeshorteningConstraint: " + std::to_string(d_->inPlane.size()) +
            " in-plane carriers; at most " + std::to_string(kMaxInPlaneCarriers));
    // Constrained body 0 is F (the ancestor: every carrier is its child),
    // body k+1 is carrier k.
    addConstrainedBody(matter.getMobilizedBody(d_->frame));
    for (MobilizedBodyIndex c : d_->carriers) addConstrainedBody(matter.getMobilizedBody(c));
}

namespace {
// g = G z for one form G (n×n row-major).
inline void formTimes(const double* G, const double* z, int n, double* g) {
    for (int i = 0; i < n; ++i) {
        const double* r = G + i * n;
        double a = 0;
        for (int j = 0; j < n; ++j) a += r[j] * z[j];
        g[i] = a;
    }
}
inline double dot(const double* a, const double* b, int n) {
    double s = 0;
    for (int i = 0; i < n; ++i) s += a[i] * b[i];
    return s;
}
inline const Vec3& linear(const SpatialVec& v) {
    return v[1];
}
inline Vec3& updLinear(SpatialVec& v) {
    return v[1];
}
}  // namespace

void PlateForeshorteningConstraint::calcPositionErrors(
    const State&, const Array_<Transform, ConstrainedBodyIndex>& X_AB,
    const Array_<Real, ConstrainedQIndex>&, Array_<Real>& perr) const {
    const PlateData& d = *d_;
    const int n = d.n, nj = int(d.inPlane.size());
    Buf z, g;
    for (int k = 0; k < n; ++k) z[k] = X_AB[ConstrainedBodyIndex(k + 1)].p()[2];
    for (int r = 0; r < nj; ++r) {
        const int c = d.inPlane[r];
        const Vec3 off = X_AB[ConstrainedBodyIndex(c + 1)].p() - d.station[c];
        formTimes(&d.Gx[size_t(r) * n * n], z.data(), n, g.data());
        perr[2 * r] = off[0] - dot(z.data(), g.data(), n);
        formTimes(&d.Gy[size_t(r) * n * n], z.data(), n, g.data());
        perr[2 * r + 1] = off[1] - dot(z.data(), g.data(), n);
    }
}

void PlateForeshorteningConstraint::calcPositionDotErrors(
    const State& s, const Array_<SpatialVec, ConstrainedBodyIndex>& V_AB,
    const Array_<Real, ConstrainedQIndex>&, Array_<Real>& pverr) const {
    const PlateData& d = *d_;
    const int n = d.n, nj = int(d.inPlane.size());
    Buf z, zd, g;
    d.readZeta(s, z.data());
    for (int k = 0; k < n; ++k) zd[k] = linear(V_AB[ConstrainedBodyIndex(k + 1)])[2];
    for (int r = 0; r < nj; ++r) {
        const Vec3& v = linear(V_AB[ConstrainedBodyIndex(d.inPlane[r] + 1)]);
        formTimes(&d.Gx[size_t(r) * n * n], z.data(), n, g.data());
        pverr[2 * r] = v[0] - 2 * dot(zd.data(), g.data(), n);
        formTimes(&d.Gy[size_t(r) * n * n], z.data(), n, g.data());
        pverr[2 * r + 1] = v[1] - 2 * dot(zd.data(), g.data(), n);
    }
}

void PlateForeshorteningConstraint::calcPositionDotDotErrors(
    const State& s, const Array_<SpatialVec, ConstrainedBodyIndex>& A_AB,
    const Array_<Real, ConstrainedQIndex>&, Array_<Real>& paerr) const {
    const PlateData& d = *d_;
    const int n = d.n, nj = int(d.inPlane.size());
    Buf z, zd, zdd, g, gd;
    d.readZeta(s, z.data());
    d.readZetaDot(s, zd.data());
    for (int k = 0; k < n; ++k) zdd[k] = linear(A_AB[ConstrainedBodyIndex(k + 1)])[2];
    for (int r = 0; r < nj; ++r) {
        const Vec3& a = linear(A_AB[ConstrainedBodyIndex(d.inPlane[r] + 1)]);
        for (int c = 0; c < 2; ++c) {
            const double* G = (c == 0 ? d.Gx.data() : d.Gy.data()) + size_t(r) * n * n;
            formTimes(G, z.data(), n, g.data());
            formTimes(G, zd.data(), n, gd.data());
            paerr[2 * r + c] =
                a[c] - 2 * (dot(zd.data(), gd.data(), n) + dot(zdd.data(), g.data(), n));
        }
    }
}

void PlateForeshorteningConstraint::addInPositionConstraintForces(
    const State& s, const Array_<Real>& lambda, Array_<SpatialVec, ConstrainedBodyIndex>& F_A,
    Array_<Real, ConstrainedQIndex>&) const {
    const PlateData& d = *d_;
    const int n = d.n, nj = int(d.inPlane.size());
    // F_A += Gᵀ λ as body forces (Simbody's convention). Simbody calls this
    // with unit multipliers to build G M⁻¹ Gᵀ: skip the zero ones.
    Buf z, fz;
    bool any = false;
    d.readZeta(s, z.data());
    for (int k = 0; k < n; ++k) fz[k] = 0;
    Vec2 fIn[kMaxInPlaneCarriers];
    for (int r = 0; r < nj; ++r) {
        fIn[r] = Vec2(lambda[2 * r], lambda[2 * r + 1]);
        for (int a = 0; a < 2; ++a) {
            const double l = fIn[r][a];
            if (l == 0) continue;
            any = true;
            Buf g;
            const double* G = (a == 0 ? d.Gx.data() : d.Gy.data()) + size_t(r) * n * n;
            formTimes(G, z.data(), n, g.data());
            for (int j = 0; j < n; ++j) fz[j] -= 2 * l * g[j];
        }
    }
    if (!any) return;
    // Carrier origins in F (for the reactions on F).
    const double* q = &s.getQ()[d.firstCarrierQ(s)];
    SpatialVec& onF = F_A[ConstrainedBodyIndex(0)];
    auto apply = [&](int k, const Vec3& f, const Vec3& pointInF) {
        updLinear(F_A[ConstrainedBodyIndex(k + 1)]) += f;
        onF[0] -= pointInF % f;
        onF[1] -= f;
    };
    for (int k = 0; k < n; ++k) {
        Vec3 f(0, 0, fz[k]);
        Vec3 p = d.station[k];
        p[2] = z[k];
        for (int r = 0; r < nj; ++r)
            if (d.inPlane[r] == k) {
                f[0] = fIn[r][0];
                f[1] = fIn[r][1];
                p[0] += q[d.inPlaneQOff[r]];
                p[1] += q[d.inPlaneQOff[r] + 1];
            }
        if (f != Vec3(0)) apply(k, f, p);
    }
}

// ---------------------------------------------------------- plate load ----

void PlateLoadForce::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&,
                               Vector& mobilityForces) const {
    const PlateData& d = *d_;
    const int n = d.n;
    if (n == 0) return;  // rigid fidelity: no modes
    const double f = spec_.f(s.getTime());
    if (f == 0) return;
    // f_ζ = S⁻ᵀ Q with Q = f e_mode.
    double* out = &mobilityForces[d.firstCarrierU(s)];
    for (int k = 0; k < n; ++k) out[d.zOff[k]] += d.Sinv[spec_.mode * n + k] * f;
}

}  // namespace internal
}  // namespace flexfold
