#pragma once
// The model of examples/ExampleComposePendulum.cpp (docs/composing.md), for
// the benchmark set (bench/BenchmarkSetBench.cpp): a chain of ten 0.2 m
// links on Ball joints under gravity (-y), 0.5 kg each 0.2 m below its
// joint, with a nonlinear FlexiblePlate fin (0.25 m x 0.15 m, 4 modes) on
// the last link, started from the example's random joint angles (seed 2026,
// uniform in [-0.6, 0.6] rad) with the fin undeformed. The example keeps its
// own copy of these lines on purpose: it is the program a user reads and
// copies; change both together.
#include "flexfold/element/FlexiblePlate.h"

#include "SimTKsimbody.h"

#include <memory>
#include <random>
#include <vector>

namespace flexfold::internal {

struct PendulumChainFin {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter{system};
    SimTK::GeneralForceSubsystem forces{system};
    std::vector<SimTK::MobilizedBody::Ball> links;
    std::unique_ptr<FlexiblePlate> fin;
    double tipX = 0.25, tipY = 0.075;  ///< the fin's tip point, plate coordinates [m]

    explicit PendulumChainFin(int numLinks = 10) {
        using namespace SimTK;
        Force::UniformGravity(forces, matter, Vec3(0, -9.81, 0));
        const double linkLength = 0.2;
        const Vec3 p_BJ(0, -linkLength, 0);
        const Body::Rigid linkBody(
            MassProperties(0.5, p_BJ, Inertia(5e-4).shiftFromMassCenter(p_BJ, 0.5)));
        MobilizedBody parent = matter.Ground();
        for (int k = 0; k < numLinks; ++k) {
            links.emplace_back(parent, Transform(k == 0 ? Vec3(0) : p_BJ), linkBody, Transform());
            parent = links.back();
        }
        PlateModelOptions basis;
        basis.spanwiseFunctions = 5;
        basis.chordwiseFunctions = 3;
        auto model =
            std::make_shared<PlateModel>(Planform::rectangle(0.25, 0.15), Material(), basis);
        FlexiblePlateOptions po;
        po.fidelity = Fidelity::Nonlinear;
        po.numModes = 4;
        fin = std::make_unique<FlexiblePlate>(forces, links.back(),
                                              Transform(Rotation(-Pi / 2, ZAxis), p_BJ), model, po);
    }

    /** The example's random start: every q but the fin's uniform in
     * [-0.6, 0.6] (seed 2026), at rest; realized through Velocity. */
    SimTK::State initial() {
        using namespace SimTK;
        State s = system.realizeTopology();
        system.realize(s, Stage::Model);
        std::mt19937 rng(2026);
        std::uniform_real_distribution<double> random(-0.6, 0.6);
        for (int i = 0; i < s.getNQ(); ++i)
            if (!fin->ownsQ(s, QIndex(i))) s.updQ()[i] = random(rng);
        system.realize(s, Stage::Velocity);
        return s;
    }
};

}  // namespace flexfold::internal
