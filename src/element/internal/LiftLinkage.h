#pragma once
// A tall driven closed-loop mechanism carrying a plate deck, for the
// integration tests and benchmarks (tests/element/LiftLinkageIntegrationTest.cpp,
// bench/IntegrationBench.cpp "lift"): a parallelogram lift of two bars of
// length L pinned to Ground d apart, a deck pinned on top of the first bar
// and closed on the second by two PointInPlane constraints (the loop's two
// planar equations, no redundant one), under gravity; the first bar is
// driven by a Motion::Sinusoid (q = A sin(omega t)), so the deck sweeps an
// arc of metres while staying level. A FlexiblePlate (4 modes by default)
// is cantilevered on the deck, its plane horizontal, so the deck's vertical
// acceleration bends it. Pins turn about z; gravity is -y.
#include "flexfold/element/FlexiblePlate.h"

#include "SimTKsimbody.h"

#include <memory>

namespace flexfold::internal {

struct LiftLinkageOptions {
    double barLength_m = 2.5;
    double pivotSpacing_m = 1.0;
    double amplitude_rad = 0.6;
    double frequency_Hz = 0.5;
    Fidelity fidelity = Fidelity::Linear;
    int numModes = 4;
    double gravity_m_s2 = 9.81;
    /** > 0: no Motion; bar A is held by a torsional spring of this
     * stiffness [N m/rad] about upright and released from amplitude_rad at
     * rest (a free, torque-driven swing of the whole mechanism). */
    double springStiffness_N_m_rad = 0;
};

struct LiftLinkage {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter{system};
    SimTK::GeneralForceSubsystem forces{system};
    SimTK::MobilizedBody::Pin barA, barB, deck;
    std::unique_ptr<FlexiblePlate> plate;
    LiftLinkageOptions opt;
    double tipX = 0, tipY = 0;  // the plate's tip point, plate coordinates [m]

    explicit LiftLinkage(const LiftLinkageOptions& o = {}) : opt(o) {
        using namespace SimTK;
        const double L = o.barLength_m, d = o.pivotSpacing_m;
        auto bar = [L](double mass) {
            return Body::Rigid(MassProperties(
                mass, Vec3(0, 0.5 * L, 0),
                UnitInertia(L * L / 12, 0.001, L * L / 12).shiftFromCentroid(-Vec3(0, 0.5 * L, 0))));
        };
        barA = MobilizedBody::Pin(matter.Ground(), Transform(), bar(6.0), Transform());
        barB = MobilizedBody::Pin(matter.Ground(), Transform(Vec3(d, 0, 0)), bar(6.0), Transform());
        const Body::Rigid deckBody(MassProperties(
            4.0, Vec3(0.5 * d, 0, 0),
            UnitInertia(0.01, d * d / 12, d * d / 12).shiftFromCentroid(-Vec3(0.5 * d, 0, 0))));
        deck = MobilizedBody::Pin(barA, Transform(Vec3(0, L, 0)), deckBody, Transform());
        // The loop: the deck's far end on the top of bar B, in B's x and y.
        Constraint::PointInPlane(barB, UnitVec3(1, 0, 0), 0, deck, Vec3(d, 0, 0));
        Constraint::PointInPlane(barB, UnitVec3(0, 1, 0), L, deck, Vec3(d, 0, 0));
        if (o.springStiffness_N_m_rad > 0)
            Force::MobilityLinearSpring(forces, barA, 0, o.springStiffness_N_m_rad, 0);
        else
            Motion::Sinusoid(barA, Motion::Position, o.amplitude_rad, 2 * Pi * o.frequency_Hz, 0);
        if (o.gravity_m_s2 != 0) Force::UniformGravity(forces, matter, Vec3(0, -o.gravity_m_s2, 0));
        Planform pf = Planform::rectangle(0.6, 0.3);
        PlateModelOptions pmo;
        pmo.spanwiseFunctions = 5;
        pmo.chordwiseFunctions = 3;
        auto model = std::make_shared<PlateModel>(pf, Material(), pmo);
        FlexiblePlateOptions po;
        po.fidelity = o.fidelity;
        po.numModes = o.numModes;
        // Plate frame: x along the deck, z (the deflection) vertical.
        const Transform X_BF(Rotation(-Pi / 2, XAxis), Vec3(0.2 * d, 0, 0));
        plate = std::make_unique<FlexiblePlate>(forces, deck, X_BF, model, po);
        tipX = pf.span_m;
        tipY = pf.leadingEdgeY(pf.span_m) + 0.5 * pf.tipChord();
    }

    // On its Motion's path at t = 0 (or released at rest from the amplitude) (bars upright, deck level),
    // plate undeformed, realized through Velocity.
    SimTK::State initial() {
        using namespace SimTK;
        State s = system.realizeTopology();
        system.realize(s, Stage::Time);
        system.prescribe(s);
        if (opt.springStiffness_N_m_rad > 0) barA.setQ(s, opt.amplitude_rad);
        barB.setQ(s, barA.getQ(s));
        deck.setQ(s, -barA.getQ(s));
        system.realize(s, Stage::Velocity);
        return s;
    }
};

}  // namespace flexfold::internal
