// Cost of building the plate modal model (integrals + Ritz eigenproblem) and
// of extracting modal data, against basis size and quadrature order, on the
// paper's Section 4 swept outer plate.
#include "flexfold/element/PlateModel.h"

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

flexfold::Planform section4OuterPlate() {
    const double deg = 3.14159265358979323846 / 180.0;
    flexfold::Planform p;
    p.span_m = 0.2;
    p.rootChord_m = 0.8 - 0.4 * (std::tan(27 * deg) + std::tan(4 * deg));
    p.leadingEdgeSweep_rad = 27 * deg;
    p.trailingEdgeSweep_rad = -4 * deg;
    return p;
}

flexfold::PlateModelOptions options(flexfold::BasisKind kind, int ns, int nc, int qs = 0,
                                    int qc = 0) {
    flexfold::PlateModelOptions o;
    o.basis = kind;
    o.spanwiseFunctions = ns;
    o.chordwiseFunctions = nc;
    o.quadratureOrderSpan = qs;
    o.quadratureOrderChord = qc;
    return o;
}

// Build + calcModalData(all modes) against the basis size n x (n - 1),
// default (automatic, converged) quadrature.
void buildVsModes(benchmark::State& state, flexfold::BasisKind kind) {
    const int n = static_cast<int>(state.range(0));
    const flexfold::Planform pf = section4OuterPlate();
    const flexfold::Material mat;
    int modes = 0, qs = 0, qc = 0;
    for (auto _ : state) {
        const flexfold::PlateModel pm(pf, mat, options(kind, n, n - 1));
        const flexfold::ModalData md = pm.calcModalData(std::min(12, pm.getNumModes()));
        benchmark::DoNotOptimize(md.F[2](0, 0));
        modes = pm.getNumModes();
        qs = pm.getQuadratureOrderSpan();
        qc = pm.getQuadratureOrderChord();
    }
    state.counters["functions"] = modes;
    state.counters["quad_span"] = qs;
    state.counters["quad_chord"] = qc;
}

void BM_BuildPolynomial(benchmark::State& s) {
    buildVsModes(s, flexfold::BasisKind::Polynomial);
}
void BM_BuildBeam(benchmark::State& s) {
    buildVsModes(s, flexfold::BasisKind::BeamFunctions);
}
BENCHMARK(BM_BuildPolynomial)->DenseRange(2, 12, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildBeam)->DenseRange(2, 12, 2)->Unit(benchmark::kMillisecond);

// The 6 x 5 polynomial default model (the project's default options).
void BM_BuildDefault6x5(benchmark::State& state) {
    const flexfold::Planform pf = section4OuterPlate();
    for (auto _ : state) {
        const flexfold::PlateModel pm(pf, flexfold::Material());
        benchmark::DoNotOptimize(pm.getLambda(0));
    }
}
BENCHMARK(BM_BuildDefault6x5)->Unit(benchmark::kMillisecond);

// Against the quadrature order (same order in both directions), 6 x 5 basis.
void BM_BuildVsQuadratureOrder(benchmark::State& state) {
    const int q = static_cast<int>(state.range(0));
    const flexfold::Planform pf = section4OuterPlate();
    for (auto _ : state) {
        const flexfold::PlateModel pm(pf, flexfold::Material(),
                                      options(flexfold::BasisKind::Polynomial, 6, 5, q, q));
        benchmark::DoNotOptimize(pm.getLambda(0));
    }
}
BENCHMARK(BM_BuildVsQuadratureOrder)
    ->Arg(8)
    ->Arg(12)
    ->Arg(16)
    ->Arg(24)
    ->Arg(32)
    ->Arg(48)
    ->Unit(benchmark::kMillisecond);

// calcModalData alone (projections of the precomputed basis tables).
void BM_CalcModalData(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    const flexfold::PlateModel pm(section4OuterPlate(), flexfold::Material(),
                                  options(flexfold::BasisKind::Polynomial, 8, 7));
    for (auto _ : state) {
        const flexfold::ModalData md = pm.calcModalData(n);
        benchmark::DoNotOptimize(md.F[0](0, 0));
    }
}
BENCHMARK(BM_CalcModalData)->Arg(3)->Arg(6)->Arg(12)->Arg(24)->Unit(benchmark::kMicrosecond);

// One evaluation of all of 12 modes at a point (what a renderer or a load
// integration calls per point).
void BM_EvalModes12(benchmark::State& state) {
    const flexfold::PlateModel pm(section4OuterPlate(), flexfold::Material(),
                                  options(flexfold::BasisKind::Polynomial, 8, 7));
    flexfold::FieldValue out[12];
    for (auto _ : state) {
        pm.evalModes(12, 0.13, 0.3, out);
        benchmark::DoNotOptimize(out[11].w);
    }
}
BENCHMARK(BM_EvalModes12)->Unit(benchmark::kNanosecond);

