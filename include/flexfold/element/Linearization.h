#pragma once
/** @file
 * Small-vibration analysis of a Simbody system that contains FlexiblePlates:
 * the equations of motion are linearised numerically (central differences of
 * Simbody's own accelerations, constraints included) about a reference state
 * in a set of independent coordinates, and the eigenvalues of the first-order
 * system give the natural frequencies about that motion (steady spin,
 * prescribed motion, or equilibrium).
 *
 * Independent coordinates: every plate's modal amplitudes η (the carriers'
 * in-plane coordinates follow from η through the foreshortening constraint)
 * plus any listed rigid mobilities (one q and one u each, with q̇ = u, e.g.
 * Pin or Slider hinges). Prescribed mobilities (Motion) are held as they are.
 */
#include "flexfold/element/FlexiblePlate.h"

#include <vector>

namespace flexfold {

struct LinearizationResult {
    /** Damped natural frequencies [Hz], ascending, one per complex pair
     * (and 0 for real, non-oscillating roots; see growthRate). */
    std::vector<double> frequencies_Hz;
    /** Real part of each root [1/s]: > 0 means the motion is unstable. */
    std::vector<double> growthRate;
    /** Modal participation: for root k, |η| part of its eigenvector per plate
     * mode (for mode shape drawing), plates concatenated. */
    std::vector<std::vector<double>> etaShape;
    /** Real mode shape of root k over all coordinates (the plates' η, then
     * the rigid coordinates in the order given): the displacement part of
     * the eigenvector, its phase turned so that its largest component is
     * real and positive, real part, scaled to a largest |value| of 1. Signs
     * are meaningful (undamped modes are real up to that phase). */
    std::vector<std::vector<double>> modeShape;
    /** Largest eigenvalue real part [1/s] (stability indicator). */
    double maxRealPart = 0;
};

/** A rigid mobility to include: the first q/u of mobilizer `body` plus `which`. */
struct RigidCoordinate {
    SimTK::MobilizedBodyIndex body;
    int which = 0;
};

/** Linearises about `state` (realised to Velocity at least; constraints
 * satisfied). relativeStep scales the central-difference steps. Throws
 * std::invalid_argument for empty coordinate sets. */
LinearizationResult linearize(const SimTK::MultibodySystem& system, const SimTK::State& state,
                              const std::vector<const FlexiblePlate*>& plates,
                              const std::vector<RigidCoordinate>& rigid = {},
                              double relativeStep = 1e-6);

}  // namespace flexfold
