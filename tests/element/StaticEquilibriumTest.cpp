// solveStaticEquilibrium against independent references: closed forms
// (spring under gravity, Euler-Bernoulli, hanging pendulums), the plate
// model's own Ritz solve, the second-order potential's stationarity
// equation, a long damped settle with Simbody's integrator and the
// stationarity of the System's potential energy on a closed loop; Simbody's
// LocalEnergyMinimizer on the same problems.
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/StaticEquilibrium.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace flexfold_test {
using namespace SimTK;
using flexfold::Fidelity;
using flexfold::FlexiblePlate;
using flexfold::FlexiblePlateOptions;
using flexfold::Material;
using flexfold::Planform;
using flexfold::PlateModel;
using flexfold::PlateModelOptions;
using flexfold::solveStaticEquilibrium;
using flexfold::StaticSolveOptions;
using flexfold::StaticSolveResult;
using testing::HasSubstr;

namespace {

constexpr double kG = 9.81;

// A rigid body of mass m with its mass centre at c and central inertia Ic.
Body::Rigid bodyAt(double m, const Vec3& c, const Inertia& Ic) {
    return Body::Rigid(MassProperties(m, c, Ic + Inertia(c, m)));
}

void print(const char* what, const StaticSolveResult& r) {
    std::printf(
        "%s: %d iterations, %d residual evaluations, max |udot| %.2e (from %.2e), max |f - G^T "
        "lambda| %.2e, constraint error %.2e, %d free u, %d position constraints, %.4f s\n",
        what, r.iterations, r.residualEvaluations, r.residualNorm, r.initialResidualNorm,
        r.forceResidualNorm, r.constraintError, r.numFreeCoordinates, r.numConstraintEquations,
        r.time_s);
}

// A narrow ν = 0 strip: an Euler-Bernoulli cantilever (EI = D c, q = m g c).
std::shared_ptr<const PlateModel> strip(double L, double c, int ns = 6) {
    Material mat;
    mat.poissonRatio = 0;
    mat.thickness_m = 0.004;
    PlateModelOptions o;
    o.spanwiseFunctions = ns;
    o.chordwiseFunctions = 1;
    return std::make_shared<PlateModel>(Planform::rectangle(L, c), mat, o);
}

std::shared_ptr<const PlateModel> plate(double span, double chord, int ns, int nc) {
    Material mat;
    PlateModelOptions o;
    o.spanwiseFunctions = ns;
    o.chordwiseFunctions = nc;
    return std::make_shared<PlateModel>(Planform::rectangle(span, chord), mat, o);
}

// A plate on a body welded to Ground (F = Ground's frame), gravity g_G.
struct WeldedPlate {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Weld base{matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1)))};
    std::unique_ptr<FlexiblePlate> plate;
    WeldedPlate(std::shared_ptr<const PlateModel> model, Fidelity fid, int n, const Vec3& g_G,
                std::vector<double> damping = {}) {
        Force::UniformGravity(forces, matter, g_G);
        FlexiblePlateOptions o;
        o.fidelity = fid;
        o.numModes = n;
        o.dampingRatio = std::move(damping);
        plate = std::make_unique<FlexiblePlate>(forces, base, model, o);
        system.realizeTopology();
    }
};

// The second-order static solution of a welded plate under uniform gravity
// g_F (in F), from the plate model's integrals alone: the potential
// ½ ηᵀKη − g_z aᵀη − g_x ηᵀF₀η − g_y ηᵀF₁η is stationary at
// (K − 2 g_x F₀ − 2 g_y F₁) η = g_z a (F₀ = F₁ = 0 in linear fidelity).
Eigen::VectorXd secondOrderStatic(const PlateModel& pm, int n, const Vec3& g_F, bool nonlinear) {
    const flexfold::ModalData md = pm.calcModalData(n);
    Eigen::MatrixXd K = md.K;
    if (nonlinear) K -= 2 * g_F[0] * md.F[0] + 2 * g_F[1] * md.F[1];
    return K.ldlt().solve(g_F[2] * md.a);
}

