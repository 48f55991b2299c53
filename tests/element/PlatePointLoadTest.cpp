// State-dependent loads and spring-dampers at plate points
// (FlexiblePlate::addPointLoad, addPointSpring) against independent
// references: today's time-function point force, the virtual work of the
// point's own kinematics (the plate's point queries), energy and momentum
// conservation, Euler-Bernoulli cantilever closed forms.
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/StaticEquilibrium.h"

#include "SimTKcommon/internal/MeasureImplementation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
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
using flexfold::PlatePointKinematics;
using flexfold::PlatePointLoad;
using testing::AllOf;
using testing::HasSubstr;

namespace {

const Fidelity kFidelities[] = {Fidelity::Rigid, Fidelity::Linear, Fidelity::Nonlinear};

std::shared_ptr<const PlateModel> makePlate(
    double span, double chord, double nu, int ns, int nc, double thickness = 0.002,
    flexfold::BasisKind basis = flexfold::BasisKind::Polynomial) {
    Material mat;
    mat.poissonRatio = nu;
    mat.thickness_m = thickness;
    PlateModelOptions opt;
    opt.basis = basis;
    opt.spanwiseFunctions = ns;
    opt.chordwiseFunctions = nc;
    return std::make_shared<PlateModel>(Planform::rectangle(span, chord), mat, opt);
}

FlexiblePlateOptions options(Fidelity fid, int modes, double damping = 0) {
    FlexiblePlateOptions o;
    o.fidelity = fid;
    o.numModes = modes;
    if (damping > 0) o.dampingRatio = {damping};
    return o;
}

// A plate on a Pin about its hinge line (F's y), optionally under gravity.
struct HingedPlate {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Pin hinge;
    std::unique_ptr<FlexiblePlate> plate;
    HingedPlate(std::shared_ptr<const PlateModel> model, const FlexiblePlateOptions& o, double g) {
        const Rotation R(UnitVec3(0, 1, 0), ZAxis);
        hinge = MobilizedBody::Pin(matter.Ground(), Transform(R),
                                   Body::Rigid(MassProperties(0.1, Vec3(0), Inertia(1e-3))),
                                   Transform(R));
        if (g != 0) Force::UniformGravity(forces, matter, Vec3(0, 0, -g));
        plate = std::make_unique<FlexiblePlate>(forces, hinge, model, o);
    }
};

// A plate clamped to a body on a Free mobilizer.
struct FreePlate {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Free frame;
    std::unique_ptr<FlexiblePlate> plate;
    FreePlate(std::shared_ptr<const PlateModel> model, const FlexiblePlateOptions& o,
              const MassProperties& frameMass) {
        frame =
            MobilizedBody::Free(matter.Ground(), Transform(), Body::Rigid(frameMass), Transform());
        plate = std::make_unique<FlexiblePlate>(forces, frame, model, o);
    }
};

// A strip welded to Ground at F = G.
struct ClampedStrip {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Weld root{matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1)))};
    std::unique_ptr<FlexiblePlate> plate;
    ClampedStrip(std::shared_ptr<const PlateModel> model, const FlexiblePlateOptions& o) {
        plate = std::make_unique<FlexiblePlate>(forces, root, model, o);
    }
};

// Integrator::stepTo may return early (start of interval, events): step until there.
void advanceTo(Integrator& integ, double t) {
    while (integ.getTime() < t * (1 - 1e-14)) integ.stepTo(t);
}

// A generic deformed and moving plate state.
void deform(const FlexiblePlate& plate, State& s, double scale) {
    const int n = plate.getNumModes();
    Vector eta(n), etaDot(n);
    for (int i = 0; i < n; ++i) {
        eta[i] = scale * std::cos(1.0 + 0.7 * i) / (1 + i);
        etaDot[i] = 20 * scale * std::sin(2.0 + 1.3 * i) / (1 + i);
    }
    plate.setModalAmplitudes(s, eta);
    plate.setModalRates(s, etaDot);
}

double massScale(const PlateModel& m) {
    return std::sqrt(m.getMass_kg()) * m.getPlanform().span_m;  // η of a span-sized deflection
}

// Generalized forces of one force element: its mobility forces plus Jᵀ of its body forces.
Vector generalizedForces(const MultibodySystem& system, const SimbodyMatterSubsystem& matter,
                         const Force& force, const State& s) {
    Vector_<SpatialVec> bodyForces(matter.getNumBodies());
    Vector_<Vec3> particleForces(0);
    Vector mobility(s.getNU());
    force.calcForceContribution(s, bodyForces, particleForces, mobility);
    Vector fromBodies;
    matter.multiplyBySystemJacobianTranspose(s, bodyForces, fromBodies);
    return mobility + fromBodies;
}

/** c (ḋ·e)²: the power a spring-damper dissipates, computed here from the
 * plate's point queries and the station's velocity (integrated by a
 * Measure::Integrate along with the motion). */
class DamperPower : public Measure {
    class Impl : public Measure::Implementation {
    public:
        Impl(const FlexiblePlate& plate, FlexiblePlate::Point point, const MobilizedBody& body,
             const Vec3& station, double c)
            : Measure::Implementation(0.0, 1),
              plate_(plate),
              point_(std::move(point)),
              body_(body),
              station_(station),
              c_(c) {}
        Implementation* cloneVirtual() const override { return new Impl(*this); }
        int getNumTimeDerivativesVirtual() const override { return 0; }
        Stage getDependsOnStageVirtual(int) const override { return Stage::Velocity; }
        void calcCachedValueVirtual(const State& s, int, Real& value) const override {
            const Vec3 d = body_.findStationLocationInGround(s, station_) -
                           plate_.findPointLocationInGround(s, point_);
            const Vec3 dd = body_.findStationVelocityInGround(s, station_) -
                            plate_.findPointVelocityInGround(s, point_);
            const double rate = dot(dd, d) / d.norm();
            value = c_ * rate * rate;
        }

