#include "element/internal/PlatePointConstraints.h"

#include "util/Require.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace flexfold {
namespace internal {

using namespace SimTK;

namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// out = H z for an n×n row-major H.
inline void formTimes(const double* H, const double* z, int n, double* out) {
    for (int i = 0; i < n; ++i) {
        const double* r = H + i * n;
        double a = 0;
        for (int j = 0; j < n; ++j) a += r[j] * z[j];
        out[i] = a;
    }
}
inline double dotn(const double* a, const double* b, int n) {
    double s = 0;
    for (int i = 0; i < n; ++i) s += a[i] * b[i];
    return s;
}

const ConstrainedBodyIndex kF(0);
inline ConstrainedBodyIndex carrier(int k) {
    return ConstrainedBodyIndex(k + 1);
}

// H1 and H2 at (x, y), n×n row-major each.
void evalHAt(const PlateModel& model, int n, double x, double y, RowMajor& H1, RowMajor& H2) {
    H1.resize(n, n);
    H2.resize(n, n);
    model.evalH(n, x, y, H1.data(), H2.data());
}

// ∂H1/∂y and ∂H2/∂x at (x, y), by differences in the planform's mapped
// coordinates (s, t) in [0, 1]² (x = s a, y = y_LE(x) + t c(x)), central
// inside and one-sided second order on an edge or a corner, where a step
// along x or y would leave the planform. Step 1e-5: truncation and
// round-off both near 1e-10 of the field. With y_s = ∂y/∂s at fixed t:
//   ∂/∂y = (1/c) ∂/∂t,   ∂/∂x = (∂/∂s − y_s ∂/∂y)/a.
void inPlaneGradients(const PlateModel& model, int n, double x, double y, RowMajor& dH1dy,
                      RowMajor& dH2dx) {
    const Planform& pf = model.getPlanform();
    double s0, t0;
    pf.mapFromPlane(x, y, s0, t0);
    s0 = std::min(std::max(s0, 0.0), 1.0);
    t0 = std::min(std::max(t0, 0.0), 1.0);
    const double k = 1e-5;
    // d/du of (H1, H2) along the mapped direction (ds, dt) at (s0, t0).
    auto derivative = [&](double ds, double dt, RowMajor& d1, RowMajor& d2) {
        auto at = [&](double u, RowMajor& a1, RowMajor& a2) {
            double xx, yy;
            pf.mapToPlane(s0 + u * ds, t0 + u * dt, xx, yy);
            evalHAt(model, n, xx, yy, a1, a2);
        };
        const double c0 = ds != 0 ? s0 : t0;
        RowMajor p1, p2, m1, m2, q1, q2;
        if (c0 - k >= 0 && c0 + k <= 1) {
            at(k, p1, p2);
            at(-k, m1, m2);
            d1 = (p1 - m1) / (2 * k);
            d2 = (p2 - m2) / (2 * k);
        } else {
            const double sg = c0 + 2 * k <= 1 ? 1.0 : -1.0;
            at(0, q1, q2);
            at(sg * k, p1, p2);
            at(sg * 2 * k, m1, m2);
            d1 = sg * (-3 * q1 + 4 * p1 - m1) / (2 * k);
            d2 = sg * (-3 * q2 + 4 * p2 - m2) / (2 * k);
        }
    };
    RowMajor dH1dt, dH2dt, dH1ds, dH2ds;
    derivative(0, 1, dH1dt, dH2dt);
    derivative(1, 0, dH1ds, dH2ds);
    const double a = pf.span_m, c = pf.chordAt(x);
    const double ys =
        a * (std::tan(pf.leadingEdgeSweep_rad) +
             t0 * (std::tan(pf.trailingEdgeSweep_rad) - std::tan(pf.leadingEdgeSweep_rad)));
    dH1dy = dH1dt / c;
    const RowMajor dH2dy = dH2dt / c;
    dH2dx = (dH2ds - ys * dH2dy) / a;
}

// H in carrier coordinates: S⁻ᵀ H S⁻¹, symmetrised, into a row-major vector.
std::vector<double> toCarriers(const RowMajor& H, const RowMajor& Sinv) {
    const int n = int(H.rows());
    const RowMajor Hs = 0.5 * (H + H.transpose());
    const RowMajor Hc = Sinv.transpose() * Hs * Sinv;
    const RowMajor Hcs = 0.5 * (Hc + Hc.transpose());
    return std::vector<double>(Hcs.data(), Hcs.data() + size_t(n) * n);
}

}  // namespace

