#include "flexfold/render/FrameReporter.h"
#include "flexfold/util/ChildProcess.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace flexfold {

namespace {

namespace fs = std::filesystem;

bool isFrameName(const std::string& name) {
    // frame_NNNNN.png, or its temporary frame_NNNNN.png.tmp
    std::string n = name;
    if (n.size() > 4 && n.compare(n.size() - 4, 4, ".tmp") == 0) n.resize(n.size() - 4);
    if (n.size() != 15 || n.compare(0, 6, "frame_") != 0 || n.compare(11, 4, ".png") != 0)
        return false;
    for (int i = 6; i < 11; ++i) {
        if (!std::isdigit(static_cast<unsigned char>(n[static_cast<size_t>(i)]))) return false;
    }
    return true;
}

std::string fmt(double x) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.6g", x);
    return buf;
}

std::string tailOf(const std::string& path, size_t maxChars) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string s = ss.str();
    if (s.size() > maxChars) s = "..." + s.substr(s.size() - maxChars);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    return s;
}

// Runs one ffmpeg pass into tmpOut (stdin from /dev/null, output into a log
// next to it) and renames it to finalOut.
void runFfmpeg(const std::string& ffmpeg, const std::vector<std::string>& args,
               const std::string& tmpOut, const std::string& finalOut) {
    ChildProcessOptions o;
    o.program = ffmpeg;
    o.arguments = args;
    o.logFile = tmpOut + ".log";
    const ChildProcessResult r = runChildProcess(o);
    if (!r.succeeded()) {
        const std::string log = tailOf(o.logFile, 600);
        std::remove(o.logFile.c_str());
        std::remove(tmpOut.c_str());
        throw std::runtime_error("assembleVideo: ffmpeg failed making '" + finalOut +
                                 "': " + r.message + (log.empty() ? "" : "\n" + log));
    }
    std::remove(o.logFile.c_str());
    if (std::rename(tmpOut.c_str(), finalOut.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        std::remove(tmpOut.c_str());
        throw std::runtime_error("assembleVideo: cannot rename '" + tmpOut + "' to '" + finalOut +
                                 "' (" + why + ")");
    }
}

// Validates before Simbody's PeriodicEventReporter sees the interval.
double checkedInterval(double interval_s) {
    if (!(interval_s > 0) || !std::isfinite(interval_s)) {
        throw std::invalid_argument("FrameReporter: reporting interval " + fmt(interval_s) +
                                    " s is outside the allowed range (0, inf)");
    }
    return interval_s;
}

}  // namespace

// ----------------------------------------------------------- reporter ----
FrameReporter::FrameReporter(const SimTK::MultibodySystem& sys,
                             std::shared_ptr<OffscreenRenderer> r, const std::string& dir,
                             double interval_s)
    : SimTK::PeriodicEventReporter(checkedInterval(interval_s)),
      system(sys),
      renderer(std::move(r)),
      folder(dir) {
    if (!renderer) throw std::invalid_argument("FrameReporter: the renderer is null");
    if (folder.empty()) throw std::invalid_argument("FrameReporter: the folder name is empty");
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec || !fs::is_directory(folder)) {
        throw std::runtime_error("FrameReporter: cannot create the folder '" + folder + "' (" +
                                 (ec ? ec.message() : std::string("not a directory")) + ")");
    }
    for (const auto& entry : fs::directory_iterator(folder, ec)) {
        if (entry.is_regular_file() && isFrameName(entry.path().filename().string())) {
            fs::remove(entry.path(), ec);
        }
    }
}

FrameReporter& FrameReporter::setShowProgress(bool show) {
    showProgress = show;
    return *this;
}

FrameReporter& FrameReporter::setTimeCaption(const std::string& printfFormat) {
    captionFormat = printfFormat;
    return *this;
}

std::string FrameReporter::getFramePath(int i) const {
    return frameFileName(folder, i);
}

