// Cost against accuracy of every model of the hinged plate, in one run
// (docs/reference-models.md, section 5). Google Benchmark reports
// the time of one run (use --benchmark_repetitions=5 for medians); the
// counter `error` is the run's relative error against a converged reference
// computed once at start-up, so that time can be read at matched accuracy.
//
//  - Spinup/<model>/<n>: the Kane spin-up (Ωs = 6 rad/s, Ts = 15 s), first
//    8 s (past the peak lag at 6.8 s), accuracy 1e-6. Reference: Richardson
//    extrapolation of the 16- and 32-segment chains' peak tip deflection.
//    error = |peak − reference| / |reference|.
//  - Frequencies/<model>/<n>: the first five clamped frequencies of the
//    1 m x 0.5 m aluminium plate. Reference: Ritz 14 x 11. error = the
//    largest relative error of the five.
//  - CompareReferencesQuick: the whole `flexfold compare-references --quick`
//    study (spin-up, torque-driven swing, frequencies; CalculiX left out).
#include "flexfold/references/CompareReferences.h"
#include "flexfold/references/DirectModel.h"
#include "flexfold/references/KaneSpinup.h"
#include "flexfold/references/RigidSegmentGrid.h"
#include "flexfold/references/RigidSegmentPlate.h"
#include "flexfold/studies/Campbell.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace {

using namespace SimTK;

flexfold::SpinupOptions spinupOptions() {
    flexfold::SpinupOptions o;
    o.duration_s = 8;
    o.accuracy = 1e-6;              // the direct model
    o.integration.accuracy = 1e-6;  // FlexiblePlate and the chains (RK-Merson)
    return o;
}

double spinupReferencePeak() {
    static const double peak = [] {
        const flexfold::SpinupOptions o = spinupOptions();
        const double a = flexfold::runRigidSegmentSpinup(o, 16).minTipDeflection_m;
        const double b = flexfold::runRigidSegmentSpinup(o, 32).minTipDeflection_m;
        return (32.0 * 32 * b - 16.0 * 16 * a) / (32.0 * 32 - 16.0 * 16);
    }();
    return peak;
}

void report(benchmark::State& state, double peak) {
    const double ref = spinupReferencePeak();
    state.counters["error"] = std::abs(peak - ref) / std::abs(ref);
    state.counters["peak_m"] = peak;
}

void BM_SpinupFlexiblePlate(benchmark::State& state) {
    flexfold::SpinupOptions o = spinupOptions();
    o.numModes = int(state.range(0));
    double peak = 0;
    for (auto _ : state) peak = flexfold::runSpinup(o).minTipDeflection_m;
    report(state, peak);
}
BENCHMARK(BM_SpinupFlexiblePlate)
    ->Name("Spinup/NonlinearFlexiblePlate")
    ->Arg(3)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond);

void BM_SpinupDirect(benchmark::State& state) {
    flexfold::SpinupOptions o = spinupOptions();
    o.numModes = int(state.range(0));
    double peak = 0;
    for (auto _ : state) peak = flexfold::runDirectSpinup(o).minTipDeflection_m;
    report(state, peak);
}
BENCHMARK(BM_SpinupDirect)
    ->Name("Spinup/NonlinearDirect")
    ->Arg(3)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond);

void BM_SpinupSegments(benchmark::State& state) {
    const flexfold::SpinupOptions o = spinupOptions();
    double peak = 0;
    for (auto _ : state)
        peak = flexfold::runRigidSegmentSpinup(o, int(state.range(0))).minTipDeflection_m;
    report(state, peak);
}
BENCHMARK(BM_SpinupSegments)
    ->Name("Spinup/RigidSegments")
    ->Arg(4)
    ->Arg(8)
    ->Arg(12)
    ->Arg(16)
    ->Unit(benchmark::kMillisecond);

const std::vector<double>& ritzReference() {
    static const std::vector<double> ref = [] {
        const auto p = flexfold::makeCompareReferencesPlate(14);
        std::vector<double> w;
        for (int k = 0; k < 5; ++k) w.push_back(p->getNaturalFrequency_rad_s(k));
        return w;
    }();
    return ref;
}

