#pragma once
/** @file
 * Gauss-Legendre quadrature of any order and the orthogonal polynomials the
 * plate bases are built from (Legendre, Jacobi), with first and second
 * derivatives. Private to flexfold (namespace flexfold::internal).
 */
#include <vector>

namespace flexfold {
namespace internal {

/** Nodes and weights of an n-point Gauss-Legendre rule. */
struct GaussRule {
    std::vector<double> nodes;
    std::vector<double> weights;
    int size() const { return static_cast<int>(nodes.size()); }
};

/** n-point Gauss-Legendre rule on [−1, 1], exact for polynomials of degree
 * ≤ 2n − 1. Nodes are the roots of P_n found by Newton's method (from
 * Tricomi's initial guesses), ascending. Throws std::invalid_argument unless
 * 1 ≤ n ≤ 2000. */
GaussRule gaussLegendre(int n);

/** The same rule mapped to [lo, hi] (weights scaled by (hi − lo)/2). */
GaussRule gaussLegendre(int n, double lo, double hi);

/** Legendre polynomials P_0..P_{count−1} at x ∈ [−1, 1], with their first and
 * second derivatives with respect to x. Output arrays hold count values;
 * d1 and d2 may be null. */
void evalLegendre(int count, double x, double* p, double* d1, double* d2);

/** Jacobi polynomials P_n^(α,β)(x), n = 0..count−1, with first and second
 * derivatives (d/dx). Uses the three-term recurrence and
 * d/dx P_n^(α,β) = (n+α+β+1)/2 · P_{n−1}^(α+1,β+1). d1, d2 may be null;
 * count ≤ 64. */
void evalJacobi(int count, double alpha, double beta, double x, double* p, double* d1, double* d2);

}  // namespace internal
}  // namespace flexfold
