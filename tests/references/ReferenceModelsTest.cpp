// Reference models against FlexiblePlate and against independent
// values:
//  - DormandPrince45: its order of convergence and its error control, on
//    problems with closed-form solutions;
//  - DirectModel: Lagrange's equations checked by finite differences of its
//    own energies, energy conservation, then agreement with FlexiblePlate on
//    the Kane spin-up, free vibration and torque-driven swings (one hinge and
//    the two-hinge chain): to integrator accuracy for the linear fidelity, and
//    with a difference of third order in the deflection for the nonlinear one;
//  - RigidSegmentPlate: frequencies converging to the Ritz values at O(1/n²),
//    and the geometrically exact spin-up, against which both second-order
//    models are measured.
// Tolerances and the measured values they guard are documented in
// docs/reference-models.md.
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/Linearization.h"
#include "flexfold/references/DirectModel.h"
#include "flexfold/references/KaneSpinup.h"
#include "flexfold/references/RigidSegmentPlate.h"
#include "flexfold/studies/Campbell.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <memory>
#include <vector>

namespace {

using namespace SimTK;
using flexfold::DirectHinge;
using flexfold::DirectInnerPanel;
using flexfold::DirectModel;
using flexfold::DirectModelOptions;
using flexfold::DirectState;
using flexfold::DormandPrince45;
using flexfold::Fidelity;
using flexfold::FlexiblePlate;
using flexfold::FlexiblePlateOptions;
using flexfold::KaneBeam;
using flexfold::PlateModel;
using flexfold::RigidSegmentBeam;
using flexfold::RigidSegmentPlate;
using flexfold::SpinupOptions;
using flexfold::SpinupResult;
using testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

// ------------------------------------------------------------- helpers ----

// A mobility torque τ(t) on a Pin (the FlexiblePlate side of the comparisons).
class HingeTorque : public Force::Custom::Implementation {
public:
    HingeTorque(const MobilizedBody& body, std::function<double(double)> tau)
        : body_(body), tau_(std::move(tau)) {}
    void calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&,
                   Vector& mobilityForces) const override {
        body_.applyOneMobilityForce(s, MobilizerUIndex(0), tau_(s.getTime()), mobilityForces);
    }
    Real calcPotentialEnergy(const State&) const override { return 0; }

private:
    MobilizedBody body_;
    std::function<double(double)> tau_;
};

// Pin frames whose z (the Pin axis) is +y: q is the angle about +y, as in DirectModel.
const Rotation& pinOnY() {
    static const Rotation R(UnitVec3(0, 1, 0), ZAxis);
    return R;
}

enum class Drive { Free, Steady };

struct HingeSpec {
    Drive drive = Drive::Free;
    double rate = 0;                       // Steady
    std::function<double(double)> torque;  // Free (may be empty)
};

// FlexiblePlate on one hinge (inner == nullptr) or on the two-hinge chain.
struct FpModel {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody root, fold;
    std::unique_ptr<FlexiblePlate> plate;

    FpModel(std::shared_ptr<const PlateModel> model, Fidelity fid, int nModes, const Vec3& gravity,
            const HingeSpec& foldSpec, const DirectInnerPanel* inner = nullptr,
            const HingeSpec& rootSpec = {}) {
        const Body::Rigid massless(MassProperties(0, Vec3(0), Inertia(0)));
        MobilizedBody parent = matter.Ground();
        Vec3 hingePoint(0);
        if (inner) {
            const double m = inner->mass_kg;
            // Only the inertia about the hinge (y) axis matters for the planar
            // chain; the others are set to a positive-definite lamina value.
            const double Iyy = inner->inertiaAboutHinge_kg_m2;
            const Inertia I(Iyy, Iyy, 2 * Iyy);
            MobilizedBody::Pin r(matter.Ground(), Transform(pinOnY()),
                                 Body::Rigid(MassProperties(m, inner->centerOfMass_m, I)),
                                 Transform(pinOnY()));
            attach(r, rootSpec);
            root = r;
            parent = r;
            hingePoint = inner->foldHinge_m;
        }
        MobilizedBody::Pin f(parent, Transform(pinOnY(), hingePoint), massless,
                             Transform(pinOnY()));
        attach(f, foldSpec);
        fold = f;
        if (gravity.norm() > 0) Force::UniformGravity(forces, matter, gravity);
        FlexiblePlateOptions o;
        o.fidelity = fid;
        o.numModes = nModes;
        plate = std::make_unique<FlexiblePlate>(forces, fold, model, o);
    }
    void attach(MobilizedBody& b, const HingeSpec& spec) {
        if (spec.drive == Drive::Steady)
            Motion::Steady(b, spec.rate);
        else if (spec.torque)
            Force::Custom(forces, new HingeTorque(b, spec.torque));
    }
};

struct History {
    std::vector<double> t, w, angle;
    std::vector<Vec3> p_G;  // the sampled point's location in Ground
};

// Runs FlexiblePlate with RungeKuttaMerson, sampling the deflection at (x, y).
History runFlexiblePlate(FpModel& fp, const std::vector<double>& eta0, double tEnd, double dt,
                         double accuracy, double x, double y) {
    State s = fp.system.realizeTopology();
    fp.system.realize(s, Stage::Model);
    Vector eta(int(eta0.size()));
    for (int i = 0; i < eta.size(); ++i) eta[i] = eta0[i];
    fp.plate->setModalAmplitudes(s, eta);
    RungeKuttaMersonIntegrator integ(fp.system);
    integ.setAccuracy(accuracy);
    integ.setConstraintTolerance(1e-2 * accuracy);
    integ.initialize(s);
    History h;
    auto sample = [&] {
        const State& st = integ.getState();
        h.t.push_back(st.getTime());
        h.w.push_back(fp.plate->calcDeflection(st, x, y));
        h.angle.push_back(fp.fold.getOneQ(st, MobilizerQIndex(0)));
        h.p_G.push_back(fp.plate->findPointLocationInGround(st, x, y));
    };
    sample();
    const long n = std::lround(tEnd / dt);
    for (long k = 1; k <= n; ++k) {
        const double t = k * dt;
        while (integ.getTime() < t * (1 - 1e-14)) integ.stepTo(t);
        sample();
    }
    return h;
}

