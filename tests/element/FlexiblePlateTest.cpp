// FlexiblePlate: the Simbody element against independent references
// (continuum quadrature, Ritz frequencies, conservation laws, beam theory).
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/Linearization.h"
#include "support/TestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

// The SimTK using-directive stays inside this namespace: at global scope
// SimTK's generic comparison operators break Eigen's templates.
namespace flexfold_test {
using namespace SimTK;
using flexfold::Fidelity;
using flexfold::FlexiblePlate;
using flexfold::FlexiblePlateOptions;
using flexfold::Material;
using flexfold::Planform;
using flexfold::PlateModel;
using flexfold::PlateModelOptions;
using testing::HasSubstr;

namespace {

// A System whose only body is welded to Ground, to carry plates.
struct WeldedPlateSystem {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Weld frame{matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1)))};
};

std::shared_ptr<const PlateModel> makePlate(double span, double chord, double nu, int ns = 6,
                                            int nc = 3, double leSweep = 0, double teSweep = 0,
                                            double thickness = 0.002) {
    Planform pf = Planform::rectangle(span, chord);
    pf.leadingEdgeSweep_rad = leSweep;
    pf.trailingEdgeSweep_rad = teSweep;
    Material mat;
    mat.poissonRatio = nu;
    mat.thickness_m = thickness;
    PlateModelOptions opt;
    opt.spanwiseFunctions = ns;
    opt.chordwiseFunctions = nc;
    return std::make_shared<PlateModel>(pf, mat, opt);
}

// Continuum kinetic energy ½∫ m |v + ω×(r+U+w e_z) + U̇ + ẇ e_z|² dA, in F.
double continuumKineticEnergy(const PlateModel& m, const Vec3& v, const Vec3& w,
                              const std::vector<double>& eta, const std::vector<double>& etad,
                              bool foreshortening) {
    const Planform& pf = m.getPlanform();
    const double md = m.getMaterial().arealDensity();
    const int n = int(eta.size());
    std::vector<double> gx, gw;
    flexfold::test::gaussLegendre01(24, gx, gw);
    double T = 0;
    for (size_t a = 0; a < gx.size(); ++a)
        for (size_t b = 0; b < gx.size(); ++b) {
            const double x = gx[a] * pf.span_m;
            const double yle = x * std::tan(pf.leadingEdgeSweep_rad);
            const double c = pf.rootChord_m + x * (std::tan(pf.trailingEdgeSweep_rad) -
                                                   std::tan(pf.leadingEdgeSweep_rad));
            const double y = yle + gx[b] * c;
            const double dA = gw[a] * gw[b] * pf.span_m * c;
            double wz = 0, wzd = 0, ux = 0, uy = 0, uxd = 0, uyd = 0;
            for (int i = 0; i < n; ++i) {
                const double phi = m.evalMode(i, x, y).w;
                wz += phi * eta[i];
                wzd += phi * etad[i];
                if (foreshortening)
                    for (int j = 0; j < n; ++j) {
                        const double h1 = m.evalH1(i, j, x, y), h2 = m.evalH2(i, j, x, y);
                        ux -= 0.5 * eta[i] * eta[j] * h1;
                        uy -= 0.5 * eta[i] * eta[j] * h2;
                        uxd -= etad[i] * eta[j] * h1;
                        uyd -= etad[i] * eta[j] * h2;
                    }
            }
            const Vec3 r(x + ux, y + uy, wz);
            const Vec3 V = v + w % r + Vec3(uxd, uyd, wzd);
            T += 0.5 * md * dA * (~V * V);
        }
    return T;
}

struct FreePlateSystem {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Free frame;
    std::unique_ptr<FlexiblePlate> plate;
    FreePlateSystem(std::shared_ptr<const PlateModel> model, Fidelity fid, int nModes,
                    const MassProperties& frameMass = MassProperties(0, Vec3(0), Inertia(0))) {
        frame =
            MobilizedBody::Free(matter.Ground(), Transform(), Body::Rigid(frameMass), Transform());
        FlexiblePlateOptions o;
        o.fidelity = fid;
        o.numModes = nModes;
        plate = std::make_unique<FlexiblePlate>(forces, frame, model, o);
        system.realizeTopology();
    }
};

// Integrator::stepTo may return early (start of interval, events): step until there.
void advanceTo(Integrator& integ, double t) {
    while (integ.getTime() < t * (1 - 1e-14)) integ.stepTo(t);
}

// Relative KE error of the mechanism for random frame motion at modal amplitude scale `amp`.
double kineticEnergyError(FreePlateSystem& fs, std::mt19937& rng, double amp, double& Tcont) {
    std::uniform_real_distribution<double> U(-1, 1);
    State s = fs.system.getDefaultState();
    const int n = fs.plate->getNumModes();
    fs.frame.setQToFitRotation(
        s, Rotation(BodyRotationSequence, U(rng), XAxis, U(rng), YAxis, U(rng), ZAxis));
    fs.frame.setQToFitTranslation(s, Vec3(U(rng), U(rng), U(rng)));
    const Vec3 w_G(2 * U(rng), 2 * U(rng), 2 * U(rng)), v_G(U(rng), U(rng), U(rng));
    fs.frame.setUToFitAngularVelocity(s, w_G);
    fs.frame.setUToFitLinearVelocity(s, v_G);
    const double sc = std::sqrt(fs.plate->getPlateModel().getMass_kg()) *
                      fs.plate->getPlateModel().getPlanform().span_m;
    std::vector<double> eta(n), etad(n);
    Vector e(n), ed(n);
    std::mt19937 rng2(7);  // same shape at every amplitude
    for (int i = 0; i < n; ++i) {
        eta[i] = e[i] = amp * sc * U(rng2) / (1 + i);
        etad[i] = ed[i] = amp * sc * 20 * U(rng2) / (1 + i);
    }
    fs.system.realize(s, Stage::Model);
    fs.plate->setModalAmplitudes(s, e);
    fs.plate->setModalRates(s, ed);
    fs.system.realize(s, Stage::Velocity);
    const Rotation& R = fs.frame.getBodyRotation(s);
    // Frame velocity in F: the Free mobilizer's origin is F's origin.
    const Vec3 v_F = ~R * fs.frame.getBodyOriginVelocity(s),
               w_F = ~R * fs.frame.getBodyAngularVelocity(s);
    Tcont = continuumKineticEnergy(fs.plate->getPlateModel(), v_F, w_F, eta, etad,
                                   fs.plate->getFidelity() == Fidelity::Nonlinear);
    const double Tsim = fs.system.calcKineticEnergy(s);
    return (Tsim - Tcont) / Tcont;
}

}  // namespace

