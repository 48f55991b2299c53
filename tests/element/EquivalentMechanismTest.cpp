// EquivalentMechanism::build on its own, as plain data, against quantities
// computed here independently of it: the continuum's kinetic energy for any
// floating-frame motion (the test's own Gauss rule over the plate), the
// foreshortening moments of the in-plane field (same rule over evalH), the
// Ritz strain energy and the modal damping roots. The modal data are given
// in a mixed, scaled basis (modes T phi, so the modal mass T T^T is full and
// far from the identity): with the identity modal mass S is symmetric and a
// transposed S or S^-1 would pass unnoticed. Bad input is refused clearly.
#include "flexfold/element/EquivalentMechanism.h"
#include "flexfold/element/PlateModel.h"

#include "support/TestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace {

using flexfold::EquivalentMechanism;
using flexfold::ModalData;
using flexfold::Planform;
using flexfold::PlateModel;
using flexfold::PlateModelOptions;
using testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

// The Section 4 swept outer plate, 6 x 4 basis.
PlateModel sweptPlate() {
    Planform p;
    p.span_m = 0.2;
    p.rootChord_m = 0.5683;
    p.leadingEdgeSweep_rad = 27 * kPi / 180;
    p.trailingEdgeSweep_rad = -4 * kPi / 180;
    PlateModelOptions o;
    o.spanwiseFunctions = 6;
    o.chordwiseFunctions = 4;
    return PlateModel(p, flexfold::Material(), o);
}

