// The direct Lagrangian model of a hinged assumed-mode plate (and the
// two-hinge folding wing). Derivation: docs/reference-models.md. Nothing here
// uses the equivalent mechanism; only the plate's integrals (ModalData) and
// its mode shapes (for the deflection output).
#include "flexfold/references/DirectModel.h"

#include "references/internal/SpinupRun.h"
#include "util/Require.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace flexfold {

namespace {

constexpr int kMaxN = DirectModel::kMaxModes;
constexpr int kMaxDof = kMaxN + 2;
using MatN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxN, kMaxN>;
using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxN, 1>;
using MatD = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxDof>;
using VecD = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;

using internal::num;
using internal::require;

bool finite(const SimTK::Vec3& v) {
    return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

void checkHinge(const DirectHinge& h, const char* who) {
    if (h.mode == DirectHinge::Mode::Prescribed)
        require(bool(h.angle) && bool(h.rate) && bool(h.acceleration),
                std::string("DirectModel: ") + who +
                    " is prescribed but its angle, rate or acceleration function is empty (all "
                    "three are needed)");
}

// Components in a frame turned by α about y of a vector given in the outer
// frame: R_y(α)ᵀ g.
inline void rotateInto(double alpha, const SimTK::Vec3& g, double& gx, double& gy, double& gz) {
    const double c = std::cos(alpha), s = std::sin(alpha);
    gx = c * g[0] - s * g[2];
    gy = g[1];
    gz = s * g[0] + c * g[2];
}

}  // namespace

// ------------------------------------------------------------- DirectHinge ----

DirectHinge DirectHinge::free(std::function<double(double, double, double)> torque) {
    DirectHinge h;
    h.mode = Mode::Free;
    h.torque = std::move(torque);
    return h;
}

DirectHinge DirectHinge::freeWithTorque(TimeFunction torque_of_t) {
    if (!torque_of_t) return free();
    return free([f = std::move(torque_of_t)](double t, double, double) { return f(t); });
}

DirectHinge DirectHinge::prescribed(TimeFunction angle, TimeFunction rate,
                                    TimeFunction acceleration) {
    DirectHinge h;
    h.mode = Mode::Prescribed;
    h.angle = std::move(angle);
    h.rate = std::move(rate);
    h.acceleration = std::move(acceleration);
    return h;
}

DirectHinge DirectHinge::locked(double angle_rad) {
    require(std::isfinite(angle_rad),
            "DirectHinge::locked: the angle " + num(angle_rad) + " rad must be finite");
    return prescribed([angle_rad](double) { return angle_rad; }, [](double) { return 0.0; },
                      [](double) { return 0.0; });
}

DirectHinge DirectHinge::steady(double rate_rad_s, double angle0_rad) {
    require(std::isfinite(rate_rad_s) && std::isfinite(angle0_rad),
            "DirectHinge::steady: the rate " + num(rate_rad_s) + " rad/s and angle " +
                num(angle0_rad) + " rad must be finite");
    return prescribed([=](double t) { return angle0_rad + rate_rad_s * t; },
                      [=](double) { return rate_rad_s; }, [](double) { return 0.0; });
}

DirectHinge DirectHinge::spinup(const SpinupProfile& p, double sign) {
    require(sign == 1 || sign == -1,
            "DirectHinge::spinup: sign = " + num(sign) + " must be +1 or -1");
    return prescribed([=](double t) { return sign * p.angle(t); },
                      [=](double t) { return sign * p.rate(t); },
                      [=](double t) { return sign * p.acceleration(t); });
}

void DirectModelOptions::validate() const {
    require(fidelity == Fidelity::Rigid || fidelity == Fidelity::Linear ||
                fidelity == Fidelity::Nonlinear,
            "DirectModel: fidelity = " + std::to_string(int(fidelity)) +
                " is not one of Fidelity::Rigid, Linear, Nonlinear");
    require(fidelity == Fidelity::Rigid || (numModes >= 1 && numModes <= DirectModel::kMaxModes),
            "DirectModel: numModes = " + std::to_string(numModes) +
                " is outside the allowed range [1, " + std::to_string(DirectModel::kMaxModes) +
                "]");
    require(finite(gravity_G), "DirectModel: the gravity vector must be finite");
    for (double z : dampingRatio)
        require(std::isfinite(z) && z >= 0 && z < 10,
                "DirectModel: damping ratio " + num(z) + " is outside the allowed range [0, 10)");
}

// ------------------------------------------------------------------- Impl ----

struct DirectModel::Impl {
    std::shared_ptr<const PlateModel> plate;
    DirectModelOptions opt;
    bool hasRoot = false;  // two-hinge chain
    DirectHinge hinge[2];  // internal: [0] root (θ1), [1] fold (θ2); single hinge uses [1]
    DirectInnerPanel inner;
    int N = 0;  // modes
    // Plate integrals (F forms zero in the linear fidelity).
    double M = 0, fx = 0, fy = 0, Jxx = 0;
    MatN Mff, K, F0, F1, P, C;  // P = 2 F2 + M_ff
    VecN a, b;
    double hx = 0, hz = 0;  // fold hinge on the inner panel (x, z in B)

