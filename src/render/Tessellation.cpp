// Triangle meshes of Simbody's decorative primitives in their local frames.
#include "render/internal/Scene.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace flexfold {
namespace internal {

namespace {

SimTK::Vec3 unitOr(const SimTK::Vec3& v, const SimTK::Vec3& fallback) {
    const double n = v.norm();
    return n > 1e-300 ? SimTK::Vec3(v / n) : fallback;
}

int addVertex(LocalMesh& m, const SimTK::Vec3& p, const SimTK::Vec3& n) {
    m.p.push_back(p);
    m.n.push_back(n);
    return static_cast<int>(m.p.size()) - 1;
}

}  // namespace

void LocalMesh::append(const LocalMesh& o, const SimTK::Transform& X) {
    const int base = static_cast<int>(p.size());
    for (size_t i = 0; i < o.p.size(); ++i) {
        p.push_back(X * o.p[i]);
        n.push_back(X.R() * o.n[i]);
    }
    for (const auto& t : o.tri) tri.push_back({t[0] + base, t[1] + base, t[2] + base});
    for (const auto& e : o.featureEdges) featureEdges.push_back({e[0] + base, e[1] + base});
    for (const auto& e : o.wireEdges) wireEdges.push_back({e[0] + base, e[1] + base});
}

LocalMesh makeSphereMesh(int slices, int stacks) {
    LocalMesh m;
    // Vertex (i, j): longitude i in [0, slices], latitude j in [0, stacks]
    // from the +y pole.
    for (int j = 0; j <= stacks; ++j) {
        const double theta = SimTK::Pi * j / stacks;
        for (int i = 0; i <= slices; ++i) {
            const double phi = 2 * SimTK::Pi * i / slices;
            const SimTK::Vec3 q(std::sin(theta) * std::cos(phi), std::cos(theta),
                                -std::sin(theta) * std::sin(phi));
            addVertex(m, q, q);
        }
    }
    auto idx = [slices](int i, int j) { return j * (slices + 1) + i; };
    for (int j = 0; j < stacks; ++j) {
        for (int i = 0; i < slices; ++i) {
            const int a = idx(i, j), b = idx(i + 1, j), c = idx(i + 1, j + 1), d = idx(i, j + 1);
            if (j > 0) m.tri.push_back({a, d, b});
            if (j + 1 < stacks) m.tri.push_back({b, d, c});
            if (j > 0) m.wireEdges.push_back({a, b});
            m.wireEdges.push_back({a, d});
        }
    }
    return m;
}

LocalMesh makeBrickMesh(const SimTK::Vec3& h) {
    LocalMesh m;
    // One quad per face: normal axis k, sign s.
    for (int k = 0; k < 3; ++k) {
        for (int s = -1; s <= 1; s += 2) {
            const int a = (k + 1) % 3, b = (k + 2) % 3;
            SimTK::Vec3 n(0);
            n[k] = s;
            int v[4];
            const double ua[4] = {-1, 1, 1, -1};
            const double ub[4] = {-1, -1, 1, 1};
            for (int c = 0; c < 4; ++c) {
                SimTK::Vec3 q;
                q[k] = s * h[k];
                q[a] = ua[c] * h[a];
                q[b] = ub[c] * h[b];
                v[c] = addVertex(m, q, n);
            }
            m.tri.push_back({v[0], v[1], v[2]});
            m.tri.push_back({v[0], v[2], v[3]});
        }
    }
    // The 12 edges, between 8 extra corner vertices (corner c has
    // coordinate k at +h[k] if bit k of c is set).
    int corner[8];
    for (int c = 0; c < 8; ++c) {
        const SimTK::Vec3 q((c & 1) ? h[0] : -h[0], (c & 2) ? h[1] : -h[1], (c & 4) ? h[2] : -h[2]);
        corner[c] = addVertex(m, q, unitOr(q, SimTK::Vec3(0, 0, 1)));
    }
    for (int c = 0; c < 8; ++c) {
        for (int k = 0; k < 3; ++k) {
            if (!(c & (1 << k))) m.wireEdges.push_back({corner[c], corner[c | (1 << k)]});
        }
    }
    m.featureEdges = m.wireEdges;
    return m;
}

LocalMesh makeCylinderMesh(double r, double hh, int n) {
    LocalMesh m;
    std::vector<int> bottomRim, topRim;
    for (int i = 0; i <= n; ++i) {
        const double phi = 2 * SimTK::Pi * i / n;
        const SimTK::Vec3 radial(std::cos(phi), 0, -std::sin(phi));
        bottomRim.push_back(addVertex(m, SimTK::Vec3(r * radial[0], -hh, r * radial[2]), radial));
        topRim.push_back(addVertex(m, SimTK::Vec3(r * radial[0], hh, r * radial[2]), radial));
    }
    for (int i = 0; i < n; ++i) {
        m.tri.push_back({bottomRim[i], bottomRim[i + 1], topRim[i + 1]});
        m.tri.push_back({bottomRim[i], topRim[i + 1], topRim[i]});
        m.featureEdges.push_back({bottomRim[i], bottomRim[i + 1]});
        m.featureEdges.push_back({topRim[i], topRim[i + 1]});
        m.wireEdges.push_back({bottomRim[i], bottomRim[i + 1]});
        m.wireEdges.push_back({topRim[i], topRim[i + 1]});
        if (i % std::max(1, n / 12) == 0) m.wireEdges.push_back({bottomRim[i], topRim[i]});
    }
    for (int s = -1; s <= 1; s += 2) {
        const SimTK::Vec3 nrm(0, s, 0);
        const int c = addVertex(m, SimTK::Vec3(0, s * hh, 0), nrm);
        std::vector<int> rim;
        for (int i = 0; i <= n; ++i) {
            const double phi = 2 * SimTK::Pi * i / n;
            rim.push_back(
                addVertex(m, SimTK::Vec3(r * std::cos(phi), s * hh, -r * std::sin(phi)), nrm));
        }
        for (int i = 0; i < n; ++i) m.tri.push_back({c, rim[i], rim[i + 1]});
    }
    return m;
}

LocalMesh makeConeMesh(double r, double h, int n) {
    LocalMesh m;
    const double L = std::sqrt(r * r + h * h);
    const double nr = L > 0 ? h / L : 1.0;  // radial part of the side normal
    const double ny = L > 0 ? r / L : 0.0;  // axial part
    std::vector<int> rim;
    for (int i = 0; i <= n; ++i) {
        const double phi = 2 * SimTK::Pi * i / n;
        const SimTK::Vec3 radial(std::cos(phi), 0, -std::sin(phi));
        rim.push_back(addVertex(m, r * radial, SimTK::Vec3(nr * radial[0], ny, nr * radial[2])));
    }
    for (int i = 0; i < n; ++i) {
        const double phi = 2 * SimTK::Pi * (i + 0.5) / n;
        const SimTK::Vec3 radial(std::cos(phi), 0, -std::sin(phi));
        const int apex =
            addVertex(m, SimTK::Vec3(0, h, 0), SimTK::Vec3(nr * radial[0], ny, nr * radial[2]));
        m.tri.push_back({rim[i], rim[i + 1], apex});
        m.featureEdges.push_back({rim[i], rim[i + 1]});
        m.wireEdges.push_back({rim[i], rim[i + 1]});
        if (i % std::max(1, n / 12) == 0) m.wireEdges.push_back({rim[i], apex});
    }
    const SimTK::Vec3 down(0, -1, 0);
    const int c = addVertex(m, SimTK::Vec3(0), down);
    std::vector<int> base;
    for (int i = 0; i <= n; ++i) base.push_back(addVertex(m, m.p[rim[i]], down));
    for (int i = 0; i < n; ++i) m.tri.push_back({c, base[i + 1], base[i]});
    return m;
}

LocalMesh makeTorusMesh(double R, double r, int nu, int nv) {
    LocalMesh m;
    for (int j = 0; j <= nv; ++j) {
        const double v = 2 * SimTK::Pi * j / nv;
        for (int i = 0; i <= nu; ++i) {
            const double u = 2 * SimTK::Pi * i / nu;
            const SimTK::Vec3 n(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
            const SimTK::Vec3 p((R + r * std::cos(v)) * std::cos(u),
                                (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
            addVertex(m, p, n);
        }
    }
    auto idx = [nu](int i, int j) { return j * (nu + 1) + i; };
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            const int a = idx(i, j), b = idx(i + 1, j), c = idx(i + 1, j + 1), d = idx(i, j + 1);
            m.tri.push_back({a, b, c});
            m.tri.push_back({a, c, d});
            m.wireEdges.push_back({a, b});
            m.wireEdges.push_back({a, d});
        }
    }
    return m;
}

LocalMesh makeDiskMesh(double r, int n) {
    LocalMesh m;
    const SimTK::Vec3 z(0, 0, 1);
    const int c = addVertex(m, SimTK::Vec3(0), z);
    std::vector<int> rim;
    for (int i = 0; i <= n; ++i) {
        const double phi = 2 * SimTK::Pi * i / n;
        rim.push_back(addVertex(m, SimTK::Vec3(r * std::cos(phi), r * std::sin(phi), 0), z));
    }
    for (int i = 0; i < n; ++i) {
        m.tri.push_back({c, rim[i], rim[i + 1]});
        m.featureEdges.push_back({rim[i], rim[i + 1]});
    }
    m.wireEdges = m.featureEdges;
    return m;
}

LocalMesh makeArrowMesh(const SimTK::Vec3& start, const SimTK::Vec3& end, double tipLength, int n) {
    LocalMesh m;
    const SimTK::Vec3 d = end - start;
    const double L = d.norm();
    if (!(L > 0)) return m;
    const double tip = std::min(tipLength > 0 ? tipLength : 0.35 * L, L);
    const double shaft = L - tip;
    const double shaftRadius = 0.09 * tip;
    const double tipRadius = 0.3 * tip;
    // Rotation taking +y to the arrow direction.
    const SimTK::Rotation R(SimTK::UnitVec3(d / L), SimTK::YAxis);
    if (shaft > 0) {
        const LocalMesh cyl = makeCylinderMesh(shaftRadius, 0.5 * shaft, n);
        m.append(cyl, SimTK::Transform(R, start + (0.5 * shaft / L) * d));
    }
    const LocalMesh cone = makeConeMesh(tipRadius, tip, n);
    m.append(cone, SimTK::Transform(R, start + (shaft / L) * d));
    return m;
}

LocalMesh makePolygonalMesh(const SimTK::PolygonalMesh& mesh) {
    LocalMesh m;
    const int nf = mesh.getNumFaces();
    const int nvtx = mesh.getNumVertices();
    std::vector<SimTK::Vec3> faceNormal(static_cast<size_t>(nf), SimTK::Vec3(0));
    std::vector<std::vector<int>> facesOfVertex(static_cast<size_t>(nvtx));
    for (int f = 0; f < nf; ++f) {
        const int k = mesh.getNumVerticesForFace(f);
        SimTK::Vec3 nsum(0);  // Newell's method: area-weighted for any polygon
        for (int c = 0; c < k; ++c) {
            const SimTK::Vec3& a = mesh.getVertexPosition(mesh.getFaceVertex(f, c));
            const SimTK::Vec3& b = mesh.getVertexPosition(mesh.getFaceVertex(f, (c + 1) % k));
            nsum[0] += (a[1] - b[1]) * (a[2] + b[2]);
            nsum[1] += (a[2] - b[2]) * (a[0] + b[0]);
            nsum[2] += (a[0] - b[0]) * (a[1] + b[1]);
            facesOfVertex[static_cast<size_t>(mesh.getFaceVertex(f, c))].push_back(f);
        }
        faceNormal[static_cast<size_t>(f)] = nsum;
    }
    const double cosCrease = std::cos(40.0 * SimTK::Pi / 180.0);
    std::vector<SimTK::Vec3> unitNormal(static_cast<size_t>(nf));
    for (int f = 0; f < nf; ++f) unitNormal[f] = unitOr(faceNormal[f], SimTK::Vec3(0, 0, 1));
    // Corner vertices are unshared so that creases stay sharp.
    std::map<std::pair<int, int>, std::vector<std::pair<int, int>>>
        edgeUse;  // edge -> (face, corner vertex)
    std::vector<int> cornerIndex;
    for (int f = 0; f < nf; ++f) {
        const int k = mesh.getNumVerticesForFace(f);
        cornerIndex.clear();
        for (int c = 0; c < k; ++c) {
            const int v = mesh.getFaceVertex(f, c);
            SimTK::Vec3 nsum(0);
            for (int g : facesOfVertex[static_cast<size_t>(v)]) {
                if (SimTK::dot(unitNormal[g], unitNormal[f]) >= cosCrease) nsum += faceNormal[g];
            }
            cornerIndex.push_back(
                addVertex(m, mesh.getVertexPosition(v), unitOr(nsum, unitNormal[f])));
        }
        for (int c = 1; c + 1 < k; ++c)
            m.tri.push_back({cornerIndex[0], cornerIndex[c], cornerIndex[c + 1]});
        for (int c = 0; c < k; ++c) {
            const int va = mesh.getFaceVertex(f, c), vb = mesh.getFaceVertex(f, (c + 1) % k);
            edgeUse[{std::min(va, vb), std::max(va, vb)}].push_back({f, cornerIndex[c]});
            (void)vb;
        }
        for (int c = 0; c < k; ++c) {
            m.wireEdges.push_back({cornerIndex[c], cornerIndex[(c + 1) % k]});
        }
    }
    // Feature edges: borders, non-manifold edges and creases. The corner
    // index stored with each use is the edge's first vertex in that face.
    for (const auto& entry : edgeUse) {
        const auto& uses = entry.second;
        bool feature = uses.size() != 2;
        if (!feature) {
            feature = SimTK::dot(unitNormal[uses[0].first], unitNormal[uses[1].first]) < cosCrease;
        }
        if (!feature) continue;
        // Draw between the two mesh vertices' positions, using fresh
        // vertices so the line does not depend on corner normals.
        const SimTK::Vec3& pa = mesh.getVertexPosition(entry.first.first);
        const SimTK::Vec3& pb = mesh.getVertexPosition(entry.first.second);
        const SimTK::Vec3 nn = unitNormal[uses[0].first];
        const int a = addVertex(m, pa, nn);
        const int b = addVertex(m, pb, nn);
        m.featureEdges.push_back({a, b});
    }
    return m;
}

}  // namespace internal
}  // namespace flexfold
