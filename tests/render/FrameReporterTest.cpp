// FrameReporter during a TimeStepper run, the contact sheet, and video
// assembly with ffmpeg, its frames counted by ffprobe (skipped when ffmpeg is
// not installed, a failure in CI: FLEXFOLD_REQUIRE_TOOL).
#include "flexfold/render/FrameReporter.h"
#include "support/ImageRegions.h"
#include "support/ScratchDir.h"
#include "support/TestSupport.h"
#include "support/VideoProbe.h"

#include <Simbody.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using flexfold::FrameReporter;
using flexfold::Image;
using flexfold::OffscreenRenderer;

const flexfold::test::ScratchDir kScratch("flexfold-frames-test-");

std::string freshDir(const std::string& name) {
    return kScratch.freshDir(name);
}

// A pendulum released from 1 rad, rendered every 0.05 s over 0.5 s
// (160 x 120, antialiasing 2, a one-line time caption).
struct PendulumRun {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter{system};
    SimTK::GeneralForceSubsystem forces{system};
    FrameReporter* frames = nullptr;
    SimTK::State last;  ///< the state at 0.5 s

    explicit PendulumRun(const std::string& folder) {
        SimTK::Force::UniformGravity gravity(forces, matter, SimTK::Vec3(0, -9.81, 0));
        SimTK::Body::Rigid bob(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::Inertia(0.01)));
        bob.addDecoration(SimTK::Transform(), SimTK::DecorativeSphere(0.1).setColor(SimTK::Red));
        bob.addDecoration(SimTK::Vec3(0, 0.5, 0), SimTK::DecorativeCylinder(0.015, 0.5));
        SimTK::MobilizedBody::Pin pin(matter.Ground(), SimTK::Transform(), bob,
                                      SimTK::Transform(SimTK::Vec3(0, 1, 0)));
        auto renderer = std::make_shared<OffscreenRenderer>(160, 120, 2);
        renderer->setCamera(
            flexfold::Camera::front().setAutoFit(false).setTarget({0, -0.5, 0}).setDistance(4));
        frames = new FrameReporter(system, renderer, folder, 0.05);
        frames->setTimeCaption("t = %.2f s");
        system.addEventReporter(frames);  // the System adopts it
        SimTK::State s = system.realizeTopology();
        pin.setAngle(s, 1.0);
        SimTK::RungeKuttaMersonIntegrator integ(system);
        integ.setAccuracy(1e-6);
        SimTK::TimeStepper ts(system, integ);
        ts.initialize(s);
        ts.stepTo(0.5);
        last = ts.getState();
    }
};

// The rows of the pendulum frames' time caption.
const flexfold::test::PixelBox kCaption = flexfold::test::captionBand(160, 120, 2, 1);

TEST(FrameReporter, WritesOneNumberedFramePerReportingInterval) {
    const std::string dir = freshDir("pendulum");
    PendulumRun run(dir);
    // Reports at t = 0, 0.05, ..., 0.5: floor(0.5 / 0.05) + 1 = 11 frames.
    ASSERT_EQ(run.frames->getNumFrames(), 11);
    const auto& times = run.frames->getFrameTimes();
    for (int i = 0; i < 11; ++i) {
        EXPECT_NEAR(times[static_cast<size_t>(i)], 0.05 * i, 1e-9);
        EXPECT_TRUE(fs::exists(run.frames->getFramePath(i))) << i;
    }
    EXPECT_EQ(fs::path(run.frames->getFramePath(7)).filename().string(), "frame_00007.png");
    EXPECT_FALSE(fs::exists(run.frames->getFramePath(11)));
    for (const auto& e : fs::directory_iterator(dir)) {
        EXPECT_NE(e.path().extension().string(), ".tmp") << e.path();
    }
    // The pendulum moved: first and last frames are full images and differ
    // below the time caption (which differs whatever is drawn).
    const Image first = Image::readPng(run.frames->getFramePath(0));
    const Image last = Image::readPng(run.frames->getFramePath(10));
    EXPECT_EQ(first.width, 160);
    EXPECT_EQ(first.height, 120);
    const long moved = flexfold::test::countDifferingPixelsOutside(first, last, kCaption);
    std::printf("first and last frames differ in %ld pixels below the caption\n", moved);
    EXPECT_GT(moved, 160 * 120 / 100);  // 1 % of the frame
    // The last pose drawn at another time differs in the caption only: the
    // band left out above holds the whole caption.
    SimTK::State later = run.last;
    later.setTime(0.75);
    run.frames->handleEvent(later);
    const Image again = Image::readPng(run.frames->getFramePath(11));
    EXPECT_GT(flexfold::test::countDifferingPixelsInside(last, again, kCaption), 0);
    EXPECT_EQ(flexfold::test::countDifferingPixelsOutside(last, again, kCaption), 0);
}