TEST(FlexiblePlate, LinearKineticEnergyMatchesContinuumQuadrature) {
    auto model = makePlate(0.2, 0.4, 0.3, 5, 3, 27 * Pi / 180, -4 * Pi / 180);
    FreePlateSystem fs(model, Fidelity::Linear, 6);
    std::mt19937 rng(1);
    for (int trial = 0; trial < 5; ++trial) {
        double T = 0;
        const double err = kineticEnergyError(fs, rng, 0.05, T);
        EXPECT_LT(std::abs(err), 1e-12) << "trial " << trial << " T = " << T;
    }
}

TEST(FlexiblePlate, NonlinearKineticEnergyErrorIsThirdOrder) {
    auto model = makePlate(0.2, 0.8, 0.3, 5, 3);
    FreePlateSystem fs(model, Fidelity::Nonlinear, 6);
    const double amps[] = {0.02, 0.04, 0.08, 0.16};
    std::vector<double> lx, ly;
    for (double a : amps) {
        std::mt19937 rng(3);  // same frame motion at every amplitude
        double T = 0;
        const double err = kineticEnergyError(fs, rng, a, T);
        lx.push_back(std::log(a));
        ly.push_back(std::log(std::abs(err * T)));
    }
    // Least-squares slope of log|ΔT| against log(amplitude).
    const int n = int(lx.size());
    double mx = 0, my = 0;
    for (int i = 0; i < n; ++i) {
        mx += lx[i] / n;
        my += ly[i] / n;
    }
    double sxy = 0, sxx = 0;
    for (int i = 0; i < n; ++i) {
        sxy += (lx[i] - mx) * (ly[i] - my);
        sxx += (lx[i] - mx) * (lx[i] - mx);
    }
    const double slope = sxy / sxx;
    // ΔT scales as amplitude^k; the frame-velocity terms are O(1), so a
    // second-order error would give k = 2 and a third-order one k = 3.
    EXPECT_NEAR(slope, 3.0, 0.25) << "ΔT ~ amplitude^" << slope;
}

namespace {
// Hinge welded to Ground: linearised frequencies (calcM and differentiated forces).
std::vector<double> weldedFrequencies(std::shared_ptr<const PlateModel> model, Fidelity fid,
                                      int nModes) {
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Weld frame(matter.Ground(), Transform(),
                              Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))), Transform());
    FlexiblePlateOptions o;
    o.fidelity = fid;
    o.numModes = nModes;
    FlexiblePlate plate(forces, frame, model, o);
    State s = system.realizeTopology();
    system.realize(s, Stage::Position);
    Matrix M;
    matter.calcM(s, M);
    // ζ dofs only (the in-plane carrier dofs are constrained to O(ζ²)).
    std::vector<int> zi;
    for (MobilizedBodyIndex c : plate.getCarrierBodies())
        zi.push_back(matter.getMobilizedBody(c).getFirstUIndex(s) +
                     matter.getMobilizedBody(c).getNumU(s) - 1);
    const int n = int(zi.size());
    Eigen::MatrixXd Mz(n, n), Kz(n, n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) Mz(i, j) = M(zi[i], zi[j]);
    const double h = 1e-7;
    for (int j = 0; j < n; ++j) {
        State sp = s, sm = s;
        sp.updQ()[zi[j]] += h;  // q index equals u index for these mobilizers here
        sm.updQ()[zi[j]] -= h;
        system.realize(sp, Stage::Dynamics);
        system.realize(sm, Stage::Dynamics);
        const Vector& fp = system.getMobilityForces(sp, Stage::Dynamics);
        const Vector& fm = system.getMobilityForces(sm, Stage::Dynamics);
        for (int i = 0; i < n; ++i) Kz(i, j) = -(fp[zi[i]] - fm[zi[i]]) / (2 * h);
    }
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (Kz + Kz.transpose()), Mz);
    std::vector<double> f;
    for (int i = 0; i < n; ++i) f.push_back(std::sqrt(es.eigenvalues()[i]) / (2 * Pi));
    return f;
}
}  // namespace

TEST(FlexiblePlate, WeldedLinearisedFrequenciesAreTheRitzFrequencies) {
    auto model = makePlate(0.2, 0.5, 0.3, 5, 4, 27 * Pi / 180, -4 * Pi / 180);
    for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear}) {
        const auto f = weldedFrequencies(model, fid, 6);
        for (int i = 0; i < 6; ++i)
            EXPECT_NEAR(f[i] / model->getNaturalFrequency_Hz(i), 1.0, 1e-8)
                << flexfold::toString(fid) << " mode " << i;
    }
}

