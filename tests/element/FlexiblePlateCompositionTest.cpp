// Composing a FlexiblePlate into a model not built for it: the plate frame
// placed on a body by X_BF, the plate's own coordinates, the validity
// monitor, the rigid fidelity's surface and Simbody decorations.
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/Linearization.h"
#include "flexfold/element/PlateDecorations.h"
#include "flexfold/element/PlateValidity.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

namespace {

using namespace SimTK;
using flexfold::Fidelity;
using flexfold::FlexiblePlate;
using flexfold::FlexiblePlateOptions;
using flexfold::PlateModel;
using flexfold::PlateValidity;
using flexfold::PlateValidityMonitor;
using flexfold::PlateValidityVerdict;
using testing::HasSubstr;

std::shared_ptr<const PlateModel> makePlate(double span, double chord, double leSweep = 0,
                                            double teSweep = 0) {
    flexfold::Planform pf = flexfold::Planform::rectangle(span, chord);
    pf.leadingEdgeSweep_rad = leSweep;
    pf.trailingEdgeSweep_rad = teSweep;
    flexfold::PlateModelOptions opt;
    opt.spanwiseFunctions = 5;
    opt.chordwiseFunctions = 3;
    return std::make_shared<PlateModel>(pf, flexfold::Material(), opt);
}

FlexiblePlateOptions options(Fidelity f, int n) {
    FlexiblePlateOptions o;
    o.fidelity = f;
    o.numModes = n;
    return o;
}

const Transform kX_BF(Rotation(BodyRotationSequence, 0.3, XAxis, -0.5, YAxis, 0.8, ZAxis),
                      Vec3(0.05, -0.1, -0.4));

// A rigid link on a Pin about Ground's x axis with a torsional spring, the
// plate on the link at kX_BF: either given X_BF directly, or (the second
// formulation) on a massless Weld body placed at X_BF on the link.
struct LinkWithPlate {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Pin link;
    std::unique_ptr<FlexiblePlate> plate;
    LinkWithPlate(std::shared_ptr<const PlateModel> model, Fidelity f, bool viaWeld,
                  double gravity) {
        const Rotation R_x(UnitVec3(1, 0, 0), ZAxis);  // the Pin turns about its frames' z
        link = MobilizedBody::Pin(
            matter.Ground(), Transform(R_x),
            Body::Rigid(
                MassProperties(1.5, Vec3(0, 0, -0.2),
                               UnitInertia(0.02, 0.03, 0.01).shiftFromCentroid(Vec3(0, 0, -0.2)))),
            Transform(R_x));
        Force::MobilityLinearSpring(forces, link, 0, 4.0, 0);
        if (gravity != 0) Force::UniformGravity(forces, matter, Vec3(0, 0, -gravity));
        if (viaWeld) {
            MobilizedBody::Weld mount(
                link, kX_BF, Body::Rigid(MassProperties(0, Vec3(0), Inertia(0))), Transform());
            plate = std::make_unique<FlexiblePlate>(forces, mount, model, options(f, 4));
        } else {
            plate = std::make_unique<FlexiblePlate>(forces, link, kX_BF, model, options(f, 4));
        }
    }
    State initial(double rate) {
        State s = system.realizeTopology();
        system.realize(s, Stage::Model);
        const PlateModel& m = plate->getPlateModel();
        const double scale = std::sqrt(m.getMass_kg()) * m.getPlanform().span_m;
        Vector eta(4, 0.0);
        eta[0] = 0.02 * scale;
        eta[1] = -0.01 * scale;
        eta[3] = 0.004 * scale;
        plate->setModalAmplitudes(s, eta);
        link.setRate(s, rate);
        system.realize(s, Stage::Velocity);
        return s;
    }
};

}  // namespace

