#pragma once
/** @file
 * The frames of a folding-wing scenario run, as `flexfold run` draws them:
 * the renderer set up from the scenario's [frames] table (camera, ground
 * grid, background, colouring of w, the outer plate's surface, the caption
 * of hinge angles and tip deflection, the time caption) and a FrameReporter
 * on the run's System; after the run, the video and the contact sheet.
 *
 * The scenes layer is where the wing and studies layers meet the renderer
 * (which knows only the element): what a scenario or a study looks like.
 *
 * Usage:
 * @code
 *   flexfold::ScenarioRun run(spec);
 *   flexfold::ScenarioRenderer frames(run, "renders/fold/frames", "fold");
 *   flexfold::ScenarioRunOptions options;
 *   options.outDir = "renders/fold";
 *   options.onFinished = [&](flexfold::ScenarioResult& r) {  // before summary.json
 *       r.render = frames.getOutputs();
 *       if (r.complete) frames.assemble("renders/fold", r.render, std::cerr);
 *   };
 *   flexfold::ScenarioResult res = run.run(options);
 * @endcode
 */
#include "flexfold/render/Camera.h"
#include "flexfold/render/FrameReporter.h"
#include "flexfold/render/OffscreenRenderer.h"
#include "flexfold/wing/ScenarioResult.h"
#include "flexfold/wing/ScenarioRun.h"

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace flexfold {

/** The camera of a scenario's [frames] table: "fold" is the folding wing's
 * own view (from behind the wing, inboard and above, looking at its middle,
 * auto-fitted); every other name is the render layer's cameraFromName
 * (PlateCameras.h), placed on `outerPlate`. Throws std::invalid_argument for
 * an unknown name, as cameraFromName does. */
Camera makeScenarioCamera(const ScenarioSpec& spec, const FlexiblePlate& outerPlate);

class ScenarioRenderer {
public:
    /** Sets up the drawing of `run` as run.getSpec().frames says and adds a
     * FrameReporter (one frame per 1/fps s, into `framesDir`) to the run's
     * System, which adopts it: make it before the run takes its initial
     * state (std::logic_error otherwise). `name` (the scenario
     * file's stem in `flexfold run`) begins the time caption and names the
     * videos. Throws std::invalid_argument for [frames] settings the renderer
     * refuses (with their value), std::runtime_error if framesDir cannot be
     * made or no GL context can be had. */
    ScenarioRenderer(ScenarioRun& run, const std::string& framesDir, const std::string& name);
    ScenarioRenderer(const ScenarioRenderer&) = delete;
    ScenarioRenderer& operator=(const ScenarioRenderer&) = delete;

    /** Draws `state` of the run's System as the next frame now, as the
     * TimeStepper's report does (for states made rather than integrated: a
     * replay, a pose). `state` must be realized to Position. */
    void drawFrame(const SimTK::State& state) const;

    int getNumFrames() const;
    std::vector<std::string> getFramePaths() const;
    const std::string& getFolder() const;

    /** The frames drawn so far and their folder, for ScenarioResult::render. */
    ScenarioRenderOutputs getOutputs() const;

    /** After a run with frames: assembles outDir/NAME.mp4 and outDir/NAME.gif
     * (assembleVideo; skipped, saying so on `log`, when ffmpeg is not on
     * PATH) and outDir/contact-sheet.png (makeRunContactSheet), and records
     * them in `outputs`. Throws std::invalid_argument when no frame was drawn,
     * std::runtime_error when ffmpeg fails or a file cannot be written. */
    void assemble(const std::string& outDir, ScenarioRenderOutputs& outputs,
                  std::ostream& log) const;

private:
    std::shared_ptr<OffscreenRenderer> renderer_;
    FrameReporter* reporter_ = nullptr;  // owned by the run's System
    std::string name_;
    double fps_ = 0;
    int width_px_ = 0;
};

}  // namespace flexfold