namespace {
// Pin about F's y axis (the hinge line), Ground's y axis.
struct HingedPlate {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Pin hinge;
    std::unique_ptr<FlexiblePlate> plate;
    HingedPlate(std::shared_ptr<const PlateModel> model, Fidelity fid, int nModes, double g,
                const Vec3& axis = Vec3(0, 1, 0)) {
        // Pin rotates about the z axis of its frames: put z on `axis`.
        const Rotation R(UnitVec3(axis), ZAxis);
        hinge =
            MobilizedBody::Pin(matter.Ground(), Transform(R),
                               Body::Rigid(MassProperties(0, Vec3(0), Inertia(0))), Transform(R));
        if (g != 0) Force::UniformGravity(forces, matter, Vec3(0, 0, -g));
        FlexiblePlateOptions o;
        o.fidelity = fid;
        o.numModes = nModes;
        plate = std::make_unique<FlexiblePlate>(forces, hinge, model, o);
    }
};
}  // namespace

TEST(FlexiblePlate, EnergyIsConservedInUndampedNonlinearSwing) {
    auto model = makePlate(0.2, 0.4, 0.3, 4, 3);
    HingedPlate hp(model, Fidelity::Nonlinear, 3, 9.81);
    State s = hp.system.realizeTopology();
    hp.system.realize(s, Stage::Model);
    Vector eta(3, 0.0);
    eta[0] = 0.01 * std::sqrt(model->getMass_kg()) * 0.2;
    eta[1] = 0.3 * eta[0];
    hp.plate->setModalAmplitudes(s, eta);
    hp.hinge.setRate(s, 0.5);
    RungeKuttaMersonIntegrator integ(hp.system);
    integ.setAccuracy(1e-8);
    integ.setConstraintTolerance(1e-10);
    integ.initialize(s);
    const double E0 = hp.system.calcEnergy(integ.getState());
    // Energy is measured against the hanging rest state (the lowest energy
    // the system can have): E0 − E_rest is the energy actually in motion.
    // The pin is about y, so hanging lowers the centre of mass by its
    // distance x_c from the hinge line (y_c lies along the axis); the static
    // sag lowers E_rest a little further, which only makes the bound stricter.
    const double g = 9.81, M = model->getMass_kg();
    const Eigen::Vector2d com = model->getCenterOfMass();
    const double Erest = -M * g * std::abs(com.x());
    const double Escale = E0 - Erest;
    const double T1 = 1.0 / model->getNaturalFrequency_Hz(0);
    const double tEnd = 200 * T1;
    double maxDrift = 0;
    for (int k = 1; k <= 200; ++k) {
        advanceTo(integ, k * T1);
        const double E = hp.system.calcEnergy(integ.getState());
        maxDrift = std::max(maxDrift, std::abs(E - E0) / Escale);
    }
    EXPECT_NEAR(integ.getTime(), tEnd, 1e-9);
    std::printf("energy drift over 200 periods: %.3g of the energy in motion (%.6g J)\n", maxDrift,
                Escale);
    ::testing::Test::RecordProperty("max_energy_drift", std::to_string(maxDrift));
    // Measured 3.7e-7: the README's "< 1e-6" is held at twice the measured drift.
    EXPECT_LT(maxDrift, 7.5e-7) << "E0 - Erest = " << Escale << " J over " << tEnd << " s";
    // The hinge really swung and the plate vibrated.
    EXPECT_GT(std::abs(hp.hinge.getAngle(integ.getState())), 1e-3);
}

TEST(FlexiblePlate, MomentumIsConservedOnAFreeBody) {
    // A soft plate (0.4 m, 1 mm: first mode near 2.6 Hz) clamped to a 2 kg
    // body on a Free mobilizer. (On a massless frame the free-free system of
    // a few cantilever modes has a very stiff rigid-body/flexible coupling
    // and needs ten times the steps.)
    auto model = makePlate(0.4, 0.4, 0.3, 4, 3, 0, 0, 0.001);
    FreePlateSystem fs(model, Fidelity::Nonlinear, 4,
                       MassProperties(2.0, Vec3(0), Inertia(0.02, 0.01, 0.025)));
    State s = fs.system.getDefaultState();
    fs.system.realize(s, Stage::Model);
    Vector eta(4, 0.0);
    eta[0] = 0.02 * std::sqrt(model->getMass_kg()) * 0.4;
    eta[2] = -0.5 * eta[0];
    fs.plate->setModalAmplitudes(s, eta);
    fs.frame.setUToFitAngularVelocity(s, Vec3(0.7, -1.1, 2.3));
    fs.frame.setUToFitLinearVelocity(s, Vec3(0.1, 0.2, -0.3));
    RungeKuttaMersonIntegrator integ(fs.system);
    integ.setAccuracy(1e-10);
    integ.setConstraintTolerance(1e-12);
    integ.initialize(s);
    fs.system.realize(integ.getState(), Stage::Velocity);
    const SpatialVec P0 = fs.matter.calcSystemMomentumAboutGroundOrigin(integ.getState());
    double errL = 0, errA = 0;
    for (int k = 1; k <= 20; ++k) {
        advanceTo(integ, 0.5 * k);
        fs.system.realize(integ.getState(), Stage::Velocity);
        const SpatialVec P = fs.matter.calcSystemMomentumAboutGroundOrigin(integ.getState());
        errA = std::max(errA, (P[0] - P0[0]).norm() / P0[0].norm());
        errL = std::max(errL, (P[1] - P0[1]).norm() / P0[1].norm());
    }
    EXPECT_LT(errA, 1e-8);
    EXPECT_LT(errL, 1e-8);
}

