#pragma once
/** @file
 * The axis of a steady spin or a spin-up of a plate's frame F, shared by the
 * Campbell study, the Kane spin-up and the CalculiX driver. */

#include <string>

namespace flexfold {

/** Axis of a spin, through F's origin (root leading edge). */
enum class SpinAxis {
    HingeLine,   ///< F's y axis: the plate spins about its root edge line (lagwise bending)
    PlateNormal  ///< F's z axis: the plate spins in its own plane (flapwise)
};

/** "hinge" or "normal" (throws std::invalid_argument otherwise). */
SpinAxis spinAxisFromString(const std::string& name);
const char* toString(SpinAxis axis);

}  // namespace flexfold