// ------------------------------------------------------------ point data ----

std::shared_ptr<const PlatePointData> PlatePointData::make(const PlateData& d, double x, double y) {
    auto pd = std::make_shared<PlatePointData>();
    pd->x = x;
    pd->y = y;
    const int n = pd->n = d.n;
    pd->foreshortening = d.options.fidelity == Fidelity::Nonlinear && n > 0;
    if (n == 0) return pd;
    std::vector<FieldValue> fv(static_cast<size_t>(n));
    d.model->evalModes(n, x, y, fv.data());
    const Eigen::Map<const RowMajor> Sinv(d.Sinv.data(), n, n);
    // w = φᵀ η = φᵀ S⁻¹ ζ: the carrier-coordinate row is (S⁻ᵀ φ)ᵀ.
    for (int k = 0; k < n; ++k) {
        double a = 0, ax = 0, ay = 0;
        for (int i = 0; i < n; ++i) {
            a += Sinv(i, k) * fv[size_t(i)].w;
            ax += Sinv(i, k) * fv[size_t(i)].wx;
            ay += Sinv(i, k) * fv[size_t(i)].wy;
        }
        pd->cw[size_t(k)] = a;
        pd->cwx[size_t(k)] = ax;
        pd->cwy[size_t(k)] = ay;
    }
    if (pd->foreshortening) {
        RowMajor H1, H2, dH1dy, dH2dx;
        evalHAt(*d.model, n, x, y, H1, H2);
        inPlaneGradients(*d.model, n, x, y, dH1dy, dH2dx);
        const RowMajor S = Sinv;
        pd->H1 = toCarriers(H1, S);
        pd->H2 = toCarriers(H2, S);
        // θz = ½ (∂U_y/∂x − ∂U_x/∂y) = −¼ ηᵀ (∂H2/∂x − ∂H1/∂y) η.
        pd->Hz = toCarriers(-0.25 * (dH2dx - dH1dy), S);
    }
    return pd;
}

// ----------------------------------------------------- point kinematics ----