    private:
        const FlexiblePlate& plate_;
        FlexiblePlate::Point point_;
        const MobilizedBody& body_;
        Vec3 station_;
        double c_;
    };

public:
    DamperPower(Subsystem& sub, const FlexiblePlate& plate, FlexiblePlate::Point point,
                const MobilizedBody& body, const Vec3& station, double c)
        : Measure(sub, new Impl(plate, std::move(point), body, station, c),
                  AbstractMeasure::SetHandle()) {}
};

double maxAbsDiff(const Vector& a, const Vector& b) {
    double m = 0;
    for (int i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
    return m;
}

}  // namespace

// ---------------------------------------------------------------------------
// The general load with a constant value is today's addPointForce: the same
// realized forces and the same trajectory, in every fidelity, for a
// direction in F and in Ground. (addPointForce is now built on addPointLoad,
// so this checks the frames of the two entry points; the virtual-work test
// below is the independent check of the path they share.)
TEST(PlatePointLoad, ConstantLoadReproducesTheTimeFunctionPointForce) {
    auto model = makePlate(0.2, 0.4, 0.3, 4, 3);
    const double x = 0.15, y = 0.3, P = 0.5;
    const Vec3 dir = Vec3(1, 0.5, 2) / Vec3(1, 0.5, 2).norm();  // in-plane parts too
    for (Fidelity fid : kFidelities)
        for (bool inGround : {false, true}) {
            const int modes = fid == Fidelity::Rigid ? 1 : 4;
            HingedPlate a(model, options(fid, modes), 9.81), b(model, options(fid, modes), 9.81);
            a.plate->addPointForce(x, y, dir, inGround, [P](double) { return P; });
            b.plate->addPointLoad(x, y, [=](const State&, const PlatePointKinematics& k) {
                PlatePointLoad l;
                l.force_G = inGround ? P * dir : k.R_GF * (P * dir);
                return l;
            });
            State sa = a.system.realizeTopology(), sb = b.system.realizeTopology();
            for (auto* st : {&sa, &sb}) {
                HingedPlate& hp = st == &sa ? a : b;
                hp.system.realize(*st, Stage::Model);
                hp.hinge.setAngle(*st, 0.3);
                hp.hinge.setRate(*st, 1.0);
                if (fid != Fidelity::Rigid) deform(*hp.plate, *st, 0.02 * massScale(*model));
                hp.system.realize(*st, Stage::Acceleration);
            }
            const double dF = maxAbsDiff(a.system.getMobilityForces(sa, Stage::Dynamics),
                                         b.system.getMobilityForces(sb, Stage::Dynamics));
            const auto& Fa = a.system.getRigidBodyForces(sa, Stage::Dynamics);
            const auto& Fb = b.system.getRigidBodyForces(sb, Stage::Dynamics);
            double dB = 0;
            for (int i = 0; i < Fa.size(); ++i) dB = std::max(dB, (Fa[i] - Fb[i]).norm());
            const double dA = maxAbsDiff(sa.getUDot(), sb.getUDot());
            RungeKuttaMersonIntegrator ia(a.system), ib(b.system);
            for (auto* in : {&ia, &ib}) {
                in->setAccuracy(1e-8);
                in->setConstraintTolerance(1e-10);
            }
            ia.initialize(sa);
            ib.initialize(sb);
            advanceTo(ia, 0.15);
            advanceTo(ib, 0.15);
            const double dQ = maxAbsDiff(ia.getState().getQ(), ib.getState().getQ());
            std::printf(
                "%-9s direction in %-6s: |dF_mobility| %.2g N, |dF_body| %.2g, |d udot| %.2g, "
                "|dq| after 0.15 s %.2g\n",
                flexfold::toString(fid), inGround ? "Ground" : "F", dF, dB, dA, dQ);
            // In Ground the two paths do the same arithmetic; in F the general
            // load's R_GF round trip differs by round-off.
            const double tol = inGround ? 0.0 : 1e-15;
            EXPECT_LE(dF, tol * 10) << flexfold::toString(fid);
            EXPECT_LE(dB, tol * 10) << flexfold::toString(fid);
            EXPECT_LE(dQ, inGround ? 0.0 : 1e-12) << flexfold::toString(fid);
            EXPECT_GT(std::abs(a.hinge.getAngle(ia.getState()) - 0.3), 1e-3);  // it moved
        }
}