TEST(PlatePlacement, FrameOnBodyMatchesAWeldedMountBody) {
    auto model = makePlate(0.3, 0.2, 20 * Pi / 180, 0);
    for (Fidelity f : {Fidelity::Linear, Fidelity::Nonlinear}) {
        SCOPED_TRACE(flexfold::toString(f));
        // Frequencies about rest, no gravity (hinge spring + plate).
        std::vector<double> freq[2];
        for (int weld = 0; weld < 2; ++weld) {
            LinkWithPlate m(model, f, weld == 1, 0);
            const State s = m.initial(0);
            State rest = s;
            m.plate->setUndeformed(rest);
            m.system.realize(rest, Stage::Velocity);
            freq[weld] = flexfold::linearize(m.system, rest, {m.plate.get()},
                                             {{m.link.getMobilizedBodyIndex(), 0}})
                             .frequencies_Hz;
        }
        ASSERT_EQ(freq[0].size(), freq[1].size());
        for (size_t i = 0; i < freq[0].size(); ++i)
            EXPECT_NEAR(freq[0][i] / freq[1][i], 1.0, 1e-7) << "frequency " << i;

        // Motion under gravity: same hinge angle, modal amplitudes, plate
        // point and energy at t = 0 and after 0.3 s.
        LinkWithPlate a(model, f, false, 9.81), b(model, f, true, 9.81);
        State sa = a.initial(1.2), sb = b.initial(1.2);
        const PlateModel& pm = *model;
        const flexfold::Planform& pf = pm.getPlanform();
        const double L = pf.span_m, yTip = pf.leadingEdgeY(L) + 0.5 * pf.tipChord();
        EXPECT_NEAR(a.system.calcEnergy(sa), b.system.calcEnergy(sb),
                    1e-12 * std::abs(b.system.calcEnergy(sb)));
        EXPECT_LT((a.plate->findPointLocationInGround(sa, L, yTip) -
                   b.plate->findPointLocationInGround(sb, L, yTip))
                      .norm(),
                  1e-14);
        // Both frames are F: the frame query gives the same X_GF.
        EXPECT_LT((a.plate->getFrame().getBodyTransform(sa).p() -
                   b.plate->getFrame().getBodyTransform(sb).p())
                      .norm(),
                  1e-14);
        RungeKuttaMersonIntegrator ia(a.system), ib(b.system);
        for (Integrator* i : {(Integrator*)&ia, (Integrator*)&ib}) {
            i->setAccuracy(1e-10);
            i->setConstraintTolerance(1e-12);
        }
        TimeStepper ta(a.system, ia), tb(b.system, ib);
        ta.initialize(sa);
        tb.initialize(sb);
        const double E0 = a.system.calcEnergy(ia.getState());
        ta.stepTo(0.3);
        tb.stepTo(0.3);
        const State &ea = ia.getState(), &eb = ib.getState();
        EXPECT_NEAR(a.link.getAngle(ea), b.link.getAngle(eb), 1e-8);
        const Vector etaA = a.plate->getModalAmplitudes(ea), etaB = b.plate->getModalAmplitudes(eb);
        for (int i = 0; i < 4; ++i)
            EXPECT_NEAR(etaA[i], etaB[i], 1e-7 * std::abs(etaB[0])) << "eta " << i;
        EXPECT_LT((a.plate->findPointLocationInGround(ea, L, yTip) -
                   b.plate->findPointLocationInGround(eb, L, yTip))
                      .norm(),
                  1e-8);
        // Conservative: energy kept (both), and equal between the two.
        EXPECT_NEAR(a.system.calcEnergy(ea), E0, 1e-7 * std::abs(E0));
        EXPECT_NEAR(a.system.calcEnergy(ea), b.system.calcEnergy(eb), 1e-7 * std::abs(E0));
    }
}

