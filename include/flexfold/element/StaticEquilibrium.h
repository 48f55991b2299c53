#pragma once
/** @file
 * Static equilibrium of any Simbody MultibodySystem (rigid bodies, plates,
 * constraints, closed loops, quaternions, prescribed motion held), found by
 * the project's own damped Newton method.
 *
 * The equilibrium is the configuration q at which the System, at rest
 * (u = 0), has no acceleration. With f(q) = f_mobility + Jᵀ F_body the
 * applied generalized forces at rest (every force element: gravity, springs,
 * the plates' elastic forces; velocity-dependent forces vanish), M the mass
 * matrix and G the constraint Jacobian, both restricted to the free
 * (non-prescribed) mobilities, the constrained accelerations at rest are
 *
 *     u̇_f(q) = M⁻¹ (f − Gᵀ λ),   λ such that G u̇_f = 0,
 *
 * and the solver drives u̇_f(q) to zero together with the position
 * constraints perr(q) = 0: u̇_f = 0 is the principle of virtual work
 * f · δu = 0 for every admissible δu (G δu = 0), so it holds at stable and
 * unstable equilibria alike, with no potential energy needed (Simbody's
 * LocalEnergyMinimizer, which minimises the potential energy, takes the
 * mobility forces' gradient with the wrong sign in Simbody 3.7 and fails on
 * every System with a plate: docs/composing.md, "Static equilibrium").
 *
 * Method: Newton steps in the tangent space of the position constraints
 * (δu = Z δy, P Z = 0, P the holonomic rows of G), the Jacobian ∂u̇_f/∂y by
 * central differences, the step δq = N δu (so quaternions and any q̇ ≠ u
 * mobilizer work), least squares with minimum norm (neutral directions, such
 * as a Ball pendulum's turn about the vertical, and redundant constraints are
 * fine), a backtracking line search on |u̇_f|₂, and a projection onto the
 * constraint manifold (System::projectQ) after each step. Prescribed
 * coordinates (Motion at position level, locks) are held at their values at
 * the State's time; their velocities and accelerations are taken as zero.
 * The solver allocates (it is not a hot path): each iteration costs
 * 2 × (number of free mobilities − holonomic constraints) residuals, each an
 * O(n²) mass matrix and an O(m n) constraint Jacobian.
 *
 * Units: SI; accelerations in m/s² or rad/s² per mobility.
 */
#include "SimTKsimbody.h"

namespace flexfold {

struct StaticSolveOptions {
    /** Converged when the largest constrained acceleration at rest,
     * max |u̇_f| over the free mobilities, is at most this [m/s², rad/s²];
     * > 0. */
    double accelerationTolerance = 1e-9;
    /** Position constraints (and quaternion norms) are held to this, the
     * largest absolute error [m, rad]; in (0, 1e-3]. */
    double constraintTolerance = 1e-10;
    /** Newton steps before the solve gives up (and throws); ≥ 1. */
    int maxIterations = 50;
    /** Central-difference step of the Jacobian, along unit tangent
     * directions of δu [m, rad]; in (0, 1e-2]. */
    double finiteDifferenceStep = 1e-7;
    /** Largest change of any mobility in one step, max |δu| [m, rad];
     * > 0. Longer Newton steps are shortened to this. */
    double maxStep = 0.5;
    /** Throws std::invalid_argument naming the bad value and its range. */
    void validate() const;
};

struct StaticSolveResult {
    int iterations = 0;            ///< Newton steps taken
    int residualEvaluations = 0;   ///< evaluations of u̇_f(q)
    double residualNorm = 0;       ///< max |u̇_f| at the solution [m/s², rad/s²]
    double forceResidualNorm = 0;  ///< max |f − Gᵀλ| at the solution [N, N m]
    double initialResidualNorm = 0;  ///< max |u̇_f| at the start
    double constraintError = 0;    ///< largest |perr| (and quaternion-norm error)
    int numFreeCoordinates = 0;    ///< free mobilities (u) the solve moved
    int numConstraintEquations = 0;  ///< holonomic (position) constraint equations
    double potentialEnergy_J = 0;  ///< System::calcPotentialEnergy at the solution
    double time_s = 0;             ///< wall time of the solve
};

/** Moves `state` to the static equilibrium nearest (in Newton's sense) to
 * its configuration: the free q change, the prescribed q are set to their
 * values at the State's time and held, the free u are set to 0 (the
 * prescribed u to their Motion's values, prescribeU), time and auxiliary
 * states are kept; on return the State is realized through Velocity.
 * `state` must belong to `system` and be realized to Model stage at least.
 * Throws std::invalid_argument for bad options, a State not realized to
 * Model, non-finite coordinates, or a Motion (or lock) prescribing velocity
 * or acceleration only (no static equilibrium is defined for it), and
 * std::runtime_error when the solve does not converge within
 * maxIterations, the line search cannot reduce the residual, the residual
 * is not finite or the constraints cannot be satisfied (the message says
 * which, with the iteration and the residual). On any exception `state` is
 * left unchanged. */
StaticSolveResult solveStaticEquilibrium(const SimTK::MultibodySystem& system,
                                         SimTK::State& state,
                                         const StaticSolveOptions& options = StaticSolveOptions());

}  // namespace flexfold