TEST(FrameReporter, RemovesStaleFramesButNothingElse) {
    const std::string dir = freshDir("stale");
    Image(4, 4).writePng(dir + "/frame_00099.png");
    { std::ofstream(dir + "/notes.txt") << "keep me"; }
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    auto renderer = std::make_shared<OffscreenRenderer>(32, 24, 1);
    FrameReporter reporter(system, renderer, dir, 0.1);
    EXPECT_FALSE(fs::exists(dir + "/frame_00099.png"));
    EXPECT_TRUE(fs::exists(dir + "/notes.txt"));
    EXPECT_THROW(FrameReporter(system, renderer, dir, 0.0), std::invalid_argument);
    EXPECT_THROW(FrameReporter(system, nullptr, dir, 0.1), std::invalid_argument);
    { std::ofstream(dir + "/plainfile") << "x"; }
    EXPECT_THROW(FrameReporter(system, renderer, dir + "/plainfile/sub", 0.1), std::runtime_error);
}

// n frames of 160 x 120 in dir, frame i of the colour (i * redStep, 100, 200).
std::vector<std::string> writeFrames(const std::string& dir, int n, int redStep) {
    std::vector<std::string> paths;
    for (int i = 0; i < n; ++i) {
        const std::string p = flexfold::frameFileName(dir, i);
        Image(160, 120, {static_cast<std::uint8_t>(redStep * i), 100, 200}).writePng(p);
        paths.push_back(p);
    }
    return paths;
}

TEST(FrameReporter, ContactSheetHasTheDocumentedSize) {
    const std::string dir = freshDir("sheet");
    const std::vector<std::string> paths = writeFrames(dir, 11, 20);
    const std::string out = dir + "/sheet.png";
    const Image sheet = flexfold::makeContactSheet(paths, 4, 40, out);
    // 4 columns of 40 px with 4-px gaps; 3 rows of 30 px (aspect 4:3).
    EXPECT_EQ(sheet.width, 4 * 40 + 5 * 4);
    EXPECT_EQ(sheet.height, 3 * 30 + 4 * 4);
    const Image back = Image::readPng(out);
    EXPECT_EQ(back, sheet);
    // Thumbnail 5 (row 1, column 1) carries frame 5's colour.
    EXPECT_EQ(sheet.getPixel(4 + 44 + 20, 4 + 34 + 15),
              (std::array<std::uint8_t, 3>{100, 100, 200}));
    EXPECT_THROW(flexfold::makeContactSheet({}, 4, 40, out), std::invalid_argument);
    EXPECT_THROW(flexfold::makeContactSheet(paths, 0, 40, out), std::invalid_argument);
    EXPECT_THROW(flexfold::makeContactSheet({dir + "/missing.png"}, 2, 40, out),
                 std::runtime_error);
}

TEST(FrameReporter, ContactSheetFramesAreSpreadEvenlyOverTheRun) {
    std::vector<std::string> all;
    for (int i = 0; i < 34; ++i) all.push_back("f" + std::to_string(i));
    // floor(i * 33 / 11) for i = 0 ... 11: first and last included.
    EXPECT_EQ(flexfold::pickContactSheetFrames(all, 12),
              (std::vector<std::string>{"f0", "f3", "f6", "f9", "f12", "f15", "f18", "f21", "f24",
                                        "f27", "f30", "f33"}));
    const std::vector<std::string> few = {"a", "b", "c"};
    EXPECT_EQ(flexfold::pickContactSheetFrames(few, 12), few);
    EXPECT_EQ(flexfold::pickContactSheetFrames(few, 1), std::vector<std::string>{"a"});
    EXPECT_EQ(flexfold::pickContactSheetFrames(few, 2), (std::vector<std::string>{"a", "c"}));
    EXPECT_TRUE(flexfold::pickContactSheetFrames({}, 12).empty());
    try {
        flexfold::pickContactSheetFrames(few, 0);
        ADD_FAILURE() << "count 0 was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("count = 0 is not allowed (>= 1)"), std::string::npos)
            << e.what();
    }
}

