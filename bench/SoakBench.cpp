// Soak run: a long undamped swing of a nonlinear FlexiblePlate on a free
// hinge under gravity, over thousands of periods of the plate's first mode,
// reporting how far the energy and the foreshortening constraint drift.
// A benchmark (one long iteration), not a unit test: the unit test
// FlexiblePlate.EnergyIsConservedInUndampedNonlinearSwing covers 200
// periods; this checks that nothing accumulates over 25x longer.
//
// Model: the reference paper's Section 3 outer plate (0.2 m span x 0.4 m
// chord, 2 mm, E = 10 GPa, nu = 0.3, 1600 kg/m^3; polynomial basis 4 x 3,
// first mode 21.1 Hz), nonlinear fidelity, N retained modes, on a Pin about
// Ground's y axis (the hinge line) with gravity 9.81 m/s^2 along -z; it
// starts horizontal with a hinge rate of 0.5 rad/s and the first two modes
// excited, so it swings as a pendulum (about 0.7 s period) and vibrates.
// Integrator: Runge-Kutta-Merson, accuracy 1e-8, constraint tolerance 1e-10
// (the unit test's settings).
//
// Counters:
//   periods, sim_time_s          simulated span, in first-mode periods and s
//   max_rel_energy_drift         max |E - E0| / (E0 - E_rest) over the run,
//                                sampled 4 times per period; E_rest = -M g |r_com|
//                                is the hanging rest energy, so the
//                                denominator is the energy in motion
//   drift_first_tenth, drift_last_tenth   the same max over the first and
//                                the last 10% of the run (bounded, not growing,
//                                when they are alike)
//   final_rel_energy_drift       (E_end - E0) / (E0 - E_rest), signed
//   max_constraint_error_m       max FlexiblePlate::calcConstraintError
//   steps_per_period             integrator steps per first-mode period
//   realtime_ratio               simulated seconds per wall-clock second
//
// Cost: about 660 integrator steps and 0.26 s of CPU per first-mode period
// with 3 modes, so the 5000-period run takes about 22 CPU minutes.
//   run: build/bench/SoakBench [--benchmark_filter=periods:5000]
#include "flexfold/element/FlexiblePlate.h"

#include "SimTKsimbody.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

namespace {

std::shared_ptr<const flexfold::PlateModel> section3Plate() {
    const flexfold::Planform pf = flexfold::Planform::rectangle(0.2, 0.4);
    flexfold::Material mat;
    mat.youngsModulus_Pa = 10e9;
    mat.poissonRatio = 0.3;
    mat.density_kg_m3 = 1600;
    mat.thickness_m = 0.002;
    flexfold::PlateModelOptions opt;
    opt.basis = flexfold::BasisKind::Polynomial;
    opt.spanwiseFunctions = 4;
    opt.chordwiseFunctions = 3;
    return std::make_shared<flexfold::PlateModel>(pf, mat, opt);
}

void Soak(benchmark::State& state) {
    const int periods = static_cast<int>(state.range(0));
    const int numModes = static_cast<int>(state.range(1));
    const double g = 9.81;
    const auto model = section3Plate();

    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    SimTK::GeneralForceSubsystem forces(system);
    // A Pin rotates about the z axes of its frames: put them on Ground's y.
    const SimTK::Rotation R(SimTK::UnitVec3(0, 1, 0), SimTK::ZAxis);
    SimTK::MobilizedBody::Pin hinge(
        matter.Ground(), SimTK::Transform(R),
        SimTK::Body::Rigid(SimTK::MassProperties(0, SimTK::Vec3(0), SimTK::Inertia(0))),
        SimTK::Transform(R));
    SimTK::Force::UniformGravity(forces, matter, SimTK::Vec3(0, 0, -g));
    flexfold::FlexiblePlateOptions o;
    o.fidelity = flexfold::Fidelity::Nonlinear;
    o.numModes = numModes;
    flexfold::FlexiblePlate plate(forces, hinge, model, o);

    const double T1 = 1.0 / model->getNaturalFrequency_Hz(0);
    const int samplesPerPeriod = 4;
    const int nSamples = periods * samplesPerPeriod;
    double maxDrift = 0, firstTenth = 0, lastTenth = 0, finalDrift = 0, maxConstraint = 0;
    double wall = 0;
    int steps = 0;
    for (auto _ : state) {
        SimTK::State s = system.realizeTopology();
        system.realize(s, SimTK::Stage::Model);
        SimTK::Vector eta(numModes, 0.0);
        eta[0] = 0.01 * std::sqrt(model->getMass_kg()) * 0.2;
        eta[1] = 0.3 * eta[0];
        plate.setModalAmplitudes(s, eta);
        hinge.setRate(s, 0.5);
        SimTK::RungeKuttaMersonIntegrator integ(system);
        integ.setAccuracy(1e-8);
        integ.setConstraintTolerance(1e-10);
        integ.initialize(s);
        const double E0 = system.calcEnergy(integ.getState());
        const Eigen::Vector2d com = model->getCenterOfMass();
        const double Erest = -model->getMass_kg() * g * com.norm();
        const double Escale = E0 - Erest;
        maxDrift = firstTenth = lastTenth = maxConstraint = 0;
        const auto t0 = std::chrono::steady_clock::now();
        for (int k = 1; k <= nSamples; ++k) {
            const double t = k * T1 / samplesPerPeriod;
            while (integ.getTime() < t * (1 - 1e-14)) integ.stepTo(t);
            const SimTK::State& sk = integ.getState();
            const double drift = (system.calcEnergy(sk) - E0) / Escale;
            maxDrift = std::max(maxDrift, std::abs(drift));
            if (k <= nSamples / 10) firstTenth = std::max(firstTenth, std::abs(drift));
            if (k > nSamples - nSamples / 10) lastTenth = std::max(lastTenth, std::abs(drift));
            finalDrift = drift;
            maxConstraint = std::max(maxConstraint, plate.calcConstraintError(sk));
        }
        wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        steps = integ.getNumStepsTaken();
    }
    state.counters["periods"] = periods;
    state.counters["modes"] = numModes;
    state.counters["f1_Hz"] = model->getNaturalFrequency_Hz(0);
    state.counters["sim_time_s"] = periods * T1;
    state.counters["max_rel_energy_drift"] = maxDrift;
    state.counters["drift_first_tenth"] = firstTenth;
    state.counters["drift_last_tenth"] = lastTenth;
    state.counters["final_rel_energy_drift"] = finalDrift;
    state.counters["max_constraint_error_m"] = maxConstraint;
    state.counters["steps_per_period"] = double(steps) / periods;
    state.counters["realtime_ratio"] = periods * T1 / wall;
}

}  // namespace

// {periods, retained modes}. One iteration each: the run is the measurement.
BENCHMARK(Soak)
    ->ArgNames({"periods", "modes"})
    ->Args({500, 3})
    ->Args({500, 4})
    ->Args({5000, 3})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

BENCHMARK_MAIN();