History runDirect(const DirectModel& dm, const std::vector<double>& eta0, double tEnd, double dt,
                  double accuracy, double x, double y) {
    DirectState s = dm.makeState(0);
    dm.setModalAmplitudes(s, eta0);
    History h;
    dm.simulate(s, tEnd, accuracy, dt, [&](const DirectState& st) {
        h.t.push_back(st.time_s);
        h.w.push_back(dm.calcDeflection(st, x, y));
        h.angle.push_back(st.q[dm.getNumHinges() - 1]);
        h.p_G.push_back(dm.findPointLocationInGround(st, x, y));
        return true;
    });
    return h;
}

double maxAbs(const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
}

double maxDiff(const std::vector<double>& a, const std::vector<double>& b) {
    EXPECT_EQ(a.size(), b.size());
    double m = 0;
    for (size_t i = 0; i < std::min(a.size(), b.size()); ++i)
        m = std::max(m, std::abs(a[i] - b[i]));
    return m;
}

double maxDiff(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    EXPECT_EQ(a.size(), b.size());
    double m = 0;
    for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) m = std::max(m, (a[i] - b[i]).norm());
    return m;
}

double maxDiff(const SpinupResult& a, const SpinupResult& b) {
    EXPECT_EQ(a.history.size(), b.history.size());
    double m = 0;
    for (size_t i = 0; i < std::min(a.history.size(), b.history.size()); ++i)
        m = std::max(m, std::abs(a.history[i].tipDeflection_m - b.history[i].tipDeflection_m));
    return m;
}

std::shared_ptr<const PlateModel> kanePlate(double EI = 1.4e4) {
    KaneBeam b;
    b.bendingStiffness_N_m2 = EI;
    b.spanwiseFunctions = 8;
    return b.makePlateModel();
}

// The inner panel of the chain tests: a rigid 4 m strip of the Kane beam.
DirectInnerPanel innerStrip() {
    DirectInnerPanel p;
    const double mu = 1.2, a1 = 4, c = 0.1;
    p.mass_kg = mu * a1;
    p.centerOfMass_m = Vec3(a1 / 2, c / 2, 0);
    p.inertiaAboutHinge_kg_m2 = mu * a1 * a1 * a1 / 3;
    p.foldHinge_m = Vec3(a1, 0, 0);
    return p;
}

// Least-squares slope of log(y) against log(x).
double logSlope(const std::vector<double>& x, const std::vector<double>& y) {
    const double n = double(x.size());
    double mx = 0, my = 0;
    for (size_t i = 0; i < x.size(); ++i) {
        mx += std::log(x[i]) / n;
        my += std::log(y[i]) / n;
    }
    double sxy = 0, sxx = 0;
    for (size_t i = 0; i < x.size(); ++i) {
        sxy += (std::log(x[i]) - mx) * (std::log(y[i]) - my);
        sxx += (std::log(x[i]) - mx) * (std::log(x[i]) - mx);
    }
    return sxy / sxx;
}

}  // namespace

// ------------------------------------------------------ DormandPrince45 ----

TEST(DormandPrince45, FixedStepConvergesAtFifthOrder) {
    // y'' = −y, y(0) = 1: y = cos t. Error at t = 10 for h, h/2, h/4.
    std::vector<double> hs, errs;
    for (double h : {0.2, 0.1, 0.05}) {
        DormandPrince45 ode(2, [](double, const double* y, double* yd) {
            yd[0] = y[1];
            yd[1] = -y[0];
        });
        ode.setFixedStep(h);
        double t = 0;
        std::vector<double> y = {1, 0};
        ode.integrate(t, y, 10);
        EXPECT_DOUBLE_EQ(t, 10);
        hs.push_back(h);
        errs.push_back(std::abs(y[0] - std::cos(10.0)) + std::abs(y[1] + std::sin(10.0)));
    }
    EXPECT_NEAR(logSlope(hs, errs), 5, 0.3);
}

TEST(DormandPrince45, AdaptiveErrorFollowsTheTolerance) {
    // A stiffening nonlinear problem with a closed form: y' = y², y(0) = 1/2,
    // y = 1/(2 − t) on [0, 1.5] (y grows by 4×); and the oscillator again.
    for (double tol : {1e-6, 1e-9}) {
        DormandPrince45 ode(1, [](double, const double* y, double* yd) { yd[0] = y[0] * y[0]; });
        ode.setTolerances(tol, tol);
        double t = 0;
        std::vector<double> y = {0.5};
        ode.integrate(t, y, 1.5);
        EXPECT_LT(std::abs(y[0] - 2.0) / 2.0, 20 * tol) << "tol " << tol;
        EXPECT_GT(ode.getStats().numSteps, 3);

        DormandPrince45 osc(2, [](double, const double* z, double* zd) {
            zd[0] = z[1];
            zd[1] = -z[0];
        });
        osc.setTolerances(tol, tol);
        double to = 0;
        std::vector<double> z = {1, 0};
        for (int k = 1; k <= 20; ++k) osc.integrate(to, z, 0.5 * k);  // stepping to report times
        EXPECT_LT(std::abs(z[0] - std::cos(10.0)), 100 * tol) << "tol " << tol;
    }
}

TEST(DormandPrince45, RefusesBadInput) {
    EXPECT_THROW(DormandPrince45(-1, [](double, const double*, double*) {}), std::invalid_argument);
    EXPECT_THROW(DormandPrince45(1, DormandPrince45::Rhs()), std::invalid_argument);
    DormandPrince45 ode(1, [](double, const double* y, double* yd) { yd[0] = y[0]; });
    EXPECT_THROW(ode.setTolerances(0, 1e-6), std::invalid_argument);
    EXPECT_THROW(ode.setFixedStep(-1), std::invalid_argument);
    EXPECT_THROW(ode.setMaxStep(-1), std::invalid_argument);
    double t = 0;
    std::vector<double> y = {1, 2};
    EXPECT_THROW(ode.integrate(t, y, 1), std::invalid_argument);
    std::vector<double> y1 = {1};
    EXPECT_THAT(
        [&] { ode.integrate(t, y1, Infinity); },
        testing::ThrowsMessage<std::invalid_argument>(HasSubstr("tEnd = inf s; allowed: finite")));
    EXPECT_THAT([&] { ode.integrate(t, y1, NaN); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("tEnd = nan")));
    // Blow-up: y' = y² from 1 reaches infinity at t = 1.
    DormandPrince45 blow(1, [](double, const double* z, double* zd) { zd[0] = z[0] * z[0]; });
    double tb = 0;
    std::vector<double> yb = {1};
    EXPECT_THROW(blow.integrate(tb, yb, 2), std::runtime_error);
}

