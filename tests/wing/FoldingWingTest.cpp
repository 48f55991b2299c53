// FoldingWing: a rigid inner panel on a root hinge carrying a FlexiblePlate on
// a fold hinge. Every physics check is against something independent: the
// plate model's static solution with a gravity load vector integrated here,
// the plate's Ritz frequencies, the work-energy balance, and a two-body
// Simbody model built by hand with mass properties integrated here.
#include "flexfold/wing/FoldingWing.h"
#include "support/TestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <vector>

using namespace SimTK;
using namespace flexfold;

namespace {

const double kG = 9.81;

// ∫ f(x, y) dA over a planform by Gauss-Legendre in (s, t): x = s a,
// y = y_LE(x) + t c(x), dA = a c(x) ds dt.
double integratePlanform(const Planform& p, const std::function<double(double, double)>& f,
                         int n = 24) {
    std::vector<double> g, w;
    flexfold::test::gaussLegendre01(n, g, w);
    double sum = 0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double x = g[size_t(i)] * p.span_m;
            const double c = p.rootChord_m + x * (std::tan(p.trailingEdgeSweep_rad) -
                                                  std::tan(p.leadingEdgeSweep_rad));
            const double y = x * std::tan(p.leadingEdgeSweep_rad) + g[size_t(j)] * c;
            sum += w[size_t(i)] * w[size_t(j)] * p.span_m * c * f(x, y);
        }
    return sum;
}

// Lamina mass properties about the panel origin, by quadrature.
MassProperties laminaByQuadrature(const Planform& p, double areal) {
    const double m = areal * integratePlanform(p, [](double, double) { return 1.0; });
    const double sx = areal * integratePlanform(p, [](double x, double) { return x; });
    const double sy = areal * integratePlanform(p, [](double, double y) { return y; });
    const double xx = areal * integratePlanform(p, [](double x, double) { return x * x; });
    const double yy = areal * integratePlanform(p, [](double, double y) { return y * y; });
    const double xy = areal * integratePlanform(p, [](double x, double y) { return x * y; });
    return MassProperties(m, Vec3(sx / m, sy / m, 0),
                          Inertia(Vec3(yy, xx, xx + yy), Vec3(-xy, 0, 0)));
}

Planform swept(double span, double root, double le_deg, double te_deg) {
    Planform p;
    p.span_m = span;
    p.rootChord_m = root;
    p.leadingEdgeSweep_rad = le_deg * Pi / 180;
    p.trailingEdgeSweep_rad = te_deg * Pi / 180;
    return p;
}

Material glassFibre() {
    Material m;
    m.youngsModulus_Pa = 10e9;
    m.poissonRatio = 0.3;
    m.density_kg_m3 = 1600;
    m.thickness_m = 0.002;
    return m;
}

// The paper's Section 4 wing (inner panel 0.4 m, root chord 0.8 m, sweeps
// 27 / -4 deg; outer plate 0.2 m), with a modest basis to keep tests fast.
FoldingWingGeometry section4Wing(int spanwise = 5, int chordwise = 4) {
    FoldingWingGeometry g;
    RigidPanel inner;
    inner.planform = swept(0.4, 0.8, 27, -4);
    g.innerPanels.push_back(inner);
    PlateModelOptions o;
    o.spanwiseFunctions = spanwise;
    o.chordwiseFunctions = chordwise;
    g.outerPlate = std::make_shared<PlateModel>(swept(0.2, inner.planform.tipChord(), 27, -4),
                                                glassFibre(), o);
    return g;
}

struct WingSystem {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    std::unique_ptr<FoldingWing> wing;
    WingSystem(const FoldingWingGeometry& g, const FoldingWingOptions& o,
               const Vec3& gravity = Vec3(0), const Transform& X_GW = Transform()) {
        matter.setShowDefaultGeometry(false);
        wing = std::make_unique<FoldingWing>(forces, matter.updGround(), X_GW, g, o);
        if (gravity.norm() > 0) Force::UniformGravity(forces, matter, gravity);
        system.realizeTopology();
    }
    State initialState() {
        State s = system.getDefaultState();
        system.realize(s, Stage::Model);
        wing->setInitialState(s);
        system.realize(s, Stage::Velocity);
        return s;
    }
};

