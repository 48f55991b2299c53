#pragma once
// Private: the kinematics of a plate point P (its deformed location and the
// rotation of the surface there) as functions of the plate frame F's motion
// and the carriers' coordinates, and the three Constraint::Custom elements
// built on it: a ball (P at a station of another body), a point in plane (P
// on a plane fixed on another body) and a frame weld (a body's frame on the
// surface frame at P). docs/composing.md ("Supports and bodies that follow a
// plate point") derives the formulas.
#include "element/internal/PlateElements.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace flexfold {
namespace internal {

/** The plate's shared data, for the point elements (FlexiblePlate's friend). */
struct PlateDataAccess {
    static const std::shared_ptr<PlateData>& get(const FlexiblePlate& plate) { return plate.data_; }
};

/** A plate point's fields evaluated once, in carrier coordinates ζ = S η:
 *   w = cw·ζ, w_x = cwx·ζ, w_y = cwy·ζ,
 *   U = −½ (ζᵀ H1 ζ, ζᵀ H2 ζ)   (foreshortening only),
 *   θz = ζᵀ Hz ζ  with Hz = −¼ S⁻ᵀ (∂H2/∂x − ∂H1/∂y) S⁻¹, the rotation about
 *        the normal of the polar decomposition of the surface's deformation
 *        gradient, ½ (∂U_y/∂x − ∂U_x/∂y), to second order (foreshortening only).
 * The rotation vector of the surface frame is θ = (w_y, −w_x, θz); the frame
 * is built from the Gibbs vector g = θ/2 (exact rotation, equal to exp[θ]
 * to second order). */
struct PlatePointData {
    double x = 0, y = 0;
    int n = 0;
    bool foreshortening = false;
    Buf cw{}, cwx{}, cwy{};
    std::vector<double> H1, H2, Hz;  // n×n row-major, symmetric; empty unless foreshortening

    /** Evaluates the fields of plate `d` at (x, y) (already checked). */
    static std::shared_ptr<const PlatePointData> make(const PlateData& d, double x, double y);
};

/** P's motion relative to F, in F: location, velocity, acceleration, and the
 * surface frame's Gibbs vector, its rotation R_FP, angular velocity w_FP and
 * angular acceleration b_FP. */
struct PointRelative {
    SimTK::Vec3 p, v, a;
    SimTK::Vec3 g, gd, gdd;
    SimTK::Vec3 w, b;
    SimTK::Rotation R;
};

/** P's motion in the constraint's ancestor A. */
struct PointInAncestor {
    SimTK::Vec3 p, v, a;  // p_AP, v_AP, a_AP
    SimTK::Rotation R;    // R_AP (frames only)
    SimTK::Vec3 w, b;     // w_AP, b_AP (frames only)
};

/** Common part of the point constraints: constrained body 0 is the lamina
 * F, bodies 1..n the carriers, body n+1 the other body (or the follower). */
class PlatePointConstraintBase : public SimTK::Constraint::Custom::Implementation {
public:
    PlatePointConstraintBase(SimTK::SimbodyMatterSubsystem& matter, int numEquations,
                             std::shared_ptr<const PlateData> d,
                             std::shared_ptr<const PlatePointData> point,
                             const SimTK::MobilizedBody& other, bool frame);

    const PlatePointData& getPoint() const { return *pd_; }
    /** The relative kinematics from ζ (and ζ̇, ζ̈ when not null). */
    void calcRelative(const double* z, const double* zd, const double* zdd, PointRelative& r) const;

protected:
    SimTK::ConstrainedBodyIndex otherBody() const { return SimTK::ConstrainedBodyIndex(d_->n + 1); }
    /** P in A at position, velocity and acceleration level, from the
     * arguments Simbody passes (and the state for the lower levels). */
    void pointPosition(const SimTK::Array_<SimTK::Transform, SimTK::ConstrainedBodyIndex>& X_AB,
                       PointInAncestor& P, PointRelative& r) const;
    void pointVelocity(const SimTK::State& s,
                       const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& V_AB,
                       PointInAncestor& P, PointRelative& r) const;
    void pointAcceleration(
        const SimTK::State& s,
        const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& A_AB,
        PointInAncestor& P, PointRelative& r) const;
    /** e = p_BP (P from the other body B's origin, in B) and its exact
     * first and second time derivatives. */
    SimTK::Vec3 relativePosition(
        const SimTK::Array_<SimTK::Transform, SimTK::ConstrainedBodyIndex>& X_AB,
        const PointInAncestor& P) const;
    SimTK::Vec3 relativeVelocity(
        const SimTK::State& s,
        const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& V_AB,
        const PointInAncestor& P) const;
    SimTK::Vec3 relativeAcceleration(
        const SimTK::State& s,
        const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& A_AB,
        const PointInAncestor& P) const;
    /** The forces of multipliers λ_B on e (in B) and of torque t_A on the
     * surface frame at P (frames only): R_AB λ_B at P on the plate, its
     * opposite at B's point coincident with P, and −t_A on B. */
    void applyRelative(const SimTK::State& s, const Buf& z, const PointRelative& r,
                       const SimTK::Vec3& lambda_B, const SimTK::Vec3& t_A,
                       SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& F_A) const;
    /** ζ and P's position-level relative kinematics from the state. */
    void positionFromState(const SimTK::State& s, Buf& z, PointRelative& r) const;
    /** Applies force f_A at P and torque t_A on the surface frame at P (both
     * in A) to F and the carriers with their exact virtual work. */
    void applyAtPoint(const SimTK::State& s, const Buf& z, const PointRelative& r,
                      const SimTK::Vec3& f_A, const SimTK::Vec3& t_A,
                      SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& F_A) const;