// ----------------------------------------------- DirectModel: internals ----

namespace {
// Residual of Lagrange's equations, d/dt(∂T/∂u) − ∂T/∂q + ∂V/∂q − τ, with
// every derivative taken by central differences of the model's own energies
// and mass matrix, and q̈ from calcAccelerations.
std::vector<double> lagrangeResidual(const DirectModel& dm, const DirectState& s0) {
    const int n = dm.getNumCoordinates();
    std::vector<double> qdd(n);
    dm.calcAccelerations(s0.time_s, s0.q.data(), s0.u.data(), qdd.data());
    std::vector<double> M0;
    dm.calcMassMatrix(s0, M0);
    std::vector<double> res(n, 0.0);
    const double h = 1e-6;
    // Ṁ u = Σ_k ∂M/∂q_k u_k u.
    std::vector<double> Mp, Mm;
    for (int k = 0; k < n; ++k) {
        DirectState sp = s0, sm = s0;
        sp.q[k] += h;
        sm.q[k] -= h;
        dm.calcMassMatrix(sp, Mp);
        dm.calcMassMatrix(sm, Mm);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                res[i] += (Mp[i * n + j] - Mm[i * n + j]) / (2 * h) * s0.u[k] * s0.u[j];
        const double dT = (dm.calcKineticEnergy(sp) - dm.calcKineticEnergy(sm)) / (2 * h);
        const double dV = (dm.calcPotentialEnergy(sp) - dm.calcPotentialEnergy(sm)) / (2 * h);
        res[k] += -dT + dV;
    }
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) res[i] += M0[i * n + j] * qdd[j];
        if (i < dm.getNumHinges()) res[i] -= dm.calcHingeTorque(s0, i);
    }
    return res;
}
}  // namespace

TEST(DirectModel, EquationsAreLagrangesEquationsOfItsEnergies) {
    // Two-hinge chain, gravity with all three components, nonlinear, with
    // sizeable deflections and rates; and the single hinge.
    auto plate = kanePlate();
    DirectModelOptions o;
    o.numModes = 4;
    o.gravity_G = Vec3(1.5, -2.0, -9.81);
    const DirectModel chain(
        plate, innerStrip(), DirectHinge::freeWithTorque([](double t) { return 50 * t; }),
        DirectHinge::free([](double, double q, double u) { return -30 * q - 2 * u; }), o);
    const DirectModel single(plate, DirectHinge::free(), o);
    for (const DirectModel* dm : {&chain, &single}) {
        DirectState s = dm->makeState(0.7);
        const int nh = dm->getNumHinges();
        for (int k = 0; k < nh; ++k) dm->setHinge(s, k, 0.4 - 0.9 * k, 0.8 + 0.5 * k);
        dm->setModalAmplitudes(s, {0.6, -0.15, 0.05, 0.02});
        dm->setModalRates(s, {1.1, 0.4, -0.3, 0.2});
        const std::vector<double> r = lagrangeResidual(*dm, s);
        std::vector<double> M;
        dm->calcMassMatrix(s, M);
        const int n = dm->getNumCoordinates();
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j)
                EXPECT_NEAR(M[i * n + j], M[j * n + i], 1e-12 * (1 + std::abs(M[i * n + j])));
            // Scale: the size of the terms in equation i.
            EXPECT_NEAR(r[i], 0, 1e-6 * (1 + M[i * n + i]))
                << "equation " << i << " of " << nh << "-hinge model";
        }
    }
}

TEST(DirectModel, UndampedChainConservesEnergy) {
    auto plate = kanePlate(1.4e5);
    DirectModelOptions o;
    o.numModes = 4;
    o.gravity_G = Vec3(0, 0, -9.81);
    const DirectModel dm(plate, innerStrip(), DirectHinge::free(), DirectHinge::free(), o);
    DirectState s = dm.makeState(0);
    dm.setHinge(s, 0, 0.2, 0.0);
    dm.setHinge(s, 1, -0.5, 1.0);
    dm.setModalAmplitudes(s, {0.2, 0.02, 0, 0});
    const double E0 = dm.calcKineticEnergy(s) + dm.calcPotentialEnergy(s);
    double scale = 0, drift = 0;
    dm.simulate(s, 5, 1e-10, 0.1, [&](const DirectState& st) {
        const double T = dm.calcKineticEnergy(st);
        scale = std::max(scale, T);
        drift = std::max(drift, std::abs(T + dm.calcPotentialEnergy(st) - E0));
        return true;
    });
    EXPECT_GT(scale, 100);  // it swung
    EXPECT_LT(drift / scale, 1e-8) << "largest kinetic energy " << scale << " J";
}

TEST(DirectModel, SpinningPlateHasTheCampbellStiffness) {
    // The η equations about a steady spin Ω about the hinge line are
    // M_ff η̈ + (K − Ω² (2 F2 + M_ff)) η = 0 (theory.md 1.5): check the
    // accelerations at a deflected state against that closed form.
    auto plate = kanePlate();
    for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear}) {
        DirectModelOptions o;
        o.fidelity = fid;
        o.numModes = 3;
        const double Om = 2.5;
        const DirectModel dm(plate, DirectHinge::steady(Om), o);
        DirectState s = dm.makeState(1.0);
        const std::vector<double> eta = {1e-3, -2e-4, 1e-4};
        dm.setModalAmplitudes(s, eta);
        std::vector<double> qdd(4);
        dm.calcAccelerations(s.time_s, s.q.data(), s.u.data(), qdd.data());
        const flexfold::ModalData md = plate->calcModalData(3);
        for (int i = 0; i < 3; ++i) {
            double expect = 0;
            for (int j = 0; j < 3; ++j) {
                const double F2 = fid == Fidelity::Nonlinear ? md.F[2](i, j) : 0.0;
                expect -= (md.K(i, j) - Om * Om * (2 * F2 + md.Mff(i, j))) * eta[j];
            }
            EXPECT_NEAR(qdd[1 + i], expect, 1e-9 * std::abs(md.K(i, i) * eta[0]))
                << toString(fid) << " mode " << i;
        }
    }
}