void advanceTo(Integrator& integ, double t) {
    while (integ.getTime() < t * (1 - 1e-14)) integ.stepTo(t);
}

}  // namespace

// ------------------------------------------------------------------ statics --

TEST(FoldingWing, StaticDeflectionUnderGravityIsThePlateModelsStaticSolution) {
    const FoldingWingGeometry g = section4Wing();
    const PlateModel& pm = *g.outerPlate;
    const int n = 6;
    struct Case {
        Fidelity fid;
        double fold_deg;
        double tol;
    };
    // Linear: exact (the plate's in-plane gravity does nothing without
    // foreshortening). Nonlinear, level: equal up to O((w/a)^2) ~ 1e-4.
    for (const Case c : {Case{Fidelity::Linear, 30.0, 1e-7}, Case{Fidelity::Linear, 0.0, 1e-7},
                         Case{Fidelity::Nonlinear, 0.0, 2e-3}}) {
        FoldingWingOptions o;
        o.plate.fidelity = c.fid;
        o.plate.numModes = n;
        o.plate.dampingRatio = {1.0};  // critical: the static state after a short run
        o.hinges = {HingeActuation::locked(0), HingeActuation::locked(c.fold_deg * Pi / 180)};
        WingSystem ws(g, o, Vec3(0, 0, -kG));
        State s = ws.initialState();
        RungeKuttaMersonIntegrator integ(ws.system);
        integ.setAccuracy(1e-9);
        integ.setConstraintTolerance(1e-11);
        integ.initialize(s);
        advanceTo(integ, 0.4);
        const State& sf = integ.getState();
        // The load: gravity's component along the plate normal z_F (the plate
        // is tilted by the fold angle about y), Q_i = g_n ∫ m φ_i dA.
        const double gn = -kG * std::cos(c.fold_deg * Pi / 180);
        const double m = pm.getMaterial().arealDensity();
        Eigen::VectorXd Q(n);
        for (int i = 0; i < n; ++i)
            Q[i] = gn * m * integratePlanform(pm.getPlanform(), [&](double x, double y) {
                       return pm.evalMode(i, x, y).w;
                   });
        const Eigen::VectorXd eta = pm.solveStatic(Q);
        const Vec2 tip = ws.wing->getTipPoint();
        double wRef = 0;
        for (int i = 0; i < n; ++i) wRef += eta[i] * pm.evalMode(i, tip[0], tip[1]).w;
        const double w = ws.wing->calcTipDeflection(sf);
        EXPECT_NEAR(w / wRef, 1.0, c.tol)
            << toString(c.fid) << " fold " << c.fold_deg << " deg: w_tip = " << w
            << " m, static solution " << wRef << " m";
        const Vector etaSim = ws.wing->getOuterPlate().getModalAmplitudes(sf);
        for (int i = 0; i < n; ++i)
            EXPECT_NEAR(etaSim[i], eta[i], c.tol * std::abs(eta[0]) + 1e-14) << "mode " << i;
        if (c.fid == Fidelity::Linear && c.fold_deg == 0)
            std::printf(
                "[ static ] level wing, gravity: tip deflection %.6e m (static solution %.6e m)\n",
                w, wRef);
    }
}

// -------------------------------------------------------------- frequencies --