TEST(PlatePlacement, RefusesABadFrameOnBody) {
    auto model = makePlate(0.3, 0.2);
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Weld body(matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    auto expectRefused = [&](const Transform& X, const char* what) {
        try {
            FlexiblePlate p(forces, body, X, model, options(Fidelity::Linear, 3));
            ADD_FAILURE() << "accepted " << what;
        } catch (const std::invalid_argument& e) {
            EXPECT_THAT(e.what(), HasSubstr("X_BF")) << what;
        }
    };
    expectRefused(Transform(Vec3(0, nan, 0)), "NaN position");
    expectRefused(Transform(Vec3(inf, 0, 0)), "infinite position");
    Rotation R;
    Mat33 M(1);
    M(0, 1) = nan;
    R.setRotationFromMat33TrustMe(M);
    expectRefused(Transform(R, Vec3(0)), "NaN rotation");
    R.setRotationFromMat33TrustMe(Mat33(1.1));
    expectRefused(Transform(R, Vec3(0)), "scaled rotation");
    M = Mat33(1);
    M(2, 2) = -1;
    R.setRotationFromMat33TrustMe(M);
    expectRefused(Transform(R, Vec3(0)), "reflection");
    // A proper rotation is accepted, and reported back.
    FlexiblePlate ok(forces, body, kX_BF, model, options(Fidelity::Linear, 3));
    EXPECT_LT((ok.getFrameOnBody().p() - kX_BF.p()).norm(), 1e-15);
    EXPECT_EQ(ok.getBody().getMobilizedBodyIndex(), body.getMobilizedBodyIndex());
}

// ---------------------------------------------------------- coordinates ----

namespace {
// A chain of three Ball-jointed links with a plate on the last one.
struct ChainWithPlate {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    std::vector<MobilizedBody> links;
    std::unique_ptr<FlexiblePlate> plate;
    ChainWithPlate(std::shared_ptr<const PlateModel> model, Fidelity f, int n) {
        Force::UniformGravity(forces, matter, Vec3(0, -9.81, 0));
        const Body::Rigid linkBody(MassProperties(
            1, Vec3(0, -0.25, 0), UnitInertia(0.02).shiftFromCentroid(Vec3(0, -0.25, 0))));
        MobilizedBody parent = matter.Ground();
        for (int k = 0; k < 3; ++k) {
            MobilizedBody::Ball b(parent, Transform(Vec3(0, k ? -0.5 : 0, 0)), linkBody,
                                  Transform());
            links.push_back(b);
            parent = b;
        }
        plate = std::make_unique<FlexiblePlate>(forces, links.back(), Transform(Vec3(0, -0.5, 0)),
                                                model, options(f, n));
    }
};
}  // namespace

TEST(PlateCoordinates, IndicesAreTheCarriersCoordinates) {
    auto model = makePlate(0.3, 0.2);
    for (Fidelity f : {Fidelity::Rigid, Fidelity::Linear, Fidelity::Nonlinear}) {
        SCOPED_TRACE(flexfold::toString(f));
        ChainWithPlate c(model, f, 4);
        State s = c.system.realizeTopology();
        c.system.realize(s, Stage::Model);
        // The carriers' own q and u, from Simbody (independent of the plate's bookkeeping).
        std::vector<int> q, u;
        for (MobilizedBodyIndex b : c.plate->getCarrierBodies()) {
            const MobilizedBody& mb = c.matter.getMobilizedBody(b);
            for (int i = 0; i < mb.getNumQ(s); ++i) q.push_back(mb.getFirstQIndex(s) + i);
            for (int i = 0; i < mb.getNumU(s); ++i) u.push_back(mb.getFirstUIndex(s) + i);
        }
        const int expected = f == Fidelity::Rigid ? 0 : f == Fidelity::Linear ? 4 : 4 + 6;
        EXPECT_EQ(c.plate->getNumQ(), expected);
        EXPECT_EQ(c.plate->getNumU(), expected);
        EXPECT_EQ(int(q.size()), expected);
        EXPECT_EQ(s.getNQ(), 3 * 4 + expected);  // Ball: 4 quaternion q's
        EXPECT_EQ(s.getNU(), 3 * 3 + expected);
        const auto qi = c.plate->getQIndices(s);
        const auto ui = c.plate->getUIndices(s);
        ASSERT_EQ(qi.size(), q.size());
        ASSERT_EQ(ui.size(), u.size());
        for (size_t i = 0; i < q.size(); ++i) {
            EXPECT_EQ(int(qi[i]), q[i]);
            EXPECT_EQ(int(ui[i]), u[i]);
        }
        for (int i = 0; i < s.getNQ(); ++i)
            EXPECT_EQ(c.plate->ownsQ(s, QIndex(i)), std::find(q.begin(), q.end(), i) != q.end())
                << "q " << i;
        for (int i = 0; i < s.getNU(); ++i)
            EXPECT_EQ(c.plate->ownsU(s, UIndex(i)), std::find(u.begin(), u.end(), i) != u.end())
                << "u " << i;
        EXPECT_EQ(c.plate->getFirstQIndex(s).isValid(), expected > 0);
    }
}

TEST(PlateCoordinates, RandomisingTheOtherCoordinatesKeepsThePlateAtRest) {
    auto model = makePlate(0.3, 0.2);
    ChainWithPlate c(model, Fidelity::Nonlinear, 4);
    State s = c.system.realizeTopology();
    c.system.realize(s, Stage::Model);
    const PlateValidityMonitor monitor(*c.plate);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(-1, 1);
    for (int i = 0; i < s.getNQ(); ++i)
        if (!c.plate->ownsQ(s, QIndex(i))) s.updQ()[i] = U(rng);
    for (int i = 0; i < s.getNU(); ++i)
        if (!c.plate->ownsU(s, UIndex(i))) s.updU()[i] = U(rng);
    c.system.realize(s, Stage::Velocity);
    const Vector eta = c.plate->getModalAmplitudes(s), etad = c.plate->getModalRates(s);
    for (int i = 0; i < eta.size(); ++i) {
        EXPECT_EQ(eta[i], 0.0);
        EXPECT_EQ(etad[i], 0.0);
    }
    EXPECT_EQ(c.plate->calcStrainEnergy(s), 0.0);
    EXPECT_EQ(c.plate->calcConstraintError(s), 0.0);
    const PlateValidity v = monitor.check(s);
    EXPECT_EQ(v.verdict, PlateValidityVerdict::Valid) << v.message;
    // The links did move: the plate's frame is somewhere else.
    EXPECT_GT(c.plate->getFrame().getBodyTransform(s).p().norm(), 1e-3);

    // Randomising every q (the plate's too) is what the monitor is for.
    State all = s;
    for (int i = 0; i < all.getNQ(); ++i) all.updQ()[i] = U(rng);
    c.system.realize(all, Stage::Position);
    // Given the check before the q were written (at the same time, at rest),
    // the jump the rates do not explain gets the hint.
    const PlateValidity bad = monitor.check(all, &v);
    EXPECT_EQ(bad.verdict, PlateValidityVerdict::Invalid) << bad.message;
    EXPECT_GT(bad.deflectionRatio, 1.0);
    EXPECT_THAT(bad.message, HasSubstr("ownsQ"));
    // setUndeformed puts it back.
    c.plate->setUndeformed(all);
    EXPECT_EQ(c.plate->calcStrainEnergy(all), 0.0);
    EXPECT_EQ(monitor.check(all).verdict, PlateValidityVerdict::Valid);
}

// ------------------------------------------------------------- validity ----

namespace {
struct WeldedPlate {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Weld base{matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1)))};
    FlexiblePlate plate;
    State s;
    WeldedPlate(std::shared_ptr<const PlateModel> model, Fidelity f, int n)
        : plate(forces, base, model, options(f, n)) {
        s = system.realizeTopology();
        system.realize(s, Stage::Model);
    }
    // Largest |w| on a fine sampling of the planform (through calcDeflection).
    double maxDeflection() const {
        const flexfold::Planform& pf = plate.getPlateModel().getPlanform();
        double m = 0;
        for (int i = 0; i <= 40; ++i)
            for (int j = 0; j <= 40; ++j) {
                double x, y;
                pf.mapToPlane(i / 40.0, j / 40.0, x, y);
                m = std::max(m, std::abs(plate.calcDeflection(s, x, y)));
            }
        return m;
    }
    // η along mode k scaled so that max |w| = r L.
    void setMode(int k, double r) {
        Vector eta(plate.getNumModes(), 0.0);
        eta[k] = 1;
        plate.setModalAmplitudes(s, eta);
        const double w1 = maxDeflection();
        eta[k] = r * plate.getPlateModel().getPlanform().span_m / w1;
        plate.setModalAmplitudes(s, eta);
        system.realize(s, Stage::Position);
    }
};
}  // namespace