TEST(DirectModel, RigidFidelityIsTheCompoundPendulum) {
    // No modes: a rigid strip on a hinge under gravity, small swing about the
    // hanging position θ = π/2 (g along −z): ω² = g f_x / J_xx = 3 g / (2 L).
    auto plate = kanePlate();
    DirectModelOptions o;
    o.fidelity = Fidelity::Rigid;
    o.gravity_G = Vec3(0, 0, -9.81);
    const DirectModel dm(plate, DirectHinge::free(), o);
    EXPECT_EQ(dm.getNumModes(), 0);
    EXPECT_EQ(dm.getNumCoordinates(), 1);
    const double w = std::sqrt(3 * 9.81 / (2 * 10.0)), a0 = 1e-3;
    DirectState s = dm.makeState(0);
    dm.setHinge(s, 0, kPi / 2 + a0, 0);
    double err = 0;
    dm.simulate(s, 10, 1e-10, 0.5, [&](const DirectState& st) {
        err = std::max(err, std::abs(st.q[0] - kPi / 2 - a0 * std::cos(w * st.time_s)));
        return true;
    });
    EXPECT_LT(err, 1e-3 * a0);  // the amplitude-dependent period shift is ~(a0/4)² relative
    EXPECT_EQ(dm.calcDeflection(s, 10, 0.05), 0);
}

TEST(DirectModel, ModalDampingGivesTheRequestedRatio) {
    // Hinge held, mode 2 alone: η2(t) = η0 e^{−ζωt} (cos ω_d t + ζω/ω_d sin ω_d t).
    auto plate = kanePlate();
    DirectModelOptions o;
    o.fidelity = Fidelity::Linear;
    o.numModes = 3;
    o.dampingRatio = {0.01, 0.05, 0.02};
    const DirectModel dm(plate, DirectHinge::locked(0), o);
    const double w = plate->getNaturalFrequency_rad_s(1), z = 0.05, wd = w * std::sqrt(1 - z * z);
    DirectState s = dm.makeState(0);
    dm.setModalAmplitudes(s, {0, 1, 0});
    double err = 0;
    dm.simulate(s, 2, 1e-10, 0.01, [&](const DirectState& st) {
        const double t = st.time_s;
        const double exact =
            std::exp(-z * w * t) * (std::cos(wd * t) + z * w / wd * std::sin(wd * t));
        err = std::max(err, std::abs(st.q[2] - exact));
        EXPECT_NEAR(st.q[1], 0, 1e-12);
        return true;
    });
    EXPECT_LT(err, 1e-7);
}

TEST(DirectModel, RefusesBadInput) {
    auto plate = kanePlate();
    DirectModelOptions o;
    o.numModes = 0;
    EXPECT_THAT([&] { DirectModel(plate, DirectHinge::free(), o); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("numModes = 0")));
    o.numModes = 9;  // basis of 8
    EXPECT_THAT([&] { DirectModel(plate, DirectHinge::free(), o); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("basis size")));
    o.numModes = 3;
    o.dampingRatio = {0.1, 0.2};
    EXPECT_THAT([&] { DirectModel(plate, DirectHinge::free(), o); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("damping ratios")));
    o.dampingRatio = {-0.1};
    EXPECT_THAT([&] { DirectModel(plate, DirectHinge::free(), o); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("[0, 10)")));
    o.dampingRatio.clear();
    o.fidelity = static_cast<Fidelity>(-1);
    EXPECT_THAT([&] { DirectModel(plate, DirectHinge::free(), o); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("fidelity = -1")));
    o.fidelity = Fidelity::Nonlinear;
    EXPECT_THAT([&] { DirectModel(nullptr, DirectHinge::free(), o); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("null")));
    DirectHinge broken;
    broken.mode = DirectHinge::Mode::Prescribed;
    EXPECT_THAT([&] { DirectModel(plate, broken, o); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("prescribed")));
    DirectInnerPanel bad = innerStrip();
    bad.mass_kg = -1;
    EXPECT_THAT([&] { DirectModel(plate, bad, DirectHinge::free(), DirectHinge::free(), o); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("mass -1")));
    const DirectModel dm(plate, DirectHinge::locked(0.1), o);
    DirectState s = dm.makeState();
    EXPECT_NEAR(s.q[0], 0.1, 1e-15);
    EXPECT_THAT([&] { dm.setHinge(s, 0, 0, 0); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("prescribed")));
    EXPECT_THAT([&] { dm.setHinge(s, 1, 0, 0); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("[0, 0]")));
    EXPECT_THAT(
        [&] {
            dm.setModalAmplitudes(s, {1, 2});
        },
        testing::ThrowsMessage<std::invalid_argument>(HasSubstr("3 modes")));
    EXPECT_THAT(
        [&] {
            dm.setModalRates(s, {1, 2, 3, 4});
        },
        testing::ThrowsMessage<std::invalid_argument>(HasSubstr("4 rates given")));
    EXPECT_THAT([&] { dm.calcHingeTorque(s, 3); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("hinge 3")));
    EXPECT_THAT([&] { dm.simulate(s, 1, 0, 0.1); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("accuracy 0")));
    EXPECT_THAT([&] { dm.simulate(s, -1, 1e-6, 0.1); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("end time -1")));
    EXPECT_THROW(DirectHinge::spinup(flexfold::SpinupProfile(), 2), std::invalid_argument);
    // Non-finite values, a state of another model, a point off the plate.
    EXPECT_THAT(
        [&] {
            dm.setModalAmplitudes(s, {0, NaN, 0});
        },
        testing::ThrowsMessage<std::invalid_argument>(
            HasSubstr("setModalAmplitudes: eta[1] = nan")));
    EXPECT_THAT(
        [&] {
            dm.setModalRates(s, {0, 0, Infinity});
        },
        testing::ThrowsMessage<std::invalid_argument>(HasSubstr("setModalRates: etaDot[2] = inf")));
    EXPECT_THAT([&] { dm.makeState(NaN); }, testing::ThrowsMessage<std::invalid_argument>(
                                                HasSubstr("makeState: the time nan")));
    const DirectModel chain(plate, innerStrip(), DirectHinge::free(), DirectHinge::free(), o);
    DirectState cs = chain.makeState();
    EXPECT_THAT([&] { chain.setHinge(cs, 1, NaN, 0); },
                testing::ThrowsMessage<std::invalid_argument>(
                    HasSubstr("setHinge: hinge 1: angle nan rad")));
    EXPECT_THAT([&] { dm.calcKineticEnergy(cs); },
                testing::ThrowsMessage<std::invalid_argument>(
                    HasSubstr("the state has 5 coordinates and 5 rates")));
    EXPECT_THAT(
        [&] {
            chain.setModalAmplitudes(s, {0, 0, 0});
        },
        testing::ThrowsMessage<std::invalid_argument>(HasSubstr("the model has 5 of each")));
    EXPECT_THAT([&] { chain.calcHingeTorque(DirectState(), 0); },
                testing::ThrowsMessage<std::invalid_argument>(
                    HasSubstr("calcHingeTorque: the state has 0")));
    EXPECT_THAT([&] { dm.calcDeflection(s, 10.5, 0.05); },
                testing::ThrowsMessage<std::invalid_argument>(
                    HasSubstr("calcDeflection: point (x, y) = (10.5, 0.05)")));
    o.fidelity = Fidelity::Rigid;
    const DirectModel rigid(plate, DirectHinge::free(), o);
    EXPECT_THAT([&] { rigid.findPointLocationInGround(rigid.makeState(), NaN, 0); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("outside the planform")));
}