double tipDeflection(const PlateModel& pm, const Eigen::VectorXd& eta, double x, double y) {
    double w = 0;
    for (int i = 0; i < eta.size(); ++i) w += pm.evalMode(i, x, y).w * eta[i];
    return w;
}

// An exception's message on one line, shortened.
std::string oneLine(const std::exception& e) {
    std::string m = e.what();
    for (char& ch : m)
        if (ch == '\n') ch = ' ';
    return m.substr(0, 160);
}

double maxAbsDiff(const Vector& a, const Eigen::VectorXd& b) {
    double e = 0;
    for (int i = 0; i < a.size(); ++i) e = std::max(e, std::abs(a[i] - b[i]));
    return e;
}

}  // namespace

// ---------------------------------------------------------------- Simbody's trap ----

TEST(StaticEquilibrium, SliderSpringUnderGravityIsMgOverKWhereLocalEnergyMinimizerIsNot) {
    // A 2 kg block on a vertical Slider held by a MobilityLinearSpring
    // (k = 300 N/m, rest at 0) under gravity: x = −m g / k. The spring force
    // is a mobility force, which Simbody 3.7's LocalEnergyMinimizer puts into
    // its gradient with the wrong sign.
    const double m = 2, k = 300;
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    Force::UniformGravity(forces, matter, Vec3(-kG, 0, 0));
    MobilizedBody::Slider slider(matter.Ground(), Transform(),
                                 Body::Rigid(MassProperties(m, Vec3(0), Inertia(1))), Transform());
    Force::MobilityLinearSpring(forces, slider, MobilizerQIndex(0), k, 0);
    State s0 = system.realizeTopology();
    slider.setQ(s0, 0.3);
    const double exact = -m * kG / k;

    State s = s0;
    const StaticSolveResult r = solveStaticEquilibrium(system, s);
    print("slider + spring", r);
    std::printf("slider + spring: flexfold x = %.15g, closed form -m g / k = %.15g\n", slider.getQ(s),
                exact);
    EXPECT_NEAR(slider.getQ(s), exact, 1e-12);
    EXPECT_NEAR(slider.getU(s), 0, 0);
    EXPECT_LE(r.residualNorm, 1e-9);
    EXPECT_LE(r.iterations, 2);  // a linear problem: one Newton step (and one for round-off)

    // Simbody's LocalEnergyMinimizer from the same start.
    State sl = s0;
    bool threw = false;
    std::string what;
    try {
        LocalEnergyMinimizer::minimizeEnergy(system, sl, 1e-10);
    } catch (const std::exception& e) {
        threw = true;
        what = oneLine(e);
    }
    const double xl = slider.getQ(sl);
    std::printf("slider + spring: LocalEnergyMinimizer %s x = %.15g (error %.3g m)\n",
                threw ? ("threw (" + what + "),").c_str() : "returned", xl,
                xl - exact);
    EXPECT_TRUE(threw || std::abs(xl - exact) > 1e-3 * std::abs(exact))
        << "LocalEnergyMinimizer found x = " << xl << ": has Simbody fixed its gradient sign?";
}

// ---------------------------------------------------------------- the plate ----