namespace {
void calcPointRelative(const PlatePointData& pd, bool frame, const double* z, const double* zd,
                       const double* zdd, PointRelative& r) {
    const int n = pd.n;
    const bool fs = pd.foreshortening;
    Buf h1z, h2z, hzz, h1zd, h2zd, hzzd;
    const double w = dotn(pd.cw.data(), z, n);
    double ux = 0, uy = 0, thz = 0;
    if (fs) {
        formTimes(pd.H1.data(), z, n, h1z.data());
        formTimes(pd.H2.data(), z, n, h2z.data());
        ux = -0.5 * dotn(z, h1z.data(), n);
        uy = -0.5 * dotn(z, h2z.data(), n);
        if (frame) {
            formTimes(pd.Hz.data(), z, n, hzz.data());
            thz = dotn(z, hzz.data(), n);
        }
    }
    r.p = Vec3(pd.x + ux, pd.y + uy, w);
    if (frame) r.g = 0.5 * Vec3(dotn(pd.cwy.data(), z, n), -dotn(pd.cwx.data(), z, n), thz);
    if (zd) {
        double uxd = 0, uyd = 0, thzd = 0;
        if (fs) {
            uxd = -dotn(zd, h1z.data(), n);
            uyd = -dotn(zd, h2z.data(), n);
            if (frame) thzd = 2 * dotn(zd, hzz.data(), n);
        }
        r.v = Vec3(uxd, uyd, dotn(pd.cw.data(), zd, n));
        if (frame) r.gd = 0.5 * Vec3(dotn(pd.cwy.data(), zd, n), -dotn(pd.cwx.data(), zd, n), thzd);
    }
    if (zd && zdd) {
        double uxdd = 0, uydd = 0, thzdd = 0;
        if (fs) {
            formTimes(pd.H1.data(), zd, n, h1zd.data());
            formTimes(pd.H2.data(), zd, n, h2zd.data());
            uxdd = -(dotn(zdd, h1z.data(), n) + dotn(zd, h1zd.data(), n));
            uydd = -(dotn(zdd, h2z.data(), n) + dotn(zd, h2zd.data(), n));
            if (frame) {
                formTimes(pd.Hz.data(), zd, n, hzzd.data());
                thzdd = 2 * (dotn(zdd, hzz.data(), n) + dotn(zd, hzzd.data(), n));
            }
        }
        r.a = Vec3(uxdd, uydd, dotn(pd.cw.data(), zdd, n));
        if (frame)
            r.gdd = 0.5 * Vec3(dotn(pd.cwy.data(), zdd, n), -dotn(pd.cwx.data(), zdd, n), thzdd);
    }
    if (!frame) return;
    // Gibbs vector g: R = I + 2c([g]× + g gᵀ − |g|² I), c = 1/(1 + |g|²);
    // w = 2c (ġ + g × ġ); ẇ = −2c (g·ġ) w + 2c (g̈ + g × g̈).
    const Vec3& g = r.g;
    const double gg = dot(g, g), c = 1 / (1 + gg);
    Mat33 R;
    R(0, 0) = 1 + 2 * c * (g[0] * g[0] - gg);
    R(1, 1) = 1 + 2 * c * (g[1] * g[1] - gg);
    R(2, 2) = 1 + 2 * c * (g[2] * g[2] - gg);
    R(0, 1) = 2 * c * (g[0] * g[1] - g[2]);
    R(1, 0) = 2 * c * (g[0] * g[1] + g[2]);
    R(0, 2) = 2 * c * (g[0] * g[2] + g[1]);
    R(2, 0) = 2 * c * (g[0] * g[2] - g[1]);
    R(1, 2) = 2 * c * (g[1] * g[2] - g[0]);
    R(2, 1) = 2 * c * (g[1] * g[2] + g[0]);
    r.R = Rotation(R, true);
    if (zd) r.w = 2 * c * (r.gd + g % r.gd);
    if (zd && zdd) r.b = -2 * c * dot(g, r.gd) * r.w + 2 * c * (r.gdd + g % r.gdd);
}
}  // namespace

PlatePointConstraintBase::PlatePointConstraintBase(SimbodyMatterSubsystem& matter, int numEquations,
                                                   std::shared_ptr<const PlateData> d,
                                                   std::shared_ptr<const PlatePointData> point,
                                                   const MobilizedBody& other, bool frame)
    : Implementation(matter, numEquations, 0, 0),
      d_(std::move(d)),
      pd_(std::move(point)),
      frame_(frame) {
    addConstrainedBody(matter.getMobilizedBody(d_->frame));
    for (MobilizedBodyIndex c : d_->carriers) addConstrainedBody(matter.getMobilizedBody(c));
    addConstrainedBody(other);
}

void PlatePointConstraintBase::calcRelative(const double* z, const double* zd, const double* zdd,
                                            PointRelative& r) const {
    calcPointRelative(*pd_, frame_, z, zd, zdd, r);
}

void PlatePointConstraintBase::pointPosition(const Array_<Transform, ConstrainedBodyIndex>& X_AB,
                                             PointInAncestor& P, PointRelative& r) const {
    const int n = d_->n;
    const Transform& X_AF = X_AB[kF];
    const Vec3 ez = X_AF.R().z().asVec3();
    Buf z;
    for (int k = 0; k < n; ++k) z[size_t(k)] = dot(ez, X_AB[carrier(k)].p() - X_AF.p());
    calcRelative(z.data(), nullptr, nullptr, r);
    P.p = X_AF * r.p;
    if (frame_) P.R = X_AF.R() * r.R;
}