// --------------------------------------- DirectModel against FlexiblePlate ----

// Kane spin-up, first 8 s (the peak lag comes at 6.8 s). Linear: both models
// are the same equations, so they agree to integrator accuracy (measured
// 2.5e-8 m at 1e-8). Nonlinear: the mechanism reproduces the second-order
// kinetic energy exactly but adds third-order terms of its own; the
// difference (measured 4.7e-4 m at Ωs = 4, 1.7e-3 m at Ωs = 6 on peaks of
// 0.40 and 0.58 m) grows as the cube of the deflection (next test).
TEST(DirectModelVsFlexiblePlate, KaneSpinup) {
    for (double Os : {4.0, 6.0}) {
        SpinupOptions o;
        o.profile.finalRate_rad_s = Os;
        o.duration_s = 8;
        o.numModes = 4;
        o.accuracy = o.integration.accuracy = 1e-8;
        for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear}) {
            o.fidelity = fid;
            const SpinupResult fp = flexfold::runSpinup(o);
            const SpinupResult dm = flexfold::runDirectSpinup(o);
            ASSERT_FALSE(dm.diverged) << dm.stopReason;
            ASSERT_FALSE(fp.diverged) << fp.stopReason;
            const double peak = std::abs(fp.minTipDeflection_m), d = maxDiff(fp, dm);
            if (fid == Fidelity::Linear)
                EXPECT_LT(d, 1e-6 * peak) << "Os " << Os;
            else
                EXPECT_LT(d, 0.006 * peak) << "Os " << Os;
            EXPECT_NEAR(dm.timeOfMin_s, fp.timeOfMin_s, 0.021);
            std::printf(
                "[ measured ] spin-up Os = %g, %s: max |w_FP - w_direct| = %.3g m (peak %.4f m)\n",
                Os, toString(fid), d, peak);
        }
    }
}

TEST(DirectModelVsFlexiblePlate, NonlinearSpinupDifferenceIsThirdOrderInDeflection) {
    // Slower spin-ups (Ωs = 1, 2, 3 rad/s, below ω1) scale the deflection;
    // the models' difference must scale as its cube.
    std::vector<double> amp, diff;
    for (double Os : {1.0, 2.0, 3.0}) {
        SpinupOptions o;
        o.profile.finalRate_rad_s = Os;
        o.duration_s = 8;
        o.numModes = 4;
        o.accuracy = o.integration.accuracy = 1e-9;
        const SpinupResult fp = flexfold::runSpinup(o);
        const SpinupResult dm = flexfold::runDirectSpinup(o);
        amp.push_back(std::abs(fp.minTipDeflection_m));
        diff.push_back(maxDiff(fp, dm));
    }
    EXPECT_NEAR(logSlope(amp, diff), 3, 0.35)
        << "differences " << diff[0] << ", " << diff[1] << ", " << diff[2];
}

// Free vibration from initial modal amplitudes, no load, the hinge held at 0
// or spun steadily at 2 rad/s about the hinge line (stiffening in the
// nonlinear model). Linear: integrator accuracy (measured 1e-7 m, 1.2e-6 of
// the peak, at 1e-9). Nonlinear: with the frame at rest every cubic kinetic
// term vanishes and the models differ at third order (slope 3.0 measured);
// with the frame spinning, the cubic gyroscopic terms (Ω ∫ m (w U̇ − U ẇ) in
// the continuum, the carriers' own version in the mechanism) give
// differences of second order at small amplitude (slopes 1.9 and 2.1 between
// successive amplitudes).
TEST(DirectModelVsFlexiblePlate, FreeVibrationWithHingeHeldOrSpinning) {
    auto plate = kanePlate();
    const double L = 10, yc = 0.05, tEnd = 3, dt = 0.02;
    for (double Om : {0.0, 2.0}) {
        std::vector<double> amp, diff;
        for (double a : {0.125, 0.25, 0.5}) {  // tip deflection ≈ 0.65 a m
            const std::vector<double> eta0 = {a, -0.1 * a, 0.02 * a};
            for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear}) {
                DirectModelOptions o;
                o.fidelity = fid;
                o.numModes = 3;
                const DirectModel dm(plate, DirectHinge::steady(Om), o);
                HingeSpec spec;
                spec.drive = Drive::Steady;
                spec.rate = Om;
                FpModel fp(plate, fid, 3, Vec3(0), spec);
                const History hf = runFlexiblePlate(fp, eta0, tEnd, dt, 1e-9, L, yc);
                const History hd = runDirect(dm, eta0, tEnd, dt, 1e-9, L, yc);
                const double peak = maxAbs(hf.w), d = maxDiff(hf.w, hd.w);
                std::printf(
                    "[ measured ] free vibration Omega = %g, amplitude %g, %s: max |dw| = %.3g m "
                    "(peak %.4f m)\n",
                    Om, a, toString(fid), d, peak);
                if (fid == Fidelity::Linear) {
                    EXPECT_LT(d, 1e-5 * peak) << "Omega " << Om << " amplitude " << a;
                } else {
                    EXPECT_LT(d, 0.01 * peak) << "Omega " << Om << " amplitude " << a;
                    amp.push_back(peak);
                    diff.push_back(d);
                }
            }
        }
        const double slope = logSlope(amp, diff);
        if (Om == 0)
            EXPECT_NEAR(slope, 3, 0.3)
                << "differences " << diff[0] << ", " << diff[1] << ", " << diff[2];
        else
            EXPECT_TRUE(slope > 1.8 && slope < 3.3) << "slope " << slope;
    }
}