// The generalized forces of a force P and moment M at the point are the
// virtual work of the point's own kinematics: g_j = P·v_P(e_j) + M·ω_P(e_j),
// with v_P from the plate's point query findPointVelocityInGround and ω_P =
// ω_F + R_GF (Σ φ_i,y η̇_i, −Σ φ_i,x η̇_i, 0) from the plate model's slopes,
// for u = e_j (v and ω are linear in u). A plate on a Free body, deformed.
TEST(PlatePointLoad, GeneralizedForcesAreTheVirtualWorkOfThePoint) {
    auto model = makePlate(0.2, 0.4, 0.3, 4, 3);
    const double x = 0.17, y = 0.12;
    const Vec3 P_G(0.3, -0.7, 1.1), M_G(0.05, 0.08, -0.03);
    for (Fidelity fid : kFidelities) {
        const int n = fid == Fidelity::Rigid ? 1 : 5;
        FreePlate fp(model, options(fid, n), MassProperties(1, Vec3(0), Inertia(0.1)));
        const ForceIndex fi =
            fp.plate->addPointLoad(x, y, [&](const State&, const PlatePointKinematics&) {
                PlatePointLoad l;
                l.force_G = P_G;
                l.moment_G = M_G;
                return l;
            });
        State s = fp.system.realizeTopology();
        fp.system.realize(s, Stage::Model);
        fp.frame.setQToFitRotation(
            s, Rotation(BodyRotationSequence, 0.4, XAxis, -0.8, YAxis, 1.9, ZAxis));
        fp.frame.setQToFitTranslation(s, Vec3(0.1, -0.2, 0.3));
        if (fid != Fidelity::Rigid) deform(*fp.plate, s, 0.05 * massScale(*model));
        fp.system.realize(s, Stage::Velocity);
        const Vector g = generalizedForces(fp.system, fp.matter, fp.forces.getForce(fi), s);
        const int nm = fp.plate->getNumModes();
        double err = 0, scale = 0;
        for (int j = 0; j < s.getNU(); ++j) {
            State sj = s;
            sj.updU() = 0;
            sj.updU()[j] = 1;
            fp.system.realize(sj, Stage::Velocity);
            const Vec3 v = fp.plate->findPointVelocityInGround(sj, x, y);
            const Vector etad = fp.plate->getModalRates(sj);
            double wxd = 0, wyd = 0;
            for (int i = 0; i < nm; ++i) {
                const flexfold::FieldValue f = model->evalMode(i, x, y);
                wxd += f.wx * etad[i];
                wyd += f.wy * etad[i];
            }
            const Vec3 w = fp.frame.getBodyAngularVelocity(sj) +
                           fp.frame.getBodyRotation(sj) * Vec3(wyd, -wxd, 0);
            const double expect = dot(P_G, v) + dot(M_G, w);
            err = std::max(err, std::abs(g[j] - expect));
            scale = std::max(scale, std::abs(expect));
        }
        std::printf("%-9s: %d generalized forces, max |g - virtual work| = %.2g (largest %.3g)\n",
                    flexfold::toString(fid), s.getNU(), err, scale);
        EXPECT_LT(err, 1e-13 * scale) << flexfold::toString(fid);
    }
}

// The load function is told the point's kinematics: they equal the plate's
// own point queries, and the normal is that of the slopes.
TEST(PlatePointLoad, LoadFunctionSeesThePointKinematics) {
    auto model = makePlate(0.2, 0.4, 0.3, 4, 3);
    const double x = 0.2, y = 0.05;
    for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear}) {
        HingedPlate hp(model, options(fid, 4), 0);
        PlatePointKinematics seen;
        double seenTime = -1;
        const FlexiblePlate::Point pt = hp.plate->makePoint(x, y);
        hp.plate->addPointLoad(pt, [&](const State& s, const PlatePointKinematics& k) {
            seen = k;
            seenTime = s.getTime();
            return PlatePointLoad();
        });
        State s = hp.system.realizeTopology();
        hp.system.realize(s, Stage::Model);
        s.updTime() = 0.125;
        hp.hinge.setAngle(s, -0.4);
        hp.hinge.setRate(s, 2.0);
        deform(*hp.plate, s, 0.05 * massScale(*model));
        hp.system.realize(s, Stage::Dynamics);
        EXPECT_EQ(seenTime, 0.125);
        EXPECT_LT((seen.p_GP - hp.plate->findPointLocationInGround(s, pt)).norm(), 1e-15);
        EXPECT_LT((seen.p_FP - hp.plate->findPointLocationInFrame(s, pt)).norm(), 1e-15);
        EXPECT_LT((seen.v_GP - hp.plate->findPointVelocityInGround(s, pt)).norm(), 1e-14);
        const Vector eta = hp.plate->getModalAmplitudes(s);
        const Vector etad = hp.plate->getModalRates(s);
        double wx = 0, wy = 0, wxd = 0, wyd = 0;
        for (int i = 0; i < 4; ++i) {
            const flexfold::FieldValue f = model->evalMode(i, x, y);
            wx += f.wx * eta[i];
            wy += f.wy * eta[i];
            wxd += f.wx * etad[i];
            wyd += f.wy * etad[i];
        }
        const Rotation& R = hp.hinge.getBodyRotation(s);
        EXPECT_LT((seen.n_G - R * UnitVec3(-wx, -wy, 1)).norm(), 1e-15);
        EXPECT_GT(std::abs(wx), 1e-3);
        EXPECT_LT(
            (seen.w_GP - (hp.hinge.getBodyAngularVelocity(s) + R * Vec3(wyd, -wxd, 0))).norm(),
            1e-14);
        EXPECT_LT((~seen.R_GF * R).convertRotationToAngleAxis()[0], 1e-15);
    }
}

// ------------------------------------------------------------- springs ----

