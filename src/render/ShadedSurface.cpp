#include "flexfold/render/ShadedSurface.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace flexfold {

namespace {

bool isFinite(const SimTK::Vec3& v) {
    return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

}  // namespace

SurfaceSource::~SurfaceSource() = default;

void ShadedSurface::validate() const {
    const size_t n = vertices_G.size();
    if (!normals_G.empty() && normals_G.size() != n) {
        throw std::invalid_argument(
            "ShadedSurface: normals_G has " + std::to_string(normals_G.size()) +
            " entries; allowed: 0 or the vertex count " + std::to_string(n));
    }
    if (!scalar.empty() && scalar.size() != n) {
        throw std::invalid_argument("ShadedSurface: scalar has " + std::to_string(scalar.size()) +
                                    " entries; allowed: 0 or the vertex count " +
                                    std::to_string(n));
    }
    for (size_t i = 0; i < n; ++i) {
        if (!isFinite(vertices_G[i])) {
            throw std::invalid_argument("ShadedSurface: vertex " + std::to_string(i) +
                                        " is not finite");
        }
    }
    for (size_t i = 0; i < normals_G.size(); ++i) {
        if (!isFinite(normals_G[i])) {
            throw std::invalid_argument("ShadedSurface: normal " + std::to_string(i) +
                                        " is not finite");
        }
    }
    for (size_t t = 0; t < triangles.size(); ++t) {
        for (int k = 0; k < 3; ++k) {
            const int idx = triangles[t][static_cast<size_t>(k)];
            if (idx < 0 || static_cast<size_t>(idx) >= n) {
                throw std::invalid_argument("ShadedSurface: triangle " + std::to_string(t) +
                                            " has vertex index " + std::to_string(idx) +
                                            "; allowed: 0 to " + std::to_string(n) + " - 1");
            }
        }
    }
    for (size_t e = 0; e < outlineEdges.size(); ++e) {
        for (int k = 0; k < 2; ++k) {
            const int idx = outlineEdges[e][static_cast<size_t>(k)];
            if (idx < 0 || static_cast<size_t>(idx) >= n) {
                throw std::invalid_argument("ShadedSurface: outline edge " + std::to_string(e) +
                                            " has vertex index " + std::to_string(idx) +
                                            "; allowed: 0 to " + std::to_string(n) + " - 1");
            }
        }
    }
    if (!(opacity >= 0.0 && opacity <= 1.0)) {
        throw std::invalid_argument("ShadedSurface: opacity " + std::to_string(opacity) +
                                    " is outside the allowed range [0, 1]");
    }
}

namespace {

void checkGrid(int nu, int nv) {
    if (nu < 2 || nu > 4096 || nv < 2 || nv > 4096) {
        throw std::invalid_argument("makeGridSurface: grid size nu = " + std::to_string(nu) +
                                    ", nv = " + std::to_string(nv) +
                                    " is not allowed (each in [2, 4096])");
    }
}

// Triangles, normals and outline of a grid whose vertices are already set.
void completeGrid(int nu, int nv, ShadedSurface& s) {
    const size_t n = s.vertices_G.size();
    auto index = [nu](int i, int j) {
        return static_cast<size_t>(i) + static_cast<size_t>(nu) * j;
    };
    // Triangles: cell (i, j) -> (a b c) (a c d), counter-clockwise about
    // dp/du x dp/dv.
    s.triangles.reserve(static_cast<size_t>(2 * (nu - 1) * (nv - 1)));
    for (int j = 0; j + 1 < nv; ++j) {
        for (int i = 0; i + 1 < nu; ++i) {
            const int a = static_cast<int>(index(i, j));
            const int b = static_cast<int>(index(i + 1, j));
            const int c = static_cast<int>(index(i + 1, j + 1));
            const int d = static_cast<int>(index(i, j + 1));
            s.triangles.push_back({a, b, c});
            s.triangles.push_back({a, c, d});
        }
    }
    // Normals from finite differences of the grid.
    s.normals_G.resize(n);
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            const int i0 = i > 0 ? i - 1 : i;
            const int i1 = i + 1 < nu ? i + 1 : i;
            const int j0 = j > 0 ? j - 1 : j;
            const int j1 = j + 1 < nv ? j + 1 : j;
            const SimTK::Vec3 du = s.vertices_G[index(i1, j)] - s.vertices_G[index(i0, j)];
            const SimTK::Vec3 dv = s.vertices_G[index(i, j1)] - s.vertices_G[index(i, j0)];
            SimTK::Vec3 nrm = SimTK::cross(du, dv);
            double len = nrm.norm();
            if (!(len > 1e-300)) {
                // Degenerate corner (for example a collapsed edge): average
                // the normals of the cells around the vertex.
                nrm = SimTK::Vec3(0);
                for (int jj = std::max(0, j - 1); jj <= std::min(nv - 2, j); ++jj) {
                    for (int ii = std::max(0, i - 1); ii <= std::min(nu - 2, i); ++ii) {
                        const SimTK::Vec3& pa = s.vertices_G[index(ii, jj)];
                        const SimTK::Vec3& pc = s.vertices_G[index(ii + 1, jj + 1)];
                        const SimTK::Vec3& pb = s.vertices_G[index(ii + 1, jj)];
                        const SimTK::Vec3& pd = s.vertices_G[index(ii, jj + 1)];
                        nrm += SimTK::cross(pc - pa, pd - pb);
                    }
                }
                len = nrm.norm();
            }
            s.normals_G[index(i, j)] = len > 1e-300 ? SimTK::Vec3(nrm / len) : SimTK::Vec3(0, 0, 1);
        }
    }
    // Border, walked once around: v = 0, u = 1, v = 1, u = 0.
    for (int i = 0; i + 1 < nu; ++i) {
        s.outlineEdges.push_back(
            {static_cast<int>(index(i, 0)), static_cast<int>(index(i + 1, 0))});
    }
    for (int j = 0; j + 1 < nv; ++j) {
        s.outlineEdges.push_back(
            {static_cast<int>(index(nu - 1, j)), static_cast<int>(index(nu - 1, j + 1))});
    }
    for (int i = nu - 1; i > 0; --i) {
        s.outlineEdges.push_back(
            {static_cast<int>(index(i, nv - 1)), static_cast<int>(index(i - 1, nv - 1))});
    }
    for (int j = nv - 1; j > 0; --j) {
        s.outlineEdges.push_back(
            {static_cast<int>(index(0, j)), static_cast<int>(index(0, j - 1))});
    }
}

}  // namespace

