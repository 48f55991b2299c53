#pragma once
/** @file
 * The equivalent mechanism of an assumed-mode plate: plain data, computed
 * once from the plate's ModalData, from which FlexiblePlate builds ordinary
 * Simbody parts. See docs/theory.md ("equivalent mechanism").
 *
 * N carriers of equal mass μ sit at p_k in F's x-y plane and move along F's
 * z by ζ = S η (η: modal amplitudes). With R the upper Cholesky factor of
 * Mff, â = R⁻ᵀ a and Q the Householder reflection taking â to
 * (|â|/√N)(1,…,1):
 *     μ = |â|²/N,  p_k = ((Q R⁻ᵀ b)_k, (Q R⁻ᵀ c)_k)/√μ,  S = Q R/√μ,
 * so that Σ_k μ S_kj (1, p_k) = (a_j, b_j, c_j) and Sᵀ diag(μ) S = Mff:
 * the mechanism's kinetic energy equals the continuum's to second order
 * for every floating-frame motion. The rest of the plate's mass properties
 * (mass, first and second moment less the carriers') is a rigid lamina on F;
 * bodies the plate carries (PlateModelOptions::carriedMasses) add to it and
 * to a, b, c, Mff and the forms (docs/plate-model.md, section 8).
 *
 * Foreshortening: three carriers J (the non-collinear triple spanning the
 * largest triangle; all of them when N ≤ 3) also move in the plane by
 * d_r(η) = (ηᵀ Dx_r η, ηᵀ Dy_r η), the minimum-norm solution of the six
 * moment equations Σ μ d = (F0, F1), Σ μ p_x d = (F2, F3),
 * Σ μ p_y d = (F4, F5). Six unknowns per direction pair suffice, and
 * Simbody's constraint cost grows with the number of constraint equations,
 * so the compact choice keeps the nonlinear element cheap. Stored in
 * carrier coordinates as Gx_r = S⁻ᵀ Dx_r S⁻¹.
 */
#include "flexfold/element/PlateModel.h"

#include "flexfold/element/SimTKSafeEigen.h"
#include <vector>

namespace flexfold {

struct EquivalentMechanism {
    int numCarriers = 0;
    double carrierMass_kg = 0;                       ///< μ (all equal)
    std::vector<Eigen::Vector2d> carrierPosition_m;  ///< p_k in F
    Eigen::MatrixXd S;                               ///< ζ = S η
    Eigen::MatrixXd Sinv;                            ///< η = S⁻¹ ζ
    // Remainder rigid body on F: the plate's and the carried bodies' mass
    // properties less the carriers'. A lamina in F's x-y plane (the 3D
    // fields have zero z parts) unless bodies are carried off the plane or
    // with rotary inertia about in-plane axes.
    double remainderMass_kg = 0;
    Eigen::Vector2d remainderFirstMoment;   ///< in-plane part [kg m]
    Eigen::Matrix2d remainderSecondMoment;  ///< in-plane part of Σ m r rᵀ [kg m²]
    Eigen::Vector3d remainderFirstMoment3D = Eigen::Vector3d::Zero();   ///< Σ m r [kg m]
    Eigen::Matrix3d remainderSecondMoment3D = Eigen::Matrix3d::Zero();  ///< Σ m r rᵀ [kg m²]
    // Elastic and damping matrices in carrier coordinates.
    Eigen::MatrixXd stiffness;  ///< S⁻ᵀ K S⁻¹ [N/m]
    Eigen::MatrixXd damping;    ///< S⁻ᵀ C S⁻¹ [N s/m]
    /** Carriers that move in the plane (indices into the carriers). */
    std::vector<int> inPlaneCarriers;
    /** Foreshortening forms in carrier coordinates, one per in-plane carrier
     * r: Gx[r], Gy[r] (N×N each). Empty unless built with foreshortening. */
    std::vector<Eigen::MatrixXd> Gx, Gy;
    /** Same forms in modal coordinates (Dx_r, Dy_r). */
    std::vector<Eigen::MatrixXd> Dx, Dy;
    /** Largest residual of the six moment equations, relative to the size of
     * the forms (round-off when solvable). */
    double foreshorteningResidual = 0;

    /** Builds the mechanism. dampingRatio: per Ritz mode (size n or 1, or
     * empty for none), each in [0, 10). Throws std::invalid_argument when
     * a = 0, when Mff is not positive definite, when carried bodies give
     * the modes in-plane or z-rotation participation (ModalData::ax, ay, hz
     * non-zero: the carriers move along z only), when the remainder is not a
     * physical rigid body (a large rotary inertia of carried bodies about
     * in-plane axes), or, withForeshortening, when
     * the moment equations have no exact solution (e.g. fewer than three
     * non-collinear carriers for a genuine plate). */
    static EquivalentMechanism build(const ModalData& data, const std::vector<double>& dampingRatio,
                                     bool withForeshortening);
    /** The checks of build on the damping ratios alone (n modes). */
    static void checkDampingRatios(const std::vector<double>& dampingRatio, int n);
};

}  // namespace flexfold
