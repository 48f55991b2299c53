#pragma once
/** @file
 * Membrane-consistent foreshortening: the second-order in-plane
 * displacement U(x, y; η) = Σ_ij η_i η_j U_ij(x, y) that makes the membrane
 * energy of the von Kármán strain
 *   ε = sym ∇U + ½ ∇w ⊗ ∇w   (components ε_xx, ε_yy, γ_xy)
 * stationary, plane stress with A = E h/(1 − ν²) [[1 ν 0][ν 1 0][0 0 (1−ν)/2]],
 * U = 0 on the clamped root edge x = 0, free elsewhere; and the membrane
 * energy that remains at that minimum, the quartic
 *   V4(η) = ½ ∫ εᵀ A ε dA = ½ ζᵀ W ζ,   ζ_p = c_p η_i η_j   (pairs p = (i ≤ j),
 *   c_p = 1 for i = j, 2 otherwise),
 * W_pq = ∫ e_pᵀ A e_q dA with e_p the strain of the pair's own problem.
 *
 * In-plane Ritz basis, per component, in the planform's mapped coordinates
 * (x = s a, y = y_LE(x) + t c(x)):
 *   ψ_ab(s, t) = √(2a+3) s P_a^(0,2)(2s−1) · √(2b+1) P_b(2t−1),
 * orthonormal on the unit square (the span of s P_a(2s−1) P_b(2t−1)), zero on
 * the root edge. One Cholesky factorisation of the in-plane stiffness, one
 * right-hand side per mode pair. See docs/membrane-foreshortening.md.
 *
 * Private to flexfold (namespace flexfold::internal).
 */
#include <Eigen/Dense>

#include <array>
#include <vector>

namespace flexfold {
namespace internal {

/** Index of the mode pair {i, j}: j(j+1)/2 + i for i ≤ j (either order is
 * accepted), so that the pairs of the first n modes are 0..n(n+1)/2 − 1. */
constexpr int pairIndex(int i, int j) {
    return i <= j ? j * (j + 1) / 2 + i : i * (i + 1) / 2 + j;
}
/** Number of pairs i ≤ j < n. */
constexpr int numPairs(int n) {
    return n * (n + 1) / 2;
}

/** Largest number of modes the membrane tables can be built for. */
constexpr int kMaxMembraneModes = 64;

/** The planform's mapping (as in PlateModel): span a, root chord c0,
 * tan Λ_LE = p, tan Λ_TE = q. */
struct MembraneGeometry {
    double span = 0, rootChord = 0, tanLE = 0, tanTE = 0;
    double chord(double x) const { return rootChord + x * (tanTE - tanLE); }
};

/** The quadrature rule of the membrane integrals and the mode slopes there. */
struct MembraneSamples {
    std::vector<double> s, t, dA;  ///< mapped coordinates and area weights [m²]
    Eigen::MatrixXd wx, wy;        ///< Q × n: φ_i,x and φ_i,y at the points
};

/** Everything computed once per plate. */
struct MembraneSolution {
    int numModes = 0;
    int nsu = 0, ncu = 0;  ///< in-plane functions along s, t
    MembraneGeometry geometry;
    /** 2·nsu·ncu × numPairs: column p holds the coefficients of U_p, first
     * the x component (index a·ncu + b), then the y component. */
    Eigen::MatrixXd coefficients;
    std::array<Eigen::MatrixXd, 6> F;  ///< n × n forms, as ModalData::F
    Eigen::MatrixXd W;                 ///< numPairs × numPairs quartic tensor [N/m]
};

/** Solves the N(N+1)/2 pair problems. membraneStiffness_N_m = E h,
 * arealDensity_kg_m2 = ρ h. Throws std::runtime_error when the in-plane
 * stiffness is not positive definite. */
MembraneSolution solveMembrane(const MembraneGeometry& geometry, double membraneStiffness_N_m,
                               double poissonRatio, double arealDensity_kg_m2, int nsu, int ncu,
                               const MembraneSamples& samples);

/** U_p = (ux[p], uy[p]) of the pairs p < numPairs(n) at mapped point (s, t).
 * No heap allocation. */
void evalPairDisplacements(const MembraneSolution& solution, int n, double s, double t, double* ux,
                           double* uy);

/** V4(η) = ½ ζᵀ W ζ for the first n modes; W is the (leading part of the)
 * pair tensor with leading dimension ldW (column-major, symmetric). No heap
 * allocation for n ≤ kMaxMembraneModes. */
double calcMembraneEnergy(const double* W, int ldW, int n, const double* eta);

/** Adds the generalized force −∂V4/∂η_i to force[i], i < n (and returns V4):
 * the membrane restoring force on the modal amplitudes. No heap allocation
 * for n ≤ kMaxMembraneModes. For the elastic force element: with carrier
 * coordinates ζ and η = S⁻¹ ζ, the force on ζ_k is Σ_i (S⁻¹)_ik force[i]. */
double addMembraneForce(const double* W, int ldW, int n, const double* eta, double* force);

/** The Hessian ∂²V4/∂η∂η (n × n, column-major into H). */
void calcMembraneHessian(const double* W, int ldW, int n, const double* eta, double* H);

}  // namespace internal
}  // namespace flexfold