TEST(PlateValidity, VerdictFollowsTheDeflectionLimits) {
    auto model = makePlate(0.4, 0.2);
    WeldedPlate w(model, Fidelity::Nonlinear, 4);
    const PlateValidityMonitor monitor(w.plate);
    struct Case {
        double r;
        PlateValidityVerdict v;
    };
    for (const Case& c :
         {Case{0.05, PlateValidityVerdict::Valid}, Case{0.2, PlateValidityVerdict::Degraded},
          Case{0.5, PlateValidityVerdict::Invalid}}) {
        w.setMode(0, c.r);
        const PlateValidity v = monitor.check(w.s);
        EXPECT_EQ(v.verdict, c.v) << "r = " << c.r << ": " << v.message;
        EXPECT_NEAR(v.deflectionRatio, c.r, 1e-3 * c.r);
        EXPECT_NEAR(v.maxDeflection_m, c.r * 0.4, 1e-3 * c.r * 0.4);
        // First mode: its strain energy ½ ω₁² η₁² gives the same ratio.
        EXPECT_NEAR(v.energyDeflectionRatio, v.deflectionRatio, 1e-6 * c.r);
        EXPECT_NEAR(
            v.strainEnergy_J,
            0.5 * std::pow(model->getNaturalFrequency_rad_s(0) * w.plate.getModalAmplitudes(w.s)[0],
                           2),
            1e-9 * v.strainEnergy_J);
        EXPECT_NEAR(v.estimatedPeakError, 1.03 * c.r * c.r, 1e-3 * c.r * c.r);
        EXPECT_FALSE(v.message.empty());
        // The limits are the theory's accuracy, not the plate's deflection
        // limit, and a check without a previous one cannot tell that q were
        // written: no such hint.
        EXPECT_THAT(v.message, HasSubstr("not a deflection limit of the plate")) << v.message;
        EXPECT_THAT(v.message, HasSubstr("geometrically exact deflection"));
        EXPECT_THAT(v.message, ::testing::Not(HasSubstr("set directly")));
    }
    // A higher mode at the same |w| carries more energy: flagged earlier.
    w.setMode(3, 0.05);
    const PlateValidity hi = monitor.check(w.s);
    EXPECT_NEAR(hi.deflectionRatio, 0.05, 1e-3 * 0.05);
    EXPECT_GT(hi.energyDeflectionRatio, 2 * hi.deflectionRatio);
}