ShadedSurface makeGridSurface(int nu, int nv,
                              const std::function<SimTK::Vec3(double, double)>& position_G,
                              const std::function<double(double, double)>& scalar) {
    checkGrid(nu, nv);
    if (!position_G) {
        throw std::invalid_argument("makeGridSurface: position_G is an empty function");
    }
    ShadedSurface s;
    const size_t n = static_cast<size_t>(nu) * static_cast<size_t>(nv);
    s.vertices_G.resize(n);
    if (scalar) s.scalar.resize(n);
    for (int j = 0; j < nv; ++j) {
        const double v = static_cast<double>(j) / (nv - 1);
        for (int i = 0; i < nu; ++i) {
            const double u = static_cast<double>(i) / (nu - 1);
            const SimTK::Vec3 p = position_G(u, v);
            if (!isFinite(p)) {
                throw std::invalid_argument("makeGridSurface: position_G(" + std::to_string(u) +
                                            ", " + std::to_string(v) + ") is not finite");
            }
            const size_t k = static_cast<size_t>(i) + static_cast<size_t>(nu) * j;
            s.vertices_G[k] = p;
            if (scalar) s.scalar[k] = scalar(u, v);
        }
    }
    completeGrid(nu, nv, s);
    return s;
}

ShadedSurface makeGridSurface(int nu, int nv, const std::vector<SimTK::Vec3>& points_G,
                              const std::vector<double>& scalar) {
    checkGrid(nu, nv);
    const size_t n = static_cast<size_t>(nu) * static_cast<size_t>(nv);
    if (points_G.size() != n) {
        throw std::invalid_argument("makeGridSurface: " + std::to_string(points_G.size()) +
                                    " points given; a " + std::to_string(nu) + " x " +
                                    std::to_string(nv) + " grid needs " + std::to_string(n));
    }
    if (!scalar.empty() && scalar.size() != n) {
        throw std::invalid_argument("makeGridSurface: " + std::to_string(scalar.size()) +
                                    " scalars given; allowed: 0 or " + std::to_string(n));
    }
    for (size_t k = 0; k < n; ++k) {
        if (!isFinite(points_G[k])) {
            throw std::invalid_argument("makeGridSurface: point " + std::to_string(k) +
                                        " is not finite");
        }
    }
    ShadedSurface s;
    s.vertices_G = points_G;
    s.scalar = scalar;
    completeGrid(nu, nv, s);
    return s;
}

}  // namespace flexfold