void PlatePointConstraintBase::pointVelocity(const State& s,
                                             const Array_<SpatialVec, ConstrainedBodyIndex>& V_AB,
                                             PointInAncestor& P, PointRelative& r) const {
    const int n = d_->n;
    const Transform& X_AF = getBodyTransformFromState(s, kF);
    const SpatialVec& V_AF = V_AB[kF];
    const Vec3 ez = X_AF.R().z().asVec3();
    Buf z, zd;
    for (int k = 0; k < n; ++k) {
        const Vec3 rk = getBodyOriginLocationFromState(s, carrier(k)) - X_AF.p();
        z[size_t(k)] = dot(ez, rk);
        zd[size_t(k)] = dot(ez, V_AB[carrier(k)][1] - V_AF[1] - V_AF[0] % rk);
    }
    calcRelative(z.data(), zd.data(), nullptr, r);
    const Vec3 rP = X_AF.R() * r.p;
    P.p = X_AF.p() + rP;
    P.v = V_AF[1] + V_AF[0] % rP + X_AF.R() * r.v;
    if (frame_) {
        P.R = X_AF.R() * r.R;
        P.w = V_AF[0] + X_AF.R() * r.w;
    }
}

void PlatePointConstraintBase::pointAcceleration(
    const State& s, const Array_<SpatialVec, ConstrainedBodyIndex>& A_AB, PointInAncestor& P,
    PointRelative& r) const {
    const int n = d_->n;
    const Transform& X_AF = getBodyTransformFromState(s, kF);
    const SpatialVec& V_AF = getBodyVelocityFromState(s, kF);
    const SpatialVec& A_AF = A_AB[kF];
    const Vec3& w = V_AF[0];
    const Vec3 ez = X_AF.R().z().asVec3();
    Buf z, zd, zdd;
    for (int k = 0; k < n; ++k) {
        const Vec3 rk = getBodyOriginLocationFromState(s, carrier(k)) - X_AF.p();
        const Vec3 rdk = getBodyOriginVelocityFromState(s, carrier(k)) - V_AF[1];
        z[size_t(k)] = dot(ez, rk);
        zd[size_t(k)] = dot(ez, rdk - w % rk);
        // ζ̈ = e_z · (r̈ − ẇ × r − 2 w × ṙ + w × (w × r)), all in A.
        zdd[size_t(k)] =
            dot(ez, A_AB[carrier(k)][1] - A_AF[1] - A_AF[0] % rk - 2 * (w % rdk) + w % (w % rk));
    }
    calcRelative(z.data(), zd.data(), zdd.data(), r);
    const Vec3 rP = X_AF.R() * r.p;
    const Vec3 vrel = X_AF.R() * r.v;
    P.p = X_AF.p() + rP;
    P.v = V_AF[1] + w % rP + vrel;
    P.a = A_AF[1] + A_AF[0] % rP + w % (w % rP) + 2 * (w % vrel) + X_AF.R() * r.a;
    if (frame_) {
        const Vec3 wrel = X_AF.R() * r.w;
        P.R = X_AF.R() * r.R;
        P.w = w + wrel;
        P.b = A_AF[0] + w % wrel + X_AF.R() * r.b;
    }
}

void PlatePointConstraintBase::positionFromState(const State& s, Buf& z, PointRelative& r) const {
    const int n = d_->n;
    const Transform& X_AF = getBodyTransformFromState(s, kF);
    const Vec3 ez = X_AF.R().z().asVec3();
    for (int k = 0; k < n; ++k)
        z[size_t(k)] = dot(ez, getBodyOriginLocationFromState(s, carrier(k)) - X_AF.p());
    calcRelative(z.data(), nullptr, nullptr, r);
}