TEST(FoldingWing, LockedWingHasThePlatesRitzFrequencies) {
    const FoldingWingGeometry g = section4Wing();
    const int n = 6;
    for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear}) {
        FoldingWingOptions o;
        o.plate.fidelity = fid;
        o.plate.numModes = n;
        o.hinges = {HingeActuation::locked(0.1), HingeActuation::locked(25 * Pi / 180)};
        WingSystem ws(g, o);
        const State s = ws.initialState();
        const LinearizationResult r = linearize(ws.system, s, {&ws.wing->getOuterPlate()});
        ASSERT_GE(int(r.frequencies_Hz.size()), n);
        for (int i = 0; i < n; ++i)
            EXPECT_NEAR(r.frequencies_Hz[size_t(i)] / g.outerPlate->getNaturalFrequency_Hz(i), 1.0,
                        1e-7)
                << toString(fid) << " mode " << i;
        if (fid == Fidelity::Nonlinear)
            std::printf("[ freq ] locked wing: %.4f %.4f %.4f Hz (Ritz %.4f %.4f %.4f Hz)\n",
                        r.frequencies_Hz[0], r.frequencies_Hz[1], r.frequencies_Hz[2],
                        g.outerPlate->getNaturalFrequency_Hz(0),
                        g.outerPlate->getNaturalFrequency_Hz(1),
                        g.outerPlate->getNaturalFrequency_Hz(2));
    }
}

// ----------------------------------------------------------- energy balance --

TEST(FoldingWing, TorqueWorkEqualsTheChangeOfEnergyUndamped) {
    const FoldingWingGeometry g = section4Wing(4, 3);
    // The paper's fold torque τ2 = 0.04 sin(2π f t), here with f = 0.8 Hz,
    // and a root torque too; gravity on; no damping; nonlinear fidelity.
    auto tau1 = [](double t) { return 0.3 * std::sin(2 * Pi * 0.6 * t); };
    auto tau2 = [](double t) { return 0.04 * std::sin(2 * Pi * 0.8 * t); };
    FoldingWingOptions o;
    o.plate.fidelity = Fidelity::Nonlinear;
    o.plate.numModes = 4;
    o.hinges = {HingeActuation::free(tau1), HingeActuation::free(tau2)};
    WingSystem ws(g, o, Vec3(0, 0, -kG));
    State s = ws.initialState();
    RungeKuttaMersonIntegrator integ(ws.system);
    integ.setAccuracy(1e-9);
    integ.setConstraintTolerance(1e-11);
    integ.initialize(s);
    const double E0 = ws.system.calcEnergy(integ.getState());
    // W = ∫ (τ1 θ̇1 + τ2 θ̇2) dt by Simpson's rule on a 0.5 ms grid.
    const double h = 5e-4, T = 0.8;
    const int N = int(std::lround(T / h));
    auto power = [&](const State& st) {
        const double t = st.getTime();
        return tau1(t) * ws.wing->getHingeRate(st, 0) + tau2(t) * ws.wing->getHingeRate(st, 1);
    };
    double Wacc = 0, Wmax = 0, maxErr = 0;
    double P0 = power(integ.getState()),
           Pmid = 0;  // power at the start and the middle of a Simpson pair
    for (int k = 1; k <= N; ++k) {
        advanceTo(integ, k * h);
        const double P = power(integ.getState());
        if (k % 2 == 1) {
            Pmid = P;
            continue;
        }
        Wacc += h / 3 * (P0 + 4 * Pmid + P);  // Simpson over [t_(k-2), t_k]
        P0 = P;
        const double dE = ws.system.calcEnergy(integ.getState()) - E0;
        maxErr = std::max(maxErr, std::abs(dE - Wacc));
        Wmax = std::max(Wmax, std::abs(Wacc));
    }
    EXPECT_GT(Wmax, 1e-3);  // the torques really did work
    EXPECT_LT(maxErr / Wmax, 1e-6)
        << "max |ΔE − W| = " << maxErr << " J, max |W| = " << Wmax << " J";
    std::printf(
        "[ energy ] torque-driven, undamped, nonlinear: max |dE - W| = %.3e J of max |W| = %.4f J "
        "(%.2e)\n",
        maxErr, Wmax, maxErr / Wmax);
    // The wing folded substantially (not a trivial test).
    EXPECT_GT(std::abs(ws.wing->getHingeAngle(integ.getState(), 1)), 0.05);
}

