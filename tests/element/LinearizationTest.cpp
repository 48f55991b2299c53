// linearize() on systems whose small vibrations are known in closed form:
// a two-mass spring chain on sliders (frequencies and mode shapes), a damped
// oscillator (decay rate and damped frequency), a pendulum hanging and
// inverted (stable frequency, unstable real root), a prescribed mobility
// that is held, and every bad input refused with a clear message. The
// plate's own linearisation is checked in FlexiblePlateTest (welded
// frequencies = Ritz frequencies, spin stiffening) and MembraneTest.
#include "flexfold/element/Linearization.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace {

using namespace SimTK;
using flexfold::LinearizationResult;
using flexfold::linearize;
using flexfold::RigidCoordinate;
using testing::HasSubstr;

// Ground -> slider 1 (mass m1, spring k1 on q1 = x1) -> slider 2 (mass m2,
// spring k2 on q2 = x2 - x1): the fixed-free two-mass chain. Slider motion
// is along x of the mobilizer frames.
struct SpringChain {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Slider s1, s2;
    SpringChain(double m1, double m2, double k1, double k2) {
        s1 = MobilizedBody::Slider(matter.Ground(),
                                   Body::Rigid(MassProperties(m1, Vec3(0), Inertia(1))));
        s2 = MobilizedBody::Slider(s1, Body::Rigid(MassProperties(m2, Vec3(0), Inertia(1))));
        Force::MobilityLinearSpring(forces, s1, MobilizerQIndex(0), k1, 0);
        Force::MobilityLinearSpring(forces, s2, MobilizerQIndex(0), k2, 0);
    }
};

std::vector<RigidCoordinate> both(const SpringChain& c) {
    return {{c.s1.getMobilizedBodyIndex(), 0}, {c.s2.getMobilizedBodyIndex(), 0}};
}

TEST(Linearization, TwoMassSpringChainHasItsClosedFormModes) {
    const double m = 0.7, k = 350;
    SpringChain c(m, m, k, k);
    State s = c.system.realizeTopology();
    c.system.realize(s, Stage::Velocity);
    const LinearizationResult r = linearize(c.system, s, {}, both(c));
    // det(K - w^2 M) = 0 with M = m [[2, 1], [1, 1]], K = k I in (q1, q2):
    // w^2 = (3 -+ sqrt 5)/2 k/m; in x = (x1, x2) the modes are (1, phi) and
    // (1, 1 - phi), phi = (1 + sqrt 5)/2, so in q: (1, phi - 1), (1, -phi).
    const double phi = 0.5 * (1 + std::sqrt(5.0));
    const double f1 = std::sqrt((3 - std::sqrt(5.0)) / 2 * k / m) / (2 * Pi);
    const double f2 = std::sqrt((3 + std::sqrt(5.0)) / 2 * k / m) / (2 * Pi);
    ASSERT_EQ(r.frequencies_Hz.size(), 2u);
    EXPECT_NEAR(r.frequencies_Hz[0] / f1, 1.0, 1e-8);
    EXPECT_NEAR(r.frequencies_Hz[1] / f2, 1.0, 1e-8);
    for (double g : r.growthRate) EXPECT_NEAR(g, 0.0, 1e-6 * 2 * Pi * f2);
    EXPECT_NEAR(r.maxRealPart, 0.0, 1e-6 * 2 * Pi * f2);
    // Mode shapes over (q1, q2): largest component +1.
    ASSERT_EQ(r.modeShape.size(), 2u);
    ASSERT_EQ(r.modeShape[0].size(), 2u);
    EXPECT_NEAR(r.modeShape[0][0], 1.0, 1e-6);
    EXPECT_NEAR(r.modeShape[0][1], phi - 1, 1e-6);
    EXPECT_NEAR(r.modeShape[1][0], -1 / phi, 1e-6);
    EXPECT_NEAR(r.modeShape[1][1], 1.0, 1e-6);
    EXPECT_TRUE(r.etaShape[0].empty());  // no plates
}

TEST(Linearization, DampedOscillatorDecaysAtZetaOmega) {
    // m x'' + c x' + k x = 0: roots -zeta w0 +- i w0 sqrt(1 - zeta^2).
    const double m = 2.0, k = 800, c = 8.0;
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Slider slider(matter.Ground(),
                                 Body::Rigid(MassProperties(m, Vec3(0), Inertia(1))));
    Force::MobilityLinearSpring(forces, slider, MobilizerQIndex(0), k, 0);
    Force::MobilityLinearDamper(forces, slider, MobilizerUIndex(0), c);
    State s = system.realizeTopology();
    system.realize(s, Stage::Velocity);
    const LinearizationResult r = linearize(system, s, {}, {{slider.getMobilizedBodyIndex(), 0}});
    const double w0 = std::sqrt(k / m), zeta = c / (2 * std::sqrt(k * m));
    ASSERT_EQ(r.frequencies_Hz.size(), 1u);
    EXPECT_NEAR(r.frequencies_Hz[0] / (w0 * std::sqrt(1 - zeta * zeta) / (2 * Pi)), 1.0, 1e-8);
    EXPECT_NEAR(r.growthRate[0] / (-zeta * w0), 1.0, 1e-6);
    EXPECT_NEAR(r.maxRealPart / (-zeta * w0), 1.0, 1e-6);
}

