#pragma once
/** @file
 * PlatePointFrame: a body M whose pose follows a point P = (x, y) of a
 * FlexiblePlate: its origin at P's deformed location and its axes along the
 * surface frame there, so that anything Simbody builds on a body can be
 * built on M (a Pin to a child, a Weld of a tip body, a constraint to Ground
 * or the host, contact geometry, another FlexiblePlate).
 *
 * M is mobilized on the plate's lamina F by a Free mobilizer and held by a
 * 6-equation Constraint::Custom, X_FM(q_M) = X_FP(η):
 *     p_FP = (x + U_x, y + U_y, w),
 *     R_FP = rotation with vector θ = (∂w/∂y, −∂w/∂x, θz)   (slopes and twist)
 *     θz = ½ (∂U_y/∂x − ∂U_x/∂y)   (nonlinear fidelity; 0 in linear),
 * exact to first order in η in the linear fidelity and to second order in
 * the nonlinear one (θz is the rotation of the polar decomposition of the
 * surface's deformation gradient; docs/composing.md derives it). R_FP is
 * built from the Gibbs vector g = θ/2 (R = I + 2([g]× + [g]×²)/(1 + |g|²)),
 * an exact rotation equal to exp[θ]× to second order. Its rotational
 * equations are Simbody's ConstantOrientation form (x_P·y_M, y_P·z_M,
 * z_P·x_M) = 0, its translational ones p_M − p_P = 0; velocity and
 * acceleration errors are the exact time derivatives.
 *
 * M must carry mass: its own mass properties plus those of the bodies
 * welded to it (recursively: a tip body, a FlexiblePlate's lamina) need a
 * positive mass and a positive definite central inertia, or Simbody's mass
 * matrix is singular (a Pin or Free child alone does not help). A massless
 * M is accepted at the call (a plate or a tip body may be welded to it
 * later); realizeTopology() throws std::logic_error if it is still singular.
 *
 * The constructor throws std::invalid_argument for a non-finite point, a
 * point outside the planform or on the clamped root edge x = 0, and bad mass
 * properties (negative or non-finite mass); std::logic_error after the
 * System's topology has been realized. Units: SI.
 */
#include "flexfold/element/FlexiblePlate.h"

#include "SimTKsimbody.h"

#include <memory>

namespace flexfold {

namespace internal {
struct PlatePointData;
}

class PlatePointFrame {
public:
    /** Adds M (mass properties `massProperties` in M's frame [kg, m, kg m²];
     * M's frame is the surface frame at P) and its constraint to the
     * plate's System. */
    PlatePointFrame(FlexiblePlate& plate, double x_m, double y_m,
                    const SimTK::MassProperties& massProperties);

    /** Constraint equations it adds: 6 (and 6 mobilities for M). */
    int getNumEquations() const { return 6; }
    double getX_m() const;
    double getY_m() const;
    /** The follower body M (build on it with ordinary Simbody calls). */
    const SimTK::MobilizedBody& getBody() const;
    SimTK::MobilizedBody& updBody();
    const SimTK::Constraint& getConstraint() const;

    /** X_FP: the surface frame at P in the plate frame F (state at Position). */
    SimTK::Transform calcSurfaceFrameInPlate(const SimTK::State& state) const;
    /** Its spatial velocity in F, (w_FP, v_FP) (state at Velocity). */
    SimTK::SpatialVec calcSurfaceFrameVelocityInPlate(const SimTK::State& state) const;
    /** Sets M's q and u so that it follows the plate exactly (call after
     * setting the plate's η or η̇; state at Model or higher). */
    void setBodyToFollow(SimTK::State& state) const;
    /** Largest absolute position error of its six equations (state at
     * Position): rotation error (dimensionless, ≈ angle) and distance [m]. */
    double calcPositionError(const SimTK::State& state) const;

private:
    std::shared_ptr<internal::PlateData> plate_;
    std::shared_ptr<const internal::PlatePointData> point_;
    SimTK::MobilizedBodyIndex body_;
    SimTK::ConstraintIndex constraint_;
};

}  // namespace flexfold
