// One evaluation of the constrained accelerations u̇ = f(t, q, u) as
// GeneralizedAlphaStepper makes it: realize(Acceleration) (Simbody rebuilds
// and factors G M⁻¹ Gᵀ every time) against the fast path
// (src/integration/internal/ConstrainedAccelerations.h: realize(Dynamics), the
// accelerations ignoring constraints, the multipliers refined with a factor of
// G M⁻¹ Gᵀ kept from call to call; docs/integration.md, section 7).
//
// Each iteration sets (t, q, u) of the next of 50 states 2 ms apart along a
// trajectory (RK-Merson), as consecutive steps do, so the kept factor is
// refreshed when the configuration has moved too far, and evaluates there.
//   BM_Pins_*:  N plates (the paper's Section 3 plate, 6 modes), each on its
//               own Pin from Ground; arguments N, fidelity (0 linear,
//               1 nonlinear: six foreshortening equations per plate)
//   BM_Lift_*:  the closed-loop lift of src/element/internal/LiftLinkage.h
//               (two loop equations, a Motion, a plate with 4 modes);
//               argument fidelity
#include "integration/internal/ConstrainedAccelerations.h"
#include "element/internal/LiftLinkage.h"
#include "flexfold/element/FlexiblePlate.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <vector>

namespace {

using namespace SimTK;
using flexfold::Fidelity;

std::shared_ptr<const flexfold::PlateModel> section3Plate() {
    static const std::shared_ptr<const flexfold::PlateModel> model = [] {
        flexfold::PlateModelOptions o;
        o.basis = flexfold::BasisKind::Polynomial;
        o.spanwiseFunctions = 6;
        o.chordwiseFunctions = 5;
        return std::make_shared<const flexfold::PlateModel>(
            flexfold::Planform::rectangle(0.2, 0.4), flexfold::Material(), o);
    }();
    return model;
}

struct Pins {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    std::vector<std::unique_ptr<flexfold::FlexiblePlate>> plates;
    std::vector<MobilizedBody::Pin> pins;
    Pins(int n, Fidelity f) {
        Force::UniformGravity(forces, matter, Vec3(0, 0, -9.81));
        flexfold::FlexiblePlateOptions po;
        po.fidelity = f;
        po.numModes = 6;
        for (int i = 0; i < n; ++i) {
            const Rotation R_x(UnitVec3(1, 0, 0), ZAxis);
            pins.emplace_back(matter.Ground(), Transform(R_x, Vec3(0, 0.5 * i, 0)),
                              Body::Rigid(MassProperties(0.1, Vec3(0), Inertia(1e-4))),
                              Transform(R_x));
            plates.push_back(
                std::make_unique<flexfold::FlexiblePlate>(forces, pins.back(), section3Plate(), po));
        }
    }
    State initial() {
        State s = system.realizeTopology();
        for (size_t i = 0; i < pins.size(); ++i) pins[i].setQ(s, 0.3 + 0.05 * double(i));
        system.realize(s, Stage::Velocity);
        return s;
    }
};

std::vector<State> trajectory(const MultibodySystem& sys, const State& s0) {
    RungeKuttaMersonIntegrator integ(sys);
    integ.setAccuracy(1e-6);
    TimeStepper ts(sys, integ);
    ts.initialize(s0);
    std::vector<State> out;
    for (int k = 1; k <= 50; ++k) {
        ts.stepTo(0.1 + 0.002 * k);
        out.push_back(ts.getState());
    }
    return out;
}

void evaluate(benchmark::State& bs, const MultibodySystem& sys, const State& s0, bool fast) {
    const std::vector<State> states = trajectory(sys, s0);
    State s = states.front();
    flexfold::internal::ConstrainedAccelerations ca;
    ca.bind(sys);
    Vector udot(s.getNU());
    size_t k = 0;
    for (auto _ : bs) {
        const State& from = states[k];
        k = (k + 1) % states.size();
        s.setTime(from.getTime());
        s.updQ() = from.getQ();
        s.updU() = from.getU();
        sys.realize(s, Stage::Time);
        sys.prescribeQ(s);
        sys.realize(s, Stage::Position);
        sys.prescribeU(s);
        if (fast) {
            sys.realize(s, Stage::Dynamics);
            if (!ca.calc(s, udot)) bs.SkipWithError("the fast path refused");
            benchmark::DoNotOptimize(udot[0]);
        } else {
            sys.realize(s, Stage::Acceleration);
            benchmark::DoNotOptimize(s.getUDot()[0]);
        }
    }
    bs.counters["factorizations/eval"] =
        double(ca.getNumFactorizations()) / double(std::max<int64_t>(1, bs.iterations()));
    bs.counters["sweeps/eval"] =
        double(ca.getNumSweeps()) / double(std::max<int64_t>(1, bs.iterations()));
}

void BM_Pins_RealizeAcceleration(benchmark::State& bs) {
    Pins p(int(bs.range(0)), bs.range(1) ? Fidelity::Nonlinear : Fidelity::Linear);
    evaluate(bs, p.system, p.initial(), false);
}
void BM_Pins_Fast(benchmark::State& bs) {
    Pins p(int(bs.range(0)), bs.range(1) ? Fidelity::Nonlinear : Fidelity::Linear);
    evaluate(bs, p.system, p.initial(), true);
}
void BM_Lift_RealizeAcceleration(benchmark::State& bs) {
    flexfold::internal::LiftLinkageOptions o;
    o.fidelity = bs.range(0) ? Fidelity::Nonlinear : Fidelity::Linear;
    flexfold::internal::LiftLinkage lift(o);
    evaluate(bs, lift.system, lift.initial(), false);
}
void BM_Lift_Fast(benchmark::State& bs) {
    flexfold::internal::LiftLinkageOptions o;
    o.fidelity = bs.range(0) ? Fidelity::Nonlinear : Fidelity::Linear;
    flexfold::internal::LiftLinkage lift(o);
    evaluate(bs, lift.system, lift.initial(), true);
}

void pinArgs(benchmark::internal::Benchmark* b) {
    b->Args({1, 0});
    for (int n : {1, 4, 16}) b->Args({n, 1});
}

}  // namespace

BENCHMARK(BM_Pins_RealizeAcceleration)->Apply(pinArgs)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Pins_Fast)->Apply(pinArgs)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Lift_RealizeAcceleration)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Lift_Fast)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