    std::shared_ptr<const PlateData> d_;
    std::shared_ptr<const PlatePointData> pd_;
    bool frame_;
};

/** P's location relative to body B held by m linear equations (1 ≤ m ≤ 3),
 * C_k · p_BP − c_k = 0 with the rows C_k in B's frame: a ball (the rows B's
 * axes and c = p_BS: P at station p_BS, 3 equations) or a point in plane
 * (the plane's unit normal n_B and its height h: n_B · p_BP − h = 0,
 * 1 equation). */
class PlatePointLocationConstraint : public PlatePointConstraintBase {
public:
    /** The first m of `rows_B` and of `offsets`. */
    PlatePointLocationConstraint(SimTK::SimbodyMatterSubsystem& matter,
                                 std::shared_ptr<const PlateData> d,
                                 std::shared_ptr<const PlatePointData> point,
                                 const SimTK::MobilizedBody& body, int m,
                                 const std::array<SimTK::Vec3, 3>& rows_B,
                                 const SimTK::Vec3& offsets);
    Implementation* clone() const override { return new PlatePointLocationConstraint(*this); }
    void calcPositionErrors(
        const SimTK::State& s,
        const SimTK::Array_<SimTK::Transform, SimTK::ConstrainedBodyIndex>& X_AB,
        const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& q,
        SimTK::Array_<SimTK::Real>& perr) const override;
    void calcPositionDotErrors(
        const SimTK::State& s,
        const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& V_AB,
        const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qdot,
        SimTK::Array_<SimTK::Real>& pverr) const override;
    void calcPositionDotDotErrors(
        const SimTK::State& s,
        const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& A_AB,
        const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qdotdot,
        SimTK::Array_<SimTK::Real>& paerr) const override;
    void addInPositionConstraintForces(
        const SimTK::State& s, const SimTK::Array_<SimTK::Real>& lambda,
        SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& F,
        SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qForces) const override;

private:
    /** err_k = C_k · e − offset · c_k, k < m. */
    void project(const SimTK::Vec3& e, double offset, SimTK::Array_<SimTK::Real>& err) const;
    int m_;
    std::array<SimTK::Vec3, 3> C_;  // the rows C_k, in B
    SimTK::Vec3 c_;
};

/** The frame of body M on the surface frame at P: 6 equations, Simbody's
 * ConstantOrientation form for the rotation, (x_P·y_M, y_P·z_M, z_P·x_M) = 0,
 * then p_MP = 0 (P's location in M's frame). At realizeTopology, refuses (std::logic_error) an M
 * whose own and welded descendants' mass properties would leave Simbody's
 * mass matrix singular. */
class PlateFrameConstraint : public PlatePointConstraintBase {
public:
    PlateFrameConstraint(SimTK::SimbodyMatterSubsystem& matter, std::shared_ptr<const PlateData> d,
                         std::shared_ptr<const PlatePointData> point,
                         const SimTK::MobilizedBody& follower);
    Implementation* clone() const override { return new PlateFrameConstraint(*this); }
    void realizeTopology(SimTK::State&) const override;
    void calcPositionErrors(
        const SimTK::State& s,
        const SimTK::Array_<SimTK::Transform, SimTK::ConstrainedBodyIndex>& X_AB,
        const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& q,
        SimTK::Array_<SimTK::Real>& perr) const override;
    void calcPositionDotErrors(
        const SimTK::State& s,
        const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& V_AB,
        const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qdot,
        SimTK::Array_<SimTK::Real>& pverr) const override;
    void calcPositionDotDotErrors(
        const SimTK::State& s,
        const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& A_AB,
        const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qdotdot,
        SimTK::Array_<SimTK::Real>& paerr) const override;
    void addInPositionConstraintForces(
        const SimTK::State& s, const SimTK::Array_<SimTK::Real>& lambda,
        SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& F,
        SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qForces) const override;

private:
    SimTK::MobilizedBodyIndex follower_;
};

/** Checks shared by the point supports and the follower body: the plate
 * point (finite, inside the planform, off the clamped root edge x = 0) and
 * that the System's topology is not yet realized. `what` names the call. */
void checkPlatePointCall(const FlexiblePlate& plate, double x_m, double y_m,
                         const std::string& what);

/** The surface frame at P in F, X_FP, and its spatial velocity in F
 * (w_FP, v_FP), from the plate's coordinates in `state` (at Position, and at
 * Velocity for the velocity). */
void calcSurfaceFrame(const PlateData& d, const PlatePointData& pd, const SimTK::State& state,
                      SimTK::Transform& X_FP, SimTK::SpatialVec* V_FP);

}  // namespace internal
}  // namespace flexfold