TEST(StaticEquilibrium, StripSaggingUnderGravityIsTheBeamAndTheRitzSolution) {
    // Welded strip L = 0.4 m, c = 0.04 m, h = 4 mm, ν = 0, gravity normal to
    // it: tip = m g L⁴ / (8 D) (Euler-Bernoulli; the 6 polynomial modes
    // contain the quartic, so the Ritz truncation error is round-off).
    const double L = 0.4, c = 0.04;
    auto model = strip(L, c);
    const Material& mat = model->getMaterial();
    const double beam = -mat.arealDensity() * kG * std::pow(L, 4) / (8 * mat.flexuralRigidity());
    const Eigen::VectorXd ritz = model->solveStatic(-kG * model->calcModalData(6).a);
    for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear}) {
        WeldedPlate wp(model, fid, 6, Vec3(0, 0, -kG));
        State s = wp.system.getDefaultState();
        const StaticSolveResult r = solveStaticEquilibrium(wp.system, s);
        print(flexfold::toString(fid), r);
        const double tip = wp.plate->calcDeflection(s, L, 0.5 * c);
        const Vector eta = wp.plate->getModalAmplitudes(s);
        std::printf("%s strip: tip %.9f mm, Euler-Bernoulli %.9f mm (ratio - 1 = %.2e), |eta - "
                    "PlateModel::solveStatic| = %.2e (|eta| %.3g)\n",
                    flexfold::toString(fid), tip * 1e3, beam * 1e3, tip / beam - 1,
                    maxAbsDiff(eta, ritz), ritz.norm());
        EXPECT_NEAR(tip / beam, 1.0, 1e-8) << flexfold::toString(fid);
        EXPECT_LT(maxAbsDiff(eta, ritz), 1e-9 * ritz.norm()) << flexfold::toString(fid);
        EXPECT_LE(r.constraintError, 1e-10);
        EXPECT_LE(wp.plate->calcConstraintError(s), 1e-10);
        if (fid == Fidelity::Linear) {
            // Simbody's LocalEnergyMinimizer on the same plate (no constraints:
            // its LBFGS path): the plate's elastic force is a mobility force.
            State sl = wp.system.getDefaultState();
            std::string what = "returned";
            try {
                LocalEnergyMinimizer::minimizeEnergy(wp.system, sl, 1e-10);
            } catch (const std::exception& e) {
                what = "threw (" + oneLine(e) + ")";
            }
            const double tipL = wp.plate->calcDeflection(sl, L, 0.5 * c);
            std::printf("linear strip: LocalEnergyMinimizer %s, tip %.6f mm\n", what.c_str(),
                        tipL * 1e3);
            EXPECT_GT(std::abs(tipL / beam - 1), 1e-3) << "LocalEnergyMinimizer found the sag";
        }
    }
}

TEST(StaticEquilibrium, NonlinearPlateUnderTiltedGravityIsStiffenedAsItsPotentialSays) {
    // Gravity with a spanwise part: in tension (g_x > 0, pointing outboard)
    // the foreshortening stiffens the strip, in compression it softens it.
    // Reference: the stationarity equation of the second-order potential,
    // from the plate model's integrals (secondOrderStatic).
    const double L = 0.4, c = 0.04;
    auto model = strip(L, c);
    for (double gx : {0.8 * kG, -0.8 * kG}) {
        const Vec3 g(gx, 0, -0.6 * kG);
        const Eigen::VectorXd linear = secondOrderStatic(*model, 6, g, false);
        const Eigen::VectorXd nonlinear = secondOrderStatic(*model, 6, g, true);
        const double wLin = tipDeflection(*model, linear, L, 0.5 * c),
                     wRef = tipDeflection(*model, nonlinear, L, 0.5 * c);
        WeldedPlate wp(model, Fidelity::Nonlinear, 6, g);
        State s = wp.system.getDefaultState();
        const StaticSolveResult r = solveStaticEquilibrium(wp.system, s);
        print("tilted gravity", r);
        const double w = wp.plate->calcDeflection(s, L, 0.5 * c);
        std::printf("g_x = %+.2f: tip %.9f mm, second-order reference %.9f mm (linear %.6f mm, "
                    "stiffening %+.3f %%)\n",
                    gx, w * 1e3, wRef * 1e3, wLin * 1e3, 100 * (wRef / wLin - 1));
        EXPECT_NEAR(w / wRef, 1.0, 1e-8);
        EXPECT_GT(std::abs(wRef / wLin - 1), 1e-3);  // the test sees the effect
        EXPECT_EQ(std::abs(wRef) < std::abs(wLin), gx > 0);
        EXPECT_LE(wp.plate->calcConstraintError(s), 1e-10);
    }
}

