#include "flexfold/scenes/StudyModeShapes.h"

#include "flexfold/render/FrameReporter.h"
#include "flexfold/render/OffscreenRenderer.h"
#include "flexfold/render/PlateModeShapes.h"
#include "flexfold/render/PlateSurface.h"
#include "flexfold/studies/ModeShapePoses.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace flexfold {

void StudyModeShapeImagesOptions::validate() const {
    checkModeImageSize(width_px, height_px, "mode image size");
}

std::vector<StudyModeShapeImages> renderStudyModeShapes(
    const StudySpec& spec, const std::string& outDir, const std::vector<std::string>& caseIds,
    const StudyModeShapeImagesOptions& o,
    const std::function<void(const StudyModeShapeImages&)>& drawn) {
    o.validate();
    if (spec.getKind() != StudyKind::Frequencies)
        throw std::invalid_argument(std::string("renderStudyModeShapes: study = \"") +
                                    toString(spec.getKind()) +
                                    "\" has no mode shapes (only a frequencies study does)");
    std::vector<StudyModeShapeImages> all;
    for (const StudyCase& c : makeStudyCases(spec)) {
        if (std::find(caseIds.begin(), caseIds.end(), c.id) == caseIds.end()) continue;
        const ModeShapePoses modes(spec, c, outDir);
        if (modes.getNumModes() == 0) continue;
        OffscreenRenderer renderer(o.width_px, o.height_px, 2);
        if (c.fidelity != Fidelity::Rigid)
            renderer.addSurfaceSource(
                std::make_shared<PlateSurfaceSource>(modes.getWing().getOuterPlate(), 31, 21));
        renderer.setCamera(Camera::isometric());
        StudyModeShapeImages images;
        images.caseId = c.id;
        const std::string dir = outDir + "/cases/" + c.id;
        for (int k = 0; k < modes.getNumModes(); ++k) {
            char caption[160];
            std::snprintf(caption, sizeof caption,
                          "%s, fold %.0f deg, mode %d: %.2f Hz, lambda %.2f", toString(c.fidelity),
                          c.foldAngle_rad * 180 / SimTK::Pi, k + 1, modes.getFrequency_Hz(k),
                          modes.getLambda(k));
            renderer.setCaption(caption);
            const std::string path = dir + "/mode_" + std::to_string(k + 1) + ".png";
            renderer.renderToPng(modes.getSystem(), modes.calcPosedState(k), path);
            images.modePaths.push_back(path);
        }
        images.contactSheet = dir + "/modes.png";
        makeContactSheet(images.modePaths, 2, o.width_px / 2, images.contactSheet);
        if (drawn) drawn(images);
        all.push_back(std::move(images));
    }
    return all;
}

}  // namespace flexfold