// ------------------------------------------- rigid fidelity vs hand-built --

namespace {
class TwoTorques : public Force::Custom::Implementation {
public:
    TwoTorques(MobilizedBody a, MobilizedBody b, std::function<double(double)> ta,
               std::function<double(double)> tb)
        : a_(a), b_(b), ta_(std::move(ta)), tb_(std::move(tb)) {}
    void calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& f) const override {
        a_.applyOneMobilityForce(s, 0, ta_(s.getTime()), f);
        b_.applyOneMobilityForce(s, 0, tb_(s.getTime()), f);
    }
    Real calcPotentialEnergy(const State&) const override { return 0; }

private:
    MobilizedBody a_, b_;
    std::function<double(double)> ta_, tb_;
};
}  // namespace

TEST(FoldingWing, RigidFidelityMatchesAHandBuiltTwoBodyModel) {
    const FoldingWingGeometry g = section4Wing(3, 2);
    auto tau1 = [](double t) { return 0.5 * std::sin(2 * Pi * 0.7 * t); };
    auto tau2 = [](double t) { return 0.04 * std::sin(2 * Pi * 0.5 * t) + 0.02; };
    const Transform X_GW(Rotation(0.3, XAxis), Vec3(0.1, -0.2, 0.05));
    FoldingWingOptions o;
    o.plate.fidelity = Fidelity::Rigid;
    o.plate.numModes = 3;
    o.hinges = {HingeActuation::free(tau1), HingeActuation::free(tau2)};
    o.hinges[0].initialAngle_rad = 0.1;
    o.hinges[1].initialAngle_rad = -0.2;
    o.hinges[1].initialRate_rad_s = 0.3;
    WingSystem ws(g, o, Vec3(0, 0, -kG), X_GW);

    // The same wing by hand: Ground → Pin (about W's y) → inner lamina →
    // Pin at the inner tip leading edge → outer lamina; masses by quadrature.
    MultibodySystem sys;
    SimbodyMatterSubsystem matter(sys);
    GeneralForceSubsystem forces(sys);
    Force::UniformGravity(forces, matter, Vec3(0, 0, -kG));
    const Planform& pi = g.innerPanels[0].planform;
    const Planform& po = g.outerPlate->getPlanform();
    const double areal = 1600 * 0.002;
    const Rotation R(UnitVec3(0, 1, 0), ZAxis);  // Pin's z onto the hinge line (y)
    MobilizedBody::Pin inner(matter.Ground(), X_GW * Transform(R),
                             Body::Rigid(laminaByQuadrature(pi, areal)), Transform(R));
    const Vec3 foldPoint(pi.span_m, pi.span_m * std::tan(pi.leadingEdgeSweep_rad), 0);
    MobilizedBody::Pin outer(inner, Transform(R, foldPoint),
                             Body::Rigid(laminaByQuadrature(po, areal)), Transform(R));
    Force::Custom(forces, new TwoTorques(inner, outer, tau1, tau2));
    sys.realizeTopology();
    State sh = sys.getDefaultState();
    inner.setAngle(sh, 0.1);
    outer.setAngle(sh, -0.2);
    outer.setRate(sh, 0.3);

    State sw = ws.initialState();
    // Same accelerations at the initial state.
    ws.system.realize(sw, Stage::Acceleration);
    sys.realize(sh, Stage::Acceleration);
    EXPECT_NEAR(ws.wing->getHingeBody(0).getOneUDot(sw, 0), inner.getOneUDot(sh, 0), 1e-10);
    EXPECT_NEAR(ws.wing->getHingeBody(1).getOneUDot(sw, 0), outer.getOneUDot(sh, 0), 1e-10);

    RungeKuttaMersonIntegrator iw(ws.system), ih(sys);
    for (Integrator* i : {static_cast<Integrator*>(&iw), static_cast<Integrator*>(&ih)})
        i->setAccuracy(1e-12);
    iw.initialize(sw);
    ih.initialize(sh);
    double maxErr = 0;
    for (int k = 1; k <= 20; ++k) {
        const double t = 0.05 * k;
        advanceTo(iw, t);
        advanceTo(ih, t);
        maxErr = std::max(maxErr, std::abs(ws.wing->getHingeAngle(iw.getState(), 0) -
                                           inner.getAngle(ih.getState())));
        maxErr = std::max(maxErr, std::abs(ws.wing->getHingeAngle(iw.getState(), 1) -
                                           outer.getAngle(ih.getState())));
    }
    EXPECT_LT(maxErr, 1e-9);
    EXPECT_GT(std::abs(outer.getAngle(ih.getState()) + 0.2), 0.05);  // it moved
    std::printf(
        "[ rigid ] FoldingWing vs hand-built two-body model over 1 s: max angle difference %.2e "
        "rad\n",
        maxErr);
}

