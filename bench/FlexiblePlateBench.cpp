// Cost of the FlexiblePlate element in a Simbody system: one dynamics
// realization (realize(Acceleration)) and one simulated second, against the
// number of Ritz modes, for each fidelity, and the same model with a rigid
// plate. Model: the paper's Section 3 outer plate (span 0.2 m, chord 0.4 m,
// 2 mm, 1600 kg/m³, 10 GPa, ν = 0.3; polynomial basis 6 x 5 = 30 functions)
// on a Pin about its hinge line, gravity along −z.
//
// Realization: a hinge rate (u) is nudged by ±1e-9 rad/s before each
// realize, so Simbody recomputes the Velocity, Dynamics and Acceleration
// stages (the Position stage stays cached). The *_Q variants nudge the
// hinge angle instead, so every stage from Position on is recomputed.
// Simulation: RungeKuttaMerson, accuracy 1e-6, from a 0.3 rad hinge angle.
// Nonlinear fidelity needs at least 3 modes: it uses 3 where the others use 2.
//
// BM_SimbodyFloor_*: the lower bound Simbody 3.7 puts on any nonlinear
// fidelity built from a holonomic constraint. The foreshortening needs six
// equations (six moment forms); Simbody's realize(Acceleration) then builds
// G M^-1 G^T column by column (six multiplyByPVATranspose / multiplyByMInv /
// multiplyByPVA passes with heap temporaries), factors it with FactorQTZ and
// runs the tree dynamics twice, whatever the constraint's own code costs.
// The floors replace the plate's constraint by Simbody's own built-in
// constraints with the same six equations (or add one built-in Weld to the
// linear plate), so no project code is in the constraint path at all.
//
// BM_RealizeAcceleration_Attachment: the same plate with one attachment at
// its tip (PlatePointSupport.h, PlatePointFrame.h): kind 1 = a point-in-plane
// support to the hinge body (w = 0 at the tip: 1 equation), 2 = a ball to a
// free body in Ground (3 equations, +6 dofs), 3 = a follower body (6
// equations, +6 dofs; compare BM_SimbodyFloor_Weld, Simbody's own Weld on a
// Free body).
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/PlatePointFrame.h"
#include "flexfold/element/PlatePointSupport.h"

#include <benchmark/benchmark.h>

#include <memory>

