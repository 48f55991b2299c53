#include "element/internal/PlatePointLoad.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace flexfold {
namespace internal {

using namespace SimTK;

PointFields PointFields::at(const PlateData& d, double x, double y) {
    PointFields p;
    p.x = x;
    p.y = y;
    const int n = d.n;
    p.phi.resize(size_t(n));
    p.phix.resize(size_t(n));
    p.phiy.resize(size_t(n));
    for (int i = 0; i < n; ++i) {
        const FieldValue f = d.model->evalMode(i, x, y);
        p.phi[size_t(i)] = f.w;
        p.phix[size_t(i)] = f.wx;
        p.phiy[size_t(i)] = f.wy;
    }
    if (d.options.fidelity == Fidelity::Nonlinear && n > 0) {
        p.H1.resize(size_t(n) * n);
        p.H2.resize(size_t(n) * n);
        d.model->evalH(n, x, y, p.H1.data(), p.H2.data());
    }
    return p;
}

std::string PointFields::describe() const {
    char b[96];
    std::snprintf(b, sizeof b, "plate point (%.6g, %.6g) m", x, y);
    return b;
}

void calcPointState(const PlateData& d, const PointFields& p, const State& s, bool velocities,
                    PointState& out) {
    const int n = d.n;
    const bool fs = !p.H1.empty();
    Buf z;
    d.readZeta(s, z.data());
    d.toModal(z.data(), out.eta.data());
    const double* eta = out.eta.data();
    double w = 0, ux = 0, uy = 0, wx = 0, wy = 0;
    for (int i = 0; i < n; ++i) w += p.phi[size_t(i)] * eta[i];
    for (int i = 0; i < n; ++i) {
        wx += p.phix[size_t(i)] * eta[i];
        wy += p.phiy[size_t(i)] * eta[i];
    }
    if (fs)
        for (int i = 0; i < n; ++i) {
            double h1 = 0, h2 = 0;
            for (int j = 0; j < n; ++j) {
                h1 += p.H1[size_t(i * n + j)] * eta[j];
                h2 += p.H2[size_t(i * n + j)] * eta[j];
            }
            out.h1[i] = h1;
            out.h2[i] = h2;
            ux -= 0.5 * eta[i] * h1;
            uy -= 0.5 * eta[i] * h2;
        }
    const MobilizedBody& F = d.matter->getMobilizedBody(d.frame);
    PlatePointKinematics& k = out.kin;
    k.R_GF = F.getBodyRotation(s);
    k.p_FP = Vec3(p.x + ux, p.y + uy, w);
    k.p_GP = F.getBodyOriginLocation(s) + k.R_GF * k.p_FP;
    k.n_G = UnitVec3(k.R_GF * Vec3(-wx, -wy, 1));
    if (!velocities) {
        k.v_GP = k.w_GP = Vec3(std::numeric_limits<double>::quiet_NaN());
        return;
    }
    Buf etad;
    d.readZetaDot(s, z.data());
    d.toModal(z.data(), etad.data());
    double wd = 0, wxd = 0, wyd = 0, uxd = 0, uyd = 0;
    for (int i = 0; i < n; ++i) {
        wd += p.phi[size_t(i)] * etad[i];
        wxd += p.phix[size_t(i)] * etad[i];
        wyd += p.phiy[size_t(i)] * etad[i];
    }
    if (fs)
        for (int i = 0; i < n; ++i) {
            uxd -= etad[i] * out.h1[i];
            uyd -= etad[i] * out.h2[i];
        }
    k.v_GP = F.findStationVelocityInGround(s, k.p_FP) + k.R_GF * Vec3(uxd, uyd, wd);
    k.w_GP = F.getBodyAngularVelocity(s) + k.R_GF * Vec3(wyd, -wxd, 0);
}

void applyPointLoad(const PlateData& d, const PointFields& p, const PointState& ps, const State& s,
                    const Vec3& P_F, const Vec3& M_F, Vector_<SpatialVec>& bodyForces,
                    Vector& mobilityForces) {
    const MobilizedBody& F = d.matter->getMobilizedBody(d.frame);
    const Rotation& R_GF = ps.kin.R_GF;
    // Rigid part on F: the force at the deformed point, the moment on F.
    F.applyForceToBodyPoint(s, ps.kin.p_FP, R_GF * P_F, bodyForces);
    const bool moment = M_F != Vec3(0);
    if (moment) F.applyBodyTorque(s, R_GF * M_F, bodyForces);
    const int n = d.n;
    if (n == 0) return;  // rigid fidelity
    // Modal part, Q_i = P_F·∂p_FP/∂η_i + M_F·(φ_i,y, −φ_i,x, 0), on the
    // carriers as f_ζ = S⁻ᵀ Q.
    const bool fs = !p.H1.empty();
    Buf Q;
    for (int i = 0; i < n; ++i) {
        Q[i] = P_F[2] * p.phi[size_t(i)];
        if (fs) Q[i] -= P_F[0] * ps.h1[i] + P_F[1] * ps.h2[i];  // P·∂U/∂η_i
        if (moment) Q[i] += M_F[0] * p.phiy[size_t(i)] - M_F[1] * p.phix[size_t(i)];
    }
    double* out = &mobilityForces[d.firstCarrierU(s)];
    for (int k = 0; k < n; ++k) {
        double fk = 0;
        for (int i = 0; i < n; ++i) fk += d.Sinv[i * n + k] * Q[i];
        out[d.zOff[k]] += fk;
    }
}

namespace {
std::string vecText(const Vec3& v) {
    char b[96];
    std::snprintf(b, sizeof b, "(%g, %g, %g)", v[0], v[1], v[2]);
    return b;
}
std::string timeText(const State& s) {
    char b[48];
    std::snprintf(b, sizeof b, "t = %.9g s", s.getTime());
    return b;
}
}  // namespace

// ------------------------------------------------------- point load ----

void PlatePointLoadForce::calcForce(const State& s, Vector_<SpatialVec>& bodyForces, Vector_<Vec3>&,
                                    Vector& mobilityForces) const {
    const PlateData& d = *d_;
    PointState ps;
    calcPointState(d, spec_.point, s, true, ps);
    const PlatePointLoad l = spec_.load(s, ps.kin);
    if (!l.force_G.isFinite() || !l.moment_G.isFinite())
        throw std::runtime_error("FlexiblePlate: the load function at " + spec_.point.describe() +
                                 " returned a non-finite load at " + timeText(s) + ": force " +
                                 vecText(l.force_G) + " N, moment " + vecText(l.moment_G) + " N m");
    if (l.force_G == Vec3(0) && l.moment_G == Vec3(0)) return;
    const Rotation& R_GF = ps.kin.R_GF;
    const bool inF = spec_.frame == Frame::Plate;
    const Vec3 P_F = inF ? l.force_G : ~R_GF * l.force_G;
    const Vec3 M_F = inF ? l.moment_G : ~R_GF * l.moment_G;
    applyPointLoad(d, spec_.point, ps, s, P_F, M_F, bodyForces, mobilityForces);
}

Real PlatePointLoadForce::calcPotentialEnergy(const State& s) const {
    if (!spec_.energy) return 0;
    PointState ps;
    calcPointState(*d_, spec_.point, s, false, ps);
    const double e = spec_.energy(s, ps.kin);
    if (!std::isfinite(e))
        throw std::runtime_error("FlexiblePlate: the potential-energy function at " +
                                 spec_.point.describe() + " returned " + std::to_string(e) +
                                 " J at " + timeText(s));
    return e;
}

// ------------------------------------------------------ spring-damper ----

void PlatePointSpringForce::calcForce(const State& s, Vector_<SpatialVec>& bodyForces,
                                      Vector_<Vec3>&, Vector& mobilityForces) const {
    const PlateData& d = *d_;
    const Spec& sp = spec_;
    PointState ps;
    calcPointState(d, sp.point, s, sp.c != 0, ps);  // velocities for the damper only
    const MobilizedBody& B = d.matter->getMobilizedBody(sp.body);
    const Vec3 dv = B.findStationLocationInGround(s, sp.station_B) - ps.kin.p_GP;
    const double len = dv.norm();
    Vec3 f_G(0);  // on the plate point, towards the station when stretched
    if (sp.L0 == 0)
        f_G = sp.k * dv;
    else if (len > 0)
        f_G = (sp.k * (len - sp.L0) / len) * dv;
    else if (sp.k != 0)
        throw std::runtime_error("FlexiblePlate: the spring at " + sp.point.describe() +
                                 " has length 0 with rest length " + std::to_string(sp.L0) +
                                 " m at " + timeText(s) +
                                 ": its direction is undefined (a spring that can reach zero "
                                 "length needs rest length 0)");
    if (sp.c != 0 && len > 0) {
        const Vec3 e = dv / len;
        const Vec3 ddot = B.findStationVelocityInGround(s, sp.station_B) - ps.kin.v_GP;
        f_G += (sp.c * dot(ddot, e)) * e;
    }
    if (f_G == Vec3(0)) return;
    applyPointLoad(d, sp.point, ps, s, ~ps.kin.R_GF * f_G, Vec3(0), bodyForces, mobilityForces);
    B.applyForceToBodyPoint(s, sp.station_B, -f_G, bodyForces);
}

Real PlatePointSpringForce::calcPotentialEnergy(const State& s) const {
    const Spec& sp = spec_;
    if (sp.k == 0) return 0;
    PointState ps;
    calcPointState(*d_, sp.point, s, false, ps);
    const MobilizedBody& B = d_->matter->getMobilizedBody(sp.body);
    const double len = (B.findStationLocationInGround(s, sp.station_B) - ps.kin.p_GP).norm();
    return 0.5 * sp.k * (len - sp.L0) * (len - sp.L0);
}

}  // namespace internal
}  // namespace flexfold
