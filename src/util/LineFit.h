#pragma once
// Least-squares straight line y = a + p x (stiffening slopes, convergence
// rates). Internal to the library.
#include <vector>

namespace flexfold {
namespace internal {

/** Fits y = a + p x; p = 0 when all x are equal. */
inline void fitLine(const std::vector<double>& x, const std::vector<double>& y, double& a,
                    double& p) {
    const double n = double(x.size());
    double mx = 0, my = 0;
    for (size_t i = 0; i < x.size(); ++i) {
        mx += x[i] / n;
        my += y[i] / n;
    }
    double sxy = 0, sxx = 0;
    for (size_t i = 0; i < x.size(); ++i) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
    }
    p = sxx > 0 ? sxy / sxx : 0;
    a = my - p * mx;
}

}  // namespace internal
}  // namespace flexfold