namespace {

using namespace SimTK;

std::shared_ptr<const flexfold::PlateModel> section3Plate() {
    static const std::shared_ptr<const flexfold::PlateModel> model = [] {
        flexfold::Material mat;  // 10 GPa, ν 0.3, 1600 kg/m³, 2 mm
        flexfold::PlateModelOptions o;
        o.basis = flexfold::BasisKind::Polynomial;
        o.spanwiseFunctions = 6;
        o.chordwiseFunctions = 5;
        return std::make_shared<const flexfold::PlateModel>(flexfold::Planform::rectangle(0.2, 0.4),
                                                            mat, o);
    }();
    return model;
}

struct HingedPlate {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Pin hinge;
    std::unique_ptr<flexfold::FlexiblePlate> plate;
    State state;
    /** floor: 0 = the plate as it is; 1 / 2 = the nonlinear plate's
     * foreshortening constraint disabled and its six equations replaced by
     * Simbody's own built-in constraints on the same coordinates/bodies
     * (1: ConstantCoordinate on the six in-plane q's; 2: PointInPlane on the
     * three in-plane carriers, normals x and y of F). Same tree, same dofs,
     * same number of holonomic equations: what Simbody's constrained
     * dynamics costs with no custom code at all. 3 = the linear plate plus
     * one extra body on a Free mobilizer held to F by a built-in
     * Constraint::Weld: 13 dofs and 6 holonomic equations in Simbody's
     * cheapest form (one constraint object). 4 / 5 / 6 = one plate
     * attachment at the tip (mid-chord): a point-in-plane support to the
     * hinge body, a ball to a free body, a follower body. */
    /** extra: 0 = the bare plate; 1 = plus one state-dependent point load
     * (addPointLoad: a force from the point's velocity and a moment from its
     * normal, with a potential energy); 2 = plus one spring-damper from a
     * plate point to a Ground station (addPointSpring). */
    HingedPlate(flexfold::Fidelity fid, int modes, int floor = 0, int extra = 0) {
        const Rotation R(UnitVec3(0, 1, 0), ZAxis);  // Pin z on F's y (the hinge line)
        hinge =
            MobilizedBody::Pin(matter.Ground(), Transform(R),
                               Body::Rigid(MassProperties(0, Vec3(0), Inertia(0))), Transform(R));
        Force::UniformGravity(forces, matter, Vec3(0, 0, -9.81));
        flexfold::FlexiblePlateOptions o;
        o.fidelity = fid;
        o.numModes = modes;
        plate = std::make_unique<flexfold::FlexiblePlate>(forces, hinge, section3Plate(), o);
        if (extra == 1)
            plate->addPointLoad(
                0.2, 0.3,
                [](const State&, const flexfold::PlatePointKinematics& k) {
                    flexfold::PlatePointLoad l;
                    l.force_G = -0.5 * k.v_GP;
                    l.moment_G = 0.01 * k.n_G;
                    return l;
                },
                [](const State&, const flexfold::PlatePointKinematics& k) { return k.p_GP[2]; });
        else if (extra == 2)
            plate->addPointSpring(0.2, 0.3, matter.Ground(), Vec3(0.25, 0.3, 0.1), 50.0, 0.05, 0.5);
        if (floor == 3) {
            MobilizedBody::Free extra(hinge, Transform(Vec3(0.1, 0.2, 0)),
                                      Body::Rigid(MassProperties(0.01, Vec3(0), Inertia(1e-5))),
                                      Transform());
            Constraint::Weld(hinge, Transform(Vec3(0.1, 0.2, 0)), extra, Transform());
        } else if (floor >= 4) {
            const double L = 0.2, y = 0.2;
            const MassProperties mp(0.01, Vec3(0), Inertia(1e-5));
            if (floor == 4)
                flexfold::PlatePointSupport::pointInPlane(*plate, L, y, hinge, Vec3(0, 0, 1), 0);
            if (floor == 5) {
                MobilizedBody::Free bob(matter.Ground(), Transform(), Body::Rigid(mp), Transform());
                bobIndex = bob.getMobilizedBodyIndex();
                flexfold::PlatePointSupport::ball(*plate, L, y, bob, Vec3(0));
            }
            if (floor == 6)
                follower = std::make_unique<flexfold::PlatePointFrame>(*plate, L, y, mp);
        } else if (floor != 0) {
            for (MobilizedBodyIndex c : plate->getCarrierBodies()) {
                MobilizedBody& mb = matter.updMobilizedBody(c);
                if (!MobilizedBody::Translation::isInstanceOf(mb)) continue;
                if (floor == 1) {
                    Constraint::ConstantCoordinate(mb, MobilizerQIndex(0), 0);
                    Constraint::ConstantCoordinate(mb, MobilizerQIndex(1), 0);
                } else {
                    const Vec3 p = mb.getDefaultInboardFrame().p();
                    Constraint::PointInPlane(hinge, UnitVec3(1, 0, 0), p[0], mb, Vec3(0));
                    Constraint::PointInPlane(hinge, UnitVec3(0, 1, 0), p[1], mb, Vec3(0));
                }
            }
        }
        state = system.realizeTopology();
        if (floor == 1 || floor == 2) matter.updConstraint(ConstraintIndex(0)).disable(state);
        system.realize(state, Stage::Model);
        hinge.setAngle(state, 0.3);
        hinge.setRate(state, 0.1);
        if (bobIndex.isValid()) {
            system.realize(state, Stage::Position);
            matter.getMobilizedBody(bobIndex).setQToFitTranslation(
                state, plate->findPointLocationInGround(state, 0.2, 0.2));
        }
        system.realize(state, Stage::Acceleration);
    }
    MobilizedBodyIndex bobIndex;
    std::unique_ptr<flexfold::PlatePointFrame> follower;
};

flexfold::Fidelity fidelityOf(int code) {
    return code == 0   ? flexfold::Fidelity::Rigid
           : code == 1 ? flexfold::Fidelity::Linear
                       : flexfold::Fidelity::Nonlinear;
}

void realize(benchmark::State& st, bool nudgeQ, int floor = 0, int extra = 0) {
    const flexfold::Fidelity fid = fidelityOf(int(st.range(0)));
    const int modes = fid == flexfold::Fidelity::Rigid ? 1 : int(st.range(1));
    HingedPlate hp(fid, modes, floor, extra);
    State& s = hp.state;
    const int iu = hp.hinge.getFirstUIndex(s), iq = hp.hinge.getFirstQIndex(s);
    double sign = 1;
    for (auto _ : st) {
        if (nudgeQ)
            s.updQ()[iq] += sign * 1e-9;
        else
            s.updU()[iu] += sign * 1e-9;
        sign = -sign;
        hp.system.realize(s, Stage::Acceleration);
        benchmark::DoNotOptimize(s.getUDot()[iu]);
    }
    st.counters["dofs"] = s.getNU();
    st.counters["constraints"] = s.getNQErr();
    st.SetLabel(std::string(flexfold::toString(fid)) +
                (fid == flexfold::Fidelity::Rigid ? "" : " " + std::to_string(modes) + " modes") +
                (extra == 1   ? " + point load"
                 : extra == 2 ? " + spring-damper"
                              : ""));
}

void BM_RealizeAcceleration(benchmark::State& st) {
    realize(st, false);
}
void BM_RealizeAcceleration_Q(benchmark::State& st) {
    realize(st, true);
}
// What Simbody's constrained dynamics costs by itself (see HingedPlate).
void BM_SimbodyFloor_ConstantCoordinate(benchmark::State& st) {
    realize(st, false, 1);
}
void BM_SimbodyFloor_ConstantCoordinate_Q(benchmark::State& st) {
    realize(st, true, 1);
}
void BM_SimbodyFloor_PointInPlane(benchmark::State& st) {
    realize(st, false, 2);
}
void BM_SimbodyFloor_PointInPlane_Q(benchmark::State& st) {
    realize(st, true, 2);
}
void BM_SimbodyFloor_Weld(benchmark::State& st) {
    realize(st, false, 3);
}
void BM_SimbodyFloor_Weld_Q(benchmark::State& st) {
    realize(st, true, 3);
}

// The plate with one state-dependent point load (range(2) = 1) or one
// spring-damper to Ground (range(2) = 2): compare with BM_RealizeAcceleration
// of the same fidelity and modes for what a load at a plate point costs.
void BM_RealizeAcceleration_PointLoad(benchmark::State& st) {
    realize(st, false, 0, int(st.range(2)));
}
void BM_RealizeAcceleration_PointLoad_Q(benchmark::State& st) {
    realize(st, true, 0, int(st.range(2)));
}

// Arguments: {fidelity, modes, attachment kind 1..3}.
void BM_RealizeAcceleration_Attachment(benchmark::State& st) {
    realize(st, false, 3 + int(st.range(2)));
    const char* kind[] = {"", "point in plane", "ball", "follower body"};
    st.SetLabel(std::string(flexfold::toString(fidelityOf(int(st.range(0))))) + " " +
                std::to_string(st.range(1)) + " modes + " + kind[st.range(2)]);
}
void BM_RealizeAcceleration_Attachment_Q(benchmark::State& st) {
    realize(st, true, 3 + int(st.range(2)));
    const char* kind[] = {"", "point in plane", "ball", "follower body"};
    st.SetLabel(std::string(flexfold::toString(fidelityOf(int(st.range(0))))) + " " +
                std::to_string(st.range(1)) + " modes + " + kind[st.range(2)]);
}
void attachmentSweep(benchmark::internal::Benchmark* b) {
    for (int fid : {1, 2})
        for (int kind : {1, 2, 3}) b->Args({fid, 6, kind});
}

void BM_SimulateOneSecond(benchmark::State& st) {
    const flexfold::Fidelity fid = fidelityOf(int(st.range(0)));
    const int modes = fid == flexfold::Fidelity::Rigid ? 1 : int(st.range(1));
    HingedPlate hp(fid, modes);
    int steps = 0;
    for (auto _ : st) {
        RungeKuttaMersonIntegrator integ(hp.system);
        integ.setAccuracy(1e-6);
        integ.initialize(hp.state);
        while (integ.getTime() < 1.0 - 1e-14) integ.stepTo(1.0);
        steps = integ.getNumStepsTaken();
        benchmark::DoNotOptimize(integ.getState().getQ()[0]);
    }
    st.counters["steps"] = steps;
    st.SetLabel(std::string(flexfold::toString(fid)) +
                (fid == flexfold::Fidelity::Rigid ? "" : " " + std::to_string(modes) + " modes"));
}

// Arguments: {fidelity (0 rigid, 1 linear, 2 nonlinear), modes}.
void modeSweep(benchmark::internal::Benchmark* b) {
    b->Args({0, 0});
    for (int m : {2, 4, 6, 12, 24}) b->Args({1, m});
    for (int m : {3, 4, 6, 12, 24}) b->Args({2, m});
}

BENCHMARK(BM_RealizeAcceleration)->Apply(modeSweep)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RealizeAcceleration_Q)->Apply(modeSweep)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimbodyFloor_ConstantCoordinate)->Args({2, 6})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimbodyFloor_ConstantCoordinate_Q)->Args({2, 6})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimbodyFloor_PointInPlane)->Args({2, 6})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimbodyFloor_PointInPlane_Q)->Args({2, 6})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimbodyFloor_Weld)->Args({1, 6})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimbodyFloor_Weld_Q)->Args({1, 6})->Unit(benchmark::kMicrosecond);
// Arguments: {fidelity, modes, 1 point load / 2 spring-damper}.
void pointLoadSweep(benchmark::internal::Benchmark* b) {
    for (int extra : {1, 2}) {
        b->Args({0, 0, extra});
        b->Args({1, 6, extra});
        b->Args({2, 6, extra});
    }
}
BENCHMARK(BM_RealizeAcceleration_PointLoad)->Apply(pointLoadSweep)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RealizeAcceleration_PointLoad_Q)->Apply(pointLoadSweep)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RealizeAcceleration_Attachment)->Apply(attachmentSweep)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RealizeAcceleration_Attachment_Q)
    ->Apply(attachmentSweep)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimulateOneSecond)->Apply(modeSweep)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