TEST(DirectModelVsFlexiblePlate, SpinningRootHingeGivesTheHubRadiusStiffening) {
    // Root hinge spun steadily (the plate's root 4 m from the spin axis),
    // fold hinge locked at 0 or 0.6 rad: the η rows are linear,
    // η̈ = A η + const, with A = −(K + 2A_x F0 − Ω²(2F2 + M_ff)) and
    // A_x = −Ω² cos θ2 h_x (theory.md 1.5). The direct model's A (central
    // differences of calcAccelerations) against FlexiblePlate's frequencies
    // from flexfold::linearize: both are exact for the linearised problem.
    auto plate = kanePlate();
    const DirectInnerPanel inner = innerStrip();
    const double Om = 1.5;
    for (double th2 : {0.0, 0.6}) {
        for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear}) {
            DirectModelOptions o;
            o.fidelity = fid;
            o.numModes = 3;
            const DirectModel dm(plate, inner, DirectHinge::steady(Om), DirectHinge::locked(th2),
                                 o);
            DirectState s = dm.makeState(0.3);
            Matrix A(3, 3);
            std::vector<double> ap(5), am(5);
            for (int j = 0; j < 3; ++j) {
                DirectState sp = s, sm = s;
                sp.q[2 + j] += 1e-4;
                sm.q[2 + j] -= 1e-4;
                dm.calcAccelerations(s.time_s, sp.q.data(), sp.u.data(), ap.data());
                dm.calcAccelerations(s.time_s, sm.q.data(), sm.u.data(), am.data());
                for (int i = 0; i < 3; ++i) A(i, j) = (ap[2 + i] - am[2 + i]) / 2e-4;
            }
            Vector_<std::complex<double>> lam;
            SimTK::Eigen(A).getAllEigenValues(lam);
            std::vector<double> fDirect;
            for (int i = 0; i < 3; ++i) fDirect.push_back(std::sqrt(-lam[i].real()) / (2 * kPi));
            std::sort(fDirect.begin(), fDirect.end());

            HingeSpec rs, fs;
            rs.drive = fs.drive = Drive::Steady;
            rs.rate = Om;
            FpModel fp(plate, fid, 3, Vec3(0), fs, &inner, rs);
            State st = fp.system.realizeTopology();
            fp.fold.setOneQ(st, MobilizerQIndex(0), th2);
            fp.system.realize(st, Stage::Velocity);
            const flexfold::LinearizationResult lin =
                flexfold::linearize(fp.system, st, {fp.plate.get()});
            ASSERT_GE(lin.frequencies_Hz.size(), 3u);
            for (int i = 0; i < 3; ++i)
                EXPECT_NEAR(fDirect[i], lin.frequencies_Hz[i], 1e-6 * fDirect[i])
                    << toString(fid) << " theta2 " << th2 << " mode " << i;
            if (fid == Fidelity::Nonlinear && th2 == 0)
                std::printf(
                    "[ measured ] hub radius 4 m, Omega = %g: f1 = %.6f Hz (direct), %.6f Hz "
                    "(FlexiblePlate)\n",
                    Om, fDirect[0], lin.frequencies_Hz[0]);
        }
    }
}

TEST(DirectModelVsFlexiblePlate, TorqueDrivenSwing) {
    // Free hinge driven by τ(t) = τ0 sin(2π f t): the Kane beam without
    // gravity, and a ten times stiffer beam swinging under gravity (static
    // sag 1% of the span) from the horizontal. Compared: the tip's location
    // in Ground. (Not w in F nor the hinge angle: with the hinge free, a
    // rigid rotation of F and a deflection ∝ x move the plate almost alike
    // (the reduced mass of η1 is 1 − b1²/I ≈ 0.03 of its clamped value), so
    // either alone amplifies small model differences some 30 times; their
    // combination, the plate's actual position, does not.)
    const double L = 10, yc = 0.05;
    struct Case {
        double EI;
        Vec3 g;
        double tau0, f, tEnd;
    };
    for (const Case& c :
         {Case{1.4e4, Vec3(0), 120, 0.25, 5}, Case{1.4e5, Vec3(0, 0, -9.81), 60, 0.5, 2}}) {
        auto plate = kanePlate(c.EI);
        const auto tau = [c](double t) { return c.tau0 * std::sin(2 * kPi * c.f * t); };
        for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear}) {
            DirectModelOptions o;
            o.fidelity = fid;
            o.numModes = 3;
            o.gravity_G = c.g;
            const DirectModel dm(plate, DirectHinge::freeWithTorque(tau), o);
            HingeSpec spec;
            spec.torque = tau;
            FpModel fp(plate, fid, 3, c.g, spec);
            const History hf = runFlexiblePlate(fp, {0, 0, 0}, c.tEnd, 0.02, 1e-8, L, yc);
            const History hd = runDirect(dm, {0, 0, 0}, c.tEnd, 0.02, 1e-8, L, yc);
            const double peak = maxAbs(hf.w), dp = maxDiff(hf.p_G, hd.p_G);
            EXPECT_GT(maxAbs(hf.angle), 0.3) << "it swung";
            if (fid == Fidelity::Linear)
                EXPECT_LT(dp, 1e-5 * peak) << "EI " << c.EI;
            else
                EXPECT_LT(dp, 0.01 * peak) << "EI " << c.EI << " peak " << peak;
            std::printf(
                "[ measured ] swing EI = %g, g = %g, %s: max |tip_G difference| = %.3g m (peak w "
                "%.4f m)\n",
                c.EI, c.g.norm(), toString(fid), dp, peak);
        }
    }
}