void PlatePointConstraintBase::applyAtPoint(const State& s, const Buf& z, const PointRelative& r,
                                            const Vec3& f_A, const Vec3& t_A,
                                            Array_<SpatialVec, ConstrainedBodyIndex>& F_A) const {
    const PlatePointData& pd = *pd_;
    const int n = d_->n;
    const Transform& X_AF = getBodyTransformFromState(s, kF);
    const Vec3 ez = X_AF.R().z().asVec3();
    // The rigid part: on F at the deformed point, and the torque.
    addInStationForce(s, kF, r.p, f_A, F_A);
    if (frame_) addInBodyTorque(s, kF, t_A, F_A);
    if (n == 0) return;
    // The modal part: Q_k = f_F · ∂p_FP/∂ζ_k + t_F · ∂w_FP/∂ζ̇_k, applied as
    // a force along F's z on carrier k and its reaction on F at the carrier.
    const Vec3 f_F = ~X_AF.R() * f_A;
    Vec3 mu(0);
    if (frame_) {
        const Vec3 t_F = ~X_AF.R() * t_A;
        const double c = 1 / (1 + dot(r.g, r.g));
        mu = 2 * c * (t_F - r.g % t_F);  // Wᵀ t_F, W = 2c (I + [g]×)
    }
    Buf h1z, h2z, hzz;
    if (pd.foreshortening) {
        formTimes(pd.H1.data(), z.data(), n, h1z.data());
        formTimes(pd.H2.data(), z.data(), n, h2z.data());
        if (frame_) formTimes(pd.Hz.data(), z.data(), n, hzz.data());
    }
    double sumQ = 0;
    Vec3 sumQr(0);
    for (int k = 0; k < n; ++k) {
        const size_t kk = size_t(k);
        double Q = f_F[2] * pd.cw[kk];
        if (pd.foreshortening) Q -= f_F[0] * h1z[kk] + f_F[1] * h2z[kk];
        if (frame_) {
            Q += 0.5 * (mu[0] * pd.cwy[kk] - mu[1] * pd.cwx[kk]);
            if (pd.foreshortening) Q += mu[2] * hzz[kk];
        }
        if (Q == 0) continue;
        F_A[carrier(k)][1] += Q * ez;
        sumQ += Q;
        sumQr += Q * (getBodyOriginLocationFromState(s, carrier(k)) - X_AF.p());
    }
    F_A[kF][0] -= sumQr % ez;
    F_A[kF][1] -= sumQ * ez;
}

// ------------------------------------------- P relative to another body ----

// e = p_BP, P's location measured from B's origin in B's frame, and its
// exact time derivatives. Written in B (not in the ancestor A) so that the
// forces that do λ·δe are on constrained bodies only: +R_AB λ at P and its
// opposite at the point of B coincident with P.
Vec3 PlatePointConstraintBase::relativePosition(const Array_<Transform, ConstrainedBodyIndex>& X_AB,
                                                const PointInAncestor& P) const {
    return ~X_AB[otherBody()] * P.p;
}

Vec3 PlatePointConstraintBase::relativeVelocity(
    const State& s, const Array_<SpatialVec, ConstrainedBodyIndex>& V_AB,
    const PointInAncestor& P) const {
    const Transform& X_AB = getBodyTransformFromState(s, otherBody());
    const SpatialVec& V_B = V_AB[otherBody()];
    return ~X_AB.R() * (P.v - V_B[1] - V_B[0] % (P.p - X_AB.p()));
}

Vec3 PlatePointConstraintBase::relativeAcceleration(
    const State& s, const Array_<SpatialVec, ConstrainedBodyIndex>& A_AB,
    const PointInAncestor& P) const {
    const Transform& X_AB = getBodyTransformFromState(s, otherBody());
    const SpatialVec& V_B = getBodyVelocityFromState(s, otherBody());
    const SpatialVec& A_B = A_AB[otherBody()];
    const Vec3 d = P.p - X_AB.p(), dd = P.v - V_B[1];
    const Vec3 y = dd - V_B[0] % d;
    const Vec3 yd = P.a - A_B[1] - A_B[0] % d - V_B[0] % dd;
    return ~X_AB.R() * (yd - V_B[0] % y);
}

void PlatePointConstraintBase::applyRelative(const State& s, const Buf& z, const PointRelative& r,
                                             const Vec3& lambda_B, const Vec3& t_A,
                                             Array_<SpatialVec, ConstrainedBodyIndex>& F_A) const {
    const Transform& X_AF = getBodyTransformFromState(s, kF);
    const Transform& X_AB = getBodyTransformFromState(s, otherBody());
    const Vec3 p_AP = X_AF * r.p;
    const Vec3 f = X_AB.R() * lambda_B;
    applyAtPoint(s, z, r, f, t_A, F_A);
    addInStationForce(s, otherBody(), ~X_AB * p_AP, -f, F_A);
    if (frame_) addInBodyTorque(s, otherBody(), -t_A, F_A);
}