// A point mass m at distance L below (or above) a Pin about Ground's z,
// gravity along -y of Ground.
struct Pendulum {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Pin pin;
    Pendulum(double m, double L, double g) {
        pin = MobilizedBody::Pin(
            matter.Ground(), Transform(),
            Body::Rigid(MassProperties(m, Vec3(0, -L, 0), Inertia::pointMassAt(Vec3(0, -L, 0), m))),
            Transform());
        Force::UniformGravity(forces, matter, Vec3(0, -g, 0));
    }
};

TEST(Linearization, PendulumHangingOscillatesInvertedDiverges) {
    const double m = 1.3, L = 0.8, g = 9.81;
    Pendulum p(m, L, g);
    State s = p.system.realizeTopology();
    const std::vector<RigidCoordinate> q{{p.pin.getMobilizedBodyIndex(), 0}};
    p.system.realize(s, Stage::Velocity);
    const LinearizationResult hanging = linearize(p.system, s, {}, q);
    ASSERT_EQ(hanging.frequencies_Hz.size(), 1u);
    EXPECT_NEAR(hanging.frequencies_Hz[0] / (std::sqrt(g / L) / (2 * Pi)), 1.0, 1e-8);
    p.pin.setAngle(s, Pi);
    p.system.realize(s, Stage::Velocity);
    const LinearizationResult inverted = linearize(p.system, s, {}, q);
    // Real roots +-sqrt(g/L): the positive one is reported as frequency 0.
    EXPECT_NEAR(inverted.maxRealPart / std::sqrt(g / L), 1.0, 1e-6);
    ASSERT_EQ(inverted.frequencies_Hz.size(), 1u);
    EXPECT_EQ(inverted.frequencies_Hz[0], 0.0);
    EXPECT_NEAR(inverted.growthRate[0] / std::sqrt(g / L), 1.0, 1e-6);
}

TEST(Linearization, PrescribedMobilityIsHeld) {
    // The first slider prescribed at rest (Motion::Steady, rate 0): the
    // second mass vibrates alone on k2, w = sqrt(k2/m2).
    const double m = 0.5, k1 = 100, k2 = 450;
    SpringChain c(m, m, k1, k2);
    Motion::Steady(c.s1, 0);
    State s = c.system.realizeTopology();
    c.system.realize(s, Stage::Velocity);
    const LinearizationResult r = linearize(c.system, s, {}, {{c.s2.getMobilizedBodyIndex(), 0}});
    ASSERT_EQ(r.frequencies_Hz.size(), 1u);
    EXPECT_NEAR(r.frequencies_Hz[0] / (std::sqrt(k2 / m) / (2 * Pi)), 1.0, 1e-8);
}

TEST(Linearization, BadInputIsRefused) {
    SpringChain c(1, 1, 10, 10);
    State s = c.system.realizeTopology();
    c.system.realize(s, Stage::Velocity);
    EXPECT_THAT([&] { linearize(c.system, s, {}); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("no coordinates")));
    EXPECT_THAT([&] { linearize(c.system, s, {nullptr}, both(c)); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("plate pointer is null")));
    for (double h : {0.0, -1e-6, 0.02, std::numeric_limits<double>::quiet_NaN()})
        EXPECT_THAT([&] { linearize(c.system, s, {}, both(c), h); },
                    testing::ThrowsMessage<std::invalid_argument>(
                        HasSubstr("is outside the allowed range (0, 0.01)")))
            << h;
    EXPECT_THAT(
        [&] {
            linearize(c.system, s, {}, {{MobilizedBodyIndex(7), 0}});
        },
        testing::ThrowsMessage<std::invalid_argument>(
            HasSubstr("rigid coordinate 0: body index 7 is not a body of the system; allowed: "
                      "[0, 2]")));
    EXPECT_THAT(
        [&] {
            linearize(c.system, s, {}, {{MobilizedBodyIndex(), 0}});
        },
        testing::ThrowsMessage<std::invalid_argument>(HasSubstr("is not a body of the system")));
    EXPECT_THAT(
        [&] {
            linearize(c.system, s, {}, {{c.s1.getMobilizedBodyIndex(), 1}});
        },
        testing::ThrowsMessage<std::invalid_argument>(
            HasSubstr("which = 1 of body 1 is outside the allowed range [0, 0]")));
    EXPECT_THAT(
        [&] {
            linearize(c.system, s, {}, {{c.s1.getMobilizedBodyIndex(), -1}});
        },
        testing::ThrowsMessage<std::invalid_argument>(HasSubstr("which = -1")));
}

}  // namespace