void reportFrequencies(benchmark::State& state, const std::vector<double>& w) {
    const std::vector<double>& ref = ritzReference();
    double e = 0;
    for (int k = 0; k < 5; ++k) e = std::max(e, std::abs(w[k] - ref[k]) / ref[k]);
    state.counters["error"] = e;
}

void BM_FrequenciesRitz(benchmark::State& state) {
    std::vector<double> w(5);
    for (auto _ : state) {
        const auto p = flexfold::makeCompareReferencesPlate(int(state.range(0)));
        for (int k = 0; k < 5; ++k) w[k] = p->getNaturalFrequency_rad_s(k);
    }
    reportFrequencies(state, w);
}
BENCHMARK(BM_FrequenciesRitz)
    ->Name("Frequencies/Ritz")
    ->Arg(6)
    ->Arg(8)
    ->Unit(benchmark::kMillisecond);

void BM_FrequenciesGrid(benchmark::State& state) {
    const auto plate = flexfold::makeCompareReferencesPlate(6);
    const flexfold::RigidSegmentGridPlate gp =
        flexfold::RigidSegmentGridPlate::fromPlateModel(*plate);
    const int ny = int(state.range(0));
    std::vector<double> w;
    for (auto _ : state) {
        MultibodySystem sys;
        SimbodyMatterSubsystem matter(sys);
        GeneralForceSubsystem forces(sys);
        MobilizedBody ground = matter.Ground();
        const flexfold::RigidSegmentGrid grid(forces, ground, gp, 2 * ny, ny);
        State s = sys.realizeTopology();
        sys.realize(s, Stage::Position);
        w = grid.calcClampedFrequencies_rad_s(s);
    }
    reportFrequencies(state, w);
}
BENCHMARK(BM_FrequenciesGrid)
    ->Name("Frequencies/SegmentGrid")
    ->Arg(3)
    ->Arg(6)
    ->Arg(12)
    ->Unit(benchmark::kMillisecond);

// Rotating-frame frequencies under steady spin about the hinge line at
// Omega/omega0 = 0, 0.5, 1 (the spin-frequencies scenario's FlexiblePlate
// runs, precomputation included); counter k1 = d(omega1^2)/d(Omega^2), to
// be read against CalculiX's 0.1859 (graded 32 x 16, docs/reference-models.md 5).
void spinFrequencies(benchmark::State& state, flexfold::ForeshorteningModel fs) {
    flexfold::CampbellResult r;
    for (auto _ : state) {
        const auto plate = flexfold::makeCompareReferencesPlate(int(state.range(0)), fs);
        flexfold::CampbellOptions co;
        co.axis = flexfold::SpinAxis::HingeLine;
        co.maxSpinRatio = 1;
        co.numPoints = 3;
        co.numModes = 8;
        r = flexfold::runCampbell(plate, co);
    }
    const double w0 = 2 * SimTK::Pi * r.curves[0].frequencies_Hz[0][0];
    const double w1 = 2 * SimTK::Pi * r.curves[0].frequencies_Hz[2][0];
    state.counters["k1"] = (w1 * w1 - w0 * w0) / (r.spinRate_rad_s[2] * r.spinRate_rad_s[2]);
}
void BM_SpinFrequenciesFibre(benchmark::State& state) {
    spinFrequencies(state, flexfold::ForeshorteningModel::FibreWise);
}
void BM_SpinFrequenciesMembrane(benchmark::State& state) {
    spinFrequencies(state, flexfold::ForeshorteningModel::Membrane);
}
BENCHMARK(BM_SpinFrequenciesFibre)
    ->Name("SpinFrequencies/NonlinearFlexiblePlate")
    ->Arg(6)
    ->Arg(8)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SpinFrequenciesMembrane)
    ->Name("SpinFrequencies/MembraneFlexiblePlate")
    ->Arg(6)
    ->Arg(8)
    ->Unit(benchmark::kMillisecond);

void BM_CompareReferencesQuick(benchmark::State& state) {
    flexfold::CompareReferencesOptions o;
    o.makeQuick();  // as `compare-references --quick --no-calculix`
    o.calculix = false;
    for (auto _ : state) benchmark::DoNotOptimize(flexfold::runCompareReferences(o).rows.size());
}
BENCHMARK(BM_CompareReferencesQuick)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