// ------------------------------------------- location: ball, point in plane ----

PlatePointLocationConstraint::PlatePointLocationConstraint(
    SimbodyMatterSubsystem& matter, std::shared_ptr<const PlateData> d,
    std::shared_ptr<const PlatePointData> point, const MobilizedBody& body, int m,
    const std::array<Vec3, 3>& rows_B, const Vec3& offsets)
    : PlatePointConstraintBase(matter, m, std::move(d), std::move(point), body, false),
      m_(m),
      C_(rows_B),
      c_(offsets) {}

void PlatePointLocationConstraint::project(const Vec3& e, double offset,
                                           Array_<Real>& err) const {
    for (int k = 0; k < m_; ++k) err[k] = dot(C_[size_t(k)], e) - offset * c_[k];
}

void PlatePointLocationConstraint::calcPositionErrors(
    const State&, const Array_<Transform, ConstrainedBodyIndex>& X_AB,
    const Array_<Real, ConstrainedQIndex>&, Array_<Real>& perr) const {
    PointInAncestor P;
    PointRelative r;
    pointPosition(X_AB, P, r);
    project(relativePosition(X_AB, P), 1, perr);
}

void PlatePointLocationConstraint::calcPositionDotErrors(
    const State& s, const Array_<SpatialVec, ConstrainedBodyIndex>& V_AB,
    const Array_<Real, ConstrainedQIndex>&, Array_<Real>& pverr) const {
    PointInAncestor P;
    PointRelative r;
    pointVelocity(s, V_AB, P, r);
    project(relativeVelocity(s, V_AB, P), 0, pverr);
}

void PlatePointLocationConstraint::calcPositionDotDotErrors(
    const State& s, const Array_<SpatialVec, ConstrainedBodyIndex>& A_AB,
    const Array_<Real, ConstrainedQIndex>&, Array_<Real>& paerr) const {
    PointInAncestor P;
    PointRelative r;
    pointAcceleration(s, A_AB, P, r);
    project(relativeAcceleration(s, A_AB, P), 0, paerr);
}

void PlatePointLocationConstraint::addInPositionConstraintForces(
    const State& s, const Array_<Real>& lambda, Array_<SpatialVec, ConstrainedBodyIndex>& F_A,
    Array_<Real, ConstrainedQIndex>&) const {
    Vec3 lambda_B(0);  // Cᵀ λ: the multipliers on e = p_BP, in B
    for (int k = 0; k < m_; ++k) lambda_B += lambda[k] * C_[size_t(k)];
    if (lambda_B == Vec3(0)) return;
    Buf z;
    PointRelative r;
    positionFromState(s, z, r);
    applyRelative(s, z, r, lambda_B, Vec3(0), F_A);
}

// ----------------------------------------------------------------- frame ----

PlateFrameConstraint::PlateFrameConstraint(SimbodyMatterSubsystem& matter,
                                           std::shared_ptr<const PlateData> d,
                                           std::shared_ptr<const PlatePointData> point,
                                           const MobilizedBody& follower)
    : PlatePointConstraintBase(matter, 6, std::move(d), std::move(point), follower, true),
      follower_(follower.getMobilizedBodyIndex()) {}

