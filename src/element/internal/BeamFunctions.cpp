#include "element/internal/BeamFunctions.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace flexfold {
namespace internal {

namespace {
constexpr double kPi = 3.14159265358979323846;

void requireIndex(const char* what, int i) {
    if (i < 1)
        throw std::invalid_argument(std::string(what) + ": function index " + std::to_string(i) +
                                    " is out of range; allowed i >= 1");
}

// Newton on g(k) = cos k + sign / cosh k (the root equation divided by cosh k,
// which is bounded and well scaled for large k).
double solveRoot(double k, double sign) {
    for (int it = 0; it < 50; ++it) {
        const double ch = std::cosh(k);
        const double g = std::cos(k) + sign / ch;
        const double dg = -std::sin(k) - sign * std::tanh(k) / ch;
        const double dk = g / dg;
        k -= dk;
        if (std::abs(dk) < 1e-15 * k) break;
    }
    return k;
}
}  // namespace

double clampedFreeWaveNumber(int i) {
    requireIndex("clampedFreeWaveNumber", i);
    if (i == 1) return solveRoot(1.8751040687119611, 1.0);
    if (i == 2) return solveRoot(4.6940911329741746, 1.0);
    return solveRoot((2.0 * i - 1.0) * 0.5 * kPi, 1.0);
}

double freeFreeWaveNumber(int i) {
    requireIndex("freeFreeWaveNumber", i);
    if (i == 1) return solveRoot(4.7300407448627040, -1.0);
    return solveRoot((2.0 * i + 1.0) * 0.5 * kPi, -1.0);
}

ClampedFreeBeamFunction::ClampedFreeBeamFunction(int i) : k_(clampedFreeWaveNumber(i)) {
    const double e = std::exp(-k_);
    // α = (sinh k − sin k)/(cosh k + cos k), with numerator and denominator
    // multiplied by 2 e^{−k}.
    const double den = 1.0 + e * e + 2.0 * e * std::cos(k_);
    alpha_ = (1.0 - e * e - 2.0 * e * std::sin(k_)) / den;
    // γ = e^k (1 − α) = 2 (e^{−k} + cos k + sin k) / den.
    gamma_ = 2.0 * (e + std::cos(k_) + std::sin(k_)) / den;
}

Value1D ClampedFreeBeamFunction::eval(double s) const {
    const double k = k_;
    const double em = std::exp(-k * s), ep = std::exp(k * (s - 1.0));
    const double c = std::cos(k * s), sn = std::sin(k * s);
    const double hp = 0.5 * ((1.0 + alpha_) * em + gamma_ * ep);   // cosh − α sinh
    const double hm = 0.5 * (-(1.0 + alpha_) * em + gamma_ * ep);  // sinh − α cosh
    Value1D v;
    v.f = hp - c + alpha_ * sn;
    v.df = k * (hm + sn + alpha_ * c);
    v.d2f = k * k * (hp + c - alpha_ * sn);
    return v;
}

FreeFreeBeamFunction::FreeFreeBeamFunction(int i) : l_(freeFreeWaveNumber(i)) {
    const double e = std::exp(-l_);
    // β = (cosh l − cos l)/(sinh l − sin l), both multiplied by 2 e^{−l}.
    const double den = 1.0 - e * e - 2.0 * e * std::sin(l_);
    beta_ = (1.0 + e * e - 2.0 * e * std::cos(l_)) / den;
    // γ = e^l (1 − β) = 2 (cos l − sin l − e^{−l}) / den.
    gamma_ = 2.0 * (std::cos(l_) - std::sin(l_) - e) / den;
}

Value1D FreeFreeBeamFunction::eval(double t) const {
    const double l = l_;
    const double em = std::exp(-l * t), ep = std::exp(l * (t - 1.0));
    const double c = std::cos(l * t), sn = std::sin(l * t);
    const double hp = 0.5 * ((1.0 + beta_) * em + gamma_ * ep);   // cosh − β sinh
    const double hm = 0.5 * (-(1.0 + beta_) * em + gamma_ * ep);  // sinh − β cosh
    Value1D v;
    v.f = hp + c - beta_ * sn;
    v.df = l * (hm - sn - beta_ * c);
    v.d2f = l * l * (hp - c + beta_ * sn);
    return v;
}

}  // namespace internal
}  // namespace flexfold
