#pragma once
/** @file
 * State-dependent loads at a plate point: what a load function is told about
 * the point (PlatePointKinematics) and what it returns (PlatePointLoad).
 * FlexiblePlate::addPointLoad applies such a load, and
 * FlexiblePlate::addPointSpring builds a linear spring-damper on it.
 *
 * Plate point P = (x, y) of the planform, deformed (docs/notation.md):
 *
 *     p_FP = (x + U_x, y + U_y, w),  w = Σ φ_i η_i,
 *     U = −½ (ηᵀ H1(x, y) η, ηᵀ H2(x, y) η)        (nonlinear fidelity only)
 *
 * A force P_G at P does the virtual work P_G · δp_GP exactly: on F as a rigid
 * force at the deformed point, on the modes as Q_i = P_F · ∂p_FP/∂η_i =
 * P_z φ_i − P_x (H1 η)_i − P_y (H2 η)_i (P_F = R_FG P_G; the H terms in the
 * nonlinear fidelity only). A moment M_G does the virtual work
 * M_G · (δθ_F + R_GF δθ_t) with the surface tilt taken to first order,
 * δθ_t = (∂δw/∂y, −∂δw/∂x, 0) in F: exact for F's rotation and linear in the
 * deflection, so its modal forces Q_i = M_F · (φ_i,y, −φ_i,x, 0) do not
 * depend on η; the second-order tilt and the rotation about the normal that
 * the in-plane displacement brings are left out (relative error O(|∇w|) in
 * the moment's work). Units: SI. See docs/composing.md, "Loads and
 * spring-dampers at a plate point".
 */
#include "SimTKcommon.h"

#include <functional>

namespace flexfold {

/** The plate point as a load function sees it, at the State it is called
 * with. Vectors are in Ground unless their name says otherwise. */
struct PlatePointKinematics {
    /** Deformed location of P [m]. */
    SimTK::Vec3 p_GP = SimTK::Vec3(0);
    /** Velocity of the material point P [m/s]; NaN in a potential-energy call
     * (which may come at Position stage). */
    SimTK::Vec3 v_GP = SimTK::Vec3(0);
    /** Unit normal of the deformed surface at P, from the slopes:
     * R_GF (−∂w/∂x, −∂w/∂y, 1) / |·|. */
    SimTK::UnitVec3 n_G;
    /** Angular velocity of the surface element at P to first order,
     * ω_GF + R_GF (∂ẇ/∂y, −∂ẇ/∂x, 0) [rad/s]; NaN in a potential-energy call. */
    SimTK::Vec3 w_GP = SimTK::Vec3(0);
    /** Deformed location of P in the plate frame F [m]. */
    SimTK::Vec3 p_FP = SimTK::Vec3(0);
    /** Orientation of the plate frame F in Ground. */
    SimTK::Rotation R_GF;
};

/** What a load function returns: a force at P and a moment, both in Ground. */
struct PlatePointLoad {
    SimTK::Vec3 force_G = SimTK::Vec3(0);   ///< [N]
    SimTK::Vec3 moment_G = SimTK::Vec3(0);  ///< [N m]
};

/** A load as a function of the State (any body's positions and velocities,
 * the time) and the plate point's own kinematics. Called at every Dynamics
 * realization: it must be cheap and should not allocate. */
using PointLoadFunction =
    std::function<PlatePointLoad(const SimTK::State&, const PlatePointKinematics&)>;

/** The potential energy [J] of a conservative load, added to
 * Force::Custom::Implementation::calcPotentialEnergy (so to
 * MultibodySystem::calcPotentialEnergy and calcEnergy). It may depend on
 * positions only: the kinematics' velocities are NaN here. */
using PointEnergyFunction = std::function<double(const SimTK::State&, const PlatePointKinematics&)>;

}  // namespace flexfold