// The spring's potential energy equals ½k(|d| − L0)² by hand from the
// plate's point location and the station, and a load's own energy function
// is what the force element reports.
TEST(PlatePointSpring, PotentialEnergyIsHalfKStretchSquared) {
    auto model = makePlate(0.2, 0.4, 0.3, 4, 3);
    for (Fidelity fid : kFidelities) {
        const int n = fid == Fidelity::Rigid ? 1 : 4;
        FreePlate fp(model, options(fid, n), MassProperties(1, Vec3(0), Inertia(0.1)));
        MobilizedBody::Free other(fp.matter.Ground(), Transform(Vec3(0.5, 0, 0)),
                                  Body::Rigid(MassProperties(1, Vec3(0), Inertia(0.1))),
                                  Transform());
        const Vec3 station(0.02, -0.03, 0.05);
        const double k = 40, L0 = 0.1, k2 = 7;
        const ForceIndex f1 = fp.plate->addPointSpring(0.2, 0.3, other, station, k, L0, 0.5);
        const ForceIndex f2 =
            fp.plate->addPointSpring(0.1, 0.1, fp.matter.Ground(), Vec3(0.1, 0.1, 0.2), k2, 0.0);
        const ForceIndex f3 = fp.plate->addPointLoad(
            0.05, 0.35, [](const State&, const PlatePointKinematics&) { return PlatePointLoad(); },
            [](const State&, const PlatePointKinematics& kin) { return 2.0 * kin.p_GP[2]; });
        State s = fp.system.realizeTopology();
        fp.system.realize(s, Stage::Model);
        fp.frame.setQToFitRotation(s, Rotation(0.3, UnitVec3(1, 2, 3)));
        fp.frame.setQToFitTranslation(s, Vec3(0.05, 0.02, -0.1));
        other.setQToFitRotation(s, Rotation(-0.7, UnitVec3(0, 1, 1)));
        if (fid != Fidelity::Rigid) deform(*fp.plate, s, 0.05 * massScale(*model));
        fp.system.realize(s, Stage::Position);  // energies need positions only
        const Vec3 d1 = other.findStationLocationInGround(s, station) -
                        fp.plate->findPointLocationInGround(s, 0.2, 0.3);
        const Vec3 d2 = Vec3(0.1, 0.1, 0.2) - fp.plate->findPointLocationInGround(s, 0.1, 0.1);
        const double e1 = 0.5 * k * std::pow(d1.norm() - L0, 2), e2 = 0.5 * k2 * d2.normSqr();
        const double e3 = 2.0 * fp.plate->findPointLocationInGround(s, 0.05, 0.35)[2];
        const auto energy = [&](ForceIndex i) {
            return fp.forces.getForce(i).calcPotentialEnergyContribution(s);
        };
        std::printf(
            "%-9s: spring energies %.9g J, %.9g J (by hand %.9g, %.9g); load energy %.6g "
            "(%.6g)\n",
            flexfold::toString(fid), energy(f1), energy(f2), e1, e2, energy(f3), e3);
        EXPECT_NEAR(energy(f1), e1, 1e-15 * std::max(1.0, e1));
        EXPECT_NEAR(energy(f2), e2, 1e-15 * std::max(1.0, e2));
        EXPECT_NEAR(energy(f3), e3, 1e-15);
        EXPECT_GT(e1, 1e-3);
        // The system's potential energy includes them.
        fp.system.realize(s, Stage::Dynamics);
        double strain = fp.plate->calcStrainEnergy(s);
        EXPECT_NEAR(fp.system.calcPotentialEnergy(s), e1 + e2 + e3 + strain, 1e-13);
    }
}

// Zero rest length: the vector form k d, defined at zero length too; a
// positive rest length at zero length has no direction and is refused at
// realization.
TEST(PlatePointSpring, ZeroRestLengthWorksAtZeroLength) {
    auto model = makePlate(0.2, 0.4, 0.3, 4, 3);
    HingedPlate hp(model, options(Fidelity::Nonlinear, 4), 0);
    // The station is the undeformed plate point at hinge angle 0 (F = G).
    const ForceIndex fi =
        hp.plate->addPointSpring(0.2, 0.3, hp.matter.Ground(), Vec3(0.2, 0.3, 0), 50, 0, 2);
    State s = hp.system.realizeTopology();
    hp.system.realize(s, Stage::Velocity);
    hp.hinge.setRate(s, 0.5);  // ḋ ≠ 0 at d = 0
    hp.system.realize(s, Stage::Acceleration);
    const Vector g0 = generalizedForces(hp.system, hp.matter, hp.forces.getForce(fi), s);
    for (int i = 0; i < g0.size(); ++i) EXPECT_TRUE(std::isfinite(g0[i])) << i;
    EXPECT_EQ(g0.normInf(), 0.0);
    EXPECT_EQ(hp.forces.getForce(fi).calcPotentialEnergyContribution(s), 0.0);
    // Away from zero: the force is k d (along d), energy ½k|d|².
    hp.hinge.setAngle(s, 0.01);
    hp.system.realize(s, Stage::Velocity);
    const Vec3 d = Vec3(0.2, 0.3, 0) - hp.plate->findPointLocationInGround(s, 0.2, 0.3);
    EXPECT_NEAR(hp.forces.getForce(fi).calcPotentialEnergyContribution(s), 25 * d.normSqr(), 1e-16);

    HingedPlate bad(model, options(Fidelity::Linear, 4), 0);
    bad.plate->addPointSpring(0.2, 0.3, bad.matter.Ground(), Vec3(0.2, 0.3, 0), 50, 0.1);
    State sb = bad.system.realizeTopology();
    sb.updTime() = 0.5;
    EXPECT_THAT([&] { bad.system.realize(sb, Stage::Dynamics); },
                testing::ThrowsMessage<std::runtime_error>(
                    testing::AllOf(HasSubstr("plate point (0.2, 0.3) m"), HasSubstr("length 0"),
                                   HasSubstr("t = 0.5 s"), HasSubstr("rest length 0"))));
}