// A full, well-conditioned mixing of n modes with scales 0.2 ... 5.
Eigen::MatrixXd mixing(int n) {
    Eigen::MatrixXd T(n, n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            T(i, j) = (i == j ? 1.0 : 0.3 * std::sin(1.0 + 3 * i + 7 * j)) *
                      std::pow(25.0, double(i) / (n - 1)) / 5;
    return T;
}

// Modal data of the modes T phi (phi: the plate's mass-normalised modes):
// w = eta'^T T phi, so Mff' = T Mff T^T, K' = T K T^T, a' = T a, F' = T F T^T.
ModalData transformed(const ModalData& d, const Eigen::MatrixXd& T) {
    ModalData m = d;
    m.Mff = T * d.Mff * T.transpose();
    m.K = T * d.K * T.transpose();
    m.a = T * d.a;
    m.b = T * d.b;
    m.c = T * d.c;
    for (int k = 0; k < 6; ++k) m.F[size_t(k)] = T * d.F[size_t(k)] * T.transpose();
    return m;
}

// Gauss points of the trapezoid: (x, y, m dA).
struct Point {
    double x, y, m;
};
std::vector<Point> quadrature(const PlateModel& pm, int order) {
    const Planform& pf = pm.getPlanform();
    std::vector<double> g, w;
    flexfold::test::gaussLegendre01(order, g, w);
    std::vector<Point> pts;
    for (size_t i = 0; i < g.size(); ++i)
        for (size_t j = 0; j < g.size(); ++j) {
            const double x = g[i] * pf.span_m;
            const double c = pf.rootChord_m + x * (std::tan(pf.trailingEdgeSweep_rad) -
                                                   std::tan(pf.leadingEdgeSweep_rad));
            const double y = x * std::tan(pf.leadingEdgeSweep_rad) + g[j] * c;
            pts.push_back({x, y, pm.getMaterial().arealDensity() * w[i] * w[j] * pf.span_m * c});
        }
    return pts;
}

Eigen::Vector3d cross(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return a.cross(b);
}

// Continuum: ½∫ m |v + ω × (r + w e_z) + ẇ e_z|² dA with w = Σ η'_i (Tφ)_i.
double continuumKineticEnergy(const PlateModel& pm, const std::vector<Point>& pts,
                              const Eigen::MatrixXd& T, const Eigen::Vector3d& v,
                              const Eigen::Vector3d& om, const Eigen::VectorXd& etaP,
                              const Eigen::VectorXd& etaPd) {
    const int n = int(etaP.size());
    // Amplitudes of the plate's own modes: η = Tᵀ η'.
    const Eigen::VectorXd eta = T.transpose() * etaP, etad = T.transpose() * etaPd;
    double Tk = 0;
    for (const Point& p : pts) {
        double w = 0, wd = 0;
        for (int i = 0; i < n; ++i) {
            const double phi = pm.evalMode(i, p.x, p.y).w;
            w += eta(i) * phi;
            wd += etad(i) * phi;
        }
        const Eigen::Vector3d V =
            v + cross(om, Eigen::Vector3d(p.x, p.y, w)) + Eigen::Vector3d(0, 0, wd);
        Tk += 0.5 * p.m * V.squaredNorm();
    }
    return Tk;
}

// The mechanism: carriers μ at (p_k, ζ_k) moving along z, plus the rigid
// remainder lamina (mass, first and second moment in the plane z = 0).
double mechanismKineticEnergy(const EquivalentMechanism& m, const Eigen::Vector3d& v,
                              const Eigen::Vector3d& om, const Eigen::VectorXd& etaP,
                              const Eigen::VectorXd& etaPd) {
    const Eigen::VectorXd z = m.S * etaP, zd = m.S * etaPd;
    double Tk = 0;
    for (int k = 0; k < m.numCarriers; ++k) {
        const Eigen::Vector2d& p = m.carrierPosition_m[size_t(k)];
        const Eigen::Vector3d V =
            v + cross(om, Eigen::Vector3d(p.x(), p.y(), z(k))) + Eigen::Vector3d(0, 0, zd(k));
        Tk += 0.5 * m.carrierMass_kg * V.squaredNorm();
    }
    // Lamina: ½ m_r |v|² + v·(ω × s_r) + ½ (|ω|² tr J − ω_pᵀ J ω_p), ω_p = (ω_x, ω_y).
    const Eigen::Vector3d s(m.remainderFirstMoment.x(), m.remainderFirstMoment.y(), 0);
    const Eigen::Matrix2d& J = m.remainderSecondMoment;
    const Eigen::Vector2d op(om.x(), om.y());
    Tk += 0.5 * m.remainderMass_kg * v.squaredNorm() + v.dot(cross(om, s)) +
          0.5 * (om.squaredNorm() * J.trace() - op.dot(J * op));
    return Tk;
}

TEST(EquivalentMechanism, KineticEnergyEqualsTheContinuumForAFullModalMass) {
    const PlateModel pm = sweptPlate();
    const int n = 5;
    const Eigen::MatrixXd T = mixing(n);
    const ModalData md = transformed(pm.calcModalData(n), T);
    // The modal mass is far from the identity, so S is far from symmetric:
    // a transposed S would change every carrier displacement.
    EXPECT_GT((md.Mff - Eigen::MatrixXd::Identity(n, n)).norm(), 1.0);
    const EquivalentMechanism m = EquivalentMechanism::build(md, {}, false);
    EXPECT_GT((m.S - m.S.transpose()).norm(), 0.1 * m.S.norm());
    EXPECT_LT((m.S * m.Sinv - Eigen::MatrixXd::Identity(n, n)).norm(), 1e-12);
    const std::vector<Point> pts = quadrature(pm, 24);
    const double sc = std::sqrt(pm.getMass_kg()) * 0.01;
    double worst = 0;
    for (int trial = 0; trial < 6; ++trial) {
        Eigen::VectorXd eta(n), etad(n);
        for (int i = 0; i < n; ++i) {
            eta(i) = sc * std::sin(0.7 + 1.3 * i + trial);
            etad(i) = 40 * sc * std::cos(0.2 + 2.1 * i - trial);
        }
        const Eigen::Vector3d v(std::sin(trial), 0.5 * std::cos(2.0 * trial), -0.3);
        const Eigen::Vector3d om(1.5 * std::cos(trial), -2.0 + trial * 0.4,
                                 0.9 * std::sin(3.0 * trial));
        const double Tc = continuumKineticEnergy(pm, pts, T, v, om, eta, etad);
        const double Tm = mechanismKineticEnergy(m, v, om, eta, etad);
        worst = std::max(worst, std::abs(Tm / Tc - 1));
        EXPECT_NEAR(Tm / Tc, 1.0, 1e-11) << "trial " << trial;
        // Each half of it alone: the vibration (frame at rest) and the
        // frame motion over a deformed plate at rest.
        const Eigen::Vector3d zero(0, 0, 0);
        EXPECT_NEAR(mechanismKineticEnergy(m, zero, zero, eta, etad) /
                        continuumKineticEnergy(pm, pts, T, zero, zero, eta, etad),
                    1.0, 1e-11);
        const Eigen::VectorXd still = Eigen::VectorXd::Zero(n);
        EXPECT_NEAR(mechanismKineticEnergy(m, v, om, eta, still) /
                        continuumKineticEnergy(pm, pts, T, v, om, eta, still),
                    1.0, 1e-11);
    }
    std::printf("mechanism kinetic energy vs continuum quadrature, full modal mass: %.2g\n", worst);
    // Mass properties: carriers + lamina = the plate.
    EXPECT_NEAR(m.numCarriers * m.carrierMass_kg + m.remainderMass_kg, pm.getMass_kg(),
                1e-13 * pm.getMass_kg());
    EXPECT_GT(m.remainderMass_kg, 0);
}

TEST(EquivalentMechanism, StiffnessAndDampingKeepTheRitzModes) {
    const PlateModel pm = sweptPlate();
    const int n = 5;
    const Eigen::MatrixXd T = mixing(n);
    const ModalData md = transformed(pm.calcModalData(n), T);
    const std::vector<double> zeta{0.01, 0.05, 0.2, 0.02, 0.5};
    const EquivalentMechanism m = EquivalentMechanism::build(md, zeta, false);
    // Strain energy ½ ζᵀ K_ζ ζ = ½ Σ ω_i² η_i² of the plate's own modes.
    Eigen::VectorXd etaP(n);
    for (int i = 0; i < n; ++i) etaP(i) = std::cos(1.0 + i);
    const Eigen::VectorXd z = m.S * etaP, eta = T.transpose() * etaP;
    double V = 0;
    for (int i = 0; i < n; ++i) V += 0.5 * std::pow(pm.getNaturalFrequency_rad_s(i) * eta(i), 2);
    EXPECT_NEAR(0.5 * z.dot(m.stiffness * z) / V, 1.0, 1e-12);
    // Roots of μ ζ̈ + C ζ̇ + K ζ = 0: −ζ_i ω_i ± i ω_i √(1 − ζ_i²).
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    A.topRightCorner(n, n).setIdentity();
    A.bottomLeftCorner(n, n) = -m.stiffness / m.carrierMass_kg;
    A.bottomRightCorner(n, n) = -m.damping / m.carrierMass_kg;
    Eigen::EigenSolver<Eigen::MatrixXd> es(A);
    std::vector<bool> used(size_t(2 * n), false);
    for (int i = 0; i < n; ++i) {
        const double w = pm.getNaturalFrequency_rad_s(i);
        const std::complex<double> expected(-zeta[size_t(i)] * w,
                                            w * std::sqrt(1 - zeta[size_t(i)] * zeta[size_t(i)]));
        int best = -1;
        for (int k = 0; k < 2 * n; ++k)
            if (!used[size_t(k)] && (best < 0 || std::abs(es.eigenvalues()[k] - expected) <
                                                     std::abs(es.eigenvalues()[best] - expected)))
                best = k;
        used[size_t(best)] = true;
        EXPECT_LT(std::abs(es.eigenvalues()[best] - expected), 1e-8 * w) << "mode " << i;
    }
}

TEST(EquivalentMechanism, ForeshorteningMomentsEqualTheInPlaneFieldsMoments) {
    // Σ_r μ d_r (1, p_r) with d_r = (ζᵀ Gx_r ζ, ζᵀ Gy_r ζ) against ∫ m U (1, x, y) dA,
    // U = −½ Σ η_i η_j (H1_ij, H2_ij) of the plate's own modes, by the test's
    // own quadrature.
    const PlateModel pm = sweptPlate();
    const int n = 5;
    const Eigen::MatrixXd T = mixing(n);
    const ModalData md = transformed(pm.calcModalData(n), T);
    const EquivalentMechanism m = EquivalentMechanism::build(md, {}, true);
    ASSERT_EQ(m.inPlaneCarriers.size(), 3u);
    ASSERT_EQ(m.Gx.size(), 3u);
    EXPECT_LT(m.foreshorteningResidual, 1e-10);
    Eigen::VectorXd etaP(n);
    for (int i = 0; i < n; ++i) etaP(i) = 0.01 * std::sqrt(pm.getMass_kg()) * std::sin(2.0 + i);
    const Eigen::VectorXd z = m.S * etaP, eta = T.transpose() * etaP;
    double mech[6] = {0, 0, 0, 0, 0, 0};
    for (size_t r = 0; r < m.inPlaneCarriers.size(); ++r) {
        const Eigen::Vector2d& p = m.carrierPosition_m[size_t(m.inPlaneCarriers[r])];
        const double dx = z.dot(m.Gx[r] * z), dy = z.dot(m.Gy[r] * z);
        EXPECT_NEAR(dx, etaP.dot(m.Dx[r] * etaP), 1e-12 * std::abs(dx) + 1e-18);
        const double w[3] = {1, p.x(), p.y()};
        for (int k = 0; k < 3; ++k) {
            mech[2 * k] += m.carrierMass_kg * w[k] * dx;
            mech[2 * k + 1] += m.carrierMass_kg * w[k] * dy;
        }
    }
    double cont[6] = {0, 0, 0, 0, 0, 0};
    std::vector<double> H1(size_t(n * n)), H2(size_t(n * n));
    for (const Point& p : quadrature(pm, 24)) {
        pm.evalH(n, p.x, p.y, H1.data(), H2.data());
        double ux = 0, uy = 0;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                ux -= 0.5 * eta(i) * eta(j) * H1[size_t(i * n + j)];
                uy -= 0.5 * eta(i) * eta(j) * H2[size_t(i * n + j)];
            }
        const double w[3] = {1, p.x, p.y};
        for (int k = 0; k < 3; ++k) {
            cont[2 * k] += p.m * w[k] * ux;
            cont[2 * k + 1] += p.m * w[k] * uy;
        }
    }
    double scale = 0;
    for (double c : cont) scale = std::max(scale, std::abs(c));
    ASSERT_GT(scale, 0);
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(mech[k], cont[k], 1e-9 * scale) << "moment " << k;
}

