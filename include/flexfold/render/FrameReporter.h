#pragma once
/** @file
 * Frames of a simulation: a PeriodicEventReporter that renders one PNG per
 * reporting interval into a folder (frame_00000.png, frame_00001.png, …),
 * assembly of those frames into an MP4 and a GIF with ffmpeg, and a contact
 * sheet (a grid of thumbnails on one PNG).
 *
 * Usage (the System adopts the reporter, as with any Simbody reporter):
 * @code
 *   auto renderer = std::make_shared<flexfold::OffscreenRenderer>(640, 480, 2);
 *   auto* frames = new flexfold::FrameReporter(system, renderer, "renders/fold", 1.0 / 30);
 *   system.addEventReporter(frames);           // before realizeTopology()
 *   ... TimeStepper ts(system, integrator); ts.initialize(state); ts.stepTo(T);
 *   flexfold::assembleVideo("renders/fold", 30, "renders/fold.mp4", "renders/fold.gif");
 * @endcode
 * Simbody's TimeStepper reports at t = t0 and at every multiple of the
 * interval up to the final time, so a run from 0 to T writes
 * floor(T/interval) + 1 frames.
 */
#include "flexfold/render/OffscreenRenderer.h"

#include <Simbody.h>

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace flexfold {

class FrameReporter : public SimTK::PeriodicEventReporter {
public:
    /** Renders `system` with `renderer` every `interval_s` seconds (> 0) into
     * `folder` (created if missing). Existing files named frame_NNNNN.png in
     * the folder are removed so that a video never mixes two runs; no other
     * file is touched. Throws std::invalid_argument for a null renderer or a
     * non-positive interval, std::runtime_error if the folder cannot be made. */
    FrameReporter(const SimTK::MultibodySystem& system, std::shared_ptr<OffscreenRenderer> renderer,
                  const std::string& folder, double interval_s);

    /** Print "frame N  t = … s" to stderr as frames are written. */
    FrameReporter& setShowProgress(bool show);
    /** printf format of a caption drawn top-left with the time in seconds,
     * e.g. "t = %.2f s"; empty (the default) draws none. */
    FrameReporter& setTimeCaption(const std::string& printfFormat);

    /** Renders and writes the next frame (called by the TimeStepper). */
    void handleEvent(const SimTK::State& state) const override;

    int getNumFrames() const { return numFrames; }
    const std::string& getFolder() const { return folder; }
    /** Path of frame i (whether or not it exists yet). */
    std::string getFramePath(int i) const;
    /** Paths of the frames written so far, in order. */
    std::vector<std::string> getFramePaths() const;
    /** Times [s] of the frames written so far. */
    const std::vector<double>& getFrameTimes() const { return times; }

private:
    const SimTK::MultibodySystem& system;
    std::shared_ptr<OffscreenRenderer> renderer;
    std::string folder;
    bool showProgress = false;
    std::string captionFormat;
    // handleEvent() is const in Simbody's interface; frame bookkeeping is
    // not part of the System's state.
    mutable int numFrames = 0;
    mutable std::vector<double> times;
};

/** Path of frame i in `folder`: folder/frame_%05d.png. */
std::string frameFileName(const std::string& folder, int i);

/** The full path of the first `ffmpeg` executable on PATH, or "" if none. */
std::string findFfmpeg();

/** Assembles folder/frame_%05d.png (from frame 0) into `outMp4` (H.264,
 * yuv420p, dimensions padded to even numbers; "" to skip) and `outGif`
 * (palettegen/paletteuse, at most 640 px wide; "" to skip), at `fps`
 * frames per second (> 0). Each output is written to a temporary name and
 * renamed when complete. The GIF is made in two passes through a palette
 * file next to it (removed afterwards), so that ffmpeg's memory does not
 * depend on the number of frames. Returns false, after saying so on `log`,
 * if ffmpeg is not on PATH; throws std::runtime_error naming the command if ffmpeg
 * fails, std::invalid_argument for fps ≤ 0 or a folder without frame 0. */
bool assembleVideo(const std::string& folder, double fps, const std::string& outMp4,
                   const std::string& outGif, std::ostream& log);
bool assembleVideo(const std::string& folder, double fps, const std::string& outMp4,
                   const std::string& outGif);

/** A contact sheet: the given frames (PNG) scaled to `thumbnailWidth_px`
 * (height keeping the first frame's aspect ratio) in a grid of `columns`
 * columns, with a 4-pixel light-grey gap around every thumbnail. Image size:
 * width = columns·tw + (columns + 1)·4, rows = ⌈n / columns⌉,
 * height = rows·th + (rows + 1)·4. Written atomically to `outPath`;
 * returned too. Throws std::invalid_argument for an empty list, columns < 1
 * or a thumbnail width < 1, std::runtime_error if a frame cannot be read. */
Image makeContactSheet(const std::vector<std::string>& framePaths, int columns,
                       int thumbnailWidth_px, const std::string& outPath);

/** The frames a contact sheet shows: `count` of `framePaths` evenly spread
 * over them, the first and the last included (frame ⌊i (n − 1)/(count − 1)⌋
 * for i = 0 … count − 1), or all of them when there are no more than
 * `count`. In order. Throws std::invalid_argument for count < 1. */
std::vector<std::string> pickContactSheetFrames(const std::vector<std::string>& framePaths,
                                                int count);

/** The contact sheet of a run's frames, as `flexfold run` writes it: 12 frames
 * (pickContactSheetFrames) in 4 columns, thumbnails min(320, frameWidth_px)
 * pixels wide (frameWidth_px: the frames' width, > 0). Throws as
 * makeContactSheet does. */
Image makeRunContactSheet(const std::vector<std::string>& framePaths, int frameWidth_px,
                          const std::string& outPath);

}  // namespace flexfold