std::vector<std::string> FrameReporter::getFramePaths() const {
    std::vector<std::string> paths;
    for (int i = 0; i < numFrames; ++i) paths.push_back(getFramePath(i));
    return paths;
}

void FrameReporter::handleEvent(const SimTK::State& state) const {
    if (numFrames > 99999) {
        throw std::runtime_error("FrameReporter: more than 100000 frames in '" + folder +
                                 "'; use a longer reporting interval");
    }
    if (!captionFormat.empty()) {
        char buf[256];
        std::snprintf(buf, sizeof(buf), captionFormat.c_str(), state.getTime());
        renderer->setCaption(buf);
    }
    const std::string path = getFramePath(numFrames);
    renderer->render(system, state).writePng(path);
    times.push_back(state.getTime());
    ++numFrames;
    if (showProgress) {
        std::fprintf(stderr, "\rframe %5d  t = %.4f s", numFrames - 1, state.getTime());
        std::fflush(stderr);
    }
}

std::string frameFileName(const std::string& folder, int i) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%05d.png", i);
    return (fs::path(folder) / name).string();
}

// ---------------------------------------------------------------- video ----
std::string findFfmpeg() {
    return findProgram("ffmpeg");
}

bool assembleVideo(const std::string& folder, double fps, const std::string& outMp4,
                   const std::string& outGif) {
    return assembleVideo(folder, fps, outMp4, outGif, std::cerr);
}

bool assembleVideo(const std::string& folder, double fps, const std::string& outMp4,
                   const std::string& outGif, std::ostream& log) {
    if (!(fps > 0) || !std::isfinite(fps)) {
        throw std::invalid_argument("assembleVideo: frame rate " + fmt(fps) +
                                    " fps is outside the allowed range (0, inf)");
    }
    const std::string first = frameFileName(folder, 0);
    if (!fs::exists(first)) {
        throw std::invalid_argument("assembleVideo: '" + first +
                                    "' does not exist (expected frames frame_00000.png, ... in '" +
                                    folder + "')");
    }
    const std::string ffmpeg = findFfmpeg();
    if (ffmpeg.empty()) {
        log << "assembleVideo: ffmpeg was not found on PATH, so no video was made; the frames are "
               "in '"
            << folder << "' (install ffmpeg, e.g. apt-get install ffmpeg, and run again)"
            << std::endl;
        return false;
    }
    const std::string pattern = (fs::path(folder) / "frame_%05d.png").string();
    const std::string rate = fmt(fps);
    // Every pass reads the numbered frames at the video's rate, then adds its own arguments.
    auto ffmpegArgs = [&](std::initializer_list<std::string> rest) {
        std::vector<std::string> a = {
            "-hide_banner", "-loglevel",     "error", "-nostdin", "-y",   "-framerate",
            rate,           "-start_number", "0",     "-i",       pattern};
        a.insert(a.end(), rest.begin(), rest.end());
        return a;
    };
    if (!outMp4.empty()) {
        const std::string tmp = outMp4 + ".tmp";
        const std::vector<std::string> args = ffmpegArgs(
            {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p",
             "-crf", "20", "-preset", "medium", "-movflags", "+faststart", "-f", "mp4", tmp});
        runFfmpeg(ffmpeg, args, tmp, outMp4);
    }
    if (!outGif.empty()) {
        // Two passes over the frames: palettegen writes the palette of the
        // whole run to a one-image file, then paletteuse maps the frames
        // through it. (A single filter graph that splits the stream into
        // palettegen and paletteuse holds every decoded frame until
        // palettegen has seen the last one: memory grows by one RGBA frame
        // per frame.) Both ways give the same GIF bytes.
        const std::string scale = "scale='min(640,iw)':-1:flags=lanczos";
        const std::string palette = outGif + ".palette.png";
        const std::string paletteTmp = palette + ".tmp";
        const std::vector<std::string> paletteArgs =
            ffmpegArgs({"-vf", scale + ",palettegen=stats_mode=diff", "-frames:v", "1", "-update",
                        "1", "-c:v", "png", "-f", "image2", paletteTmp});
        runFfmpeg(ffmpeg, paletteArgs, paletteTmp, palette);
        const std::string tmp = outGif + ".tmp";
        const std::vector<std::string> args =
            ffmpegArgs({"-i", palette, "-lavfi",
                        "[0:v]" + scale + "[s];[s][1:v]paletteuse=dither=bayer:bayer_scale=4",
                        "-loop", "0", "-f", "gif", tmp});
        try {
            runFfmpeg(ffmpeg, args, tmp, outGif);
        } catch (...) {
            std::remove(palette.c_str());
            throw;
        }
        std::remove(palette.c_str());
    }
    return true;
}

