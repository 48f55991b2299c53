#pragma once
/** @file
 * The axis of a steady spin or a spin-up of a plate's frame F, shared by the
 * spin studies (SpinStudies.h) and the CalculiX driver (CalculixDriver.h). */

namespace flexfold {

/** Axis of a spin, through F's origin (root leading edge). */
enum class SpinAxis {
    HingeLine,    ///< F's y axis: the plate spins about its root edge line (lagwise bending)
    PlateNormal   ///< F's z axis: the plate spins in its own plane (flapwise)
};

}  // namespace flexfold
