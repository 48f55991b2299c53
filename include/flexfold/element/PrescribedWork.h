#pragma once
/** @file
 * The work done on a Simbody System by its Motions (prescribed motion,
 * mobilizer locks) and by its Constraints, as Measures integrated with the
 * motion, to close the energy balance of a driven model:
 *
 *     KE + PE − W_motion − W_constraint − W_other = constant,
 *
 * with W_other the work of any non-conservative force (damping, loads), and
 *
 *     W_motion(t)     = ∫ P_motion dt,     P_motion     = −τᵀ u,
 *     W_constraint(t) = ∫ P_constraint dt, P_constraint = −(Σ F_c · V + f_cᵀ u),
 *
 * τ the prescribed-motion generalized forces and (F_c, f_c) the constraint
 * reaction forces (SimbodyMatterSubsystem::calcMotionPower and
 * calcConstraintPower; positive: energy put into the System). Ideal
 * scleronomic constraints (a plate's foreshortening constraint, a closed
 * loop) do no work, so W_constraint stays at round-off for them; it is
 * non-zero for constraints that move with time (Constraint::PrescribedMotion
 * and the like).
 *
 * The works are continuous states (Measure::Integrate, z variables of the
 * force subsystem): each integrator step integrates them with the motion
 * to the integrator's accuracy, at the cost of one evaluation of each
 * power per realize(Acceleration). Units: J, W.
 */
#include "SimTKsimbody.h"

namespace flexfold {

/** The work Measures; each value is in J (powers in W). */
struct PrescribedWorkMeasures {
    SimTK::Measure::Integrate motionWork;      ///< W_motion: ∫ calcMotionPower dt [J]
    SimTK::Measure::Integrate constraintWork;  ///< W_constraint: ∫ calcConstraintPower dt [J]
    SimTK::Measure motionPower;       ///< P_motion [W] (Stage::Acceleration)
    SimTK::Measure constraintPower;   ///< P_constraint [W] (Stage::Acceleration)
};

/** Adds the Measures to `forces` (a force subsystem is realized after the
 * matter subsystem at Acceleration stage, so the Motion and constraint
 * forces are known when the powers are asked for). Call before
 * realizeTopology; both works are 0 in the System's default State (reset
 * them in another State with Measure::Integrate::setValue). Throws std::invalid_argument when `forces` is
 * not part of a MultibodySystem. */
PrescribedWorkMeasures addPrescribedWorkMeasures(SimTK::GeneralForceSubsystem& forces);

}  // namespace flexfold
