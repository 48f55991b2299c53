#include "element/internal/Quadrature.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace flexfold {
namespace internal {

namespace {
constexpr double kPi = 3.14159265358979323846;

// P_n(x) and P_n'(x) by the three-term recurrence.
void legendreAndDerivative(int n, double x, double& p, double& dp) {
    double p0 = 1.0, p1 = x;
    if (n == 0) {
        p = 1.0;
        dp = 0.0;
        return;
    }
    for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    p = p1;
    // P_n' = n (x P_n − P_{n−1}) / (x² − 1); nodes are never at ±1.
    dp = n * (x * p1 - p0) / (x * x - 1.0);
}
}  // namespace

GaussRule gaussLegendre(int n) {
    if (n < 1 || n > 2000)
        throw std::invalid_argument("gaussLegendre: number of points " + std::to_string(n) +
                                    " is out of range; allowed 1..2000");
    GaussRule rule;
    rule.nodes.resize(n);
    rule.weights.resize(n);
    const int half = (n + 1) / 2;
    for (int i = 0; i < half; ++i) {
        // Tricomi's approximation of the (i+1)-th largest root.
        const double theta = kPi * (4.0 * i + 3.0) / (4.0 * n + 2.0);
        double x = (1.0 - (n - 1.0) / (8.0 * n * n * n)) * std::cos(theta);
        double p = 0, dp = 1;
        for (int it = 0; it < 30; ++it) {
            legendreAndDerivative(n, x, p, dp);
            const double dx = p / dp;
            x -= dx;
            if (std::abs(dx) < 4e-16) break;
        }
        legendreAndDerivative(n, x, p, dp);
        const double w = 2.0 / ((1.0 - x * x) * dp * dp);
        rule.nodes[n - 1 - i] = x;
        rule.weights[n - 1 - i] = w;
        rule.nodes[i] = -x;
        rule.weights[i] = w;
    }
    if (n % 2 == 1) rule.nodes[n / 2] = 0.0;  // exact centre
    return rule;
}

GaussRule gaussLegendre(int n, double lo, double hi) {
    GaussRule rule = gaussLegendre(n);
    const double half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo);
    for (int i = 0; i < n; ++i) {
        rule.nodes[i] = mid + half * rule.nodes[i];
        rule.weights[i] *= half;
    }
    return rule;
}

void evalLegendre(int count, double x, double* p, double* d1, double* d2) {
    evalJacobi(count, 0.0, 0.0, x, p, d1, d2);
}

namespace {
// Values only, P_0..P_{count−1}^(α,β)(x).
void jacobiValues(int count, double a, double b, double x, double* p) {
    if (count <= 0) return;
    p[0] = 1.0;
    if (count == 1) return;
    p[1] = 0.5 * (a - b) + 0.5 * (a + b + 2.0) * x;
    for (int n = 2; n < count; ++n) {
        const double s = 2.0 * n + a + b;
        const double c1 = 2.0 * n * (n + a + b) * (s - 2.0);
        const double c2 = (s - 1.0) * (s * (s - 2.0) * x + a * a - b * b);
        const double c3 = 2.0 * (n + a - 1.0) * (n + b - 1.0) * s;
        p[n] = (c2 * p[n - 1] - c3 * p[n - 2]) / c1;
    }
}
}  // namespace

void evalJacobi(int count, double alpha, double beta, double x, double* p, double* d1, double* d2) {
    constexpr int kMax = 64;
    if (count < 0 || count > kMax)
        throw std::invalid_argument("evalJacobi: count " + std::to_string(count) +
                                    " is out of range; allowed 0..64");
    jacobiValues(count, alpha, beta, x, p);
    double tmp[kMax];
    if (d1) {
        d1[0] = 0.0;
        if (count > 1) {
            jacobiValues(count - 1, alpha + 1.0, beta + 1.0, x, tmp);
            for (int n = 1; n < count; ++n) d1[n] = 0.5 * (n + alpha + beta + 1.0) * tmp[n - 1];
        }
    }
    if (d2) {
        for (int n = 0; n < count && n < 2; ++n) d2[n] = 0.0;
        if (count > 2) {
            jacobiValues(count - 2, alpha + 2.0, beta + 2.0, x, tmp);
            for (int n = 2; n < count; ++n)
                d2[n] = 0.25 * (n + alpha + beta + 1.0) * (n + alpha + beta + 2.0) * tmp[n - 2];
        }
    }
}

}  // namespace internal
}  // namespace flexfold