TEST(EquivalentMechanism, BadInputIsRefused) {
    const PlateModel pm = sweptPlate();
    const ModalData good = pm.calcModalData(4);
    auto refused = [](const ModalData& d, const std::vector<double>& zeta, bool fs,
                      const char* text) {
        EXPECT_THAT([&] { EquivalentMechanism::build(d, zeta, fs); },
                    testing::ThrowsMessage<std::invalid_argument>(HasSubstr(text)))
            << text;
    };
    ModalData d = good;
    d.numModes = 0;
    refused(d, {}, false, "number of modes is 0; at least 1 is required");
    d = good;
    d.a = Eigen::VectorXd::Zero(3);
    refused(d, {}, false, "modal data sizes are inconsistent");
    refused(good, {0.1, 0.2}, false, "2 damping ratios given; expected 0, 1 or 4");
    refused(good, {-0.1}, false, "damping ratio -0.1 is outside the allowed range [0, 10)");
    refused(good, {10.0}, false, "damping ratio 10 is outside");
    refused(good, {std::numeric_limits<double>::quiet_NaN()}, false, "damping ratio nan");
    d = good;
    d.Mff(2, 2) = -1;
    refused(d, {}, false, "the modal mass matrix is not positive definite");
    d = good;
    d.a.setZero();
    refused(d, {}, false, "no net mass participation (a = 0)");
    d = good;
    d.mass_kg = 0.5 * good.a.squaredNorm();  // less than the carriers need
    refused(d, {}, false, "the carriers take all of the plate's mass");
    // Two modes of a genuine plate cannot carry the foreshortening moments.
    refused(pm.calcModalData(2), {}, true, "the nonlinear fidelity needs at least 3 modes");
}

}  // namespace