TEST(StaticEquilibrium, StaticSolutionIsWhereADampedSettleEnds) {
    // The same strip, nonlinear fidelity, tilted gravity, 4 modes with 70 %
    // modal damping, released from rest undeformed and integrated for 0.6 s
    // (first mode decays as exp(−0.7 ω₁ t), ω₁ = 63 rad/s: e^-27) by
    // Simbody's RungeKuttaMersonIntegrator.
    const double L = 0.4, c = 0.04;
    auto model = strip(L, c);
    WeldedPlate wp(model, Fidelity::Nonlinear, 4, Vec3(0.5 * kG, 0, -0.8 * kG), {0.7});
    State s = wp.system.getDefaultState();
    const StaticSolveResult r = solveStaticEquilibrium(wp.system, s);
    print("damped settle case", r);
    RungeKuttaMersonIntegrator integ(wp.system);
    integ.setAccuracy(1e-9);
    integ.setConstraintTolerance(1e-11);
    integ.initialize(wp.system.getDefaultState());
    while (integ.getTime() < 0.6 * (1 - 1e-14)) integ.stepTo(0.6);
    const State& settled = integ.getState();
    const Vector eStatic = wp.plate->getModalAmplitudes(s),
                 eSettled = wp.plate->getModalAmplitudes(settled);
    const double wStatic = wp.plate->calcDeflection(s, L, 0.5 * c),
                 wSettled = wp.plate->calcDeflection(settled, L, 0.5 * c);
    std::printf("damped settle (%d steps): tip %.9f mm, static solve %.9f mm (ratio - 1 = %.2e), "
                "max |eta difference| %.2e\n",
                integ.getNumStepsTaken(), wSettled * 1e3, wStatic * 1e3, wSettled / wStatic - 1,
                max(abs(eSettled - eStatic)));
    EXPECT_NEAR(wSettled / wStatic, 1.0, 1e-6);
    EXPECT_LT(max(abs(eSettled - eStatic)), 1e-6 * max(abs(eStatic)));
}

// ------------------------------------------------------------- mechanisms ----

namespace {
// A link of 1 kg on a joint at Ground's origin, mass centre 0.5 m down its
// −y, carrying a plate whose span runs further down (−y) from 0.6 m and
// whose chord runs along +x from the link's axis, its normal along z (the
// pin axis): gravity (−y) lies in the plate's plane in every hanging
// position, so the plate stays flat and the whole hangs with its mass
// centre straight below the joint.
const double kLinkMass = 1, kRoot = 0.6;
const Transform kX_BF(Rotation(-Pi / 2, ZAxis), Vec3(0, -kRoot, 0));  // x_F = −y_B, y_F = x_B
const Body::Rigid kLink = bodyAt(kLinkMass, Vec3(0, -0.5, 0), Inertia(0.02, 0.002, 0.02));

// Mass centre of link and undeformed plate in B, from the closed-form
// rectangle: plate mass ρ h a c at (a/2, c/2) in F.
Vec3 hangingMassCentre(const PlateModel& pm) {
    const Planform& pf = pm.getPlanform();
    const double mp = pm.getMaterial().arealDensity() * pf.span_m * pf.rootChord_m;
    const Vec3 cp = kX_BF * Vec3(pf.span_m / 2, pf.rootChord_m / 2, 0);
    return (kLinkMass * Vec3(0, -0.5, 0) + mp * cp) / (kLinkMass + mp);
}
}  // namespace