// ------------------------------------------------- actuation and geometry --

TEST(FoldingWing, RigidPanelMassPropertiesAreTheLaminaQuadrature) {
    RigidPanel p;
    p.planform = swept(0.4, 0.8, 27, -4);
    const MassProperties a = p.calcMassProperties(),
                         b = laminaByQuadrature(p.planform, 1600 * 0.002);
    EXPECT_NEAR(a.getMass(), b.getMass(), 1e-14);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(a.getMassCenter()[i], b.getMassCenter()[i], 1e-14);
    const Mat33 Ia = a.calcInertia().toMat33();
    const Mat33 Ib = b.calcInertia().toMat33();
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(Ia(i, j), Ib(i, j), 1e-14);
    // A rectangle: m = ρ h b c, I_yy about the root = m b²/3.
    RigidPanel r;
    r.planform = Planform::rectangle(0.4, 0.3);
    const MassProperties mr = r.calcMassProperties();
    EXPECT_NEAR(mr.getMass(), 3.2 * 0.12, 1e-14);
    EXPECT_NEAR(mr.calcInertia().getMoments()[1], 3.2 * 0.12 * 0.16 / 3, 1e-14);
}

TEST(FoldingWing, AngleScheduleDerivativesAreExact) {
    for (auto prof : {AngleSchedule::Profile::Quintic, AngleSchedule::Profile::Cosine}) {
        const AngleSchedule s({0.5, 2.0, 4.5, 6.0}, {0.0, 0.7, 0.7, -0.1}, prof);
        EXPECT_DOUBLE_EQ(s.getAngle(0.0), 0.0);
        EXPECT_DOUBLE_EQ(s.getAngle(3.0), 0.7);
        EXPECT_DOUBLE_EQ(s.getAngle(9.0), -0.1);
        EXPECT_NEAR(s.getAngle(1.25), 0.35, 1e-15);  // midpoint of a symmetric transition
        const double h = 1e-6;
        for (double t : {0.7, 1.1, 1.9, 4.6, 5.3, 5.99}) {
            EXPECT_NEAR(s.getRate(t), (s.getAngle(t + h) - s.getAngle(t - h)) / (2 * h), 1e-7) << t;
            EXPECT_NEAR(s.getAcceleration(t), (s.getRate(t + h) - s.getRate(t - h)) / (2 * h), 1e-6)
                << t;
        }
        // Zero rate at every waypoint (both profiles), zero acceleration (quintic).
        for (double t : {0.5, 2.0, 4.5, 6.0}) {
            EXPECT_NEAR(s.getRate(t), 0.0, 1e-12);
            if (prof == AngleSchedule::Profile::Quintic)
                EXPECT_NEAR(s.getAcceleration(t), 0.0, 1e-12);
        }
    }
}

