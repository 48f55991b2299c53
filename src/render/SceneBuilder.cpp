#include "render/internal/SceneBuilder.h"

#include "flexfold/render/ColorMap.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <iostream>
#include <map>
#include <utility>

namespace flexfold {
namespace internal {

namespace {

bool finite3(const SimTK::Vec3& v) {
    return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

void pushVec(std::vector<float>& out, const SimTK::Vec3& v) {
    out.push_back(static_cast<float>(v[0]));
    out.push_back(static_cast<float>(v[1]));
    out.push_back(static_cast<float>(v[2]));
}

void pushColor(std::vector<float>& out, const SimTK::Vec3& c, double a) {
    out.push_back(static_cast<float>(c[0]));
    out.push_back(static_cast<float>(c[1]));
    out.push_back(static_cast<float>(c[2]));
    out.push_back(static_cast<float>(a));
}

SimTK::Vec3 clampColor(const SimTK::Vec3& c) {
    SimTK::Vec3 r;
    for (int k = 0; k < 3; ++k)
        r[k] = std::min(1.0, std::max(0.0, std::isfinite(c[k]) ? c[k] : 0.0));
    return r;
}

SimTK::Vec3 edgeColorFor(const SimTK::Vec3& c) {
    return 0.32 * c;
}

// Adds a triangle whose winding agrees with its vertex normals (so that
// two-sided lighting lights both sides correctly whatever the source's
// winding).
void addTriangle(TriangleBuffer& buf, const SimTK::Vec3 p[3], const SimTK::Vec3 n[3],
                 const SimTK::Vec3 c[3], double alpha) {
    const SimTK::Vec3 face = SimTK::cross(p[1] - p[0], p[2] - p[0]);
    const bool flip = SimTK::dot(face, n[0] + n[1] + n[2]) < 0;
    const int order[3] = {0, flip ? 2 : 1, flip ? 1 : 2};
    for (int k : order) {
        pushVec(buf.position, p[k]);
        pushVec(buf.normal, n[k]);
        pushColor(buf.color, c[k], alpha);
    }
}

}  // namespace

// ------------------------------------------------------------- Scene ----
void Scene::clear() {
    opaque.clear();
    transparent.clear();
    lines.clear();
    points.clear();
    texts.clear();
    lo = SimTK::Vec3(1e300);
    hi = SimTK::Vec3(-1e300);
    hasSurfaceScalars = false;
}

void Warnings::warn(const std::string& kind, const std::string& message) {
    if (!issued.insert(kind).second) return;
    const std::string text = "flexfold render warning: " + message + " (reported once)";
    if (sink) {
        sink(text);
    } else {
        std::cerr << text << std::endl;
    }
}

// ----------------------------------------------------- surfaces ----
void addSurfaceToScene(const ShadedSurface& s, const BuildOptions& options, Scene& scene) {
    const size_t n = s.vertices_G.size();
    if (n == 0 || s.opacity <= 0) return;
    std::vector<SimTK::Vec3> normals = s.normals_G;
    if (normals.empty()) {
        normals.assign(n, SimTK::Vec3(0));
        for (const auto& t : s.triangles) {
            const SimTK::Vec3 face = SimTK::cross(s.vertices_G[t[1]] - s.vertices_G[t[0]],
                                                  s.vertices_G[t[2]] - s.vertices_G[t[0]]);
            for (int k = 0; k < 3; ++k) normals[t[k]] += face;
        }
    }
    for (auto& nn : normals) {
        const double len = nn.norm();
        nn = len > 1e-300 ? SimTK::Vec3(nn / len) : SimTK::Vec3(0, 0, 1);
    }
    std::vector<SimTK::Vec3> colors(n, clampColor(s.color));
    if (!s.scalar.empty()) {
        scene.hasSurfaceScalars = true;
        const double span = options.scalarMax - options.scalarMin;
        for (size_t i = 0; i < n; ++i) {
            const double t = span > 0 ? (s.scalar[i] - options.scalarMin) / span : 0.5;
            colors[i] = evaluateColorMap(static_cast<ColorMap>(options.colorMap), t);
        }
    }
    TriangleBuffer& buf = s.opacity < 1 ? scene.transparent : scene.opaque;
    for (const auto& t : s.triangles) {
        const SimTK::Vec3 p[3] = {s.vertices_G[t[0]], s.vertices_G[t[1]], s.vertices_G[t[2]]};
        const SimTK::Vec3 nn[3] = {normals[t[0]], normals[t[1]], normals[t[2]]};
        const SimTK::Vec3 c[3] = {colors[t[0]], colors[t[1]], colors[t[2]]};
        addTriangle(buf, p, nn, c, s.opacity);
    }
    for (const auto& p : s.vertices_G) scene.grow(p);
    const SimTK::Vec3 outline = clampColor(s.outlineColor);
    if (options.showEdges || s.triangles.empty()) {
        for (const auto& e : s.outlineEdges) {
            pushVec(scene.lines.position, s.vertices_G[e[0]]);
            pushVec(scene.lines.position, s.vertices_G[e[1]]);
            pushColor(scene.lines.color, outline, s.opacity);
            pushColor(scene.lines.color, outline, s.opacity);
            scene.lines.width.push_back(1.5f);
        }
    }
    if (s.showMeshLines) {
        std::set<std::pair<int, int>> done;
        for (const auto& t : s.triangles) {
            for (int k = 0; k < 3; ++k) {
                const int a = t[k], b = t[(k + 1) % 3];
                if (!done.insert({std::min(a, b), std::max(a, b)}).second) continue;
                pushVec(scene.lines.position, s.vertices_G[a]);
                pushVec(scene.lines.position, s.vertices_G[b]);
                pushColor(scene.lines.color, 0.55 * colors[a], 0.5 * s.opacity);
                pushColor(scene.lines.color, 0.55 * colors[b], 0.5 * s.opacity);
                scene.lines.width.push_back(1.0f);
            }
        }
    }
}

// ------------------------------------------------------ SceneBuilder ----
SceneBuilder::SceneBuilder(Scene& sc, const BuildOptions& opt, Warnings& w, MeshFileCache& cache,
                           const SimTK::SimbodyMatterSubsystem* m, const SimTK::State* s)
    : scene(sc), options(opt), warnings(w), meshCache(cache), matter(m), state(s) {}

void SceneBuilder::add(const SimTK::DecorativeGeometry& g) {
    if (!g.hasRep()) {
        warnings.warn("empty-geometry",
                      "skipped a DecorativeGeometry of unknown kind (an empty handle or a subclass "
                      "without a Simbody implementation)");
        return;
    }
    try {
        if (g.getRepresentation() == SimTK::DecorativeGeometry::Hide) return;
        g.implementGeometry(*this);
    } catch (const std::exception& e) {
        warnings.warn(
            std::string("exception:") + e.what(),
            std::string("skipped a DecorativeGeometry that could not be drawn: ") + e.what());
    }
}

bool SceneBuilder::placement(const SimTK::DecorativeGeometry& g, SimTK::Transform& X_GD,
                             const char* kind) {
    SimTK::Transform X_GB;  // identity: Ground
    const int id = g.getBodyId();
    if (matter && state && id != 0) {
        if (id < 0 || id >= matter->getNumBodies()) {
            warnings.warn(std::string("bad-body:") + kind,
                          std::string("skipped a ") + kind + " on body id " + std::to_string(id) +
                              ", which is not a body of the system (allowed: 0 to " +
                              std::to_string(matter->getNumBodies() - 1) + ")");
            return false;
        }
        X_GB = matter->getMobilizedBody(SimTK::MobilizedBodyIndex(id)).getBodyTransform(*state);
    }
    X_GD = X_GB * g.getTransform();
    if (!finite3(X_GD.p()) || !finite3(X_GD.R().x()) || !finite3(X_GD.R().y()) ||
        !finite3(X_GD.R().z())) {
        warnings.warn(std::string("nonfinite-placement:") + kind,
                      std::string("skipped a ") + kind + " whose placement is not finite");
        return false;
    }
    return true;
}

SimTK::Vec3 SceneBuilder::scaleOf(const SimTK::DecorativeGeometry& g) const {
    SimTK::Vec3 s = g.getScaleFactors();
    for (int k = 0; k < 3; ++k) {
        if (!(s[k] > 0) || !std::isfinite(s[k])) s[k] = 1;
    }
    return s;
}

SimTK::Vec3 SceneBuilder::colorOf(const SimTK::DecorativeGeometry& g,
                                  const SimTK::Vec3& fallback) const {
    const SimTK::Vec3& c = g.getColor();
    if (!(c[0] >= 0)) return fallback;
    return clampColor(c);
}

double SceneBuilder::opacityOf(const SimTK::DecorativeGeometry& g) const {
    const double o = g.getOpacity();
    if (!(o >= 0)) return 1.0;
    return std::min(1.0, o);
}

int SceneBuilder::segmentsFor(const SimTK::DecorativeGeometry& g, int base) const {
    double r = g.getResolution();
    if (!(r > 0) || !std::isfinite(r)) r = 1;
    return std::max(6, std::min(256, static_cast<int>(std::lround(base * r))));
}

void SceneBuilder::addLine(const SimTK::Vec3& a, const SimTK::Vec3& b, const SimTK::Vec3& color,
                           double opacity, double width) {
    pushVec(scene.lines.position, a);
    pushVec(scene.lines.position, b);
    pushColor(scene.lines.color, color, opacity);
    pushColor(scene.lines.color, color, opacity);
    scene.lines.width.push_back(static_cast<float>(width));
    scene.grow(a);
    scene.grow(b);
}

void SceneBuilder::emit(const SimTK::DecorativeGeometry& g, const LocalMesh& mesh,
                        const SimTK::Vec3& extraScale, const char* kind) {
    SimTK::Transform X_GD;
    if (!placement(g, X_GD, kind)) return;
    const SimTK::Vec3 s = scaleOf(g).elementwiseMultiply(extraScale);
    const SimTK::Vec3 color = colorOf(g, options.defaultColor);
    const double opacity = opacityOf(g);
    if (opacity <= 0 || mesh.p.empty()) return;
    SimTK::DecorativeGeometry::Representation rep = g.getRepresentation();
    if (rep == SimTK::DecorativeGeometry::DrawDefault) rep = SimTK::DecorativeGeometry::DrawSurface;

    std::vector<SimTK::Vec3> P(mesh.p.size());
    for (size_t i = 0; i < mesh.p.size(); ++i) {
        P[i] = X_GD * mesh.p[i].elementwiseMultiply(s);
        if (!finite3(P[i])) {
            warnings.warn(std::string("nonfinite:") + kind,
                          std::string("skipped a ") + kind + " with non-finite size or position");
            return;
        }
    }
    double lineWidth = g.getLineThickness();
    if (!(lineWidth > 0) || !std::isfinite(lineWidth)) lineWidth = 1.0;

    if (rep == SimTK::DecorativeGeometry::DrawPoints) {
        for (const auto& p : P) {
            pushVec(scene.points.position, p);
            pushColor(scene.points.color, color, opacity);
            scene.points.size.push_back(static_cast<float>(2.0 * lineWidth));
            scene.grow(p);
        }
        return;
    }
    if (rep == SimTK::DecorativeGeometry::DrawWireframe) {
        if (!mesh.wireEdges.empty()) {
            for (const auto& e : mesh.wireEdges)
                addLine(P[e[0]], P[e[1]], color, opacity, lineWidth);
        } else {
            std::set<std::pair<int, int>> done;
            for (const auto& t : mesh.tri) {
                for (int k = 0; k < 3; ++k) {
                    const int a = t[k], b = t[(k + 1) % 3];
                    if (done.insert({std::min(a, b), std::max(a, b)}).second) {
                        addLine(P[a], P[b], color, opacity, lineWidth);
                    }
                }
            }
        }
        return;
    }
    // Surface. Normals transform with the inverse-transpose of the scale.
    const SimTK::Vec3 inv(1 / s[0], 1 / s[1], 1 / s[2]);
    TriangleBuffer& buf = opacity < 1 ? scene.transparent : scene.opaque;
    for (const auto& t : mesh.tri) {
        SimTK::Vec3 p[3], n[3], c[3];
        for (int k = 0; k < 3; ++k) {
            p[k] = P[t[k]];
            SimTK::Vec3 nn = X_GD.R() * mesh.n[t[k]].elementwiseMultiply(inv);
            const double len = nn.norm();
            n[k] = len > 1e-300 ? SimTK::Vec3(nn / len) : SimTK::Vec3(0, 0, 1);
            c[k] = color;
        }
        addTriangle(buf, p, n, c, opacity);
    }
    for (const auto& t : mesh.tri) {
        for (int k = 0; k < 3; ++k) scene.grow(P[t[k]]);
    }
    if (options.showEdges) {
        const SimTK::Vec3 ec = edgeColorFor(color);
        for (const auto& e : mesh.featureEdges) {
            pushVec(scene.lines.position, P[e[0]]);
            pushVec(scene.lines.position, P[e[1]]);
            pushColor(scene.lines.color, ec, opacity);
            pushColor(scene.lines.color, ec, opacity);
            scene.lines.width.push_back(1.0f);
        }
    }
}

void SceneBuilder::implementPointGeometry(const SimTK::DecorativePoint& g) {
    SimTK::Transform X_GD;
    if (!placement(g, X_GD, "DecorativePoint")) return;
    const SimTK::Vec3 p = X_GD * g.getPoint().elementwiseMultiply(scaleOf(g));
    if (!finite3(p)) return;
    double w = g.getLineThickness();
    if (!(w > 0) || !std::isfinite(w)) w = 1.0;
    pushVec(scene.points.position, p);
    pushColor(scene.points.color, colorOf(g, SimTK::Vec3(0.1)), opacityOf(g));
    scene.points.size.push_back(static_cast<float>(5.0 * w));
    scene.grow(p);
}

void SceneBuilder::implementLineGeometry(const SimTK::DecorativeLine& g) {
    SimTK::Transform X_GD;
    if (!placement(g, X_GD, "DecorativeLine")) return;
    const SimTK::Vec3 s = scaleOf(g);
    const SimTK::Vec3 a = X_GD * g.getPoint1().elementwiseMultiply(s);
    const SimTK::Vec3 b = X_GD * g.getPoint2().elementwiseMultiply(s);
    if (!finite3(a) || !finite3(b)) {
        warnings.warn("nonfinite:DecorativeLine",
                      "skipped a DecorativeLine with non-finite end points");
        return;
    }
    double w = g.getLineThickness();
    if (!(w > 0) || !std::isfinite(w)) w = 1.0;
    const double o = opacityOf(g);
    if (o > 0) addLine(a, b, colorOf(g, SimTK::Vec3(0.15)), o, w);
}

void SceneBuilder::implementBrickGeometry(const SimTK::DecorativeBrick& g) {
    emit(g, makeBrickMesh(g.getHalfLengths()), SimTK::Vec3(1), "DecorativeBrick");
}

void SceneBuilder::implementCylinderGeometry(const SimTK::DecorativeCylinder& g) {
    emit(g, makeCylinderMesh(g.getRadius(), g.getHalfHeight(), segmentsFor(g, 32)), SimTK::Vec3(1),
         "DecorativeCylinder");
}

void SceneBuilder::implementCircleGeometry(const SimTK::DecorativeCircle& g) {
    emit(g, makeDiskMesh(g.getRadius(), segmentsFor(g, 48)), SimTK::Vec3(1), "DecorativeCircle");
}

void SceneBuilder::implementSphereGeometry(const SimTK::DecorativeSphere& g) {
    const int n = segmentsFor(g, 32);
    emit(g, makeSphereMesh(n, std::max(4, n / 2)), SimTK::Vec3(g.getRadius()), "DecorativeSphere");
}

void SceneBuilder::implementEllipsoidGeometry(const SimTK::DecorativeEllipsoid& g) {
    const int n = segmentsFor(g, 32);
    emit(g, makeSphereMesh(n, std::max(4, n / 2)), g.getRadii(), "DecorativeEllipsoid");
}

void SceneBuilder::implementFrameGeometry(const SimTK::DecorativeFrame& g) {
    SimTK::Transform X_GD;
    if (!placement(g, X_GD, "DecorativeFrame")) return;
    const SimTK::Vec3 s = scaleOf(g);
    const double L = g.getAxisLength();
    double w = g.getLineThickness();
    if (!(w > 0) || !std::isfinite(w)) w = 2.0;
    const double o = opacityOf(g);
    const bool ownColor = g.getColor()[0] >= 0;
    const SimTK::Vec3 axisColor[3] = {SimTK::Vec3(0.85, 0.15, 0.15), SimTK::Vec3(0.1, 0.65, 0.15),
                                      SimTK::Vec3(0.15, 0.3, 0.9)};
    const SimTK::Vec3 origin = X_GD.p();
    if (!finite3(origin) || !std::isfinite(L) || o <= 0) return;
    for (int k = 0; k < 3; ++k) {
        SimTK::Vec3 e(0);
        e[k] = L;
        addLine(origin, X_GD * e.elementwiseMultiply(s),
                ownColor ? colorOf(g, axisColor[k]) : axisColor[k], o, w);
    }
}

void SceneBuilder::implementTextGeometry(const SimTK::DecorativeText& g) {
    TextItem item;
    item.text = g.getText();
    if (item.text.empty()) return;
    item.screen = g.getIsScreenText();
    if (!item.screen && g.getFaceCamera() == 0) {
        warnings.warn("text-not-facing-camera",
                      "DecorativeText with setFaceCamera(false) is drawn facing the camera "
                      "(the built-in bitmap font has no 3D orientation)");
    }
    item.color = colorOf(g, SimTK::Vec3(0.08));
    const SimTK::Vec3 s = g.getScaleFactors();
    item.scale = (s[0] > 0 && std::isfinite(s[0])) ? s[0] : 1.0;
    if (!item.screen) {
        SimTK::Transform X_GD;
        if (!placement(g, X_GD, "DecorativeText")) return;
        item.anchor_G = X_GD.p();
        scene.grow(item.anchor_G);
    }
    scene.texts.push_back(item);
}

void SceneBuilder::implementMeshGeometry(const SimTK::DecorativeMesh& g) {
    emit(g, makePolygonalMesh(g.getMesh()), SimTK::Vec3(1), "DecorativeMesh");
}

void SceneBuilder::implementMeshFileGeometry(const SimTK::DecorativeMeshFile& g) {
    const std::string& file = g.getMeshFile();
    auto it = meshCache.entries.find(file);
    if (it == meshCache.entries.end()) {
        MeshFileCache::Entry entry;
        try {
            SimTK::PolygonalMesh mesh;
            mesh.loadFile(file);
            if (mesh.getNumFaces() == 0) {
                entry.error = "it has no faces";
            } else {
                entry.mesh = std::make_shared<const LocalMesh>(makePolygonalMesh(mesh));
            }
        } catch (const std::exception& e) {
            entry.error = e.what();
        }
        it = meshCache.entries.emplace(file, std::move(entry)).first;
    }
    if (!it->second.mesh) {
        warnings.warn("meshfile:" + file, "skipped DecorativeMeshFile '" + file +
                                              "': it could not be loaded (" + it->second.error +
                                              ")");
        return;
    }
    emit(g, *it->second.mesh, SimTK::Vec3(1), "DecorativeMeshFile");
}

void SceneBuilder::implementTorusGeometry(const SimTK::DecorativeTorus& g) {
    const int n = segmentsFor(g, 48);
    emit(g, makeTorusMesh(g.getTorusRadius(), g.getTubeRadius(), n, std::max(6, n / 3)),
         SimTK::Vec3(1), "DecorativeTorus");
}

void SceneBuilder::implementArrowGeometry(const SimTK::DecorativeArrow& g) {
    emit(g, makeArrowMesh(g.getStartPoint(), g.getEndPoint(), g.getTipLength(), segmentsFor(g, 20)),
         SimTK::Vec3(1), "DecorativeArrow");
}

void SceneBuilder::implementConeGeometry(const SimTK::DecorativeCone& g) {
    const SimTK::Rotation R(g.getDirection(), SimTK::YAxis);
    LocalMesh m;
    m.append(makeConeMesh(g.getBaseRadius(), g.getHeight(), segmentsFor(g, 32)),
             SimTK::Transform(R, g.getOrigin()));
    emit(g, m, SimTK::Vec3(1), "DecorativeCone");
}

}  // namespace internal
}  // namespace flexfold