TEST(StaticEquilibrium, PendulumWithPlateOnAPinHangsWithItsMassCentreBelowThePin) {
    auto model = plate(0.3, 0.12, 4, 3);
    const Vec3 c = hangingMassCentre(*model);
    const double thetaExact = -std::atan2(c[0], -c[1]);  // rotation about z putting c below
    for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear}) {
        MultibodySystem system;
        SimbodyMatterSubsystem matter(system);
        GeneralForceSubsystem forces(system);
        Force::UniformGravity(forces, matter, Vec3(0, -kG, 0));
        MobilizedBody::Pin link(matter.Ground(), Transform(), kLink, Transform());
        FlexiblePlateOptions o;
        o.fidelity = fid;
        o.numModes = 5;
        FlexiblePlate fin(forces, link, kX_BF, model, o);
        State s = system.realizeTopology();
        system.realizeModel(s);
        link.setQ(s, 0.7);
        Vector eta(5, 0.0);
        eta[0] = 0.002;
        eta[2] = -0.001;
        fin.setModalAmplitudes(s, eta);
        const StaticSolveResult r = solveStaticEquilibrium(system, s);
        print(flexfold::toString(fid), r);
        std::printf("%s pendulum: angle %.12f rad, closed form %.12f, max |eta| %.2e\n",
                    flexfold::toString(fid), link.getQ(s), thetaExact,
                    max(abs(fin.getModalAmplitudes(s))));
        EXPECT_NEAR(link.getQ(s), thetaExact, 1e-9);
        EXPECT_LT(max(abs(fin.getModalAmplitudes(s))), 1e-9);
        EXPECT_LE(fin.calcConstraintError(s), 1e-10);
    }
}

TEST(StaticEquilibrium, BallJointPendulumWithPlateHangsStraightWithQuaternions) {
    // The same link on a Ball joint (quaternion q, q̇ = N u): any turn about
    // the vertical is an equilibrium (a neutral direction the minimum-norm
    // Newton step leaves alone); the mass centre ends below the joint.
    auto model = plate(0.3, 0.12, 4, 3);
    const Vec3 c_B = hangingMassCentre(*model);
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    Force::UniformGravity(forces, matter, Vec3(0, -kG, 0));
    MobilizedBody::Ball link(matter.Ground(), Transform(), kLink, Transform());
    FlexiblePlateOptions o;
    o.numModes = 4;
    FlexiblePlate fin(forces, link, kX_BF, model, o);
    State s = system.realizeTopology();
    system.realizeModel(s);
    ASSERT_EQ(matter.getNumQuaternionsInUse(s), 1);
    link.setQToFitRotation(s, Rotation(BodyRotationSequence, 0.5, XAxis, 0.3, YAxis, -0.6, ZAxis));
    const StaticSolveResult r = solveStaticEquilibrium(system, s);
    print("ball pendulum", r);
    const Vec3 c_G = link.getBodyRotation(s) * c_B;
    const Vec4 quat = Vec4::getAs(&s.getQ()[link.getFirstQIndex(s)]);
    std::printf("ball pendulum: mass centre in G (%.3g, %.6f, %.3g) m, |quaternion| - 1 = %.2e, "
                "max |eta| %.2e\n",
                c_G[0], c_G[1], c_G[2], quat.norm() - 1, max(abs(fin.getModalAmplitudes(s))));
    EXPECT_LT(std::hypot(c_G[0], c_G[2]), 1e-9 * c_B.norm());
    EXPECT_LT(c_G[1], 0);
    EXPECT_NEAR(quat.norm(), 1.0, 1e-12);
    EXPECT_LT(max(abs(fin.getModalAmplitudes(s))), 1e-9);
}

