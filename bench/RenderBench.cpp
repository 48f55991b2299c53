// Frames per second of the headless renderer (OSMesa, llvmpipe) at 640x480
// and 1920x1080, without and with anti-aliasing (supersampling factor 2 and
// 3), on a scene of a few bodies plus a 40x40 shaded grid surface. One
// iteration is a whole frame: decoration collection, tessellation, GL
// drawing, glFinish, read-back and down-sampling (PNG encoding is measured
// separately). The first frame of each renderer (context creation, shader
// compilation) is excluded.
//
//   RenderBench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "flexfold/render/OffscreenRenderer.h"

#include <Simbody.h>
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

namespace {

class WavyPlate : public flexfold::SurfaceSource {
public:
    void appendSurfaces(const SimTK::State& s,
                        std::vector<flexfold::ShadedSurface>& out) const override {
        const double t = s.getTime();
        auto w = [t](double u, double v) {
            return 0.15 * u * u * std::cos(2 * t) + 0.04 * u * (v - 0.5);
        };
        out.push_back(flexfold::makeGridSurface(
            40, 40,
            [&](double u, double v) {
                return SimTK::Vec3(0.8 + 1.2 * u, -1.2 + w(u, v), -0.4 + 0.8 * v);
            },
            [&](double u, double v) { return w(u, v); }));
    }
};

struct Scene {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter{system};
    SimTK::GeneralForceSubsystem forces{system};
    SimTK::State state;

    Scene() {
        SimTK::Body::Rigid link(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::Inertia(0.1)));
        link.addDecoration(SimTK::Transform(),
                           SimTK::DecorativeSphere(0.08).setColor(SimTK::Vec3(0.85, 0.3, 0.2)));
        link.addDecoration(SimTK::Vec3(0, 0.25, 0), SimTK::DecorativeCylinder(0.02, 0.25));
        link.addDecoration(SimTK::Vec3(0.12, 0, 0),
                           SimTK::DecorativeBrick(SimTK::Vec3(0.06, 0.03, 0.1)));
        SimTK::MobilizedBody parent = matter.Ground();
        for (int i = 0; i < 4; ++i) {
            SimTK::MobilizedBody::Pin pin(parent, SimTK::Transform(), link,
                                          SimTK::Transform(SimTK::Vec3(0, 0.5, 0)));
            parent = pin;
        }
        matter.Ground().addBodyDecoration(
            SimTK::Transform(),
            SimTK::DecorativeBrick(SimTK::Vec3(0.2, 0.05, 0.2)).setColor(SimTK::Vec3(0.3)));
        state = system.realizeTopology();
        for (int i = 1; i <= 4; ++i) {
            matter.getMobilizedBody(SimTK::MobilizedBodyIndex(i)).setOneQ(state, 0, 0.3 * i);
        }
        system.realize(state, SimTK::Stage::Position);
    }
};

void BM_RenderFrame(benchmark::State& st) {
    const int w = static_cast<int>(st.range(0));
    const int h = static_cast<int>(st.range(1));
    const int aa = static_cast<int>(st.range(2));
    static Scene scene;
    flexfold::OffscreenRenderer r(w, h, aa);
    r.setBackgroundGradient(SimTK::Vec3(0.8, 0.84, 0.9), SimTK::Vec3(0.97));
    r.addSurfaceSource(std::make_shared<WavyPlate>());
    // Steady state: the first frame creates the context and buffers and
    // lets llvmpipe compile its shaders (about 0.1-0.3 s); not counted.
    r.render(scene.system, scene.state);
    for (auto _ : st) {
        flexfold::Image img = r.render(scene.system, scene.state);
        benchmark::DoNotOptimize(img.rgb.data());
    }
    st.counters["fps"] =
        benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
    st.SetLabel(std::to_string(w) + "x" + std::to_string(h) +
                (aa > 1 ? " AA x" + std::to_string(aa) : " no AA"));
}

BENCHMARK(BM_RenderFrame)
    ->Args({640, 480, 1})
    ->Args({640, 480, 2})
    ->Args({640, 480, 3})
    ->Args({1920, 1080, 1})
    ->Args({1920, 1080, 2})
    ->Args({1920, 1080, 3})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_WritePng(benchmark::State& st) {
    const int w = static_cast<int>(st.range(0));
    const int h = static_cast<int>(st.range(1));
    static Scene scene;
    flexfold::OffscreenRenderer r(w, h, 2);
    r.addSurfaceSource(std::make_shared<WavyPlate>());
    const flexfold::Image img = r.render(scene.system, scene.state);
    const std::string path = "/tmp/flexfold-render-bench.png";
    for (auto _ : st) img.writePng(path);
    std::remove(path.c_str());
    st.counters["fps"] =
        benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_WritePng)
    ->Args({640, 480})
    ->Args({1920, 1080})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
