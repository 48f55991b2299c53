// Long renders in bounded memory: the memory a render needs does not depend
// on how many frames it draws. Each check runs a short and a three times
// longer job of the same kind and compares the memory after them, with a
// margin well below what keeping one frame-sized buffer per frame would add:
//  - frames drawn and written by one renderer (FrameReporter) in this
//    process: resident memory after N warm-up frames and after 3N more;
//  - renderers made and destroyed one after another (one per study case);
//  - the ffmpeg passes of assembleVideo (MP4 and GIF) over N and over 3N
//    frames: each pass's peak resident memory.
#include "flexfold/render/FrameReporter.h"
#include "flexfold/render/OffscreenRenderer.h"
#include "flexfold/render/ShadedSurface.h"

#include "support/MemoryProbe.h"
#include "support/ScratchDir.h"
#include "support/TestSupport.h"

#include <Simbody.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using flexfold::FrameReporter;
using flexfold::Image;
using flexfold::OffscreenRenderer;
using flexfold::ShadedSurface;
using flexfold::test::residentBytes;

constexpr long long kMB = 1024 * 1024;

const flexfold::test::ScratchDir kScratch("flexfold-memory-test-");

std::string freshDir(const std::string& name) {
    return kScratch.freshDir(name);
}

// A flag on the pendulum: a grid surface whose shape and scalar field
// follow the pendulum's angle, so every frame has new geometry.
class Flag : public flexfold::SurfaceSource {
public:
    explicit Flag(const SimTK::MobilizedBody& body) : body_(body) {}
    void appendSurfaces(const SimTK::State& s,
                        std::vector<ShadedSurface>& surfaces) const override {
        const SimTK::Transform& X_GB = body_.getBodyTransform(s);
        const double q = body_.getOneQ(s, 0);
        surfaces.push_back(flexfold::makeGridSurface(
            17, 9,
            [&](double u, double v) {
                return X_GB * SimTK::Vec3(0.1 + 0.4 * u, 0.2 * v, 0.05 * std::sin(3 * u + 5 * q));
            },
            [&](double u, double v) { return std::sin(3 * u + 5 * q) * (0.5 + v); }));
        ShadedSurface glass = flexfold::makeGridSurface(5, 5, [&](double u, double v) {
            return X_GB * SimTK::Vec3(-0.3 + 0.2 * u, 0.2 * v, 0.1);
        });
        glass.opacity = 0.5;
        glass.showMeshLines = true;
        surfaces.push_back(std::move(glass));
    }

private:
    const SimTK::MobilizedBody& body_;
};

// A pendulum with a sphere, a rod, a wireframe box, a point, text and the
// flag: every drawing path of the renderer (opaque and transparent
// triangles, lines of several widths, points, text, colour bar, grid).
struct PendulumScene {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter{system};
    SimTK::GeneralForceSubsystem forces{system};
    std::unique_ptr<SimTK::MobilizedBody::Pin> pin;
    SimTK::State state;

    PendulumScene() {
        SimTK::Body::Rigid bob(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::Inertia(0.01)));
        bob.addDecoration(SimTK::Transform(), SimTK::DecorativeSphere(0.1).setColor(SimTK::Red));
        bob.addDecoration(SimTK::Vec3(0, 0.5, 0), SimTK::DecorativeCylinder(0.015, 0.5));
        bob.addDecoration(SimTK::Vec3(0.2, 0, 0),
                          SimTK::DecorativeBrick(SimTK::Vec3(0.05))
                              .setRepresentation(SimTK::DecorativeGeometry::DrawWireframe));
        bob.addDecoration(SimTK::Vec3(0, -0.15, 0), SimTK::DecorativePoint().setLineThickness(3));
        bob.addDecoration(SimTK::Vec3(0, 0.1, 0), SimTK::DecorativeText("bob"));
        pin = std::make_unique<SimTK::MobilizedBody::Pin>(matter.Ground(), SimTK::Transform(), bob,
                                                          SimTK::Transform(SimTK::Vec3(0, 1, 0)));
        state = system.realizeTopology();
    }

    std::shared_ptr<OffscreenRenderer> makeRenderer(int width, int height, int aa) const {
        auto r = std::make_shared<OffscreenRenderer>(width, height, aa);
        r->addSurfaceSource(std::make_shared<Flag>(*pin));
        r->setCaption("memory");
        return r;
    }

    // The state of frame i: the pendulum at a new angle and time.
    const SimTK::State& frame(int i) {
        state.updTime() = 0.05 * i;
        pin->setAngle(state, 0.8 * std::sin(0.1 * i));
        system.realize(state, SimTK::Stage::Position);
        return state;
    }
};