namespace {
// A plate (0.2 m x 0.4 m, 2 mm, 4 nonlinear modes, first mode 20 Hz)
// clamped to a 1 kg body on a Free mobilizer, under gravity. The body hangs
// from Ground on Simbody's own TwoPointLinearSpring; the plate spring-damper
// pulls the plate tip towards a Ground station (so the plate carries its
// force, not the body's weight, and stays within its theory: tip deflection
// about 1 % of the span).
struct SwingingFreePlate {
    std::shared_ptr<const PlateModel> model = makePlate(0.2, 0.4, 0.3, 4, 3);
    FreePlate fp{model, options(Fidelity::Nonlinear, 4),
                 MassProperties(1.0, Vec3(0), Inertia(0.004, 0.003, 0.006))};
    const Vec3 station{0.3, 0.25, 0.3};
    const double k = 8, L0 = 0.25;
    FlexiblePlate::Point tip = fp.plate->makePoint(0.2, 0.2);
    double c;
    Measure::Integrate dissipated;
    explicit SwingingFreePlate(double damping) : c(damping) {
        Force::UniformGravity(fp.forces, fp.matter, Vec3(0, 0, -9.81));
        Force::TwoPointLinearSpring(fp.forces, fp.matter.Ground(), Vec3(0, 0, 0.5), fp.frame,
                                    Vec3(0), 100.0, 0.3);
        fp.plate->addPointSpring(tip, fp.matter.Ground(), station, k, L0, c);
        if (c > 0)
            dissipated = Measure::Integrate(
                fp.forces, DamperPower(fp.forces, *fp.plate, tip, fp.matter.Ground(), station, c),
                Measure::Constant(fp.forces, 0.0));
    }
    State initialState() {
        State s = fp.system.realizeTopology();
        fp.system.realize(s, Stage::Model);
        fp.frame.setQToFitTranslation(s, Vec3(0.03, -0.02, 0.1));
        fp.frame.setQToFitRotation(s, Rotation(0.2, UnitVec3(1, -1, 0.5)));
        fp.frame.setUToFitAngularVelocity(s, Vec3(0.3, -0.5, 0.8));
        fp.frame.setUToFitLinearVelocity(s, Vec3(0.1, 0.2, -0.3));
        Vector eta(4, 0.0);
        eta[0] = 0.002 * massScale(*model);
        eta[2] = -0.5 * eta[0];
        fp.plate->setModalAmplitudes(s, eta);
        return s;
    }
    double springEnergy(const State& s) const {
        const double len = (station - fp.plate->findPointLocationInGround(s, tip)).norm();
        return 0.5 * k * (len - L0) * (len - L0);
    }
};
}  // namespace

TEST(PlatePointSpring, EnergyIsConservedOnAFreeFloatingPlate) {
    SwingingFreePlate sw(0.0);
    RungeKuttaMersonIntegrator integ(sw.fp.system);
    integ.setAccuracy(1e-9);
    integ.setConstraintTolerance(1e-11);
    integ.initialize(sw.initialState());
    const double E0 = sw.fp.system.calcEnergy(integ.getState());
    const double T1 = 1 / sw.model->getNaturalFrequency_Hz(0);
    const int periods = 40;
    double maxDrift = 0, maxKE = 0, maxSpring = 0, maxW = 0;
    for (int k = 1; k <= 4 * periods; ++k) {
        advanceTo(integ, 0.25 * k * T1);
        const State& s = integ.getState();
        maxDrift = std::max(maxDrift, std::abs(sw.fp.system.calcEnergy(s) - E0));
        maxKE = std::max(maxKE, sw.fp.system.calcKineticEnergy(s));
        maxSpring = std::max(maxSpring, sw.springEnergy(s));
        maxW = std::max(maxW, std::abs(sw.fp.plate->calcDeflection(s, sw.tip)));
    }
    std::printf(
        "free-floating plate on a spring, %d plate periods (%.3g s, %d steps): "
        "max |E - E0| = %.3g J = %.3g of the largest kinetic energy %.4g J "
        "(largest plate-spring energy %.4g J, tip deflection %.3g mm)\n",
        periods, integ.getTime(), integ.getNumStepsTaken(), maxDrift, maxDrift / maxKE, maxKE,
        maxSpring, 1e3 * maxW);
    EXPECT_GT(maxSpring, 0.1 * maxKE);  // the plate spring took part
    // Measured 1.9e-9 at accuracy 1e-9.
    EXPECT_LT(maxDrift / maxKE, 1e-8);
}