void PlateFrameConstraint::realizeTopology(State&) const {
    // The follower's Free mobilizer needs a positive definite articulated
    // inertia: its own mass properties plus those of the bodies welded to it
    // (recursively) must have mass and a positive definite central inertia.
    const SimbodyMatterSubsystem& matter = getMatterSubsystem();
    double mass = 0;
    Vec3 moment(0);
    Inertia I(0);  // about M's origin, in M
    std::function<void(MobilizedBodyIndex, const Transform&)> add = [&](MobilizedBodyIndex b,
                                                                        const Transform& X_MB) {
        const MassProperties mp =
            matter.getMobilizedBody(b).getBody().getDefaultRigidBodyMassProperties();
        const MassProperties inM = mp.calcTransformedMassProps(~X_MB);
        mass += inM.getMass();
        moment += inM.getMass() * inM.getMassCenter();
        I += inM.calcInertia();
        for (MobilizedBodyIndex c(1); c < matter.getNumBodies(); ++c) {
            const MobilizedBody& child = matter.getMobilizedBody(c);
            if (child.getParentMobilizedBody().getMobilizedBodyIndex() != b ||
                !MobilizedBody::Weld::isInstanceOf(child))
                continue;
            add(c, X_MB * child.getDefaultInboardFrame() * ~child.getDefaultOutboardFrame());
        }
    };
    add(follower_, Transform());
    bool ok = mass > 0 && std::isfinite(mass);
    double minMoment = 0, maxMoment = 0;
    if (ok) {
        const Inertia Ic = I.shiftToMassCenter(moment / mass, mass);
        const Mat33 Im = Ic.toMat33();
        Eigen::Matrix3d J;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) J(i, j) = Im(i, j);
        const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(J).eigenvalues();
        minMoment = ev.minCoeff();
        maxMoment = ev.maxCoeff();
        ok = maxMoment > 0 && minMoment > 1e-12 * maxMoment;
    }
    if (!ok)
        throw std::logic_error(
            "PlatePointFrame: the follower body (MobilizedBodyIndex " +
            std::to_string(int(follower_)) + ") and the bodies welded to it have mass " +
            num(mass) + " kg and central principal moments of inertia from " + num(minMoment) +
            " to " + num(maxMoment) +
            " kg m²: on its Free mobilizer that leaves Simbody's mass matrix singular. Give the "
            "follower a mass and a rotary inertia (PlatePointFrame's massProperties), or weld a "
            "body with mass and inertia to it (a tip body, or a FlexiblePlate hosted on it); a "
            "Pin, Slider or Free child alone does not make it regular");
}

void PlateFrameConstraint::calcPositionErrors(const State&,
                                              const Array_<Transform, ConstrainedBodyIndex>& X_AB,
                                              const Array_<Real, ConstrainedQIndex>&,
                                              Array_<Real>& perr) const {
    PointInAncestor P;
    PointRelative r;
    pointPosition(X_AB, P, r);
    const Transform& X_AM = X_AB[otherBody()];
    const Rotation& RP = P.R;
    const Rotation& RM = X_AM.R();
    perr[0] = dot(RP.x(), RM.y());
    perr[1] = dot(RP.y(), RM.z());
    perr[2] = dot(RP.z(), RM.x());
    const Vec3 e = relativePosition(X_AB, P);  // p_MP
    for (int i = 0; i < 3; ++i) perr[3 + i] = e[i];
}

void PlateFrameConstraint::calcPositionDotErrors(
    const State& s, const Array_<SpatialVec, ConstrainedBodyIndex>& V_AB,
    const Array_<Real, ConstrainedQIndex>&, Array_<Real>& pverr) const {
    PointInAncestor P;
    PointRelative r;
    pointVelocity(s, V_AB, P, r);
    const Rotation& RM = getBodyRotationFromState(s, otherBody());
    const SpatialVec& V_M = V_AB[otherBody()];
    const Vec3 wPM = P.w - V_M[0];
    const Rotation& RP = P.R;
    pverr[0] = dot(wPM, RP.x() % RM.y());
    pverr[1] = dot(wPM, RP.y() % RM.z());
    pverr[2] = dot(wPM, RP.z() % RM.x());
    const Vec3 e = relativeVelocity(s, V_AB, P);
    for (int i = 0; i < 3; ++i) pverr[3 + i] = e[i];
}