// Frames drawn and written by one renderer, as a scenario run does: the
// memory after N warm-up frames and after 3N more is the same to a margin
// that one leaked frame (the output image as RGBA) per frame would exceed
// by more than four times.
TEST(RenderMemory, ResidentMemoryDoesNotGrowWithTheNumberOfFrames) {
    constexpr int kW = 160, kH = 120, kAA = 2, kN = 40;
    constexpr long long kMargin = 2 * kMB;
    constexpr long long kOneFrameLeak = 3LL * kN * kW * kH * 4;  // 3N frames, RGBA
    static_assert(kOneFrameLeak > 4 * kMargin, "the margin must catch a per-frame leak");

    PendulumScene scene;
    const std::string dir = freshDir("frames");
    FrameReporter frames(scene.system, scene.makeRenderer(kW, kH, kAA), dir, 0.05);
    frames.setTimeCaption("t = %.2f s");
    int i = 0;
    for (; i < kN; ++i) frames.handleEvent(scene.frame(i));
    const long long afterWarmUp = residentBytes();
    for (; i < 4 * kN; ++i) frames.handleEvent(scene.frame(i));
    const long long afterLong = residentBytes();
    std::printf(
        "[ memory ] %d x %d, antialiasing %d: %.1f MB after %d frames, %.1f MB after %d more\n", kW,
        kH, kAA, double(afterWarmUp) / kMB, kN, double(afterLong) / kMB, 3 * kN);
    ASSERT_EQ(frames.getNumFrames(), 4 * kN);
    ASSERT_TRUE(fs::exists(frames.getFramePath(4 * kN - 1)));
    EXPECT_LE(afterLong - afterWarmUp, kMargin)
        << "resident memory " << afterWarmUp / kMB << " MB after " << kN << " frames, "
        << afterLong / kMB << " MB after " << 3 * kN << " more (" << kW << " x " << kH
        << ", antialiasing " << kAA << ")";
}

// Renderers made, used and destroyed one after another (a study draws one
// per case): each releases its GL context and buffers. The margin is well
// below 3N supersampled buffers.
TEST(RenderMemory, RenderersMadeOneAfterAnotherReleaseTheirMemory) {
    constexpr int kW = 160, kH = 120, kAA = 2, kN = 6;
    constexpr long long kMargin = 1 * kMB;
    constexpr long long kOneBufferLeak = 3LL * kN * (kW * kAA) * (kH * kAA) * 4;
    static_assert(kOneBufferLeak > 4 * kMargin, "the margin must catch a per-renderer leak");

    PendulumScene scene;
    auto drawWithNewRenderer = [&](int i) {
        auto renderer = scene.makeRenderer(kW, kH, kAA);
        const Image a = renderer->render(scene.system, scene.frame(i));
        const Image b = renderer->render(scene.system, scene.frame(i + 1));
        ASSERT_EQ(a.width, kW);
        ASSERT_EQ(b.height, kH);
    };
    int i = 0;
    for (; i < kN; ++i) drawWithNewRenderer(i);
    const long long afterWarmUp = residentBytes();
    for (; i < 4 * kN; ++i) drawWithNewRenderer(i);
    const long long afterLong = residentBytes();
    std::printf("[ memory ] %.1f MB after %d renderers, %.1f MB after %d more\n",
                double(afterWarmUp) / kMB, kN, double(afterLong) / kMB, 3 * kN);
    EXPECT_LE(afterLong - afterWarmUp, kMargin)
        << "resident memory " << afterWarmUp / kMB << " MB after " << kN << " renderers, "
        << afterLong / kMB << " MB after " << 3 * kN << " more";
}

