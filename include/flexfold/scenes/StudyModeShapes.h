#pragma once
/** @file
 * Pictures of the mode shapes a frequencies study found: for each case, the
 * case's wing at its fold angle with each mode posed by ModeShapePoses
 * (studies layer), drawn with an isometric camera and a caption of fidelity,
 * fold angle, frequency and λ, one PNG per mode (outDir/cases/<id>/mode_<k>.png)
 * and a sheet of them (outDir/cases/<id>/modes.png, two columns, half size).
 * `flexfold frequencies` draws them after the study.
 */
#include "flexfold/studies/Studies.h"

#include <functional>
#include <string>
#include <vector>

namespace flexfold {

struct StudyModeShapeImagesOptions {
    int width_px = 480;   ///< 16 .. 8192
    int height_px = 360;  ///< 16 .. 8192
    /** Throws std::invalid_argument naming the bad size and the allowed range
     * (checkModeImageSize, PlateModeShapes.h). */
    void validate() const;
};

struct StudyModeShapeImages {
    std::string caseId;
    std::vector<std::string> modePaths;  ///< outDir/cases/<id>/mode_<k>.png, k = 1 ..
    std::string contactSheet;            ///< outDir/cases/<id>/modes.png
};

/** Draws the mode shapes of the cases of frequencies study `spec` whose ids
 * are in `caseIds` (cases of a finished run in outDir, in the study's case
 * order; a case with no modes is skipped). `drawn` (may be empty) hears each
 * case when its sheet is written. Throws std::invalid_argument (options
 * validated first, before anything is drawn) for bad options, a study that is
 * not a frequencies study or a case whose case.json is missing. */
std::vector<StudyModeShapeImages> renderStudyModeShapes(
    const StudySpec& spec, const std::string& outDir, const std::vector<std::string>& caseIds,
    const StudyModeShapeImagesOptions& options,
    const std::function<void(const StudyModeShapeImages&)>& drawn = {});

}  // namespace flexfold
