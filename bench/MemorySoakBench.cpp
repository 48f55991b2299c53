// Memory soak: long renders, long study sweeps and long scenario runs under
// a memory cap, reporting peak resident memory against run length. Flat
// figures across the lengths mean a run's memory does not depend on how
// long it is; the unit tests (RenderMemoryTest, StudySweepMemoryTest,
// ScenarioMemoryTest) check the same at small sizes.
//
// Cap: main() sets RLIMIT_AS (address space) to kMemoryCap_MB before any
// benchmark runs; the ffmpeg processes that assemble the videos inherit it.
// A run that needed more would fail (allocation failure, or ffmpeg exiting
// with an error, which assembleVideo reports) instead of finishing.
//
// Benchmarks (one iteration each: the run is the measurement):
//   RenderSoak/frames:N     the flagship scenario's wing (Section 4, 6
//                           modes) drawn as `flexfold run` draws it (its
//                           ScenarioRenderer: 640 x 480, antialiasing 2,
//                           plate surface 41 x 25, captions), N frames
//                           written as PNG, then assembled into an MP4 and a
//                           GIF (ffmpeg). The states are made, not
//                           integrated: the fold follows the scenario's
//                           prescribed schedule in time and the modal
//                           amplitudes a sine, so the cost is the renderer's.
//   SweepSoak/cases:N       a torque sweep of N cases (Section 3 wing,
//                           nonlinear, 3 modes, 0.2 s each), one worker.
//   ScenarioSoak/duration_s:T   the flagship scenario (frames off) run for T s.
// Counters (MB = 2^20 bytes):
//   rss_MB            resident memory of this process after the run
//   peak_rss_MB       this process's peak resident memory so far (VmHWM;
//                     the benchmarks of a family run shortest first, so a
//                     value that stays put means the longer run needed no more)
//   ffmpeg_*_peak_MB  peak resident memory of each ffmpeg pass (RenderSoak)
//
//   run: build/bench/MemorySoakBench
#include "flexfold/render/FrameReporter.h"
#include "flexfold/scenes/ScenarioRenderer.h"
#include "flexfold/studies/Studies.h"
#include "flexfold/wing/Scenario.h"

// The tests' memory probes (/proc readers), shared rather than copied.
#include "../tests/support/MemoryProbe.h"
#include "../tests/support/SmallWing.h"

#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using flexfold::test::peakResidentBytes;
using flexfold::test::residentBytes;

constexpr long long kMemoryCap_MB = 1536;
constexpr double kMB = 1024.0 * 1024.0;

// The source tree (FLEXFOLD_SOURCE_DIR, set by bench/CMakeLists.txt), for the
// shipped scenario and wing files.
const std::string kSource = FLEXFOLD_SOURCE_DIR;

std::string scratch(const std::string& name) {
    const fs::path dir =
        fs::temp_directory_path() / ("flexfold-memory-soak-" + std::to_string(::getpid())) / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir.string();
}

void setMemoryCounters(benchmark::State& state) {
    state.counters["rss_MB"] = double(residentBytes()) / kMB;
    state.counters["peak_rss_MB"] = double(peakResidentBytes()) / kMB;
}

flexfold::ScenarioSpec flagship() {
    return flexfold::loadScenarioFile(kSource + "/examples/scenarios/fold-0-40-0.toml");
}