namespace {
// Four-bar in the x-y plane (pins along z, gravity −y): crank 0.25 m from
// Ground's origin, coupler 0.5 m, rocker 0.35 m from (0.45, 0, 0); the loop
// closed by a Ball constraint (its z equation redundant in the plane), a
// torsion spring on the crank. A nonlinear plate sticks out of the plane
// from the coupler (span along z), its normal along the coupler's y, so its
// weight bends it and loads the loop.
struct FourBar {
    static constexpr double L1 = 0.25, L2 = 0.5, L3 = 0.35, d = 0.45;
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Pin crank, coupler, rocker;
    std::unique_ptr<FlexiblePlate> fin;
    FourBar() {
        Force::UniformGravity(forces, matter, Vec3(0, -kG, 0));
        const auto link = [](double m, double L) {
            return bodyAt(m, Vec3(L / 2, 0, 0), Inertia(0.01));
        };
        crank = MobilizedBody::Pin(matter.Ground(), Transform(), link(0.5, L1), Transform());
        coupler = MobilizedBody::Pin(crank, Transform(Vec3(L1, 0, 0)), link(1.0, L2), Transform());
        rocker = MobilizedBody::Pin(matter.Ground(), Transform(Vec3(d, 0, 0)), link(0.7, L3),
                                    Transform());
        Constraint::Ball(coupler, Vec3(L2, 0, 0), rocker, Vec3(L3, 0, 0));
        Force::MobilityLinearSpring(forces, crank, MobilizerQIndex(0), 20.0, 1.0);
        Mat33 R;  // columns x_F = z_B, y_F = x_B, z_F = y_B
        R.col(0) = Vec3(0, 0, 1);
        R.col(1) = Vec3(1, 0, 0);
        R.col(2) = Vec3(0, 1, 0);
        FlexiblePlateOptions o;
        o.numModes = 4;
        fin = std::make_unique<FlexiblePlate>(forces, coupler, Transform(Rotation(R), Vec3(0.2, 0, 0)),
                                              plate(0.3, 0.1, 4, 3), o);
        system.realizeTopology();
    }
    // An assembled configuration at crank angle θ₁ (closed-form loop closure).
    State assembled(double theta1) {
        State s = system.getDefaultState();
        const Vec3 A(L1 * std::cos(theta1), L1 * std::sin(theta1), 0), D(d, 0, 0);
        const double e = (D - A).norm();
        const double a = (L2 * L2 - L3 * L3 + e * e) / (2 * e), hgt = std::sqrt(L2 * L2 - a * a);
        const Vec3 u = (D - A) / e;
        const Vec3 B = A + a * u + hgt * Vec3(-u[1], u[0], 0);
        crank.setQ(s, theta1);
        coupler.setQ(s, std::atan2(B[1] - A[1], B[0] - A[0]) - theta1);
        rocker.setQ(s, std::atan2(B[1], B[0] - d));
        system.realize(s, Stage::Position);
        return s;
    }
};
}  // namespace

TEST(StaticEquilibrium, ClosedLoopFourBarWithAPlateSettlesOnItsConstraints) {
    FourBar fb;
    State s = fb.assembled(1.3);
    ASSERT_LT(max(abs(s.getQErr())), 1e-12);
    const StaticSolveResult r = solveStaticEquilibrium(fb.system, s);
    print("four-bar", r);
    EXPECT_LE(r.residualNorm, 1e-9);
    EXPECT_LE(r.constraintError, 1e-10);
    EXPECT_LE(max(abs(s.getQErr())), 1e-10);
    EXPECT_LE(fb.fin->calcConstraintError(s), 1e-10);
    EXPECT_EQ(r.numConstraintEquations, 3 + 6);  // Ball (one redundant) + foreshortening
    const double tip = fb.fin->calcDeflection(s, 0.3, 0.05);
    // Independent: the potential energy is stationary along the constraint
    // manifold. Along the crank (the others follow by projection) and along
    // each plate mode (the plate keeps its constraint itself), central
    // differences of PE against the size of its one-sided change.
    const auto pe = [&](State st) {
        fb.system.realize(st, Stage::Dynamics);
        return fb.system.calcPotentialEnergy(st);
    };
    const double h = 1e-5;
    {
        State sp = s, sm = s;
        fb.crank.setQ(sp, fb.crank.getQ(s) + h);
        fb.crank.setQ(sm, fb.crank.getQ(s) - h);
        fb.system.projectQ(sp, 1e-13);
        fb.system.projectQ(sm, 1e-13);
        const double dV = (pe(sp) - pe(sm)) / (2 * h);
        const double springTorque = 20.0 * std::abs(fb.crank.getQ(s) - 1.0);
        std::printf("four-bar: crank %.9f rad, plate tip %.6f mm; dPE/dcrank = %.2e J/rad "
                    "(the crank spring's torque alone %.3f N m)\n",
                    fb.crank.getQ(s), tip * 1e3, dV, springTorque);
        EXPECT_LT(std::abs(dV), 1e-8 * springTorque);
    }
    const Vector eta = fb.fin->getModalAmplitudes(s);
    for (int i = 0; i < eta.size(); ++i) {
        const double he = 1e-6;
        State sp = s, sm = s;
        Vector ep = eta, em = eta;
        ep[i] += he;
        em[i] -= he;
        fb.fin->setModalAmplitudes(sp, ep);
        fb.fin->setModalAmplitudes(sm, em);
        const double dV = (pe(sp) - pe(sm)) / (2 * he);
        const double stiffness = std::pow(fb.fin->getPlateModel().getNaturalFrequency_rad_s(i), 2);
        std::printf("four-bar: dPE/deta_%d = %.2e (omega^2 |eta| = %.2e)\n", i, dV,
                    stiffness * std::abs(eta[i]));
        EXPECT_LT(std::abs(dV), 1e-6 * (1 + stiffness * std::abs(eta[i])));
    }
}