// -------------------------------------------------------- contact sheet ----
Image makeContactSheet(const std::vector<std::string>& framePaths, int columns,
                       int thumbnailWidth_px, const std::string& outPath) {
    if (framePaths.empty())
        throw std::invalid_argument("makeContactSheet: the list of frames is empty");
    if (columns < 1) {
        throw std::invalid_argument("makeContactSheet: columns = " + std::to_string(columns) +
                                    " is not allowed (>= 1)");
    }
    if (thumbnailWidth_px < 1 || thumbnailWidth_px > 8192) {
        throw std::invalid_argument("makeContactSheet: thumbnail width " +
                                    std::to_string(thumbnailWidth_px) +
                                    " px is outside the allowed range [1, 8192]");
    }
    const int gap = 4;
    const int n = static_cast<int>(framePaths.size());
    const int cols = columns;
    const int rows = (n + cols - 1) / cols;
    Image firstFrame = Image::readPng(framePaths[0]);
    const int tw = thumbnailWidth_px;
    const int th = std::max(1, static_cast<int>(std::lround(static_cast<double>(tw) *
                                                            firstFrame.height / firstFrame.width)));
    Image sheet(cols * tw + (cols + 1) * gap, rows * th + (rows + 1) * gap, {236, 237, 240});
    for (int i = 0; i < n; ++i) {
        const Image frame =
            i == 0 ? firstFrame : Image::readPng(framePaths[static_cast<size_t>(i)]);
        const Image thumb = frame.resized(tw, th);
        const int x0 = gap + (i % cols) * (tw + gap);
        const int y0 = gap + (i / cols) * (th + gap);
        for (int y = 0; y < th; ++y) {
            std::memcpy(&sheet.rgb[(static_cast<size_t>(y0 + y) * sheet.width + x0) * 3],
                        &thumb.rgb[static_cast<size_t>(y) * tw * 3], static_cast<size_t>(tw) * 3);
        }
    }
    sheet.writePng(outPath);
    return sheet;
}

std::vector<std::string> pickContactSheetFrames(const std::vector<std::string>& framePaths,
                                                int count) {
    if (count < 1) {
        throw std::invalid_argument("pickContactSheetFrames: count = " + std::to_string(count) +
                                    " is not allowed (>= 1)");
    }
    const long n = static_cast<long>(framePaths.size());
    const long pick = std::min<long>(count, n);
    std::vector<std::string> picked;
    for (long i = 0; i < pick; ++i)
        picked.push_back(framePaths[static_cast<size_t>(pick > 1 ? i * (n - 1) / (pick - 1) : 0)]);
    return picked;
}

Image makeRunContactSheet(const std::vector<std::string>& framePaths, int frameWidth_px,
                          const std::string& outPath) {
    if (frameWidth_px < 1) {
        throw std::invalid_argument("makeRunContactSheet: frame width " +
                                    std::to_string(frameWidth_px) + " px is not allowed (> 0)");
    }
    return makeContactSheet(pickContactSheetFrames(framePaths, 12), 4, std::min(320, frameWidth_px),
                            outPath);
}

}  // namespace flexfold
