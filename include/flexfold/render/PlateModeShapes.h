#pragma once
/** @file
 * Pictures of a plate's Ritz mode shapes drawn through the Simbody element:
 * the plate (linear fidelity) on a welded root body, each mode set as the
 * modal amplitude and drawn with the OffscreenRenderer, one PNG per mode and
 * a contact sheet (`flexfold render-modes`).
 */
#include "flexfold/element/PlateModel.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace flexfold {

/** The sizes a mode-shape picture may have: 16 .. 8192 pixels a side.
 * Throws std::invalid_argument "<what> WxH is outside the allowed range
 * 16..8192 per side" otherwise. */
void checkModeImageSize(int width_px, int height_px, const std::string& what);

struct PlateModeShapeImagesOptions {
    int numModes = 4;                 ///< 1 .. min(12, the model's modes)
    int width_px = 480;               ///< 16 .. 8192
    int height_px = 360;              ///< 16 .. 8192
    double amplitudeFraction = 0.15;  ///< largest deflection / span, in (0, 1]
    /** Throws std::invalid_argument naming the bad value and the allowed
     * range (the mode count's range depends on the model). */
    void validate(const PlateModel& model) const;
};

struct PlateModeShapeImages {
    std::vector<std::string> modePaths;  ///< outDir/mode_<i>.png, i = 1 .. numModes
    std::string contactSheet;            ///< outDir/modes.png (two columns, half size)
};

/** Draws the first numModes mode shapes of `model` into outDir (created if
 * missing): each mode scaled so that its largest |w| over a 21 × 21 grid of
 * the planform is amplitudeFraction × span, an isometric camera, the caption
 * "mode i: f Hz, lambda λ". `written` (may be empty) hears each mode image's
 * path when it is written. Throws std::invalid_argument (options.validate)
 * before anything is drawn or created. */
PlateModeShapeImages renderPlateModeShapes(
    const std::shared_ptr<const PlateModel>& model, const std::string& outDir,
    const PlateModeShapeImagesOptions& options,
    const std::function<void(const std::string&)>& written = {});

}  // namespace flexfold