TEST(FoldingWing, PrescribedFoldFollowsTheScheduleAndReportsTheMotorPower) {
    const FoldingWingGeometry g = section4Wing(3, 2);
    const AngleSchedule sched({0.05, 0.45}, {0.0, 40 * Pi / 180});
    FoldingWingOptions o;
    o.plate.fidelity = Fidelity::Linear;
    o.plate.numModes = 3;
    o.hinges = {HingeActuation::locked(0), HingeActuation::prescribed(sched)};
    // The scenarios' placement (z_W down, so a positive fold lifts the tip).
    WingSystem ws(g, o, Vec3(0, 0, -kG), Transform(Rotation(Pi, XAxis), Vec3(0)));
    State s = ws.initialState();
    RungeKuttaMersonIntegrator integ(ws.system);
    integ.setAccuracy(1e-9);
    integ.initialize(s);
    const double E0 = ws.system.calcEnergy(integ.getState());
    double W = 0, Pprev = 0, tPrev = 0;
    {
        ws.system.realize(integ.getState(), Stage::Acceleration);
        Pprev = ws.wing->calcActuatorPower(integ.getState());
    }
    for (int k = 1; k <= 1000; ++k) {
        advanceTo(integ, 0.5e-3 * k);
        const State& st = integ.getState();
        EXPECT_NEAR(ws.wing->getHingeAngle(st, 1), sched.getAngle(st.getTime()), 1e-12);
        ws.system.realize(st, Stage::Acceleration);
        const double P = ws.wing->calcActuatorPower(st);
        W += 0.5 * (st.getTime() - tPrev) * (P + Pprev);
        Pprev = P;
        tPrev = st.getTime();
    }
    const double dE = ws.system.calcEnergy(integ.getState()) - E0;
    EXPECT_GT(W, 0.05);  // lifting the outer plate against gravity
    EXPECT_NEAR(dE / W, 1.0, 1e-4) << "ΔE = " << dE << " J, motor work " << W << " J";
}

TEST(FoldingWing, ServoAndStopHoldTheFoldAgainstGravity) {
    // Rigid fidelity: the outer plate's weight about the fold hinge is
    // m g x_c cos θ (positive θ lowers the tip with W = Ground); a servo
    // τ = −k θ balances it at k θ = m g x_c cos θ, a stop at θ_u + m g x_c cos θ / k_stop.
    const FoldingWingGeometry g = section4Wing(3, 2);
    const MassProperties mp = laminaByQuadrature(g.outerPlate->getPlanform(), 1600 * 0.002);
    const double mgx = mp.getMass() * kG * mp.getMassCenter()[0];
    for (int variant = 0; variant < 2; ++variant) {
        FoldingWingOptions o;
        o.plate.fidelity = Fidelity::Rigid;
        o.plate.numModes = 3;
        const double k = 20.0;
        HingeActuation fold = variant == 0
                                  ? HingeActuation::servo(AngleSchedule::constant(0), k, 1.0)
                                  : HingeActuation::free();
        if (variant == 1) {
            fold.hasStops = true;
            fold.lowerStop_rad = -0.5;
            fold.upperStop_rad = 0.1;
            fold.stopStiffness_N_m_rad = 200;
            fold.stopDissipation_s_rad = 5;
            fold.initialAngle_rad = 0.09;
        }
        o.hinges = {HingeActuation::locked(0), fold};
        WingSystem ws(g, o, Vec3(0, 0, -kG));
        State s = ws.initialState();
        RungeKuttaMersonIntegrator integ(ws.system);
        integ.setAccuracy(1e-9);
        integ.initialize(s);
        advanceTo(integ, 6.0);
        const double q = ws.wing->getHingeAngle(integ.getState(), 1);
        // Newton on the equilibrium equation.
        const double ks = variant == 0 ? k : 200.0, q0 = variant == 0 ? 0.0 : 0.1;
        double th = q0;
        for (int it = 0; it < 50; ++it)
            th -= (ks * (th - q0) - mgx * std::cos(th)) / (ks + mgx * std::sin(th));
        EXPECT_NEAR(q, th, 1e-6) << (variant == 0 ? "servo" : "stop");
        EXPECT_NEAR(ws.wing->getHingeRate(integ.getState(), 1), 0.0, 1e-5);
    }
}

