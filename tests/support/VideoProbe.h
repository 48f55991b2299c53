#pragma once
// What a video file holds, as ffprobe (Debian package ffmpeg) reads it
// (header-only, test code only): codec, size, the number of frames decoded
// and the duration, so that a test checks the frames of a video and not just
// its header.
#include "flexfold/util/ChildProcess.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

namespace flexfold {
namespace test {

struct VideoProbe {
    bool ok = false;      ///< ffprobe ran and gave every field below
    std::string message;  ///< why not, when !ok
    std::string codec;    ///< of the first video stream, e.g. "h264", "gif"
    int width = 0, height = 0;
    int frames = -1;                   ///< frames decoded (ffprobe -count_frames)
    double duration_s = std::nan("");  ///< of the file (format duration)
};

/** True when ffprobe is on PATH. */
inline bool ffprobeIsAvailable() {
    return !flexfold::findProgram("ffprobe").empty();
}

/** Decodes the first video stream of `path` with ffprobe. */
inline VideoProbe probeVideo(const std::string& path) {
    ChildProcessOptions o;
    o.program = "ffprobe";
    o.arguments = {"-v",
                   "error",
                   "-count_frames",
                   "-select_streams",
                   "v:0",
                   "-show_entries",
                   "stream=codec_name,width,height,nb_read_frames:format=duration",
                   "-of",
                   "default=noprint_wrappers=1",
                   path};
    o.captureOutput = true;
    o.timeout_s = 60;
    const ChildProcessResult r = runChildProcess(o);
    VideoProbe p;
    if (!r.succeeded()) {
        p.message = r.message + "\n" + r.output;
        return p;
    }
    std::istringstream lines(r.output);
    int found = 0;
    for (std::string line; std::getline(lines, line);) {
        const auto eq = line.find('=');
        if (eq == std::string::npos) continue;
        const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
        if (value.empty() || value == "N/A") continue;
        if (key == "codec_name") {
            p.codec = value;
        } else if (key == "width") {
            p.width = std::atoi(value.c_str());
        } else if (key == "height") {
            p.height = std::atoi(value.c_str());
        } else if (key == "nb_read_frames") {
            p.frames = std::atoi(value.c_str());
        } else if (key == "duration") {
            p.duration_s = std::strtod(value.c_str(), nullptr);
        } else {
            continue;
        }
        ++found;
    }
    p.ok = found == 5;
    if (!p.ok) p.message = "ffprobe " + path + " did not give every field:\n" + r.output;
    return p;
}

}  // namespace test
}  // namespace flexfold
