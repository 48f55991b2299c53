#pragma once
/** @file
 * Euler-Bernoulli beam mode shapes on the unit interval, evaluated in a form
 * that stays accurate for large wave numbers (no cosh − sinh cancellation).
 *
 * Clamped-free (cantilever), roots of cos k cosh k = −1:
 *   X(s) = cosh ks − cos ks − α (sinh ks − sin ks),
 *   α = (sinh k − sin k)/(cosh k + cos k).
 * Free-free (elastic), roots of cos l cosh l = 1:
 *   Y(t) = cosh lt + cos lt − β (sinh lt + sin lt),
 *   β = (cosh l − cos l)/(sinh l − sin l).
 * Both normalised so that ∫₀¹ f² = 1. The hyperbolic part is rewritten as
 *   ½[(1+α) e^{−ks} + γ e^{k(s−1)}],  γ = e^k (1 − α),
 * with γ computed from bounded terms only.
 * Private to flexfold (namespace flexfold::internal).
 */

namespace flexfold {
namespace internal {

/** i-th root (i ≥ 1) of cos k cosh k = −1: 1.8751, 4.6941, 7.8548, ...
 * Throws std::invalid_argument for i < 1. */
double clampedFreeWaveNumber(int i);

/** i-th elastic root (i ≥ 1) of cos l cosh l = 1: 4.7300, 7.8532, ...
 * Throws std::invalid_argument for i < 1. */
double freeFreeWaveNumber(int i);

/** Value and first two derivatives of a 1-D shape function. */
struct Value1D {
    double f = 0, df = 0, d2f = 0;
};

/** The i-th clamped-free beam function on s ∈ [0, 1]. */
class ClampedFreeBeamFunction {
public:
    explicit ClampedFreeBeamFunction(int i);
    double getWaveNumber() const { return k_; }
    Value1D eval(double s) const;

private:
    double k_, alpha_, gamma_;
};

/** The i-th elastic free-free beam function on t ∈ [0, 1] (i ≥ 1; the rigid
 * functions 1 and √3(1 − 2t) are not included here). */
class FreeFreeBeamFunction {
public:
    explicit FreeFreeBeamFunction(int i);
    double getWaveNumber() const { return l_; }
    Value1D eval(double t) const;

private:
    double l_, beta_, gamma_;
};

}  // namespace internal
}  // namespace flexfold