TEST(FoldingWing, BadInputIsRefusedClearly) {
    const FoldingWingGeometry g = section4Wing(3, 2);
    MultibodySystem sys;
    SimbodyMatterSubsystem matter(sys);
    GeneralForceSubsystem forces(sys);
    auto expectThrow = [&](const FoldingWingGeometry& geo, const FoldingWingOptions& o,
                           const std::string& text) {
        try {
            FoldingWing w(forces, matter.updGround(), Transform(), geo, o);
            ADD_FAILURE() << "no exception; expected one mentioning '" << text << "'";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
        }
    };
    {
        FoldingWingGeometry bad = g;
        bad.innerPanels[0].planform.rootChord_m = 0.7;  // tip chord no longer the outer root chord
        expectThrow(bad, FoldingWingOptions(), "differs from the tip chord");
    }
    {
        FoldingWingGeometry bad = g;
        bad.innerPanels[0].thickness_m = -1;
        expectThrow(bad, FoldingWingOptions(), "thickness");
    }
    {
        FoldingWingOptions o;
        o.hinges = {HingeActuation::free()};
        expectThrow(g, o, "this wing has 2 hinges");
    }
    {
        FoldingWingOptions o;
        o.hinges = {HingeActuation::free(),
                    HingeActuation::servo(AngleSchedule::constant(0), 0, 1)};
        expectThrow(g, o, "servo stiffness 0");
    }
    {
        FoldingWingOptions o;
        HingeActuation h = HingeActuation::prescribed(AngleSchedule({0, 1}, {0, 1.2}));
        h.hasStops = true;
        h.lowerStop_rad = -0.1;
        h.upperStop_rad = 1.0;
        o.hinges = {HingeActuation::free(), h};
        expectThrow(g, o, "outside the stops");
    }
    {
        FoldingWingOptions o;
        o.hinges = {HingeActuation::free(), HingeActuation::locked(0)};
        o.hinges[1].torque = [](double) { return 1.0; };
        expectThrow(g, o, "has no effect");
    }
    EXPECT_THROW(AngleSchedule({0, 0}, {0, 1}), std::invalid_argument);
    EXPECT_THROW(AngleSchedule({0, 1}, {0}), std::invalid_argument);
    EXPECT_THAT([&] { FoldingWing(forces, matter.updGround(), Transform(Vec3(0, NaN, 0)), g); },
                testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr(
                    "FoldingWing: the root frame X_PW (origin 0, nan, 0 m) is not finite")));
    // linearize: rigid coordinates that are not a q of the system.
    const FoldingWing wing(forces, matter.updGround(), Transform(), g);
    State s = sys.realizeTopology();
    sys.realizeModel(s);
    wing.setInitialState(s);
    const std::vector<const FlexiblePlate*> plates = {&wing.getOuterPlate()};
    EXPECT_THAT(
        [&] {
            linearize(sys, s, plates, {{MobilizedBodyIndex(999), 0}});
        },
        testing::ThrowsMessage<std::invalid_argument>(
            testing::HasSubstr("rigid coordinate 0: body index 999 is not a body")));
    EXPECT_THAT(
        [&] {
            linearize(sys, s, plates, {{MobilizedBodyIndex(), 0}});
        },
        testing::ThrowsMessage<std::invalid_argument>(
            testing::HasSubstr("is not a body of the system")));
    EXPECT_THAT(
        [&] {
            linearize(
                sys, s, plates,
                {wing.getHingeCoordinates()[0], {wing.getHingeBody(0).getMobilizedBodyIndex(), 1}});
        },
        testing::ThrowsMessage<std::invalid_argument>(
            testing::HasSubstr("rigid coordinate 1: which = 1 of body")));
    EXPECT_THAT([&] { linearize(sys, s, plates, {}, 0.5); },
                testing::ThrowsMessage<std::invalid_argument>(
                    testing::HasSubstr("relativeStep = 0.5 is outside")));
}
