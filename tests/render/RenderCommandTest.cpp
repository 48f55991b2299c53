// `flexfold render --scenario`: the frames of a short folding-wing run in
// every fidelity (rigid included: a flat outer plate), with the plate cameras
// and a deformation scale chosen on the command line; the videos' frames
// counted by ffprobe (skipped without ffmpeg, a failure in CI).
#include "flexfold/render/FrameReporter.h"
#include "flexfold/render/Image.h"
#include "support/TestSupport.h"
#include "support/VideoProbe.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

const std::string kSource = FLEXFOLD_SOURCE_DIR;

std::string scenarioFile() {
    const std::string path = flexfold::test::tempPath("render-command.toml");
    std::ofstream f(path);
    f << "description = \"render test\"\nmodel = \"" << kSource
      << "/examples/models/section3-wing.toml\"\nfidelity = \"linear\"\nmodes = 3\n"
         "duration_s = 0.2\nreport_interval_s = 0.01\n[integrator]\naccuracy = 1e-6\n"
         "[hinges.root]\nmode = \"locked\"\n[hinges.fold]\nmode = \"free\"\n"
         "[hinges.fold.torque]\nkind = \"constant\"\namplitude_N_m = 0.5\n"
         "[frames]\nwidth_px = 160\nheight_px = 120\nantialiasing = 1\nfps = 10\n";
    return path;
}

TEST(RenderCommand, EveryFidelityRendersWithThePlateCamerasAndADeformationScale) {
    const std::string file = scenarioFile();
    const bool ffmpeg = !flexfold::findFfmpeg().empty();
    const bool ffprobe = flexfold::test::ffprobeIsAvailable();
    for (const char* fidelity : {"rigid", "linear", "nonlinear"}) {
        for (const char* camera : {"follow-plate", "on-plate"}) {
            const std::string out =
                flexfold::test::tempPath(std::string("render-") + fidelity + "-" + camera);
            const flexfold::test::CliRun r = flexfold::test::runCli(
                "render --scenario \"" + file + "\" --out \"" + out + "\" --fidelity " + fidelity +
                " --camera " + camera + " --deformation-scale 10");
            ASSERT_EQ(r.exitCode, 0) << fidelity << " " << camera << "\n" << r.err;
            const nlohmann::json j =
                nlohmann::json::parse(flexfold::test::readAll(out + "/summary.json"));
            EXPECT_EQ(j["frames"].get<int>(), 3) << fidelity;
            EXPECT_EQ(j["frames_folder"].get<std::string>(), out + "/frames");
            EXPECT_EQ(j["contact_sheet"].get<std::string>(), out + "/contact-sheet.png");
            EXPECT_TRUE(std::filesystem::exists(out + "/contact-sheet.png"));
            // The videos are named after the scenario file, when ffmpeg made
            // them, and hold the three frames at 10 fps.
            const std::string stem = std::filesystem::path(file).stem().string();
            EXPECT_EQ(j.contains("video_mp4"), ffmpeg);
            if (j.contains("video_mp4")) {
                EXPECT_EQ(j["video_mp4"].get<std::string>(), out + "/" + stem + ".mp4");
                EXPECT_EQ(j["video_gif"].get<std::string>(), out + "/" + stem + ".gif");
                if (ffprobe) {
                    const flexfold::test::VideoProbe v =
                        flexfold::test::probeVideo(out + "/" + stem + ".mp4");
                    EXPECT_TRUE(v.ok) << v.message;
                    EXPECT_EQ(v.frames, 3) << fidelity << " " << camera;
                    EXPECT_NEAR(v.duration_s, 0.3, 0.005) << fidelity << " " << camera;
                }
            }
            const flexfold::Image last = flexfold::Image::readPng(out + "/frames/frame_00002.png");
            EXPECT_EQ(last.width, 160);
            EXPECT_EQ(last.height, 120);
            std::filesystem::remove_all(out);
        }
    }
    // The scale reaches the frames: the bent plate (linear, t = 0.2 s) is
    // drawn differently at k = 1000 than at k = 1.
    auto lastFrame = [&](const std::string& fidelity, const std::string& k) {
        const std::string out = flexfold::test::tempPath("render-scale-" + fidelity + "-" + k);
        const flexfold::test::CliRun r = flexfold::test::runCli(
            "render --scenario \"" + file + "\" --out \"" + out + "\" --fidelity " + fidelity +
            " --camera follow-plate --deformation-scale " + k);
        EXPECT_EQ(r.exitCode, 0) << r.err;
        const flexfold::Image img = flexfold::Image::readPng(out + "/frames/frame_00002.png");
        std::filesystem::remove_all(out);
        return img;
    };
    // Below the caption (which names the scale).
    auto differingBelowCaption = [](const flexfold::Image& a, const flexfold::Image& b) {
        int n = 0;
        for (int y = 40; y < a.height; ++y)
            for (int x = 0; x < a.width; ++x)
                if (a.getPixel(x, y) != b.getPixel(x, y)) ++n;
        return n;
    };
    const flexfold::Image k1 = lastFrame("linear", "1"), k10 = lastFrame("linear", "1000");
    EXPECT_GT(differingBelowCaption(k1, k10), 20);
    EXPECT_EQ(differingBelowCaption(k1, lastFrame("linear", "1")), 0);  // deterministic
    const flexfold::test::CliRun bad =
        flexfold::test::runCli("render --scenario \"" + file + "\" --out x --camera sideways");
    EXPECT_NE(bad.exitCode, 0);
    EXPECT_NE(bad.err.find("sideways"), std::string::npos) << bad.err;
    const flexfold::test::CliRun zero =
        flexfold::test::runCli("render --scenario \"" + file + "\" --out x --deformation-scale 0");
    EXPECT_NE(zero.exitCode, 0);
    EXPECT_NE(zero.err.find("deformation-scale"), std::string::npos) << zero.err;
    std::filesystem::remove(file);
    // Everything but the videos is checked without ffmpeg; their check
    // needs it (a skip, a failure in CI).
    FLEXFOLD_REQUIRE_TOOL(ffmpeg && ffprobe,
                          "ffmpeg and ffprobe (Debian package ffmpeg) not installed: the videos "
                          "were not checked");
}

}  // namespace