TEST(PlatePointSpring, DampedEnergyLossIsTheDissipatedWork) {
    SwingingFreePlate sw(0.8);
    RungeKuttaMersonIntegrator integ(sw.fp.system);
    integ.setAccuracy(1e-9);
    integ.setConstraintTolerance(1e-11);
    integ.initialize(sw.initialState());
    const double E0 = sw.fp.system.calcEnergy(integ.getState());
    const double T1 = 1 / sw.model->getNaturalFrequency_Hz(0);
    double Eprev = E0, maxRise = 0, maxErr = 0, loss = 0;
    for (int k = 1; k <= 4 * 40; ++k) {
        advanceTo(integ, 0.25 * k * T1);
        const State& s = integ.getState();
        sw.fp.system.realize(s, Stage::Acceleration);
        const double E = sw.fp.system.calcEnergy(s);
        maxRise = std::max(maxRise, E - Eprev);
        Eprev = E;
        loss = E0 - E;
        maxErr = std::max(maxErr, std::abs(loss - sw.dissipated.getValue(s)));
    }
    std::printf(
        "damped: energy lost %.6g J over %.3g s, |loss - integral of c (d'.e)^2| max "
        "%.3g J (%.3g of the loss), largest rise between samples %.3g J\n",
        loss, integ.getTime(), maxErr, maxErr / loss, maxRise);
    EXPECT_GT(loss, 1e-3);
    // Monotonic to the integrator's error (the undamped drift is ~1e-9 J);
    // the balance measured 8e-10 of the loss at accuracy 1e-9.
    EXPECT_LE(maxRise, 1e-9);
    EXPECT_LT(maxErr, 1e-8 * loss);
}

// A plate on a Free body and a second Free body joined by the
// spring-damper, no gravity: linear and angular momentum are conserved.
TEST(PlatePointSpring, MomentumIsConservedBetweenTwoFreeBodies) {
    auto model = makePlate(0.4, 0.4, 0.3, 4, 3, 0.001);
    FreePlate fp(model, options(Fidelity::Nonlinear, 4),
                 MassProperties(2.0, Vec3(0), Inertia(0.02, 0.01, 0.025)));
    MobilizedBody::Free other(
        fp.matter.Ground(), Transform(Vec3(0.6, 0.2, 0.1)),
        Body::Rigid(MassProperties(1.0, Vec3(0.01, 0, 0), Inertia(0.004, 0.006, 0.005))),
        Transform());
    fp.plate->addPointSpring(0.4, 0.2, other, Vec3(-0.05, 0.02, 0), 80.0, 0.1, 0.3);
    State s = fp.system.realizeTopology();
    fp.system.realize(s, Stage::Model);
    Vector eta(4, 0.0);
    eta[0] = 0.02 * massScale(*model);
    eta[1] = 0.4 * eta[0];
    fp.plate->setModalAmplitudes(s, eta);
    fp.frame.setUToFitAngularVelocity(s, Vec3(0.7, -1.1, 2.3));
    fp.frame.setUToFitLinearVelocity(s, Vec3(0.1, 0.2, -0.3));
    other.setUToFitAngularVelocity(s, Vec3(-2, 1, 0.5));
    other.setUToFitLinearVelocity(s, Vec3(-0.4, 0.3, 0.6));
    RungeKuttaMersonIntegrator integ(fp.system);
    integ.setAccuracy(1e-10);
    integ.setConstraintTolerance(1e-12);
    integ.initialize(s);
    fp.system.realize(integ.getState(), Stage::Velocity);
    const SpatialVec P0 = fp.matter.calcSystemMomentumAboutGroundOrigin(integ.getState());
    double errL = 0, errA = 0, maxStretch = 0;
    for (int k = 1; k <= 20; ++k) {
        advanceTo(integ, 0.1 * k);
        const State& sk = integ.getState();
        fp.system.realize(sk, Stage::Velocity);
        const SpatialVec P = fp.matter.calcSystemMomentumAboutGroundOrigin(sk);
        errA = std::max(errA, (P[0] - P0[0]).norm() / P0[0].norm());
        errL = std::max(errL, (P[1] - P0[1]).norm() / P0[1].norm());
        const double len = (other.findStationLocationInGround(sk, Vec3(-0.05, 0.02, 0)) -
                            fp.plate->findPointLocationInGround(sk, 0.4, 0.2))
                               .norm();
        maxStretch = std::max(maxStretch, std::abs(len - 0.1));
    }
    std::printf(
        "two free bodies on a spring-damper, 2 s (%d steps): relative momentum change "
        "linear %.3g, angular %.3g; largest stretch %.3g m\n",
        integ.getNumStepsTaken(), errL, errA, maxStretch);
    EXPECT_GT(maxStretch, 0.05);  // the spring worked
    // Measured 2e-10 and 9e-11 at accuracy 1e-10.
    EXPECT_LT(errL, 1e-9);
    EXPECT_LT(errA, 1e-9);
}

// ------------------------------------------------ cantilever closed forms ----

namespace {
// A ν = 0 strip with one chordwise function is an Euler-Bernoulli beam, EI =
// D c; the polynomial basis s² P_i(2s − 1) of degree ≤ 7 in x contains the
// exact static shapes under tip loads (cubic, quadratic), so the Ritz
// truncation error is zero for them: what remains is round-off and the
// settle's residual. The clamped-free beam-function basis does not (its
// functions all have w'' = 0 at the tip; a tip moment needs w'' = M/EI),
// which shows what a truncation error looks like.
constexpr double kL = 0.5, kC = 0.05;

std::shared_ptr<const PlateModel> strip(
    flexfold::BasisKind basis = flexfold::BasisKind::Polynomial) {
    return makePlate(kL, kC, 0.0, 6, 1, 0.002, basis);
}
double stripEI(const PlateModel& m) {
    return m.getMaterial().flexuralRigidity() * kC;
}

// Settles the strip (heavily damped) and returns the state.
State settle(ClampedStrip& cs) {
    State s = cs.system.realizeTopology();
    RungeKuttaMersonIntegrator integ(cs.system);
    integ.setAccuracy(1e-10);
    integ.setConstraintTolerance(1e-12);
    integ.initialize(s);
    const double w1 = cs.plate->getPlateModel().getNaturalFrequency_rad_s(0);
    advanceTo(integ, 40 / w1);
    State out = integ.getState();
    cs.system.realize(out, Stage::Acceleration);
    return out;
}

double tipSlope(const FlexiblePlate& plate, const State& s) {
    const Vector eta = plate.getModalAmplitudes(s);
    double wx = 0;
    for (int i = 0; i < eta.size(); ++i)
        wx += plate.getPlateModel().evalMode(i, kL, 0.5 * kC).wx * eta[i];
    return wx;
}
}  // namespace