namespace {
// Slope d(ω1²)/d(Ω²) under steady spin about `axis` (through F's origin).
double spinSlope(Fidelity fid, const Vec3& axis) {
    auto model = makePlate(1.0, 0.05, 0.0, 6, 2);
    const double w0 = model->getNaturalFrequency_rad_s(0);
    std::vector<double> O2, W2;
    for (double r : {0.0, 0.1, 0.2, 0.3}) {
        HingedPlate hp(model, fid, 4, 0, axis);
        Motion::Steady(hp.hinge, r * w0);
        State s = hp.system.realizeTopology();
        hp.system.realize(s, Stage::Velocity);
        const auto lin = flexfold::linearize(hp.system, s, {hp.plate.get()});
        const double w1 = 2 * Pi * lin.frequencies_Hz.at(0);
        O2.push_back(r * r * w0 * w0);
        W2.push_back(w1 * w1);
    }
    double mx = 0, my = 0;
    for (size_t i = 0; i < O2.size(); ++i) {
        mx += O2[i] / O2.size();
        my += W2[i] / O2.size();
    }
    double sxy = 0, sxx = 0;
    for (size_t i = 0; i < O2.size(); ++i) {
        sxy += (O2[i] - mx) * (W2[i] - my);
        sxx += (O2[i] - mx) * (O2[i] - mx);
    }
    return sxy / sxx;
}
}  // namespace

// The README: 1.192 against Southwell's 1.193 (to its three decimals).
TEST(FlexiblePlate, SteadySpinAboutPlateNormalStiffensBySouthwellCoefficient) {
    const double k = spinSlope(Fidelity::Nonlinear, Vec3(0, 0, 1));
    std::printf("spin about the plate normal: d(w1^2)/d(Omega^2) = %.5f (Southwell 1.193)\n", k);
    EXPECT_NEAR(k, 1.192, 0.5e-3);
    EXPECT_NEAR(k, 1.193, 0.02 * 1.193);
}

// The README: within 2 % of 0.193 (nonlinear) and -1 (linear); measured
// -0.51 % and < 1e-5, asserted at about twice that.
TEST(FlexiblePlate, SteadySpinAboutHingeLineNonlinearStiffensLinearSoftens) {
    const double kn = spinSlope(Fidelity::Nonlinear, Vec3(0, 1, 0));
    const double kl = spinSlope(Fidelity::Linear, Vec3(0, 1, 0));
    std::printf(
        "spin about the hinge line: d(w1^2)/d(Omega^2) = %.5f nonlinear (0.193), %.5f "
        "linear (-1)\n",
        kn, kl);
    EXPECT_NEAR(kn, 0.193, 0.01 * 0.193);
    EXPECT_NEAR(kl, -1.0, 2e-5);
}

TEST(FlexiblePlate, BaseAccelerationAlongSpanChangesFrequencyOnlyWhenNonlinear) {
    auto model = makePlate(0.3, 0.05, 0.0, 6, 2);
    const auto md = model->calcModalData(1);
    const double w0 = model->getNaturalFrequency_rad_s(0);
    for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear}) {
        for (double a : {-20.0, 20.0}) {
            MultibodySystem system;
            SimbodyMatterSubsystem matter(system);
            GeneralForceSubsystem forces(system);
            // A very heavy base on a slider along Ground x (= the span), pushed
            // by a constant force: it accelerates at a, the plate barely moves it.
            const double Mb = 1e7;
            MobilizedBody::Slider base(matter.Ground(), Transform(),
                                       Body::Rigid(MassProperties(Mb, Vec3(0), Inertia(1))),
                                       Transform());
            Force::MobilityConstantForce(forces, base, 0, Mb * a);
            FlexiblePlateOptions o;
            o.fidelity = fid;
            o.numModes = 3;
            FlexiblePlate plate(forces, base, model, o);
            State s = system.realizeTopology();
            system.realize(s, Stage::Velocity);
            const auto lin = flexfold::linearize(system, s, {&plate});
            const double w1 = 2 * Pi * lin.frequencies_Hz.at(0);
            // The inertial load −m a e_x does work on the foreshortening:
            // V = a ηᵀ F0 η, so ω1² = ω0² + 2 a F0_11 (first mode alone).
            const double predicted =
                fid == Fidelity::Nonlinear ? w0 * w0 + 2 * a * md.F[0](0, 0) : w0 * w0;
            EXPECT_NEAR(w1 * w1 / predicted, 1.0, 2e-3) << flexfold::toString(fid) << " a = " << a;
            if (fid == Fidelity::Nonlinear) {
                if (a > 0)
                    EXPECT_LT(w1, w0 * (1 - 1e-4)) << "acceleration towards the tip compresses";
                else
                    EXPECT_GT(w1, w0 * (1 + 1e-4)) << "acceleration towards the root stretches";
            }
        }
    }
}