void RenderSoak(benchmark::State& state) {
    const int frames = static_cast<int>(state.range(0));
    const flexfold::ScenarioSpec spec = flagship();
    const std::string dir = scratch("render-" + std::to_string(frames));
    std::vector<long long> ffmpegPeaks;
    for (auto _ : state) {
        flexfold::ScenarioRun run(spec);
        const flexfold::ScenarioRenderer drawing(run, dir, "soak");
        const flexfold::FlexiblePlate& plate = run.getWing().getOuterPlate();
        SimTK::State s = run.getInitialState();
        for (int i = 0; i < frames; ++i) {
            const double t = std::fmod(double(i) / spec.frames.fps, spec.duration_s);
            s.updTime() = t;
            SimTK::Vector eta(plate.getNumModes(), 0.0);
            eta[0] = 2e-3 * std::sin(2 * SimTK::Pi * 1.3 * t);
            plate.setModalAmplitudes(s, eta);
            run.getSystem().realize(s, SimTK::Stage::Position);
            drawing.drawFrame(s);
        }
        flexfold::test::ChildPeakMemory probe("ffmpeg");
        if (!flexfold::assembleVideo(dir, spec.frames.fps, dir + "/soak.mp4", dir + "/soak.gif")) {
            state.SkipWithError("ffmpeg is not on PATH");
        }
        ffmpegPeaks = probe.stop();
    }
    state.counters["frames"] = frames;
    setMemoryCounters(state);
    const char* names[] = {"ffmpeg_mp4_peak_MB", "ffmpeg_palette_peak_MB", "ffmpeg_gif_peak_MB"};
    for (size_t k = 0; k < ffmpegPeaks.size() && k < 3; ++k)
        state.counters[names[k]] = double(ffmpegPeaks[k]) / kMB;
    fs::remove_all(dir);
}

void SweepSoak(benchmark::State& state) {
    const int cases = static_cast<int>(state.range(0));
    const std::string dir = scratch("sweep-" + std::to_string(cases));
    fs::copy_file(kSource + "/examples/models/section3-wing.toml", dir + "/wing.toml",
                  fs::copy_options::overwrite_existing);
    std::ofstream(dir + "/base.toml") << flexfold::test::studyBaseScenarioToml(3, "0.2");
    std::string freqs;
    for (int k = 0; k < cases; ++k) freqs += (k ? ", " : "") + std::to_string(0.5 + 0.1 * k);
    const std::string study =
        "study = \"torque-sweep\"\nscenario = \"base.toml\"\n"
        "fidelities = [\"nonlinear\"]\n[torque]\nfrequencies_Hz = [" +
        freqs + "]\namplitudes_N_m = [0.04]\nend_s = 0.15\nwindow_start_s = 0.1\n";
    const flexfold::StudySpec spec = flexfold::parseStudyText(study, dir + "/study.toml", dir);
    for (auto _ : state) {
        flexfold::StudyOptions o;
        o.outDir = dir + "/out";
        o.threads = 1;
        if (!flexfold::runStudy(spec, o).complete)
            state.SkipWithError("the sweep did not complete");
    }
    state.counters["cases"] = cases;
    setMemoryCounters(state);
    fs::remove_all(dir);
}

void ScenarioSoak(benchmark::State& state) {
    flexfold::ScenarioSpec spec = flagship();
    spec.duration_s = double(state.range(0));
    spec.frames.enabled = false;
    const std::string dir = scratch("scenario-" + std::to_string(state.range(0)));
    for (auto _ : state) {
        flexfold::ScenarioRun run(spec);
        flexfold::ScenarioRunOptions o;
        o.outDir = dir;
        if (!run.run(o).complete) state.SkipWithError("the run did not complete");
    }
    state.counters["duration_s"] = spec.duration_s;
    setMemoryCounters(state);
    fs::remove_all(dir);
}

}  // namespace

BENCHMARK(RenderSoak)
    ->ArgName("frames")
    ->Arg(100)
    ->Arg(300)
    ->Arg(900)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK(SweepSoak)->ArgName("cases")->Arg(8)->Arg(32)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(ScenarioSoak)
    ->ArgName("duration_s")
    ->Arg(8)
    ->Arg(24)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

int main(int argc, char** argv) {
    const rlimit cap{static_cast<rlim_t>(kMemoryCap_MB) << 20, static_cast<rlim_t>(kMemoryCap_MB)
                                                                   << 20};
    if (setrlimit(RLIMIT_AS, &cap) != 0) {
        std::perror("MemorySoakBench: setrlimit(RLIMIT_AS)");
        return 1;
    }
    std::printf(
        "MemorySoakBench: address space capped at %lld MB (this process and its ffmpeg children)\n",
        kMemoryCap_MB);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