// Frames of a moving pattern (cheap to make, and not trivial to encode).
void writePatternFrames(const std::string& dir, int count, int width, int height) {
    for (int i = 0; i < count; ++i) {
        Image img(width, height);
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                std::uint8_t* p = &img.rgb[(static_cast<size_t>(y) * width + x) * 3];
                p[0] = static_cast<std::uint8_t>(x + 3 * i);
                p[1] = static_cast<std::uint8_t>(y * 2 + i);
                p[2] = static_cast<std::uint8_t>(((x / 16 + y / 16 + i / 4) % 2) * 200);
            }
        img.writePng(flexfold::frameFileName(dir, i));
    }
}

// assembleVideo over N and over 3N frames: every ffmpeg pass (the MP4, and
// each pass of the GIF) peaks at the same resident memory to a margin far
// below 2N frames held as RGBA (ffmpeg's pixel format for the palette
// filters). N is above x264's lookahead (40 frames), which fills up once.
TEST(RenderMemory, VideoAssemblyMemoryDoesNotGrowWithTheNumberOfFrames) {
    FLEXFOLD_REQUIRE_TOOL(!flexfold::findFfmpeg().empty(), "ffmpeg is not on PATH");
    constexpr int kW = 320, kH = 240, kN = 60;
    constexpr long long kMargin = 8 * kMB;
    constexpr long long kOneFrameLeak = 2LL * kN * kW * kH * 4;
    static_assert(kOneFrameLeak > 4 * kMargin, "the margin must catch a per-frame buffer");

    const std::string shortDir = freshDir("video-short"), longDir = freshDir("video-long");
    writePatternFrames(longDir, 3 * kN, kW, kH);
    for (int i = 0; i < kN; ++i)
        fs::create_hard_link(flexfold::frameFileName(longDir, i),
                             flexfold::frameFileName(shortDir, i));

    auto peaksOf = [&](const std::string& dir) {
        flexfold::test::ChildPeakMemory probe("ffmpeg");
        std::ostringstream log;
        EXPECT_TRUE(flexfold::assembleVideo(dir, 20, dir + "/run.mp4", dir + "/run.gif", log))
            << log.str();
        EXPECT_TRUE(fs::exists(dir + "/run.mp4"));
        EXPECT_TRUE(fs::exists(dir + "/run.gif"));
        return probe.stop();
    };
    const std::vector<long long> shortPeaks = peaksOf(shortDir);
    const std::vector<long long> longPeaks = peaksOf(longDir);
    ASSERT_FALSE(shortPeaks.empty()) << "no ffmpeg process was seen";
    ASSERT_EQ(shortPeaks.size(), longPeaks.size());
    for (size_t k = 0; k < shortPeaks.size(); ++k) {
        std::printf(
            "[ memory ] ffmpeg pass %zu of %zu: peak %.1f MB for %d frames, %.1f MB for %d\n",
            k + 1, shortPeaks.size(), double(shortPeaks[k]) / kMB, kN, double(longPeaks[k]) / kMB,
            3 * kN);
        EXPECT_LE(longPeaks[k] - shortPeaks[k], kMargin)
            << "ffmpeg pass " << k + 1 << " of " << shortPeaks.size() << ": peak "
            << shortPeaks[k] / kMB << " MB for " << kN << " frames, " << longPeaks[k] / kMB
            << " MB for " << 3 * kN << " (" << kW << " x " << kH << ")";
    }
    // No palette file is left behind.
    EXPECT_FALSE(fs::exists(longDir + "/run.gif.palette.png"));
}

}  // namespace