TEST(FlexiblePlate, ConstraintAndForceAreConsistentWithFiniteDifferences) {
    auto model = makePlate(0.2, 0.4, 0.3, 4, 3);
    HingedPlate hp(model, Fidelity::Nonlinear, 5, 9.81);
    State s = hp.system.realizeTopology();
    hp.system.realize(s, Stage::Model);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> U(-1, 1);
    const double sc = 0.05 * std::sqrt(model->getMass_kg()) * 0.2;
    Vector eta(5), etad(5);
    for (int i = 0; i < 5; ++i) {
        eta[i] = sc * U(rng);
        etad[i] = 30 * sc * U(rng);
    }
    hp.plate->setModalAmplitudes(s, eta);
    hp.plate->setModalRates(s, etad);
    hp.hinge.setRate(s, 1.3);
    // Perturb the in-plane coordinates off the constraint manifold too.
    for (int i = 0; i < s.getNQ(); ++i) s.updQ()[i] += 1e-4 * U(rng);
    for (int i = 0; i < s.getNU(); ++i) s.updU()[i] += 1e-3 * U(rng);
    hp.system.realize(s, Stage::Velocity);
    const int nq = s.getNQ(), nu = s.getNU();
    Matrix G;
    hp.matter.calcG(s, G);
    const int m = G.nrow();
    ASSERT_EQ(m, 6);  // three in-plane carriers
    // 1. G = ∂perr/∂q (q̇ = u for every mobilizer here) by central differences.
    const double h = 1e-6;
    double errG = 0, scaleG = 0;
    for (int j = 0; j < nq; ++j) {
        State sp = s, sm = s;
        sp.updQ()[j] += h;
        sm.updQ()[j] -= h;
        hp.system.realize(sp, Stage::Position);
        hp.system.realize(sm, Stage::Position);
        for (int i = 0; i < m; ++i) {
            const double fd = (sp.getQErr()[i] - sm.getQErr()[i]) / (2 * h);
            errG = std::max(errG, std::abs(fd - G(i, j)));
            scaleG = std::max(scaleG, std::abs(G(i, j)));
        }
    }
    EXPECT_LT(errG, 1e-7 * scaleG);
    // 2. Velocity errors are the time derivative of the position errors: pverr = G u.
    const Vector Gu = G * s.getU();
    for (int i = 0; i < m; ++i) EXPECT_NEAR(s.getUErr()[i], Gu[i], 1e-12 * (1 + std::abs(Gu[i])));
    // 3. Acceleration errors: paerr = G u̇ + bias, bias = Ġ u = d/dt pverr at fixed u.
    Vector bias;
    hp.matter.calcBiasForAccelerationConstraints(s, bias);
    {
        const double ht = 1e-6;
        State sp = s, sm = s;
        for (int j = 0; j < nq; ++j) {
            sp.updQ()[j] += ht * s.getU()[j];
            sm.updQ()[j] -= ht * s.getU()[j];
        }
        hp.system.realize(sp, Stage::Velocity);
        hp.system.realize(sm, Stage::Velocity);
        for (int i = 0; i < m; ++i) {
            const double fd = (sp.getUErr()[i] - sm.getUErr()[i]) / (2 * ht);
            EXPECT_NEAR(bias[i], fd, 1e-6 * (1 + std::abs(fd))) << "row " << i;
        }
        // Simbody's acceleration solve makes paerr(u̇) = 0 using our
        // calcPositionDotDotErrors; with G from the position errors and the
        // finite-difference bias above this closes the chain perr → pverr → paerr.
        State sa = s;
        hp.system.realize(sa, Stage::Acceleration);
        const Vector resid = G * sa.getUDot() + bias;
        for (int i = 0; i < m; ++i)
            EXPECT_NEAR(resid[i], 0, 1e-8 * (1 + std::abs(bias[i]))) << "row " << i;
    }
    // 4. The constraint forces are Gᵀ λ: the multipliers do virtual work on the position errors.
    Vector lambda(m);
    for (int i = 0; i < m; ++i) lambda[i] = U(rng);
    Vector_<SpatialVec> bodyF;
    Vector mobF;
    hp.matter.calcConstraintForcesFromMultipliers(s, lambda, bodyF, mobF);
    // The constraint applies body forces (pairs on F and the carriers) and
    // possibly mobility forces; their generalized force is mobF + Jᵀ bodyF.
    Vector fromBodies;
    hp.matter.multiplyBySystemJacobianTranspose(s, bodyF, fromBodies);
    const Vector GtL = ~G * lambda;
    for (int j = 0; j < nu; ++j)
        EXPECT_NEAR(mobF[j] + fromBodies[j], GtL[j], 1e-12 * (1 + std::abs(GtL[j]))) << "u " << j;
    // 5. The elastic force is minus the gradient of the potential energy it reports
    //    (gravity removed: compare the plate's own force subsystem contribution).
    HingedPlate noG(model, Fidelity::Nonlinear, 5, 0);
    State s2 = noG.system.realizeTopology();
    s2.updQ() = s.getQ();
    noG.system.realize(s2, Stage::Dynamics);
    const Vector f = noG.system.getMobilityForces(s2, Stage::Dynamics);
    for (int j = 0; j < nq; ++j) {
        State sp = s2, sm = s2;
        sp.updQ()[j] += h;
        sm.updQ()[j] -= h;
        noG.system.realize(sp, Stage::Dynamics);
        noG.system.realize(sm, Stage::Dynamics);
        const double dV =
            (noG.system.calcPotentialEnergy(sp) - noG.system.calcPotentialEnergy(sm)) / (2 * h);
        EXPECT_NEAR(f[j], -dV, 1e-6 * (1 + std::abs(dV))) << "coordinate " << j;
    }
}

