#pragma once
/** @file
 * Cameras for looking at a FlexiblePlate, and the camera and automatic-view
 * names that the scenario files and the command line use.
 *
 * The plate's frame F (span +x from the root, chord towards −y from the
 * leading edge, normal +z) is the frame of the MobilizedBody the plate was
 * given (FlexiblePlate::getFrame()); c_F = (a/2, −c_r/2, 0) is the middle of
 * its root-chord box (a the span, c_r the root chord).
 *  - makeCameraOnPlate: fixed in F (Camera::fixedInBody), behind the
 *    trailing edge, inboard and above, looking at c_F from a distance of
 *    3.2·max(a, c_r) with a 30° field of view; F's normal is up. It rides
 *    with the plate: the plate stays put in the image and the world turns.
 *  - makeCameraFollowingPlate: Camera::followFace at c_F from the direction
 *    (−0.35, −0.55, 1) in F (the +z face, from behind and inboard), upright
 *    in Ground, distance fitted to the scene.
 */
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/render/Camera.h"
#include "flexfold/render/OffscreenRenderer.h"

#include <string>
#include <vector>

namespace flexfold {

Camera makeCameraOnPlate(const FlexiblePlate& plate);
Camera makeCameraFollowingPlate(const FlexiblePlate& plate);

/** The names cameraFromName() accepts: "isometric", "front", "side", "top"
 * (auto-fit presets), "on-plate", "follow-plate" (the plate cameras above). */
const std::vector<std::string>& cameraNames();
/** The camera of that name, with `upAxis` as Ground's up axis. The plate
 * cameras need `plate` (may be null for the presets). Throws
 * std::invalid_argument naming the value and the allowed names. */
Camera cameraFromName(const std::string& name, const FlexiblePlate* plate,
                      SimTK::CoordinateAxis upAxis = SimTK::YAxis);

/** "every-frame", "frozen", "growing" (OffscreenRenderer::AutomaticView);
 * throws std::invalid_argument naming the value and the allowed names. */
OffscreenRenderer::AutomaticView automaticViewFromName(const std::string& name);

}  // namespace flexfold