TEST(StaticEquilibrium, PrescribedMotionIsHeld) {
    // A driven first link (Motion::Sinusoid on its pin, at t = 0.3 s) and a
    // free second link carrying the plate: the first link's angle stays at
    // its prescribed value, the second hangs with the mass centre of itself
    // and the plate below its pin.
    auto model = plate(0.3, 0.12, 4, 3);
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    Force::UniformGravity(forces, matter, Vec3(0, -kG, 0));
    MobilizedBody::Pin driven(matter.Ground(), Transform(),
                              bodyAt(2, Vec3(0.2, 0, 0), Inertia(0.05)),
                              Transform());
    const double A = 0.6, w = 3.0, phase = 0.2, t = 0.3;
    Motion::Sinusoid(driven, Motion::Position, A, w, phase);
    MobilizedBody::Pin link(driven, Transform(Vec3(0.4, 0, 0)), kLink, Transform());
    FlexiblePlateOptions o;
    o.numModes = 4;
    FlexiblePlate fin(forces, link, kX_BF, model, o);
    State s = system.realizeTopology();
    s.setTime(t);
    link.setQ(s, 0.5);
    const StaticSolveResult r = solveStaticEquilibrium(system, s);
    print("prescribed", r);
    const double qp = A * std::sin(w * t + phase);
    const Vec3 c = hangingMassCentre(*model);
    const double absolute = -std::atan2(c[0], -c[1]);
    std::printf("prescribed: driven q %.15f (Motion %.15f), link absolute angle %.12f (closed "
                "form %.12f), driven u %.6f (Motion %.6f)\n",
                driven.getQ(s), qp, driven.getQ(s) + link.getQ(s), absolute, driven.getU(s),
                A * w * std::cos(w * t + phase));
    EXPECT_NEAR(driven.getQ(s), qp, 1e-14);
    EXPECT_NEAR(driven.getQ(s) + link.getQ(s), absolute, 1e-9);
    EXPECT_EQ(r.numFreeCoordinates, 1 + fin.getNumU());
    EXPECT_NEAR(driven.getU(s), A * w * std::cos(w * t + phase), 1e-14);  // consistent with it
    EXPECT_NEAR(link.getU(s), 0, 0);
}

// ------------------------------------------------------------ refusals ----