TEST(FlexiblePlate, ModalDampingGivesTheRequestedDampingRatioPerMode) {
    // Roots of a damped mode: −ζω ± iω√(1−ζ²) (independent closed form).
    auto model = makePlate(0.2, 0.4, 0.3, 5, 3);
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Weld frame(matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
    FlexiblePlateOptions o;
    o.fidelity = Fidelity::Nonlinear;
    o.numModes = 4;
    o.dampingRatio = {0.02, 0.05, 0.01, 0.1};
    FlexiblePlate plate(forces, frame, model, o);
    State s = system.realizeTopology();
    system.realize(s, Stage::Velocity);
    const auto lin = flexfold::linearize(system, s, {&plate});
    ASSERT_EQ(lin.frequencies_Hz.size(), 4u);
    for (int i = 0; i < 4; ++i) {
        const double w = model->getNaturalFrequency_rad_s(i), z = o.dampingRatio[i];
        EXPECT_NEAR(2 * Pi * lin.frequencies_Hz[i] / (w * std::sqrt(1 - z * z)), 1.0, 1e-6)
            << "mode " << i;
        EXPECT_NEAR(lin.growthRate[i] / (-z * w), 1.0, 1e-5) << "mode " << i;
    }
}

TEST(FlexiblePlate, MembraneEnergyEntersTheElasticForceWithItsGradient) {
    Planform pf = Planform::rectangle(0.3, 0.3);
    Material mat;
    PlateModelOptions opt;
    opt.spanwiseFunctions = 5;
    opt.chordwiseFunctions = 4;
    opt.foreshortening = flexfold::ForeshorteningModel::Membrane;
    auto model = std::make_shared<PlateModel>(pf, mat, opt);
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Weld frame(matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
    FlexiblePlateOptions o;
    o.numModes = 4;
    o.membraneEnergy = true;
    FlexiblePlate plate(forces, frame, model, o);
    State s = system.realizeTopology();
    system.realize(s, Stage::Model);
    // Amplitudes giving deflections of a few thicknesses (the quartic matters).
    Vector eta(4);
    Eigen::VectorXd e(4);
    const double sc = 0.006 * std::sqrt(model->getMass_kg());
    const double pick[4] = {0.7, 1.0, -0.4, 0.3};
    for (int i = 0; i < 4; ++i) eta[i] = e[i] = sc * pick[i];
    plate.setModalAmplitudes(s, eta);
    system.realize(s, Stage::Dynamics);
    // Potential = bending ½ηᵀKη + the plate model's own V4(η).
    double bend = 0;
    for (int i = 0; i < 4; ++i)
        bend += 0.5 * std::pow(model->getNaturalFrequency_rad_s(i) * e[i], 2);
    const double V4 = model->calcMembraneEnergy(e);
    EXPECT_GT(V4, 1e-3 * bend);
    EXPECT_NEAR(system.calcPotentialEnergy(s) / (bend + V4), 1.0, 1e-9);
    // The force on every coordinate is −∂V/∂q (central differences).
    const Vector f = system.getMobilityForces(s, Stage::Dynamics);
    const double h = 1e-7;
    for (int j = 0; j < s.getNQ(); ++j) {
        State sp = s, sm = s;
        sp.updQ()[j] += h;
        sm.updQ()[j] -= h;
        system.realize(sp, Stage::Dynamics);
        system.realize(sm, Stage::Dynamics);
        const double dV =
            (system.calcPotentialEnergy(sp) - system.calcPotentialEnergy(sm)) / (2 * h);
        EXPECT_NEAR(f[j], -dV, 1e-6 * (1 + std::abs(dV))) << "coordinate " << j;
    }
    // Refused where it has no meaning (on a System not yet realized: a plate
    // made after realizeTopology is refused for that alone).
    MultibodySystem system2;
    SimbodyMatterSubsystem matter2(system2);
    GeneralForceSubsystem forces2(system2);
    MobilizedBody::Weld frame2(matter2.Ground(),
                               Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
    auto fibre = makePlate(0.3, 0.3, 0.3, 4, 3);
    try {
        FlexiblePlate p(forces2, frame2, fibre, o);
        FAIL();
    } catch (const std::invalid_argument& ex) {
        EXPECT_THAT(ex.what(), HasSubstr("membrane foreshortening model"));
    }
    o.fidelity = Fidelity::Linear;
    EXPECT_THROW(FlexiblePlate(forces2, frame2, model, o), std::invalid_argument);
}

TEST(FlexiblePlate, BadUseIsRefusedClearly) {
    auto model = makePlate(0.2, 0.4, 0.3, 4, 3);
    MultibodySystem sysA, sysB;
    SimbodyMatterSubsystem matterA(sysA);
    GeneralForceSubsystem forcesA(sysA);
    SimbodyMatterSubsystem matterB(sysB);
    GeneralForceSubsystem forcesB(sysB);
    MobilizedBody::Pin pinB(matterB.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
    try {
        FlexiblePlate p(forcesA, pinB, model);
        FAIL() << "attaching to a body of another system was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("another System"));
    }
    MobilizedBody::Pin pinA(matterA.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
    FlexiblePlateOptions o;
    o.numModes = 0;
    try {
        FlexiblePlate p(forcesA, pinA, model, o);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("numModes = 0"));
    }
    o.numModes = 6;
    o.dampingRatio = {-0.1};
    try {
        FlexiblePlate p(forcesA, pinA, model, o);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("damping ratio -0.1"));
    }
    o.dampingRatio = {};
    FlexiblePlate plate(forcesA, pinA, model, o);
    // Querying before realizeTopology.
    State early;
    EXPECT_THROW(plate.getModalAmplitudes(early), std::logic_error);
    sysA.realizeTopology();
    State s = sysA.getDefaultState();
    sysA.realize(s, Stage::Position);
    try {
        plate.calcDeflection(s, 0.5, 0.1);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("outside the planform"));
    }
    EXPECT_THROW(plate.addModalForce(6, [](double) { return 1.0; }), std::invalid_argument);
    EXPECT_THROW(plate.setModalAmplitudes(s, Vector(2, 0.0)), std::invalid_argument);
    {
        FlexiblePlateOptions garbage;
        garbage.fidelity = static_cast<Fidelity>(7);
        try {
            FlexiblePlate p2(forcesA, pinA, model, garbage);
            FAIL();
        } catch (const std::invalid_argument& e) {
            EXPECT_THAT(e.what(), HasSubstr("fidelity = 7"));
        }
    }
    Vector bad(plate.getNumModes(), 0.0);
    bad[1] = std::numeric_limits<double>::quiet_NaN();
    try {
        plate.setModalRates(s, bad);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("rate 1 is not finite"));
    }
    try {
        plate.setModalAmplitudes(s, bad);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("amplitude 1 is not finite"));
    }
}