// δ = P / (3EI/L³ + k) for a tip force P and a tip spring k to Ground (rest
// length 0 with the station at the undeformed tip, or rest length L0 with
// the station L0 above it).
TEST(PlatePointSpring, CantileverWithATipSpringDeflectsByTheClosedForm) {
    auto model = strip();
    const double EI = stripEI(*model), kb = 3 * EI / std::pow(kL, 3);
    const double k = kb, P = 0.02;  // the spring as stiff as the beam: δ halves
    const double expect = P / (kb + k);
    for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear})
        for (double L0 : {0.0, 0.1}) {
            ClampedStrip cs(model, options(fid, 6, 1.0));
            const FlexiblePlate::Point tip = cs.plate->makePoint(kL, 0.5 * kC);
            cs.plate->addPointLoad(tip, [P](const State&, const PlatePointKinematics&) {
                PlatePointLoad l;
                l.force_G = Vec3(0, 0, P);
                return l;
            });
            cs.plate->addPointSpring(tip, cs.matter.Ground(), Vec3(kL, 0.5 * kC, L0), k, L0);
            const State s = settle(cs);
            const double w = cs.plate->calcDeflection(s, tip);
            const double err = std::abs(w / expect - 1);
            // The same by the static equilibrium solver, from the undeformed strip.
            State s0 = cs.system.getDefaultState();
            cs.system.realize(s0, Stage::Model);
            flexfold::solveStaticEquilibrium(cs.system, s0);
            const double errStatic = std::abs(cs.plate->calcDeflection(s0, tip) / expect - 1);
            std::printf("  static equilibrium solver: relative error %.2g\n", errStatic);
            EXPECT_LT(errStatic, fid == Fidelity::Linear ? 1e-8 : 1e-5) << flexfold::toString(fid);
            std::printf(
                "%-9s L0 = %.1f m: tip deflection %.9g mm, closed form %.9g mm "
                "(relative error %.2g; without the spring it would be %.4g mm)\n",
                flexfold::toString(fid), L0, 1e3 * w, 1e3 * expect, err, 1e3 * P / kb);
            // Linear: exact to the settle's residual. Nonlinear: the tip's
            // in-plane shortening (order δ²/L) lets the spring pull it back
            // outward, stiffening the plate through the foreshortening by
            // a relative amount of order (δ/L)² (measured 2e-6 for L0 = 0).
            EXPECT_LT(err, fid == Fidelity::Linear ? 1e-8 : 1e-5) << flexfold::toString(fid);
        }
}

// A tip moment M: tip slope M L / EI and deflection M L² / (2 EI).
TEST(PlatePointLoad, CantileverUnderATipMomentBendsByTheClosedForm) {
    for (auto basis : {flexfold::BasisKind::Polynomial, flexfold::BasisKind::BeamFunctions}) {
        auto model = strip(basis);
        const double EI = stripEI(*model), M = 2.5e-3;
        ClampedStrip cs(model, options(Fidelity::Linear, 6, 1.0));
        // About −y (in F = G): positive dw/dx at the tip.
        cs.plate->addPointLoad(kL, 0.5 * kC, [M](const State&, const PlatePointKinematics&) {
            PlatePointLoad l;
            l.moment_G = Vec3(0, -M, 0);
            return l;
        });
        const State s = settle(cs);
        const double slope = tipSlope(*cs.plate, s), w = cs.plate->calcDeflection(s, kL, 0.5 * kC);
        const double eSlope = std::abs(slope / (M * kL / EI) - 1);
        const double eW = std::abs(w / (M * kL * kL / (2 * EI)) - 1);
        std::printf(
            "%-10s basis, 6 modes: tip slope %.9g (ML/EI %.9g, error %.2g), deflection "
            "%.9g mm (ML^2/2EI %.9g mm, error %.2g)\n",
            flexfold::toString(basis), slope, M * kL / EI, eSlope, 1e3 * w,
            1e3 * M * kL * kL / (2 * EI), eW);
        if (basis == flexfold::BasisKind::Polynomial) {
            EXPECT_LT(eSlope, 1e-8);
            EXPECT_LT(eW, 1e-8);
        } else {
            // Truncation: the beam functions converge slowly for a tip moment.
            EXPECT_LT(eSlope, 0.1);
            EXPECT_LT(eW, 0.05);
        }
    }
}

// ---------------------------------------------------------- bad input ----