void PlateFrameConstraint::calcPositionDotDotErrors(
    const State& s, const Array_<SpatialVec, ConstrainedBodyIndex>& A_AB,
    const Array_<Real, ConstrainedQIndex>&, Array_<Real>& paerr) const {
    PointInAncestor P;
    PointRelative r;
    pointAcceleration(s, A_AB, P, r);
    const Rotation& RM = getBodyRotationFromState(s, otherBody());
    const Vec3& wM = getBodyAngularVelocityFromState(s, otherBody());
    const SpatialVec& A_M = A_AB[otherBody()];
    const Vec3 wPM = P.w - wM, bPM = P.b - A_M[0];
    const Rotation& RP = P.R;
    auto term = [&](const Vec3& a, const Vec3& b) {
        return dot(bPM, a % b) + dot(wPM, (P.w % a) % b - (wM % b) % a);
    };
    paerr[0] = term(RP.x().asVec3(), RM.y().asVec3());
    paerr[1] = term(RP.y().asVec3(), RM.z().asVec3());
    paerr[2] = term(RP.z().asVec3(), RM.x().asVec3());
    const Vec3 e = relativeAcceleration(s, A_AB, P);
    for (int i = 0; i < 3; ++i) paerr[3 + i] = e[i];
}

void PlateFrameConstraint::addInPositionConstraintForces(
    const State& s, const Array_<Real>& lambda, Array_<SpatialVec, ConstrainedBodyIndex>& F_A,
    Array_<Real, ConstrainedQIndex>&) const {
    const Vec3 lr(lambda[0], lambda[1], lambda[2]), lt(lambda[3], lambda[4], lambda[5]);
    if (lr == Vec3(0) && lt == Vec3(0)) return;
    Buf z;
    PointRelative r;
    positionFromState(s, z, r);
    const Transform& X_AF = getBodyTransformFromState(s, kF);
    const Rotation RP = X_AF.R() * r.R;
    const Rotation& RM = getBodyRotationFromState(s, otherBody());
    const Vec3 torqueOnP =
        lr[0] * (RP.x() % RM.y()) + lr[1] * (RP.y() % RM.z()) + lr[2] * (RP.z() % RM.x());
    applyRelative(s, z, r, lt, torqueOnP, F_A);
}

// ------------------------------------------------------------ the checks ----

void checkPlatePointCall(const FlexiblePlate& plate, double x, double y, const std::string& what) {
    const PlateData& d = *PlateDataAccess::get(plate);
    if (d.matter->getSystem().systemTopologyHasBeenRealized())
        throw std::logic_error(
            what +
            ": the System's topology has already been realized "
            "(system.systemTopologyHasBeenRealized() is true); add plate supports and follower "
            "bodies while building the model, before realizeTopology()");
    if (!std::isfinite(x) || !std::isfinite(y))
        throw std::invalid_argument(what + ": the plate point (x, y) = (" + num(x) + ", " + num(y) +
                                    ") m is not finite");
    const Planform& pf = d.model->getPlanform();
    if (!pf.contains(x, y, 1e-9)) {
        const double xc = std::min(std::max(x, 0.0), pf.span_m);
        throw std::invalid_argument(
            what + ": the plate point (x, y) = (" + num(x) + ", " + num(y) +
            ") m is outside the planform (x in [0, " + num(pf.span_m) + "] m; at x = " + num(xc) +
            " m, y in [" + num(pf.leadingEdgeY(xc)) + ", " + num(pf.trailingEdgeY(xc)) + "] m)");
    }
    const double size = std::max({pf.span_m, pf.rootChord_m, pf.tipChord()});
    if (x <= 1e-9 * size)
        throw std::invalid_argument(
            what + ": the plate point (x, y) = (" + num(x) + ", " + num(y) +
            ") m lies on the clamped root edge x = 0, where the plate does not deform: it would be "
            "redundant with the clamp (hold the plate's host body, FlexiblePlate::getBody(), with "
            "a Simbody constraint instead); allowed: 0 < x <= " +
            num(pf.span_m) + " m");
}

void calcSurfaceFrame(const PlateData& d, const PlatePointData& pd, const State& s, Transform& X_FP,
                      SpatialVec* V_FP) {
    Buf z, zd;
    d.readZeta(s, z.data());
    if (V_FP) d.readZetaDot(s, zd.data());
    PointRelative r;
    calcPointRelative(pd, true, z.data(), V_FP ? zd.data() : nullptr, nullptr, r);
    X_FP = Transform(r.R, r.p);
    if (V_FP) *V_FP = SpatialVec(r.w, r.v);
}

}  // namespace internal
}  // namespace flexfold