    static std::unique_ptr<Impl> make(std::shared_ptr<const PlateModel> plate,
                                      const DirectModelOptions& o, bool hasRoot);

    int nh() const { return hasRoot ? 2 : 1; }
    int n() const { return nh() + N; }
    // Public index of internal coordinate i (0: θ1, 1: θ2, 2+j: η_j), or −1.
    int pub(int i) const { return hasRoot ? i : (i == 0 ? -1 : i - 1); }

    double hingeTorque(int ih, double t, double q, double u) const {
        const DirectHinge& h = hinge[ih];
        return (h.mode == DirectHinge::Mode::Free && h.torque) ? h.torque(t, q, u) : 0.0;
    }

    // The full internal system at (t, qi, ui): mass matrix Mq and
    // rhs = τ + Q_g − K η − C η̇ − h(q, q̇). Sizes 2 + N.
    void assemble(double t, const double* qi, const double* ui, MatD& Mq, VecD& rhs) const {
        const int nd = 2 + N;
        Mq.setZero(nd, nd);
        rhs.setZero(nd);
        const double th1 = qi[0], th2 = qi[1], w1 = ui[0], w2 = ui[1];
        const double Om = w1 + w2;
        const Eigen::Map<const VecN> eta(qi + 2, N), etad(ui + 2, N);

        const double c2 = std::cos(th2), s2 = std::sin(th2);
        const double ux = c2 * hz + s2 * hx, uz = s2 * hz - c2 * hx;  // v = θ̇1 (ux, 0, uz) in F

        const VecN F0e = F0 * eta, Pe = P * eta;
        const double m1x = fx + eta.dot(F0e), m1z = a.dot(eta);
        const double Iyy = Jxx + eta.dot(Pe);
        const double Cq = ux * m1z - uz * m1x;   // C(θ2, η)
        const double Cp = -uz * m1z - ux * m1x;  // ∂C/∂θ2
        const VecN gv = 2 * ux * F0e + uz * a;   // g = ∂(v·ṁ1)/∂η̇ / θ̇1
        const VecN gp = -2 * uz * F0e + ux * a;  // ∂g/∂θ2 = ∂C/∂η

        // Mass matrix.
        Mq(0, 0) = inner.inertiaAboutHinge_kg_m2 + M * (hx * hx + hz * hz) + 2 * Cq + Iyy;
        Mq(0, 1) = Mq(1, 0) = Cq + Iyy;
        Mq(1, 1) = Iyy;
        for (int j = 0; j < N; ++j) {
            Mq(0, 2 + j) = Mq(2 + j, 0) = gv[j] - b[j];
            Mq(1, 2 + j) = Mq(2 + j, 1) = -b[j];
        }
        Mq.bottomRightCorner(N, N) = Mff;

        // Velocity terms h.
        const double gpd = gp.dot(etad);
        const double Cdot = Cp * w2 + gpd;
        const double Idot = 2 * Pe.dot(etad);
        const double gdotEtad = w2 * gpd + 2 * ux * etad.dot(F0 * etad);
        const double h1 = Cdot * (w1 + Om) + Idot * Om + gdotEtad;
        const double h2 = -w1 * w1 * Cp + Idot * Om;
        rhs[0] = -h1;
        rhs[1] = -h2;
        rhs.tail(N) = w1 * w1 * gp + Om * Om * Pe;

        // Gravity: V_g = −g·(M1 c1 + M p_H) in B − g·m1 in F.
        const SimTK::Vec3& g = opt.gravity_G;
        if (g[0] != 0 || g[1] != 0 || g[2] != 0) {
            double gx, gy, gz;
            rotateInto(th1 + th2, g, gx, gy, gz);  // g in F
            const double Qplate = -gz * m1x + gx * m1z;
            rhs[1] += Qplate;
            if (hasRoot) {
                double bx, by, bz;
                rotateInto(th1, g, bx, by, bz);  // g in B
                const double rx = inner.mass_kg * inner.centerOfMass_m[0] + M * hx;
                const double rz = inner.mass_kg * inner.centerOfMass_m[2] + M * hz;
                rhs[0] += Qplate - bz * rx + bx * rz;
            }
            rhs.tail(N) += 2 * gx * F0e + 2 * gy * (F1 * eta) + gz * a;
        }

        // Elastic and damping forces; hinge torques.
        rhs.tail(N) -= K * eta + C * etad;
        rhs[0] += hingeTorque(0, t, th1, w1);
        rhs[1] += hingeTorque(1, t, th2, w2);
    }