TEST(PlatePointLoad, BadInputIsRefusedClearly) {
    auto model = makePlate(0.2, 0.4, 0.3, 4, 3);
    HingedPlate hp(model, options(Fidelity::Nonlinear, 4), 0);
    FlexiblePlate& plate = *hp.plate;
    const auto noLoad = [](const State&, const PlatePointKinematics&) { return PlatePointLoad(); };
    const MobilizedBody& ground = hp.matter.Ground();
    using testing::ThrowsMessage;
    EXPECT_THAT([&] { plate.addPointLoad(0.3, 0.1, noLoad); },
                ThrowsMessage<std::invalid_argument>(AllOf(
                    HasSubstr("addPointLoad"), HasSubstr("(0.300000, 0.100000) m is outside the "
                                                         "planform"))));
    EXPECT_THAT([&] { plate.addPointLoad(0.1, 0.1, flexfold::PointLoadFunction()); },
                ThrowsMessage<std::invalid_argument>(HasSubstr("the load function is empty")));
    {
        HingedPlate other(model, options(Fidelity::Linear, 4), 0);
        const FlexiblePlate::Point foreign = other.plate->makePoint(0.1, 0.1);
        EXPECT_THAT([&] { plate.addPointLoad(foreign, noLoad); },
                    ThrowsMessage<std::invalid_argument>(HasSubstr("made by another plate")));
        EXPECT_THAT([&] { plate.addPointSpring(foreign, ground, Vec3(0), 1, 0); },
                    ThrowsMessage<std::invalid_argument>(HasSubstr("made by another plate")));
        EXPECT_THAT([&] { plate.addPointSpring(0.1, 0.1, other.hinge, Vec3(0), 1, 0); },
                    ThrowsMessage<std::invalid_argument>(HasSubstr("another System")));
    }
    EXPECT_THAT([&] { plate.addPointSpring(0.1, -0.1, ground, Vec3(0), 1, 0); },
                ThrowsMessage<std::invalid_argument>(HasSubstr("outside the planform")));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_THAT([&] { plate.addPointSpring(0.1, 0.1, ground, Vec3(0), nan, 0); },
                ThrowsMessage<std::invalid_argument>(
                    AllOf(HasSubstr("stiffness = nan N/m"), HasSubstr("finite and >= 0"))));
    EXPECT_THAT([&] { plate.addPointSpring(0.1, 0.1, ground, Vec3(0), inf, 0); },
                ThrowsMessage<std::invalid_argument>(HasSubstr("stiffness = inf N/m")));
    EXPECT_THAT([&] { plate.addPointSpring(0.1, 0.1, ground, Vec3(0), -2, 0); },
                ThrowsMessage<std::invalid_argument>(HasSubstr("stiffness = -2.000000 N/m")));
    EXPECT_THAT([&] { plate.addPointSpring(0.1, 0.1, ground, Vec3(0), 1, -0.1); },
                ThrowsMessage<std::invalid_argument>(HasSubstr("rest length = -0.100000 m")));
    EXPECT_THAT([&] { plate.addPointSpring(0.1, 0.1, ground, Vec3(0), 1, 0, -1); },
                ThrowsMessage<std::invalid_argument>(
                    AllOf(HasSubstr("damping = -1.000000 N s/m"), HasSubstr("finite and >= 0"))));
    EXPECT_THAT([&] { plate.addPointSpring(0.1, 0.1, ground, Vec3(0, nan, 0), 1, 0); },
                ThrowsMessage<std::invalid_argument>(HasSubstr("station_B = (0.000000, nan")));
    MobilizedBody::Pin loose;  // not in any subsystem
    EXPECT_THAT([&] { plate.addPointSpring(0.1, 0.1, loose, Vec3(0), 1, 0); },
                ThrowsMessage<std::invalid_argument>(HasSubstr("not part of a matter subsystem")));

    // A load whose value is not finite: refused at realization, naming the
    // point and the time.
    plate.addPointLoad(0.15, 0.25, [](const State& s, const PlatePointKinematics&) {
        PlatePointLoad l;
        l.force_G = Vec3(0, 0, s.getTime() > 0.2 ? 1 / (s.getTime() - s.getTime()) : 1.0);
        return l;
    });
    plate.addPointLoad(0.05, 0.05, noLoad, [](const State& s, const PlatePointKinematics&) {
        return s.getTime() > 0.2 ? std::numeric_limits<double>::quiet_NaN() : 0.0;
    });
    State s = hp.system.realizeTopology();
    hp.system.realize(s, Stage::Acceleration);  // fine at t = 0
    s.updTime() = 0.25;
    EXPECT_THAT([&] { hp.system.realize(s, Stage::Dynamics); },
                ThrowsMessage<std::runtime_error>(
                    AllOf(HasSubstr("plate point (0.15, 0.25) m"), HasSubstr("non-finite load"),
                          HasSubstr("t = 0.25 s"), HasSubstr("force (0, 0, inf) N"))));
    EXPECT_THAT([&] { hp.system.calcPotentialEnergy(s); },
                ThrowsMessage<std::runtime_error>(
                    AllOf(HasSubstr("potential-energy function at plate point (0.05, 0.05) m"),
                          HasSubstr("t = 0.25 s"))));

    // Late calls: the topology is realized; each is refused at the call.
    const auto late =
        ThrowsMessage<std::logic_error>(AllOf(HasSubstr("topology has already been realized"),
                                              HasSubstr("before calling realizeTopology()")));
    EXPECT_THAT([&] { plate.addPointLoad(0.1, 0.1, noLoad); }, late);
    EXPECT_THAT([&] { plate.addPointLoad(plate.makePoint(0.1, 0.1), noLoad); }, late);
    EXPECT_THAT([&] { plate.addPointSpring(0.1, 0.1, ground, Vec3(0), 1, 0); }, late);
    EXPECT_THAT(
        [&] { plate.addPointForce(0.1, 0.1, Vec3(0, 0, 1), false, [](double) { return 1.0; }); },
        late);
    EXPECT_TRUE(hp.system.systemTopologyHasBeenRealized());  // nothing was added
}

}  // namespace flexfold_test