TEST(PlateValidity, ConstraintErrorIsFlagged) {
    auto model = makePlate(0.4, 0.2);
    WeldedPlate w(model, Fidelity::Nonlinear, 4);
    const PlateValidityMonitor monitor(w.plate);
    const double uRef = monitor.getReferenceForeshortening_m();
    // Independent: the foreshortening of the first mode at |w| = 9.8 % of the
    // span, from calcInPlaneDisplacement along the tip.
    w.setMode(0, 0.098);
    double u = 0;
    for (int j = 0; j <= 20; ++j) {
        const Vec2 U = w.plate.calcInPlaneDisplacement(w.s, 0.4, 0.2 * j / 20);
        u = std::max(u, U.norm());
    }
    EXPECT_NEAR(uRef, u, 1e-3 * u);
    w.setMode(0, 0.05);
    EXPECT_EQ(monitor.check(w.s).verdict, PlateValidityVerdict::Valid);
    // Push one in-plane carrier off its foreshortened position.
    const int k = w.plate.getMechanism().inPlaneCarriers[0];
    const MobilizedBody& c = w.matter.getMobilizedBody(w.plate.getCarrierBodies()[size_t(k)]);
    State s = w.s;
    s.updQ()[c.getFirstQIndex(s)] += 0.05 * uRef;
    w.system.realize(s, Stage::Position);
    PlateValidity v = monitor.check(s);
    EXPECT_NEAR(v.constraintError_m, 0.05 * uRef, 1e-9 * uRef);
    EXPECT_EQ(v.verdict, PlateValidityVerdict::Degraded) << v.message;
    EXPECT_THAT(v.message, HasSubstr("constraint"));
    s.updQ()[c.getFirstQIndex(s)] += 0.5 * uRef;
    w.system.realize(s, Stage::Position);
    v = monitor.check(s);
    EXPECT_EQ(v.verdict, PlateValidityVerdict::Invalid) << v.message;
}