TEST(DirectModelVsFlexiblePlate, TwoHingeChainWithGravity) {
    // Root and fold hinges both free and driven, gravity off and on: every
    // coupling term of the chain (the inner panel carrying the fold hinge).
    // Compared: the tip's location in Ground (see TorqueDrivenSwing). Gravity
    // is reduced to 1 m/s² so that the Kane beam's sag stays 1% of its span
    // (the stiffer beam under full gravity costs 4x more integration steps).
    auto plate = kanePlate();
    const DirectInnerPanel inner = innerStrip();
    const auto tau1 = [](double t) { return 100 * std::sin(2 * kPi * 0.3 * t); };
    const auto tau2 = [](double t) { return -20 * std::sin(2 * kPi * 0.5 * t); };
    for (const Vec3& g : {Vec3(0), Vec3(0, 0, -1)}) {
        for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear}) {
            DirectModelOptions o;
            o.fidelity = fid;
            o.numModes = 3;
            o.gravity_G = g;
            const DirectModel dm(plate, inner, DirectHinge::freeWithTorque(tau1),
                                 DirectHinge::freeWithTorque(tau2), o);
            HingeSpec rs, fs;
            rs.torque = tau1;
            fs.torque = tau2;
            FpModel fp(plate, fid, 3, g, fs, &inner, rs);
            const History hf = runFlexiblePlate(fp, {0.05, 0, 0}, 2.5, 0.02, 1e-8, 10, 0.05);
            const History hd = runDirect(dm, {0.05, 0, 0}, 2.5, 0.02, 1e-8, 10, 0.05);
            const double peak = maxAbs(hf.w), dp = maxDiff(hf.p_G, hd.p_G);
            EXPECT_GT(maxAbs(hf.angle), 0.3);
            if (fid == Fidelity::Linear)
                EXPECT_LT(dp, 1e-5 * peak) << "g " << g;
            else
                EXPECT_LT(dp, 0.01 * peak) << "g " << g << " peak " << peak;
            std::printf(
                "[ measured ] chain g = %g, %s: max |tip_G difference| = %.3g m (peak w %.4f m)\n",
                g.norm(), toString(fid), dp, peak);
        }
    }
}

// ------------------------------------------------------ RigidSegmentPlate ----