TEST(StaticEquilibrium, BadInputIsRefusedClearly) {
    const double m = 2, k = 300;
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    Force::UniformGravity(forces, matter, Vec3(-kG, 0, 0));
    MobilizedBody::Slider slider(matter.Ground(), Transform(),
                                 Body::Rigid(MassProperties(m, Vec3(0), Inertia(1))), Transform());
    Force::MobilityLinearSpring(forces, slider, MobilizerQIndex(0), k, 0);
    MobilizedBody::Pin pend(matter.Ground(), Transform(Vec3(0, 2, 0)),
                            bodyAt(1, Vec3(0.5, 0, 0), Inertia(0.1)),
                            Transform());
    State s0 = system.realizeTopology();
    pend.setQ(s0, 2.0);

    const auto expectInvalid = [&](StaticSolveOptions o, const char* text) {
        State s = s0;
        EXPECT_THAT([&] { solveStaticEquilibrium(system, s, o); },
                    testing::ThrowsMessage<std::invalid_argument>(HasSubstr(text)));
    };
    StaticSolveOptions o;
    o.accelerationTolerance = 0;
    expectInvalid(o, "accelerationTolerance = 0 is outside the allowed range (0, inf)");
    o.accelerationTolerance = std::numeric_limits<double>::quiet_NaN();
    expectInvalid(o, "accelerationTolerance = nan");
    o = StaticSolveOptions();
    o.constraintTolerance = 0.1;
    expectInvalid(o, "constraintTolerance = 0.1 is outside the allowed range (0, 1e-3]");
    o = StaticSolveOptions();
    o.maxIterations = 0;
    expectInvalid(o, "maxIterations = 0 must be at least 1");
    o = StaticSolveOptions();
    o.finiteDifferenceStep = 0.5;
    expectInvalid(o, "finiteDifferenceStep = 0.5");
    o = StaticSolveOptions();
    o.maxStep = -1;
    expectInvalid(o, "maxStep = -1");

    State empty;
    EXPECT_THAT([&] { solveStaticEquilibrium(system, empty); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("not realized to Model")));
    State bad = s0;
    bad.updQ()[0] = std::numeric_limits<double>::infinity();
    EXPECT_THAT([&] { solveStaticEquilibrium(system, bad); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("q[0] is not finite")));

    // Not converged within the iterations allowed: refused, state unchanged.
    o = StaticSolveOptions();
    o.maxIterations = 1;
    State s = s0;
    EXPECT_THAT([&] { solveStaticEquilibrium(system, s, o); },
                testing::ThrowsMessage<std::runtime_error>(HasSubstr("no convergence in 1 iterations")));
    EXPECT_NEAR(pend.getQ(s), 2.0, 0);  // untouched, bit for bit
    EXPECT_NEAR(slider.getQ(s), 0.0, 0);
    // With the iterations it needs, the same start converges.
    EXPECT_NO_THROW(solveStaticEquilibrium(system, s));
    EXPECT_NEAR(std::cos(pend.getQ(s)), -1.0, 1e-12);  // hanging along −x, with gravity
}

TEST(StaticEquilibrium, SystemsWithoutEquilibriumAreRefused) {
    {
        // A free body under gravity falls: no equilibrium, refused.
        MultibodySystem system;
        SimbodyMatterSubsystem matter(system);
        GeneralForceSubsystem forces(system);
        Force::UniformGravity(forces, matter, Vec3(0, -kG, 0));
        MobilizedBody::Free body(matter.Ground(),
                                 Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
        State s = system.realizeTopology();
        const Vector q0 = s.getQ();
        EXPECT_THAT([&] { solveStaticEquilibrium(system, s); },
                    testing::ThrowsMessage<std::runtime_error>(
                        HasSubstr("the line search cannot reduce the residual")));
        EXPECT_NEAR(max(abs(s.getQ() - q0)), 0, 0);
    }
    {
        // A Motion at velocity level leaves q free with u prescribed.
        MultibodySystem system;
        SimbodyMatterSubsystem matter(system);
        GeneralForceSubsystem forces(system);
        MobilizedBody::Pin pin(matter.Ground(), bodyAt(1, Vec3(1, 0, 0), Inertia(1)));
        Motion::Sinusoid(pin, Motion::Velocity, 1, 1, 0);
        State s = system.realizeTopology();
        EXPECT_THAT([&] { solveStaticEquilibrium(system, s); },
                    testing::ThrowsMessage<std::invalid_argument>(
                        HasSubstr("Motion or lock at velocity or acceleration level")));
    }
}

}  // namespace flexfold_test
