#pragma once
/** @file
 * Cameras for looking at a FlexiblePlate, and the camera and automatic-view
 * names that the scenario files and the command line use.
 *
 * The plate's frame F (docs/notation.md: span +x from the root, the root
 * chord along +y from the leading edge towards the trailing edge, normal +z;
 * the planform lies at 0 ≤ x ≤ a, y_LE(x) ≤ y ≤ y_TE(x)) is the body frame of
 * FlexiblePlate::getFrame(). Both cameras look at c_F, the planform's centre
 * of area (PlateModel::getCenterOfMass(), z = 0), from the distance D at
 * which the planform's bounding box in F, with a deflection of a quarter of
 * its larger in-plane size either side of the plane, fits a 30° vertical
 * field of view with a margin of 1.15 seen from any direction (its bounding
 * sphere about c_F fits; for images at least as wide as high). They frame
 * the plate, not the model it is part of: the host bodies are drawn, but do
 * not set the distance.
 *  - makeCameraOnPlate: fixed in F (Camera::fixedInBody) at c_F + D·d with
 *    d = (−0.45, 1, 0.8)/|…|: behind the trailing edge, inboard and on the
 *    +z side; F's normal is up. It rides with the plate: the plate stays
 *    put in the image and the world turns.
 *  - makeCameraFollowingPlate: Camera::followFace at c_F from the direction
 *    (−0.35, 0.55, 1) in F (the +z face, from behind and inboard), upright
 *    in Ground, at the distance D (auto-fit off).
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