TEST(FlexiblePlate, FewModesInNonlinearFidelity) {
    // One carrier cannot carry both the foreshortening's mass and its first
    // moment: refused. Two modes of a beam-like plate (collinear carriers,
    // consistent equations) are accepted. A genuine plate with two modes is
    // refused: two carriers cannot reproduce the chordwise moments of the
    // foreshortening (six moment equations per mode pair); with three
    // modes, three non-collinear carriers can, and it is accepted.
    auto narrow = makePlate(1.0, 0.05, 0.0, 4, 1);
    MultibodySystem sys;
    SimbodyMatterSubsystem matter(sys);
    GeneralForceSubsystem forces(sys);
    MobilizedBody::Weld w(matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
    FlexiblePlateOptions o;
    o.numModes = 1;
    try {
        FlexiblePlate p(forces, w, narrow, o);
        FAIL() << "one mode was accepted in nonlinear fidelity";
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("at least 3 modes"));
    }
    o.numModes = 2;
    EXPECT_NO_THROW(FlexiblePlate(forces, w, narrow, o));
    auto square = makePlate(0.3, 0.3, 0.3, 4, 4);
    o.numModes = 2;
    EXPECT_THAT([&] { FlexiblePlate(forces, w, square, o); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("at least 3 modes")));
    o.numModes = 3;
    EXPECT_NO_THROW(FlexiblePlate(forces, w, square, o));
    // The linear fidelity has no foreshortening: two modes are fine.
    o.numModes = 2;
    o.fidelity = Fidelity::Linear;
    EXPECT_NO_THROW(FlexiblePlate(forces, w, square, o));
}

TEST(FlexiblePlate, PointForceDoesTheVirtualWorkOfThePlatePoint) {
    // Static check: a transverse tip force on a welded plate gives the static
    // Ritz deflection K⁻¹ φ(P) F (independent: the plate model's own solve).
    auto model = makePlate(0.2, 0.4, 0.3, 5, 3);
    for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear}) {
        WeldedPlateSystem welded;
        MultibodySystem& system = welded.system;
        FlexiblePlateOptions o;
        o.fidelity = fid;
        o.numModes = 6;
        o.dampingRatio = {0.5};
        FlexiblePlate plate(welded.forces, welded.frame, model, o);
        const double P = 0.02;
        plate.addPointForce(0.2, 0.2, Vec3(0, 0, 1), false, [P](double) { return P; });
        State s = system.realizeTopology();
        RungeKuttaMersonIntegrator integ(system);
        integ.setAccuracy(1e-9);
        integ.initialize(s);
        advanceTo(integ, 3.0);
        Eigen::VectorXd Q(6);
        for (int i = 0; i < 6; ++i) Q[i] = model->evalMode(i, 0.2, 0.2).w * P;
        const Eigen::VectorXd eta = model->solveStatic(Q);
        double wExpect = 0;
        for (int i = 0; i < 6; ++i) wExpect += model->evalMode(i, 0.2, 0.2).w * eta[i];
        const double w = plate.calcDeflection(integ.getState(), 0.2, 0.2);
        EXPECT_NEAR(w / wExpect, 1.0, fid == Fidelity::Linear ? 1e-6 : 1e-3)
            << flexfold::toString(fid);
    }
}

TEST(FlexiblePlate, SeveralPlatesInOneSystemAreIndependent) {
    // Two different nonlinear plates and a linear one in one system, each on
    // a frame of its own (a weld, a weld elsewhere and turned, and a pin):
    // each keeps its own coordinates, constraint and energy, and the
    // system's small vibrations about rest are the union of the plates'
    // Ritz frequencies.
    auto modelA = makePlate(0.2, 0.4, 0.3, 5, 3);
    auto modelB = makePlate(0.3, 0.25, 0.3, 5, 4, 20 * Pi / 180, 0);
    auto modelC = makePlate(0.25, 0.3, 0.3, 4, 3);
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    const Body::Rigid frameBody(MassProperties(1, Vec3(0), Inertia(1)));
    MobilizedBody::Weld fa(matter.Ground(), Transform(), frameBody, Transform());
    MobilizedBody::Weld fb(matter.Ground(), Transform(Rotation(0.7, XAxis), Vec3(1, 0, 0)),
                           frameBody, Transform());
    MobilizedBody::Pin fc(matter.Ground(), Transform(Vec3(0, 2, 0)), frameBody, Transform());
    FlexiblePlateOptions oa, ob, oc;
    oa.numModes = 4;
    ob.numModes = 5;
    oc.numModes = 3;
    oc.fidelity = Fidelity::Linear;
    FlexiblePlate A(forces, fa, modelA, oa), B(forces, fb, modelB, ob), C(forces, fc, modelC, oc);
    State s = system.realizeTopology();
    system.realize(s, Stage::Model);
    EXPECT_EQ(matter.getNumConstraints(), 2);  // one foreshortening constraint per nonlinear plate

    // Setting one plate's state leaves the others alone.
    Vector etaA(4), etaB(5);
    for (int i = 0; i < 4; ++i) etaA[i] = 1e-3 * (i + 1);
    for (int i = 0; i < 5; ++i) etaB[i] = -2e-3 / (i + 1);
    A.setModalAmplitudes(s, etaA);
    EXPECT_EQ(B.getModalAmplitudes(s).normInf(), 0.0);
    EXPECT_EQ(C.getModalAmplitudes(s).normInf(), 0.0);
    B.setModalAmplitudes(s, etaB);
    EXPECT_LT((A.getModalAmplitudes(s) - etaA).normInf(), 1e-15);
    EXPECT_LT((B.getModalAmplitudes(s) - etaB).normInf(), 1e-15);
    system.realize(s, Stage::Dynamics);
    EXPECT_LT(A.calcConstraintError(s), 1e-15);
    EXPECT_LT(B.calcConstraintError(s), 1e-15);
    // The system's potential energy is the sum of the plates' strain energies,
    // and each is its own ½ ηᵀ K η.
    const double VA = A.calcStrainEnergy(s), VB = B.calcStrainEnergy(s);
    double VAref = 0, VBref = 0;
    for (int i = 0; i < 4; ++i)
        VAref += 0.5 * std::pow(modelA->getNaturalFrequency_rad_s(i) * etaA[i], 2);
    for (int i = 0; i < 5; ++i)
        VBref += 0.5 * std::pow(modelB->getNaturalFrequency_rad_s(i) * etaB[i], 2);
    EXPECT_NEAR(VA / VAref, 1.0, 1e-12);
    EXPECT_NEAR(VB / VBref, 1.0, 1e-12);
    EXPECT_NEAR(system.calcPotentialEnergy(s) / (VA + VB), 1.0, 1e-12);

    // About rest (C's pin locked out of the coordinate set: plates only).
    State rest = system.realizeTopology();
    system.realize(rest, Stage::Velocity);
    const flexfold::LinearizationResult lin = flexfold::linearize(system, rest, {&A, &B, &C});
    std::vector<double> expected;
    for (int i = 0; i < 4; ++i) expected.push_back(modelA->getNaturalFrequency_Hz(i));
    for (int i = 0; i < 5; ++i) expected.push_back(modelB->getNaturalFrequency_Hz(i));
    for (int i = 0; i < 3; ++i) expected.push_back(modelC->getNaturalFrequency_Hz(i));
    std::sort(expected.begin(), expected.end());
    ASSERT_EQ(lin.frequencies_Hz.size(), expected.size());
    for (size_t i = 0; i < expected.size(); ++i)
        EXPECT_NEAR(lin.frequencies_Hz[i] / expected[i], 1.0, 1e-8) << "root " << i;
}

