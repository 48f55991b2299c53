// Regression guard for the NDEBUG trap: Debian's Simbody 3.7 is built without
// NDEBUG and its headers change class layouts under NDEBUG, so a program
// compiled with -DNDEBUG segfaults inside realizeTopology. Every build type
// of this project must therefore compile without NDEBUG, and a small Simbody
// system must realize.
#include <Simbody.h>

#include <gtest/gtest.h>

#include <cmath>

TEST(BuildFlags, CompiledWithoutNDEBUG) {
#ifdef NDEBUG
    FAIL() << "compiled with -DNDEBUG: Debian's Simbody 3.7 then crashes in realizeTopology "
              "(see CMakeLists.txt)";
#else
    SUCCEED();
#endif
}

// A pin pendulum: a 1 kg body with central inertia 1 kg m^2 about every axis,
// its centre 1 m below the pin. Lagrange: (I + m L^2) q'' = -m g L sin q.
TEST(BuildFlags, SimbodyPendulumRealizesToAcceleration) {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    SimTK::GeneralForceSubsystem forces(system);
    const double g = 9.81, L = 1.0, m = 1.0, I = 1.0;
    SimTK::Force::Gravity gravity(forces, matter, -SimTK::YAxis, g);
    SimTK::Body::Rigid body(SimTK::MassProperties(m, SimTK::Vec3(0), SimTK::Inertia(I)));
    SimTK::MobilizedBody::Pin pendulum(matter.Ground(), SimTK::Transform(), body,
                                       SimTK::Transform(SimTK::Vec3(0, L, 0)));
    SimTK::State state = system.realizeTopology();
    const double q = 0.5;
    pendulum.setOneQ(state, 0, q);
    system.realize(state, SimTK::Stage::Acceleration);
    EXPECT_NEAR(pendulum.getOneUDot(state, 0), -m * g * L * std::sin(q) / (I + m * L * L), 1e-12);
}