void BM_EvalH1(benchmark::State& state) {
    const flexfold::PlateModel pm(section4OuterPlate(), flexfold::Material(),
                                  options(flexfold::BasisKind::Polynomial, 8, 7));
    for (auto _ : state) benchmark::DoNotOptimize(pm.evalH1(0, 1, 0.13, 0.3));
}
BENCHMARK(BM_EvalH1)->Unit(benchmark::kMicrosecond);

// All 6 x 6 pairs of H1 and H2 at a point in one call.
void BM_EvalHAllPairs6(benchmark::State& state) {
    const flexfold::PlateModel pm(section4OuterPlate(), flexfold::Material(),
                                  options(flexfold::BasisKind::Polynomial, 8, 7));
    double H1[36], H2[36];
    for (auto _ : state) {
        pm.evalH(6, 0.13, 0.3, H1, H2);
        benchmark::DoNotOptimize(H1[35] + H2[35]);
    }
}
BENCHMARK(BM_EvalHAllPairs6)->Unit(benchmark::kMicrosecond);

// Membrane foreshortening: the extra precomputation (one in-plane
// Ritz problem per mode pair and the quartic tensor over pairs) against the
// number of membrane modes, 8 x 7 bending basis, 10 x 10 in-plane functions.
// Compare with BM_BuildFibre8x7 (the fibre-wise forms of all 56 functions).
void BM_BuildMembraneVsModes(benchmark::State& state) {
    flexfold::PlateModelOptions o = options(flexfold::BasisKind::Polynomial, 8, 7);
    o.foreshortening = flexfold::ForeshorteningModel::Membrane;
    o.membraneModes = static_cast<int>(state.range(0));
    for (auto _ : state) {
        const flexfold::PlateModel pm(section4OuterPlate(), flexfold::Material(), o);
        benchmark::DoNotOptimize(pm.getLambda(0));
    }
    state.counters["pairs"] = o.membraneModes * (o.membraneModes + 1) / 2;
}
BENCHMARK(BM_BuildMembraneVsModes)
    ->Arg(4)
    ->Arg(8)
    ->Arg(12)
    ->Arg(16)
    ->Arg(24)
    ->Arg(32)
    ->Unit(benchmark::kMillisecond);

void BM_BuildFibre8x7(benchmark::State& state) {
    const flexfold::PlateModelOptions o = options(flexfold::BasisKind::Polynomial, 8, 7);
    for (auto _ : state) {
        const flexfold::PlateModel pm(section4OuterPlate(), flexfold::Material(), o);
        benchmark::DoNotOptimize(pm.getLambda(0));
    }
}
BENCHMARK(BM_BuildFibre8x7)->Unit(benchmark::kMillisecond);

// Against the in-plane basis size (k x k functions per component), 12 modes.
void BM_BuildMembraneVsInPlaneBasis(benchmark::State& state) {
    flexfold::PlateModelOptions o = options(flexfold::BasisKind::Polynomial, 8, 7);
    o.foreshortening = flexfold::ForeshorteningModel::Membrane;
    o.membraneModes = 12;
    o.inPlaneSpanwiseFunctions = o.inPlaneChordwiseFunctions = static_cast<int>(state.range(0));
    for (auto _ : state) {
        const flexfold::PlateModel pm(section4OuterPlate(), flexfold::Material(), o);
        benchmark::DoNotOptimize(pm.getLambda(0));
    }
}
BENCHMARK(BM_BuildMembraneVsInPlaneBasis)
    ->Arg(4)
    ->Arg(6)
    ->Arg(8)
    ->Arg(10)
    ->Arg(12)
    ->Arg(16)
    ->Unit(benchmark::kMillisecond);

// The quartic's gradient (the membrane force of the element) per call.
void BM_MembraneGradient(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    flexfold::PlateModelOptions o = options(flexfold::BasisKind::Polynomial, 8, 7);
    o.foreshortening = flexfold::ForeshorteningModel::Membrane;
    o.membraneModes = n;
    const flexfold::PlateModel pm(section4OuterPlate(), flexfold::Material(), o);
    const Eigen::VectorXd eta = Eigen::VectorXd::Constant(n, 1e-4);
    for (auto _ : state) {
        const Eigen::VectorXd g = pm.calcMembraneEnergyGradient(eta);
        benchmark::DoNotOptimize(g(0));
    }
}
BENCHMARK(BM_MembraneGradient)->Arg(4)->Arg(8)->Arg(12)->Unit(benchmark::kMicrosecond);

// All 6 x 6 membrane pairs at a point (evalH with the membrane model).
void BM_EvalHMembrane6(benchmark::State& state) {
    flexfold::PlateModelOptions o = options(flexfold::BasisKind::Polynomial, 8, 7);
    o.foreshortening = flexfold::ForeshorteningModel::Membrane;
    o.membraneModes = 6;
    const flexfold::PlateModel pm(section4OuterPlate(), flexfold::Material(), o);
    double H1[36], H2[36];
    for (auto _ : state) {
        pm.evalH(6, 0.13, 0.3, H1, H2);
        benchmark::DoNotOptimize(H1[35] + H2[35]);
    }
}
BENCHMARK(BM_EvalHMembrane6)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