TEST(PlateValidity, RigidIsValidAndBadLimitsAreRefused) {
    auto model = makePlate(0.4, 0.2);
    WeldedPlate w(model, Fidelity::Rigid, 4);
    const PlateValidityMonitor monitor(w.plate);
    EXPECT_EQ(monitor.check(w.s).verdict, PlateValidityVerdict::Valid);
    flexfold::PlateValidityLimits bad;
    bad.validDeflectionRatio = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(PlateValidityMonitor(w.plate, bad), std::invalid_argument);
    bad = flexfold::PlateValidityLimits();
    bad.invalidDeflectionRatio = 0.05;  // below the valid limit
    try {
        PlateValidityMonitor m(w.plate, bad);
        ADD_FAILURE() << "accepted limits out of order";
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("invalidDeflectionRatio"));
    }
    bad = flexfold::PlateValidityLimits();
    bad.invalidLinearFrequencyError = 0.005;  // below the degraded limit 0.01
    try {
        PlateValidityMonitor m(w.plate, bad);
        ADD_FAILURE() << "accepted frequency-error limits out of order";
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("invalidLinearFrequencyError = 0.005"));
    }
    try {
        monitor.classify(monitor.check(w.s), -1);
        ADD_FAILURE() << "accepted limitScale -1";
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("limitScale = -1"));
    }
    bad = flexfold::PlateValidityLimits();
    bad.degradedConstraintRatio = -1;
    EXPECT_THROW(PlateValidityMonitor(w.plate, bad), std::invalid_argument);
}

// ------------------------------------------------------ rigid and modes ----

TEST(PlateSurface, RigidFidelityGivesTheFlatPlanformOnItsFrame) {
    auto model = makePlate(0.3, 0.2, 25 * Pi / 180, -5 * Pi / 180);
    for (Fidelity f : {Fidelity::Rigid, Fidelity::Linear}) {
        MultibodySystem system;
        SimbodyMatterSubsystem matter(system);
        GeneralForceSubsystem forces(system);
        MobilizedBody::Free body(matter.Ground(),
                                 Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
        FlexiblePlate plate(forces, body, kX_BF, model, options(f, 3));
        State s = system.realizeTopology();
        body.setQToFitTransform(s, Transform(Rotation(0.4, YAxis), Vec3(1, 2, 3)));
        system.realize(s, Stage::Position);
        std::vector<Vec3> p;
        std::vector<double> w;
        ASSERT_NO_THROW(plate.calcSurfaceGrid(s, 7, 5, p, w));
        ASSERT_EQ(p.size(), 35u);
        const Transform X_GF = body.getBodyTransform(s) * kX_BF;
        for (int iv = 0; iv < 5; ++iv)
            for (int iu = 0; iu < 7; ++iu) {
                double x, y;
                model->getPlanform().mapToPlane(iu / 6.0, iv / 4.0, x, y);
                EXPECT_LT((p[size_t(iv * 7 + iu)] - X_GF * Vec3(x, y, 0)).norm(), 1e-14);
                EXPECT_EQ(w[size_t(iv * 7 + iu)], 0.0);
            }
    }
}

TEST(PlateModes, NonlinearFidelityNeedsThreeModesForAPlate) {
    auto model = makePlate(0.3, 0.2);
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Weld body(matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
    for (int n : {1, 2}) {
        try {
            FlexiblePlate p(forces, body, model, options(Fidelity::Nonlinear, n));
            ADD_FAILURE() << "nonlinear plate with " << n << " modes accepted";
        } catch (const std::invalid_argument& e) {
            EXPECT_THAT(e.what(), HasSubstr("at least 3 modes")) << n;
        }
        EXPECT_NO_THROW(FlexiblePlate(forces, body, model, options(Fidelity::Linear, n)));
    }
    EXPECT_NO_THROW(FlexiblePlate(forces, body, model, options(Fidelity::Nonlinear, 3)));
}