TEST(FlexiblePlate, PrecomputedPointsGiveTheModalSums) {
    // A Point's deflection, location and velocity against sums written out
    // from the plate model's own mode values and foreshortening integrals:
    // w = Σ φ_i η_i, U = −½ Σ η_i η_j H_ij, v_rel = (−Σ η̇_i η_j H_ij, w'), on
    // a plate welded to Ground (so v_GP = v_rel).
    auto model = makePlate(0.2, 0.4, 0.3, 5, 3);
    for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear}) {
        WeldedPlateSystem welded;
        MultibodySystem& system = welded.system;
        FlexiblePlateOptions o;
        o.fidelity = fid;
        o.numModes = 4;
        FlexiblePlate plate(welded.forces, welded.frame, model, o);
        State s = system.realizeTopology();
        Vector eta(4), etad(4);
        for (int i = 0; i < 4; ++i) {
            eta[i] = 1e-3 * (i + 1) * (i % 2 ? -1 : 1);
            etad[i] = 2e-2 * (4 - i);
        }
        plate.setModalAmplitudes(s, eta);
        plate.setModalRates(s, etad);
        system.realize(s, Stage::Velocity);
        const double x = 0.15, y = 0.27;
        const FlexiblePlate::Point p = plate.makePoint(x, y);
        EXPECT_EQ(p.x_m(), x);
        double w = 0, wd = 0, ux = 0, uy = 0, uxd = 0, uyd = 0;
        for (int i = 0; i < 4; ++i) {
            const double phi = model->evalMode(i, x, y).w;
            w += phi * eta[i];
            wd += phi * etad[i];
            if (fid != Fidelity::Nonlinear) continue;
            for (int j = 0; j < 4; ++j) {
                ux -= 0.5 * eta[i] * eta[j] * model->evalH1(i, j, x, y);
                uy -= 0.5 * eta[i] * eta[j] * model->evalH2(i, j, x, y);
                uxd -= etad[i] * eta[j] * model->evalH1(i, j, x, y);
                uyd -= etad[i] * eta[j] * model->evalH2(i, j, x, y);
            }
        }
        const double tol = 1e-12 * (std::abs(w) + 1e-9);
        EXPECT_NEAR(plate.calcDeflection(s, p), w, tol);
        const Vec3 r = plate.findPointLocationInFrame(s, p);
        EXPECT_NEAR(r[0], x + ux, 1e-15);
        EXPECT_NEAR(r[1], y + uy, 1e-15);
        EXPECT_NEAR(r[2], w, tol);
        EXPECT_LT((plate.findPointLocationInGround(s, p) - r).norm(), 1e-15);
        const Vec3 v = plate.findPointVelocityInGround(s, p);
        EXPECT_NEAR(v[0], uxd, 1e-14);
        EXPECT_NEAR(v[1], uyd, 1e-14);
        EXPECT_NEAR(v[2], wd, 1e-12 * std::abs(wd));
        // The (x, y) forms against the same independent sums.
        EXPECT_NEAR(plate.calcDeflection(s, x, y), w, tol);
        EXPECT_NEAR(plate.calcInPlaneDisplacement(s, x, y)[0], ux, 1e-15);
        EXPECT_NEAR(plate.findPointVelocityInGround(s, x, y)[2], wd, 1e-12 * std::abs(wd));
        EXPECT_THROW(plate.makePoint(5.0, 0.1), std::invalid_argument);
    }
    // A Point belongs to the plate that made it.
    WeldedPlateSystem w;
    FlexiblePlateOptions o3, o5;
    o3.numModes = 3;
    o5.numModes = 5;
    FlexiblePlate a(w.forces, w.frame, model, o3), b(w.forces, w.frame, model, o5);
    State s = w.system.realizeTopology();
    w.system.realize(s, Stage::Position);
    try {
        b.calcDeflection(s, a.makePoint(0.1, 0.1));
        ADD_FAILURE() << "a Point of another plate was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("another plate"), std::string::npos) << e.what();
    }
}

}  // namespace flexfold_test