TEST(FrameReporter, RunContactSheetShowsTwelveFramesInFourColumns) {
    const std::string dir = freshDir("run-sheet");
    const std::vector<std::string> paths = writeFrames(dir, 30, 8);
    const Image sheet = flexfold::makeRunContactSheet(paths, 160, dir + "/sheet.png");
    // 12 thumbnails of min(320, 160) = 160 x 120 px: 4 columns, 3 rows.
    EXPECT_EQ(sheet.width, 4 * 160 + 5 * 4);
    EXPECT_EQ(sheet.height, 3 * 120 + 4 * 4);
    // The last thumbnail (row 2, column 3) is the last frame.
    EXPECT_EQ(sheet.getPixel(4 + 3 * 164 + 80, 4 + 2 * 124 + 60),
              (std::array<std::uint8_t, 3>{8 * 29, 100, 200}));
    EXPECT_THROW(flexfold::makeRunContactSheet(paths, 0, dir + "/x.png"), std::invalid_argument);
}

// The videos hold every frame at the rate asked for: 11 frames at 20 fps,
// 0.55 s, at the frames' size.
TEST(FrameReporter, AssembleVideoMakesAnMp4AndAGifWithFfmpeg) {
    FLEXFOLD_REQUIRE_TOOL(!flexfold::findFfmpeg().empty() && flexfold::test::ffprobeIsAvailable(),
                          "ffmpeg and ffprobe (Debian package ffmpeg) not installed");
    const std::string dir = freshDir("video");
    PendulumRun run(dir);
    const std::string mp4 = dir + "/run.mp4", gif = dir + "/run.gif";
    std::ostringstream log;
    ASSERT_TRUE(flexfold::assembleVideo(dir, 20, mp4, gif, log)) << log.str();
    ASSERT_TRUE(fs::exists(mp4));
    ASSERT_TRUE(fs::exists(gif));
    EXPECT_FALSE(fs::exists(mp4 + ".tmp"));
    EXPECT_FALSE(fs::exists(gif + ".tmp"));
    std::ifstream in(mp4, std::ios::binary);
    char head[12] = {0};
    in.read(head, 12);
    EXPECT_EQ(std::string(head + 4, 4), "ftyp");  // an ISO media file
    std::ifstream g(gif, std::ios::binary);
    char ghead[6] = {0};
    g.read(ghead, 6);
    EXPECT_EQ(std::string(ghead, 3), "GIF");
    for (const auto& file : {std::make_pair(mp4, "h264"), std::make_pair(gif, "gif")}) {
        const flexfold::test::VideoProbe v = flexfold::test::probeVideo(file.first);
        ASSERT_TRUE(v.ok) << v.message;
        EXPECT_EQ(v.codec, file.second);
        EXPECT_EQ(v.width, 160) << file.first;
        EXPECT_EQ(v.height, 120) << file.first;
        EXPECT_EQ(v.frames, 11) << file.first;
        EXPECT_NEAR(v.duration_s, 11 / 20.0, 0.005) << file.first;
    }
}

TEST(FrameReporter, AssembleVideoSaysSoWhenFfmpegIsMissing) {
    const std::string dir = freshDir("noffmpeg");
    Image(16, 16).writePng(flexfold::frameFileName(dir, 0));
    const char* old = std::getenv("PATH");
    const std::string saved = old ? old : "";
    const std::string empty = freshDir("empty-path");
    setenv("PATH", empty.c_str(), 1);
    std::ostringstream log;
    const bool made = flexfold::assembleVideo(dir, 10, dir + "/x.mp4", "", log);
    setenv("PATH", saved.c_str(), 1);
    EXPECT_FALSE(made);
    EXPECT_NE(log.str().find("ffmpeg was not found"), std::string::npos) << log.str();
    EXPECT_FALSE(fs::exists(dir + "/x.mp4"));
    EXPECT_THROW(flexfold::assembleVideo(dir, 0, dir + "/x.mp4", "", log), std::invalid_argument);
    EXPECT_THROW(flexfold::assembleVideo(empty, 10, dir + "/x.mp4", "", log),
                 std::invalid_argument);
}

}  // namespace