TEST(RigidSegmentPlate, FrequenciesConvergeToTheRitzValuesAtSecondOrder) {
    auto plate = kanePlate();
    const RigidSegmentBeam beam = RigidSegmentBeam::fromPlateModel(*plate);
    EXPECT_NEAR(beam.bendingStiffness_N_m2, 1.4e4, 1e-8);
    EXPECT_NEAR(beam.massPerLength_kg_m, 1.2, 1e-12);
    std::vector<double> ns;
    std::vector<std::vector<double>> err(3);
    for (int n : {8, 16, 32, 64}) {
        MultibodySystem sys;
        SimbodyMatterSubsystem matter(sys);
        GeneralForceSubsystem forces(sys);
        MobilizedBody::Weld base(matter.Ground(),
                                 Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
        const RigidSegmentPlate seg(forces, base, beam, n);
        State s = sys.realizeTopology();
        sys.realize(s, Stage::Position);
        EXPECT_NEAR(seg.calcDeflection(s, 10, 0.05), 0, 1e-14);
        const std::vector<double> w = seg.calcClampedFrequencies_rad_s(s);
        ns.push_back(n);
        for (int k = 0; k < 3; ++k) {
            const double ritz = plate->getNaturalFrequency_rad_s(k);
            err[k].push_back(std::abs(w[k] - ritz) / ritz);
            EXPECT_GT(w[k], ritz) << "the chain is stiffer than the continuum at n = " << n;
        }
    }
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(logSlope(ns, err[k]), -2, 0.1) << "mode " << k + 1;
    EXPECT_LT(err[0].back(), 1e-4);  // n = 64: 6e-5 measured
}

TEST(RigidSegmentPlate, StaticTipDeflectionIsTheCantilevers) {
    // A tip force P along z_F on a welded chain: for small P the tip
    // deflection is the cantilever's P L³ / (3 EI) to O(1/n²).
    const RigidSegmentBeam beam = RigidSegmentBeam::fromKaneBeam(KaneBeam());
    const int n = 32;
    MultibodySystem sys;
    SimbodyMatterSubsystem matter(sys);
    GeneralForceSubsystem forces(sys);
    MobilizedBody::Weld base(matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
    const RigidSegmentPlate seg(forces, base, beam, n);
    const double P = 1e-3;
    const MobilizedBody& tip = matter.getMobilizedBody(seg.getSegmentBodies().back());
    Force::ConstantForce(forces, tip, Vec3(beam.length_m / n / 2, 0.05, 0), Vec3(0, 0, P));
    State s = sys.realizeTopology();
    // Equilibrium of the springs: β_j = P (L − x_j) / k, solved by hand.
    const double ell = beam.length_m / n, k = seg.getJointStiffness();
    std::vector<double> beta(n);
    for (int j = 0; j < n; ++j) beta[j] = P * (beam.length_m - (j + 0.5) * ell) / k;
    seg.setJointAngles(s, beta);
    sys.realize(s, Stage::Acceleration);
    for (int j = 0; j < n; ++j)  // the state is (very nearly) in equilibrium
        EXPECT_NEAR(
            matter.getMobilizedBody(seg.getSegmentBodies()[j]).getOneUDot(s, MobilizerUIndex(0)), 0,
            1e-9);
    const double exact = P * std::pow(beam.length_m, 3) / (3 * beam.bendingStiffness_N_m2);
    EXPECT_NEAR(seg.calcDeflection(s, beam.length_m, 0.05), exact, 1e-3 * exact);
    EXPECT_NEAR(seg.calcStrainEnergy(s), 0.5 * P * exact, 1e-3 * 0.5 * P * exact);
}

// The geometrically exact spin-up. Each segment count converges at O(1/n²)
// (observed order 1.98 from n = 8, 16, 32); the Richardson value from n = 8
// and 16 is the reference (it matches the one from 16 and 32 to 2e-5 m).
// Against it, the direct second-order model is within 0.1 % and the nonlinear
// FlexiblePlate within 0.4 % (its own third-order kinetic terms): both are
// inside the 8-segment model's discretisation error (1.2 %) and the direct
// model inside the 16-segment model's (0.3 %).
TEST(RigidSegmentPlate, SpinupAgreesWithTheNonlinearPlateModels) {
    for (double Os : {4.0, 6.0}) {
        SpinupOptions o;
        o.profile.finalRate_rad_s = Os;
        o.duration_s = 8;
        o.numModes = 4;
        o.integration.accuracy = 1e-6;
        const SpinupResult s8 = flexfold::runRigidSegmentSpinup(o, 8);
        const SpinupResult s16 = flexfold::runRigidSegmentSpinup(o, 16);
        o.accuracy = o.integration.accuracy = 1e-8;
        const SpinupResult fp = flexfold::runSpinup(o);
        const SpinupResult dm = flexfold::runDirectSpinup(o);
        ASSERT_FALSE(s8.diverged || s16.diverged || fp.diverged || dm.diverged);
        const size_t n = fp.history.size();
        ASSERT_EQ(s8.history.size(), n);
        ASSERT_EQ(s16.history.size(), n);
        double e8 = 0, e16 = 0, eFp = 0, eDm = 0, peak = 0;
        for (size_t i = 0; i < n; ++i) {
            const double w8 = s8.history[i].tipDeflection_m, w16 = s16.history[i].tipDeflection_m;
            const double wInf = w16 + (w16 - w8) / 3;  // Richardson, order 2
            peak = std::max(peak, std::abs(wInf));
            e8 = std::max(e8, std::abs(w8 - wInf));
            e16 = std::max(e16, std::abs(w16 - wInf));
            eFp = std::max(eFp, std::abs(fp.history[i].tipDeflection_m - wInf));
            eDm = std::max(eDm, std::abs(dm.history[i].tipDeflection_m - wInf));
        }
        EXPECT_LT(eFp, e8) << "Os " << Os;
        EXPECT_LT(eDm, e16) << "Os " << Os;
        EXPECT_LT(eFp, 0.006 * peak) << "Os " << Os;
        EXPECT_LT(eDm, 0.002 * peak) << "Os " << Os;
        EXPECT_NEAR(s16.timeOfMin_s, fp.timeOfMin_s, 0.05);
        std::printf(
            "[ measured ] spin-up Os = %g vs Richardson(8, 16 segments): peak %.5f m, errors n=8 "
            "%.3g, n=16 %.3g, "
            "FlexiblePlate %.3g, direct %.3g m\n",
            Os, peak, e8, e16, eFp, eDm);
    }
}

TEST(RigidSegmentPlate, SpinupStaysBoundedWhereTheLinearPlateDiverges) {
    SpinupOptions o;
    o.profile.finalRate_rad_s = 6;
    o.duration_s = 10;
    o.numModes = 4;
    o.fidelity = Fidelity::Linear;
    const SpinupResult lin = flexfold::runSpinup(o);
    EXPECT_TRUE(lin.diverged);
    EXPECT_LT(lin.endTime_s, 10);
    const SpinupResult seg = flexfold::runRigidSegmentSpinup(o, 8);
    EXPECT_FALSE(seg.diverged) << seg.stopReason;
    EXPECT_NEAR(seg.endTime_s, 10, 1e-9);
    EXPECT_LT(std::abs(seg.minTipDeflection_m), 0.7);
    EXPECT_GT(std::abs(seg.minTipDeflection_m), 0.4);
}

TEST(RigidSegmentPlate, RefusesBadInput) {
    MultibodySystem sys;
    SimbodyMatterSubsystem matter(sys);
    GeneralForceSubsystem forces(sys);
    MobilizedBody::Weld base(matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
    RigidSegmentBeam beam;
    EXPECT_THAT([&] { RigidSegmentPlate(forces, base, beam, 0); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("numSegments = 0")));
    beam.bendingStiffness_N_m2 = -1;
    EXPECT_THAT(
        [&] { RigidSegmentPlate(forces, base, beam, 4); },
        testing::ThrowsMessage<std::invalid_argument>(HasSubstr("bendingStiffness_N_m2 = -1")));
    flexfold::Material mat;
    const PlateModel swept(flexfold::Planform::fromTipChord(1, 0.2, 0.1, 0.3), mat);
    EXPECT_THAT([&] { RigidSegmentBeam::fromPlateModel(swept); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("swept")));
    MultibodySystem other;
    GeneralForceSubsystem otherForces(other);
    EXPECT_THAT([&] { RigidSegmentPlate(otherForces, base, RigidSegmentBeam(), 4); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("different systems")));
    const RigidSegmentPlate seg(forces, base, RigidSegmentBeam(), 4);
    State s = sys.realizeTopology();
    sys.realize(s, Stage::Position);
    EXPECT_THAT([&] { seg.calcDeflection(s, 10.5, 0.05); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("outside the plate")));
    EXPECT_THAT([&] { seg.setJointAngles(s, {0.1}); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("4 joints")));
    EXPECT_THAT(
        [&] {
            seg.setJointAngles(s, {0, 0, NaN, 0});
        },
        testing::ThrowsMessage<std::invalid_argument>(
            HasSubstr("setJointAngles: angle 2 = nan rad")));
    seg.setJointAngles(s, {0.1, 0, 0, 0});
    sys.realize(s, Stage::Position);
    EXPECT_THAT([&] { seg.calcClampedFrequencies_rad_s(s); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("must be zero")));
    SpinupOptions bad;
    bad.duration_s = -1;
    EXPECT_THAT([&] { flexfold::runRigidSegmentSpinup(bad, 8); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("duration -1")));
    EXPECT_THAT([&] { flexfold::runDirectSpinup(bad); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("duration -1")));
}
