// Simbody contact on a body that follows a plate point (PlatePointFrame):
// a sphere on the follower at the tip of a clamped strip, a half-space on
// Ground (Simbody's CompliantContactSubsystem, Hertz contact). The strip
// settles under gravity with its tip resting on the half-space; checked
// against what does not come from the contact code: the plate's own static
// solution with a point support at the point and height where the contact
// holds the tip (flexfold's solveStaticEquilibrium), the clamped beam whose
// tip is held at that height (Euler-Bernoulli), and Hertz's law for the
// penetration the follower's deformed location gives.
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/PlatePointFrame.h"
#include "flexfold/element/PlatePointSupport.h"
#include "flexfold/element/StaticEquilibrium.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

namespace flexfold_test {
using namespace SimTK;
using flexfold::Fidelity;
using flexfold::FlexiblePlate;
using flexfold::PlateModel;

namespace {

// A beam-like strip (w = w(x), one chordwise function, ν = 0): L = 1 m,
// EI = 100 N m², 1 kg/m; clamped at x = 0 on Ground, z up, gravity −z.
constexpr double kL = 1.0, kChord = 0.05, kEI = 100, kMassPerLength = 1, kG = 9.81;
constexpr int kModes = 8;

std::shared_ptr<const PlateModel> strip() {
    const double h = 0.002;
    flexfold::Material mat;
    mat.poissonRatio = 0;
    mat.thickness_m = h;
    mat.youngsModulus_Pa = 12 * kEI / (kChord * h * h * h);
    mat.density_kg_m3 = kMassPerLength / (kChord * h);
    flexfold::PlateModelOptions o;
    o.spanwiseFunctions = 12;
    o.chordwiseFunctions = 1;
    return std::make_shared<PlateModel>(flexfold::Planform::rectangle(kL, kChord), mat, o);
}

flexfold::FlexiblePlateOptions options(double damping) {
    flexfold::FlexiblePlateOptions o;
    o.fidelity = Fidelity::Linear;
    o.numModes = kModes;
    if (damping > 0) o.dampingRatio = {damping};
    return o;
}

struct ClampedStrip {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Weld host;
    std::unique_ptr<FlexiblePlate> plate;
    explicit ClampedStrip(double damping) {
        host = MobilizedBody::Weld(matter.Ground(), Transform(),
                                   Body::Rigid(MassProperties(0, Vec3(0), Inertia(0))), Transform());
        plate = std::make_unique<FlexiblePlate>(forces, host, strip(), options(damping));
        Force::UniformGravity(forces, matter, Vec3(0, 0, -kG));
    }
};

}  // namespace

TEST(PlatePointFrameContact, TipRestingOnAHalfSpaceCarriesTheStaticReaction) {
    const double r = 0.01;                  // sphere radius [m]
    const double E = 2e7, c = 2.0;          // contact stiffness [Pa], dissipation [s/m]
    const double yTip = 0.5 * kChord;
    ClampedStrip cs(1.0);  // modal damping ratio 1: the strip settles
    // A 10 g fitting on the follower (it must carry mass) with the sphere
    // centred on the plate point; the half-space's surface at z = −r, so the
    // sphere touches it with the plate undeformed. Hertz needs no friction.
    flexfold::PlatePointFrame tip(*cs.plate, kL, yTip,
                                  MassProperties(0.01, Vec3(0), Inertia(1e-7)));
    ContactTrackerSubsystem tracker(cs.system);
    CompliantContactSubsystem contact(cs.system, tracker);
    const ContactMaterial material(E, c, 0, 0, 0);
    tip.updBody().updBody().addContactSurface(
        Transform(), ContactSurface(ContactGeometry::Sphere(r), material));
    // The half-space's outward normal is its frame's −x: turned to +z.
    cs.matter.Ground().updBody().addContactSurface(
        Transform(Rotation(Pi / 2, YAxis), Vec3(0, 0, -r)),
        ContactSurface(ContactGeometry::HalfSpace(), material));

    State s0 = cs.system.realizeTopology();
    RungeKuttaMersonIntegrator integ(cs.system);
    integ.setAccuracy(1e-8);
    integ.setConstraintTolerance(1e-10);
    TimeStepper ts(cs.system, integ);
    ts.initialize(s0);
    ts.stepTo(1.5);
    State s = integ.getState();
    cs.system.realize(s, Stage::Dynamics);
    ASSERT_EQ(contact.getNumContactForces(s), 1);
    const ContactForce& f = contact.getContactForce(s, 0);
    // The force Simbody applies to its surface 2, in Ground: on the sphere
    // or on the half-space, the same magnitude.
    const Vec3 onSurface2 = f.getForceOnSurface2()[1];
    const double R = std::abs(onSurface2[2]);
    const Vec3 p_tip = cs.plate->findPointLocationInGround(s, kL, yTip);
    const double zTip = p_tip[2];
    const double depth = -zTip;  // the sphere's bottom at zTip − r, the plane at −r
    std::printf("[ contact ] settled: tip at z = %.6e m, contact force %.6f N, speed %.2e m/s\n",
                zTip, R, cs.plate->findPointVelocityInGround(s, kL, yTip).norm());
    ASSERT_GT(depth, 0);
    EXPECT_LT(cs.plate->findPointVelocityInGround(s, kL, yTip).norm(), 1e-7);  // at rest
    EXPECT_LT(tip.calcPositionError(s), 1e-9);
    EXPECT_NEAR(onSurface2[0], 0, 1e-9 * R);  // normal to the plane: no friction
    EXPECT_NEAR(onSurface2[1], 0, 1e-9 * R);

    // (1) Hertz: f = 4/3 √r k^{3/2} δ^{3/2}, the two materials combined as
    // k = k1 k2/(k1 + k2) with k_i = E_i^{2/3} (Simbody's
    // CompliantContactSubsystem), δ the penetration the follower's deformed
    // location gives.
    const double k23 = 0.5 * std::pow(E, 2.0 / 3.0);
    const double hertz = 4.0 / 3.0 * std::sqrt(r) * std::pow(k23, 1.5) * std::pow(depth, 1.5);
    EXPECT_NEAR(R / hertz, 1.0, 1e-6);

    // (2) The plate's own statics with a point support at the tip, at the
    // height where the contact holds it: the support's reaction is the
    // contact force (weight of the fitting included).
    double reactionStatic = 0;
    {
        ClampedStrip ps(0.0);
        flexfold::PlatePointFrame fitting(*ps.plate, kL, yTip,
                                          MassProperties(0.01, Vec3(0), Inertia(1e-7)));
        const flexfold::PlatePointSupport roller = flexfold::PlatePointSupport::pointInPlane(
            *ps.plate, kL, yTip, ps.matter.Ground(), Vec3(0, 0, 1), zTip);
        State st = ps.system.realizeTopology();
        ps.system.realize(st, Stage::Model);
        ps.system.realize(st, Stage::Position);
        ps.system.projectQ(st, 1e-12);
        fitting.setBodyToFollow(st);
        flexfold::solveStaticEquilibrium(ps.system, st);
        ps.system.realize(st, Stage::Acceleration);
        reactionStatic = roller.findForceOnPlateInGround(st)[2];
        EXPECT_NEAR(ps.plate->findPointLocationInGround(st, kL, yTip)[2], zTip, 1e-12);
    }
    EXPECT_NEAR(R / reactionStatic, 1.0, 1e-6) << R << " vs " << reactionStatic;

    // (3) The Euler-Bernoulli beam clamped at x = 0 with its tip held at
    // z_tip, under q = m g and the fitting's weight m_f g at the tip:
    // z_tip = −qL⁴/(8EI) + (R − m_f g) L³/(3EI), so
    // R = 3qL/8 + 3 EI z_tip/L³ + m_f g. Within the truncation error of the
    // cantilever modes (a support's reaction: 8e-5 at 8 modes).
    const double q = kMassPerLength * kG;
    const double beam = 3 * q * kL / 8 + 3 * kEI * zTip / (kL * kL * kL) + 0.01 * kG;
    EXPECT_NEAR(R / beam, 1.0, 5e-4) << R << " vs beam " << beam;
    // The support's compliance shows: against a rigid support (3qL/8 + m g)
    // the reaction is lower by 3 EI δ/L³.
    const double rigid = 3 * q * kL / 8 + 0.01 * kG;
    EXPECT_LT(R, rigid * (1 - 5e-3));
    std::printf("[ contact ] penetration %.4e m; reaction %.6f N: Hertz %.6f, plate statics "
                "with a support at that height %.6f, beam %.6f (rigid support %.6f)\n",
                depth, R, hertz, reactionStatic, beam, rigid);
}

}  // namespace flexfold_test