    // Internal (θ1, θ2, η) from public arrays; prescribed hinges from t.
    void toInternal(double t, const double* q, const double* u, double* qi, double* ui,
                    double* qddPres, bool* pres) const {
        for (int i = 0; i < 2 + N; ++i) {
            const int p = pub(i);
            qi[i] = p >= 0 ? q[p] : 0.0;
            ui[i] = p >= 0 ? u[p] : 0.0;
        }
        for (int ih = 0; ih < 2; ++ih) {
            pres[ih] = !hasRoot && ih == 0;  // absent root hinge: held at 0
            qddPres[ih] = 0;
            if (ih == 0 && !hasRoot) continue;
            if (hinge[ih].mode == DirectHinge::Mode::Prescribed) {
                pres[ih] = true;
                qi[ih] = hinge[ih].angle(t);
                ui[ih] = hinge[ih].rate(t);
                qddPres[ih] = hinge[ih].acceleration(t);
            }
        }
    }
};

namespace {
// A state of this model (as makeState makes it): q and u of n entries each.
// Without the check a state of another model would be read or written out
// of bounds. No allocation unless it throws.
void checkState(const DirectState& s, int n, const char* who) {
    if (int(s.q.size()) != n || int(s.u.size()) != n)
        throw std::invalid_argument(
            std::string("DirectModel::") + who + ": the state has " + std::to_string(s.q.size()) +
            " coordinates and " + std::to_string(s.u.size()) + " rates; the model has " +
            std::to_string(n) + " of each (a state of another model? use makeState)");
}

// Every value finite; names the first one that is not.
void checkFinite(const std::vector<double>& v, const char* who, const char* what) {
    for (size_t i = 0; i < v.size(); ++i)
        if (!std::isfinite(v[i]))
            throw std::invalid_argument(std::string("DirectModel::") + who + ": " + what + "[" +
                                        std::to_string(i) + "] = " + num(v[i]) +
                                        " is not finite; allowed: finite values");
}
}  // namespace

// ------------------------------------------------------------ DirectModel ----

std::unique_ptr<DirectModel::Impl> DirectModel::Impl::make(std::shared_ptr<const PlateModel> plate,
                                                           const DirectModelOptions& o,
                                                           bool hasRoot) {
    require(plate != nullptr, "DirectModel: the plate model is null");
    require(plate->getOptions().carriedMasses.empty(),
            "DirectModel: the plate model carries " +
                std::to_string(plate->getOptions().carriedMasses.size()) +
                " rigid bodies (PlateModelOptions::carriedMasses); the direct reference model is "
                "derived for the bare plate only; allowed: a plate without carried masses");
    o.validate();
    auto im = std::make_unique<DirectModel::Impl>();
    im->opt = o;
    im->hasRoot = hasRoot;
    const bool rigid = o.fidelity == Fidelity::Rigid;
    if (!rigid)
        require(o.numModes <= plate->getNumModes(),
                "DirectModel: numModes = " + std::to_string(o.numModes) +
                    " is outside the allowed range [1, " +
                    std::to_string(std::min(plate->getNumModes(), DirectModel::kMaxModes)) +
                    "] (the plate model's basis size)");
    const int N = rigid ? 0 : o.numModes;
    if (!rigid && !o.dampingRatio.empty())
        require(o.dampingRatio.size() == 1 || int(o.dampingRatio.size()) == N,
                "DirectModel: " + std::to_string(o.dampingRatio.size()) +
                    " damping ratios given; allowed: none, one, or one per mode (" +
                    std::to_string(N) + ")");
    const ModalData md = plate->calcModalData(rigid ? 1 : N);
    im->N = N;
    im->M = md.mass_kg;
    im->fx = md.firstMoment[0];
    im->fy = md.firstMoment[1];
    im->Jxx = md.secondMoment(0, 0);
    im->Mff = md.Mff.topLeftCorner(N, N);
    im->K = md.K.topLeftCorner(N, N);
    im->a = md.a.head(N);
    im->b = md.b.head(N);
    if (o.fidelity == Fidelity::Nonlinear) {
        im->F0 = md.F[0].topLeftCorner(N, N);
        im->F1 = md.F[1].topLeftCorner(N, N);
        im->P = 2 * md.F[2].topLeftCorner(N, N) + im->Mff;
    } else {
        im->F0.setZero(N, N);
        im->F1.setZero(N, N);
        im->P = im->Mff;
    }
    im->C.setZero(N, N);
    for (int j = 0; j < N && !o.dampingRatio.empty(); ++j) {
        const double z = o.dampingRatio.size() == 1 ? o.dampingRatio[0] : o.dampingRatio[j];
        im->C(j, j) = 2 * z * md.omega_rad_s[j];
    }
    im->plate = std::move(plate);
    return im;
}

DirectModel::DirectModel(std::shared_ptr<const PlateModel> plate, const DirectHinge& hinge,
                         const DirectModelOptions& options)
    : impl_(Impl::make(std::move(plate), options, false)) {
    checkHinge(hinge, "the hinge");
    impl_->hinge[1] = hinge;
}

DirectModel::DirectModel(std::shared_ptr<const PlateModel> plate, const DirectInnerPanel& inner,
                         const DirectHinge& rootHinge, const DirectHinge& foldHinge,
                         const DirectModelOptions& options)
    : impl_(Impl::make(std::move(plate), options, true)) {
    checkHinge(rootHinge, "the root hinge");
    checkHinge(foldHinge, "the fold hinge");
    require(std::isfinite(inner.mass_kg) && inner.mass_kg >= 0,
            "DirectModel: the inner panel's mass " + num(inner.mass_kg) +
                " kg must be finite and >= 0");
    require(std::isfinite(inner.inertiaAboutHinge_kg_m2) && inner.inertiaAboutHinge_kg_m2 >= 0,
            "DirectModel: the inner panel's inertia about its hinge " +
                num(inner.inertiaAboutHinge_kg_m2) + " kg m^2 must be finite and >= 0");
    require(finite(inner.centerOfMass_m) && finite(inner.foldHinge_m),
            "DirectModel: the inner panel's centre of mass and fold hinge location must be finite");
    impl_->inner = inner;
    impl_->hx = inner.foldHinge_m[0];
    impl_->hz = inner.foldHinge_m[2];
    impl_->hinge[0] = rootHinge;
    impl_->hinge[1] = foldHinge;
}

DirectModel::~DirectModel() = default;
DirectModel::DirectModel(const DirectModel& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
DirectModel& DirectModel::operator=(const DirectModel& o) {
    if (this != &o) impl_ = std::make_unique<Impl>(*o.impl_);
    return *this;
}

int DirectModel::getNumHinges() const {
    return impl_->nh();
}
int DirectModel::getNumModes() const {
    return impl_->N;
}
int DirectModel::getNumCoordinates() const {
    return impl_->n();
}
Fidelity DirectModel::getFidelity() const {
    return impl_->opt.fidelity;
}
const PlateModel& DirectModel::getPlateModel() const {
    return *impl_->plate;
}

DirectState DirectModel::makeState(double t0) const {
    require(std::isfinite(t0), "DirectModel::makeState: the time " + num(t0) + " s is not finite");
    DirectState s;
    s.time_s = t0;
    s.q.assign(impl_->n(), 0.0);
    s.u.assign(impl_->n(), 0.0);
    prescribe(s);
    return s;
}

void DirectModel::prescribe(DirectState& s) const {
    checkState(s, impl_->n(), "prescribe");
    if (!std::isfinite(s.time_s))
        throw std::invalid_argument("DirectModel::prescribe: the state's time " + num(s.time_s) +
                                    " s is not finite");
    for (int k = 0; k < impl_->nh(); ++k) {
        const DirectHinge& h = impl_->hinge[impl_->hasRoot ? k : 1];
        if (h.mode != DirectHinge::Mode::Prescribed) continue;
        s.q[k] = h.angle(s.time_s);
        s.u[k] = h.rate(s.time_s);
    }
}

void DirectModel::setModalAmplitudes(DirectState& s, const std::vector<double>& eta) const {
    require(int(eta.size()) == impl_->N,
            "DirectModel::setModalAmplitudes: " + std::to_string(eta.size()) +
                " amplitudes given; the model has " + std::to_string(impl_->N) + " modes");
    checkState(s, impl_->n(), "setModalAmplitudes");
    checkFinite(eta, "setModalAmplitudes", "eta");
    std::copy(eta.begin(), eta.end(), s.q.begin() + impl_->nh());
}

void DirectModel::setModalRates(DirectState& s, const std::vector<double>& etaDot) const {
    require(int(etaDot.size()) == impl_->N,
            "DirectModel::setModalRates: " + std::to_string(etaDot.size()) +
                " rates given; the model has " + std::to_string(impl_->N) + " modes");
    checkState(s, impl_->n(), "setModalRates");
    checkFinite(etaDot, "setModalRates", "etaDot");
    std::copy(etaDot.begin(), etaDot.end(), s.u.begin() + impl_->nh());
}

void DirectModel::setHinge(DirectState& s, int hinge, double angle_rad, double rate_rad_s) const {
    require(hinge >= 0 && hinge < impl_->nh(),
            "DirectModel::setHinge: hinge " + std::to_string(hinge) +
                " is outside the allowed range [0, " + std::to_string(impl_->nh() - 1) + "]");
    const DirectHinge& h = impl_->hinge[impl_->hasRoot ? hinge : 1];
    require(h.mode == DirectHinge::Mode::Free, "DirectModel::setHinge: hinge " +
                                                   std::to_string(hinge) +
                                                   " is prescribed; only a free hinge can be set");
    require(std::isfinite(angle_rad) && std::isfinite(rate_rad_s),
            "DirectModel::setHinge: hinge " + std::to_string(hinge) + ": angle " + num(angle_rad) +
                " rad and rate " + num(rate_rad_s) + " rad/s; allowed: finite values");
    checkState(s, impl_->n(), "setHinge");
    s.q[hinge] = angle_rad;
    s.u[hinge] = rate_rad_s;
}

void DirectModel::calcMassMatrix(const DirectState& s, std::vector<double>& out) const {
    const Impl& m = *impl_;
    checkState(s, m.n(), "calcMassMatrix");
    double qi[kMaxDof], ui[kMaxDof], qdd[2];
    bool pres[2];
    m.toInternal(s.time_s, s.q.data(), s.u.data(), qi, ui, qdd, pres);
    MatD Mq;
    VecD rhs;
    m.assemble(s.time_s, qi, ui, Mq, rhs);
    const int n = m.n(), off = m.hasRoot ? 0 : 1;
    out.assign(size_t(n) * n, 0.0);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) out[size_t(i) * n + j] = Mq(i + off, j + off);
}

void DirectModel::calcAccelerations(double t, const double* q, const double* u,
                                    double* udot) const {
    const Impl& m = *impl_;
    const int nd = 2 + m.N;
    double qi[kMaxDof], ui[kMaxDof], qddP[2];
    bool pres[2];
    m.toInternal(t, q, u, qi, ui, qddP, pres);
    MatD Mq;
    VecD rhs;
    m.assemble(t, qi, ui, Mq, rhs);
    // Free set: the free hinges and every mode.
    int idx[kMaxDof], nf = 0;
    for (int i = 0; i < nd; ++i)
        if (i >= 2 || !pres[i]) idx[nf++] = i;
    MatD A(nf, nf);
    VecD r(nf);
    for (int a = 0; a < nf; ++a) {
        r[a] = rhs[idx[a]] - Mq(idx[a], 0) * qddP[0] * pres[0] - Mq(idx[a], 1) * qddP[1] * pres[1];
        for (int c = 0; c < nf; ++c) A(a, c) = Mq(idx[a], idx[c]);
    }
    double qdd[kMaxDof];
    qdd[0] = qddP[0];
    qdd[1] = qddP[1];
    if (nf > 0) {
        const Eigen::LLT<MatD> llt(A);
        const VecD x = llt.solve(r);
        for (int a = 0; a < nf; ++a) qdd[idx[a]] = x[a];
    }
    for (int i = 0; i < nd; ++i) {
        const int p = m.pub(i);
        if (p >= 0) udot[p] = qdd[i];
    }
}

double DirectModel::calcKineticEnergy(const DirectState& s) const {
    const Impl& m = *impl_;
    checkState(s, m.n(), "calcKineticEnergy");
    double qi[kMaxDof], ui[kMaxDof], qdd[2];
    bool pres[2];
    m.toInternal(s.time_s, s.q.data(), s.u.data(), qi, ui, qdd, pres);
    MatD Mq;
    VecD rhs;
    m.assemble(s.time_s, qi, ui, Mq, rhs);
    const Eigen::Map<const VecD> uu(ui, 2 + m.N);
    return 0.5 * uu.dot(Mq * uu);
}

double DirectModel::calcPotentialEnergy(const DirectState& s) const {
    const Impl& m = *impl_;
    checkState(s, m.n(), "calcPotentialEnergy");
    double qi[kMaxDof], ui[kMaxDof], qdd[2];
    bool pres[2];
    m.toInternal(s.time_s, s.q.data(), s.u.data(), qi, ui, qdd, pres);
    const Eigen::Map<const VecN> eta(qi + 2, m.N);
    double V = 0.5 * eta.dot(m.K * eta);
    const SimTK::Vec3& g = m.opt.gravity_G;
    double gx, gy, gz;
    rotateInto(qi[0] + qi[1], g, gx, gy, gz);
    V -= gx * (m.fx + eta.dot(m.F0 * eta)) + gy * (m.fy + eta.dot(m.F1 * eta)) + gz * m.a.dot(eta);
    if (m.hasRoot) {
        double bx, by, bz;
        rotateInto(qi[0], g, bx, by, bz);
        const SimTK::Vec3 r = m.inner.mass_kg * m.inner.centerOfMass_m + m.M * m.inner.foldHinge_m;
        V -= bx * r[0] + by * r[1] + bz * r[2];
    }
    return V;
}

double DirectModel::calcDeflection(const DirectState& s, double x_m, double y_m) const {
    const Impl& m = *impl_;
    checkState(s, m.n(), "calcDeflection");
    const Planform& pf = m.plate->getPlanform();
    if (!std::isfinite(x_m) || !std::isfinite(y_m) || !pf.contains(x_m, y_m, 1e-9))
        throw std::invalid_argument(
            "DirectModel::calcDeflection: point (x, y) = (" + num(x_m) + ", " + num(y_m) +
            ") m is outside the planform; allowed: 0 <= x <= " + num(pf.span_m) +
            " m, y_LE(x) <= y <= y_TE(x), tolerance 1e-9 relative");
    if (m.N == 0) return 0;
    FieldValue f[kMaxN];
    m.plate->evalModes(m.N, x_m, y_m, f);
    double w = 0;
    for (int j = 0; j < m.N; ++j) w += f[j].w * s.q[m.nh() + j];
    return w;
}

SimTK::Vec3 DirectModel::findPointLocationInFrame(const DirectState& s, double x_m,
                                                  double y_m) const {
    const Impl& m = *impl_;
    SimTK::Vec3 p(x_m, y_m, calcDeflection(s, x_m, y_m));
    if (m.N == 0 || m.opt.fidelity != Fidelity::Nonlinear) return p;
    double H1[kMaxN * kMaxN], H2[kMaxN * kMaxN];
    m.plate->evalH(m.N, x_m, y_m, H1, H2);
    const double* eta = s.q.data() + m.nh();
    for (int i = 0; i < m.N; ++i)
        for (int j = 0; j < m.N; ++j) {
            p[0] -= 0.5 * eta[i] * H1[i * m.N + j] * eta[j];
            p[1] -= 0.5 * eta[i] * H2[i * m.N + j] * eta[j];
        }
    return p;
}

SimTK::Vec3 DirectModel::findPointLocationInGround(const DirectState& s, double x_m,
                                                   double y_m) const {
    const Impl& m = *impl_;
    checkState(s, m.n(), "findPointLocationInGround");
    const SimTK::Vec3 p = findPointLocationInFrame(s, x_m, y_m);
    const double th1 = m.hasRoot ? s.q[0] : 0.0, phi = th1 + s.q[m.nh() - 1];
    // p_G = R_y(θ1) p_BH + R_y(θ1 + θ2) p_F, with R_y(α) (x, y, z) = (c x + s z, y, −s x + c z).
    auto rot = [](double a, const SimTK::Vec3& v) {
        const double c = std::cos(a), sn = std::sin(a);
        return SimTK::Vec3(c * v[0] + sn * v[2], v[1], -sn * v[0] + c * v[2]);
    };
    SimTK::Vec3 r = rot(phi, p);
    if (m.hasRoot) r += rot(th1, m.inner.foldHinge_m);
    return r;
}

double DirectModel::calcHingeTorque(const DirectState& s, int hinge) const {
    require(hinge >= 0 && hinge < impl_->nh(),
            "DirectModel::calcHingeTorque: hinge " + std::to_string(hinge) +
                " is outside the allowed range [0, " + std::to_string(impl_->nh() - 1) + "]");
    checkState(s, impl_->n(), "calcHingeTorque");
    return impl_->hingeTorque(impl_->hasRoot ? hinge : 1, s.time_s, s.q[hinge], s.u[hinge]);
}

DirectRunStats DirectModel::simulate(DirectState& s, double tEnd, double accuracy,
                                     double reportInterval,
                                     const std::function<bool(const DirectState&)>& report) const {
    require(std::isfinite(tEnd) && tEnd >= s.time_s,
            "DirectModel::simulate: the end time " + num(tEnd) +
                " s must be finite and >= the state's time " + num(s.time_s) + " s");
    require(std::isfinite(accuracy) && accuracy > 0 && accuracy <= 0.1,
            "DirectModel::simulate: the accuracy " + num(accuracy) +
                " is outside the allowed range (0, 0.1]");
    require(std::isfinite(reportInterval) && reportInterval > 0,
            "DirectModel::simulate: the report interval " + num(reportInterval) +
                " s must be positive");
    require(int(s.q.size()) == getNumCoordinates() && int(s.u.size()) == getNumCoordinates(),
            "DirectModel::simulate: the state has " + std::to_string(s.q.size()) +
                " coordinates; the model has " + std::to_string(getNumCoordinates()));
    const Impl& m = *impl_;
    const int n = m.n();
    // ODE state: the free coordinates and their rates.
    std::vector<int> freeIdx;
    for (int k = 0; k < n; ++k) {
        const bool isHinge = k < m.nh();
        if (!isHinge || m.hinge[m.hasRoot ? k : 1].mode == DirectHinge::Mode::Free)
            freeIdx.push_back(k);
    }
    const int nf = int(freeIdx.size());
    std::vector<double> qbuf(s.q), ubuf(s.u), udot(n);
    DormandPrince45 ode(2 * nf, [&](double t, const double* y, double* yd) {
        for (int a = 0; a < nf; ++a) {
            qbuf[freeIdx[a]] = y[a];
            ubuf[freeIdx[a]] = y[nf + a];
        }
        calcAccelerations(t, qbuf.data(), ubuf.data(), udot.data());
        for (int a = 0; a < nf; ++a) {
            yd[a] = y[nf + a];
            yd[nf + a] = udot[freeIdx[a]];
        }
    });
    ode.setTolerances(accuracy, accuracy);
    std::vector<double> y(2 * nf);
    for (int a = 0; a < nf; ++a) {
        y[a] = s.q[freeIdx[a]];
        y[nf + a] = s.u[freeIdx[a]];
    }
    prescribe(s);
    if (report && !report(s)) return ode.getStats();
    double t = s.time_s;
    const double t0 = t;
    for (long k = 1; t < tEnd; ++k) {
        const double next = std::min(tEnd, t0 + k * reportInterval);
        if (next <= t) continue;
        ode.integrate(t, y, next);
        s.time_s = t;
        for (int a = 0; a < nf; ++a) {
            s.q[freeIdx[a]] = y[a];
            s.u[freeIdx[a]] = y[nf + a];
        }
        prescribe(s);
        if (report && !report(s)) break;
    }
    return ode.getStats();
}

// -------------------------------------------------------- DormandPrince45 ----

namespace {
// Dormand & Prince (1980), RK5(4)7M; e = b5 − b4 (Hairer's DOPRI5).
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                 a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784,
                 a76 = 11.0 / 84;
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                 e6 = 22.0 / 525, e7 = -1.0 / 40;
}  // namespace

DormandPrince45::DormandPrince45(int n, Rhs f) : n_(n), f_(std::move(f)) {
    require(n >= 0, "DormandPrince45: the dimension " + std::to_string(n) + " must be >= 0");
    require(bool(f_), "DormandPrince45: the right-hand side is empty");
    for (auto& k : k_) k.assign(n, 0.0);
    ytmp_.assign(n, 0.0);
    ynew_.assign(n, 0.0);
    err_.assign(n, 0.0);
}

void DormandPrince45::setTolerances(double relative, double absolute) {
    require(std::isfinite(relative) && relative > 0 && std::isfinite(absolute) && absolute > 0,
            "DormandPrince45: tolerances " + num(relative) + ", " + num(absolute) +
                " must be positive");
    rtol_ = relative;
    atol_ = absolute;
}

void DormandPrince45::setFixedStep(double h) {
    require(std::isfinite(h) && h >= 0,
            "DormandPrince45: the fixed step " + num(h) + " must be >= 0");
    hFixed_ = h;
}

void DormandPrince45::setMaxStep(double h) {
    require(std::isfinite(h) && h >= 0,
            "DormandPrince45: the largest step " + num(h) + " must be >= 0");
    hMax_ = h;
}

void DormandPrince45::integrate(double& t, std::vector<double>& y, double tEnd) {
    if (int(y.size()) !=
        n_)  // message built only on failure: integrate is called per output sample
        throw std::invalid_argument("DormandPrince45: the state has " + std::to_string(y.size()) +
                                    " entries; expected " + std::to_string(n_));
    // Not finite: an infinite end would never be reached, a NaN one would
    // return at once without integrating.
    if (!std::isfinite(t) || !std::isfinite(tEnd))
        throw std::invalid_argument("DormandPrince45::integrate: times t = " + num(t) +
                                    " s, tEnd = " + num(tEnd) + " s; allowed: finite values");
    if (tEnd <= t) return;
    const int n = n_;
    std::vector<double>&k1 = k_[0], &k2 = k_[1], &k3 = k_[2], &k4 = k_[3], &k5 = k_[4], &k6 = k_[5],
    &k7 = k_[6];
    if (!haveK1_ || tK1_ != t) {
        f_(t, y.data(), k1.data());
        ++stats_.numEvaluations;
        haveK1_ = true;
        tK1_ = t;
    }
    auto scale = [&](double yi, double yn) {
        return atol_ + rtol_ * std::max(std::abs(yi), std::abs(yn));
    };
    if (hFixed_ == 0 && hNext_ == 0) {
        // Initial step (Hairer, Norsett & Wanner, Solving ODEs I, II.4).
        double d0 = 0, d1 = 0;
        for (int i = 0; i < n; ++i) {
            const double sc = scale(y[i], y[i]);
            d0 += (y[i] / sc) * (y[i] / sc);
            d1 += (k1[i] / sc) * (k1[i] / sc);
        }
        d0 = std::sqrt(d0 / std::max(1, n));
        d1 = std::sqrt(d1 / std::max(1, n));
        double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
        h0 = std::min(h0, tEnd - t);
        for (int i = 0; i < n; ++i) ytmp_[i] = y[i] + h0 * k1[i];
        f_(t + h0, ytmp_.data(), k2.data());
        ++stats_.numEvaluations;
        double d2 = 0;
        for (int i = 0; i < n; ++i) {
            const double sc = scale(y[i], y[i]);
            d2 += ((k2[i] - k1[i]) / sc) * ((k2[i] - k1[i]) / sc);
        }
        d2 = std::sqrt(d2 / std::max(1, n)) / h0;
        const double dm = std::max(d1, d2);
        const double h1 = dm <= 1e-15 ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / dm, 0.2);
        hNext_ = std::min(100 * h0, h1);
    }
    bool lastRejected = false;
    while (t < tEnd) {
        double hProp = hFixed_ > 0 ? hFixed_ : hNext_;
        if (hMax_ > 0) hProp = std::min(hProp, hMax_);
        double h = hProp;
        bool clipped = false;
        if (t + 1.01 * h >= tEnd) {
            h = tEnd - t;
            clipped = true;
        }
        if (!(h > 1e-14 * std::max(1.0, std::abs(t))))
            throw std::runtime_error("DormandPrince45: the step size underflowed (h = " + num(h) +
                                     " s at t = " + num(t) + " s)");
        for (int i = 0; i < n; ++i) ytmp_[i] = y[i] + h * a21 * k1[i];
        f_(t + c2 * h, ytmp_.data(), k2.data());
        for (int i = 0; i < n; ++i) ytmp_[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
        f_(t + c3 * h, ytmp_.data(), k3.data());
        for (int i = 0; i < n; ++i) ytmp_[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
        f_(t + c4 * h, ytmp_.data(), k4.data());
        for (int i = 0; i < n; ++i)
            ytmp_[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
        f_(t + c5 * h, ytmp_.data(), k5.data());
        for (int i = 0; i < n; ++i)
            ytmp_[i] =
                y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
        const double tNew = clipped ? tEnd : t + h;
        f_(tNew, ytmp_.data(), k6.data());
        for (int i = 0; i < n; ++i)
            ynew_[i] =
                y[i] + h * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i] + a76 * k6[i]);
        f_(tNew, ynew_.data(), k7.data());
        stats_.numEvaluations += 6;
        double err = 0;
        bool ok = true;
        for (int i = 0; i < n; ++i) {
            if (!std::isfinite(ynew_[i]) || !std::isfinite(k7[i])) {
                ok = false;
                break;
            }
            const double e =
                h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
            const double r = e / scale(y[i], ynew_[i]);
            err += r * r;
        }
        err = ok ? std::sqrt(err / std::max(1, n)) : HUGE_VAL;
        if (hFixed_ > 0) {
            if (!ok)
                throw std::runtime_error(
                    "DormandPrince45: the state turned non-finite at t = " + num(t) + " s");
            err = 0;
        }
        if (err <= 1) {
            t = tNew;
            std::swap(y, ynew_);
            std::swap(k1, k7);
            tK1_ = t;
            hLast_ = h;
            ++stats_.numSteps;
            double fac = err == 0 ? 5.0 : std::min(5.0, std::max(0.2, 0.9 * std::pow(err, -0.2)));
            if (lastRejected) fac = std::min(fac, 1.0);
            const double hNew = h * fac;
            hNext_ = clipped ? std::max(hNew, hProp) : hNew;
            lastRejected = false;
        } else {
            ++stats_.numRejected;
            const double fac = ok ? std::max(0.2, 0.9 * std::pow(err, -0.2)) : 0.25;
            hNext_ = h * fac;
            lastRejected = true;
        }
    }
}

// ------------------------------------------------------------- spin-up ----

SpinupResult runDirectSpinup(const SpinupOptions& o) {
    o.validate();
    const std::shared_ptr<const PlateModel> plate = o.beam.makePlateModel();
    DirectModelOptions mo;
    mo.fidelity = o.fidelity;
    mo.numModes = o.numModes;
    const DirectModel model(plate, DirectHinge::spinup(o.profile, -1), mo);
    const double L = o.beam.length_m, yTip = 0.5 * o.beam.chord_m;

    DirectState s = model.makeState(0);
    const int nh = model.getNumHinges(), n = model.getNumCoordinates(), nf = n - nh;
    std::vector<double> qbuf(s.q), ubuf(s.u), udot(n);
    DormandPrince45 ode(2 * nf, [&](double t, const double* y, double* yd) {
        std::copy(y, y + nf, qbuf.begin() + nh);
        std::copy(y + nf, y + 2 * nf, ubuf.begin() + nh);
        model.calcAccelerations(t, qbuf.data(), ubuf.data(), udot.data());
        std::copy(y + nf, y + 2 * nf, yd);
        std::copy(udot.begin() + nh, udot.end(), yd + nf);
    });
    ode.setTolerances(o.accuracy, o.accuracy);
    std::vector<double> y(2 * nf, 0.0);
    double t = 0;
    internal::SpinupStepper m;
    m.advanceTo = [&](double tr) { ode.integrate(t, y, tr); };
    m.time = [&] { return t; };
    m.sample = [&] {
        s.time_s = t;
        std::copy(y.begin(), y.begin() + nf, s.q.begin() + nh);
        std::copy(y.begin() + nf, y.end(), s.u.begin() + nh);
        model.prescribe(s);
        SpinupSample smp;
        smp.t_s = t;
        smp.tipDeflection_m = model.calcDeflection(s, L, yTip);
        smp.hubAngle_rad = -s.q[0];
        smp.hubRate_rad_s = -s.u[0];
        return smp;
    };
    m.numSteps = [&] { return int(ode.getStats().numSteps); };
    return internal::runSpinupLoop(o, plate->getNaturalFrequency_rad_s(0), m);
}

}  // namespace flexfold
