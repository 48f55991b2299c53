#include "flexfold/element/PlateDecorations.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace flexfold {

using namespace SimTK;

namespace {
std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}

bool isUnitColor(const Vec3& c) {
    for (int i = 0; i < 3; ++i)
        if (!(c[i] >= 0 && c[i] <= 1)) return false;
    return true;
}

// The kind of a DecorativeGeometry (Debian's SimTKcommon exports isInstanceOf
// only for points and lines, so the type is found by Simbody's own visitor).
struct GeometryKind : DecorativeGeometryImplementation {
    bool frame = false, line = false;
    static GeometryKind of(const DecorativeGeometry& g) {
        GeometryKind k;
        g.implementGeometry(k);
        return k;
    }
    void implementPointGeometry(const DecorativePoint&) override {}
    void implementLineGeometry(const DecorativeLine&) override { line = true; }
    void implementBrickGeometry(const DecorativeBrick&) override {}
    void implementCylinderGeometry(const DecorativeCylinder&) override {}
    void implementCircleGeometry(const DecorativeCircle&) override {}
    void implementSphereGeometry(const DecorativeSphere&) override {}
    void implementEllipsoidGeometry(const DecorativeEllipsoid&) override {}
    void implementFrameGeometry(const DecorativeFrame&) override { frame = true; }
    void implementTextGeometry(const DecorativeText&) override {}
    void implementMeshGeometry(const DecorativeMesh&) override {}
    void implementMeshFileGeometry(const DecorativeMeshFile&) override {}
    void implementTorusGeometry(const DecorativeTorus&) override {}
    void implementArrowGeometry(const DecorativeArrow&) override {}
    void implementConeGeometry(const DecorativeCone&) override {}
};

// Blue (t = 0) through white (t = 0.5) to red (t = 1).
Vec3 divergingColor(double t) {
    const Vec3 blue(0.15, 0.30, 0.85), white(0.95, 0.95, 0.95), red(0.85, 0.15, 0.10);
    return t < 0.5 ? blue + (white - blue) * (2 * t) : white + (red - white) * (2 * t - 1);
}
}  // namespace

void PlateDecorationOptions::validate() const {
    auto range = [](const char* name, int v, int lo, int hi) {
        if (v < lo || v > hi)
            throw std::invalid_argument(std::string("PlateDecorationOptions: ") + name + " = " +
                                        std::to_string(v) + " is outside the allowed range [" +
                                        std::to_string(lo) + ", " + std::to_string(hi) + "]");
    };
    range("gridU", gridU, 2, 200);
    range("gridV", gridV, 2, 200);
    range("numColorBands", numColorBands, 2, 32);
    if (!(opacity > 0 && opacity <= 1))
        throw std::invalid_argument("PlateDecorationOptions: opacity = " + num(opacity) +
                                    " is outside the allowed range (0, 1]");
    if (!(std::isfinite(deflectionRange_m) && deflectionRange_m >= 0))
        throw std::invalid_argument("PlateDecorationOptions: deflectionRange_m = " +
                                    num(deflectionRange_m) + " must be finite and >= 0");
    if (!isUnitColor(color) || !isUnitColor(outlineColor))
        throw std::invalid_argument(
            "PlateDecorationOptions: color and outlineColor need components in [0, 1]");
}

PlateDecorationGenerator::PlateDecorationGenerator(const FlexiblePlate& plate,
                                                   const PlateDecorationOptions& options)
    : plate_(&plate), options_(options) {
    options.validate();
}

void PlateDecorationGenerator::removeDefaultGeometry(Array_<DecorativeGeometry>& geometry) const {
    const MobilizedBodyIndex lamina = plate_->getLaminaBody();
    const int host = plate_->getBody().getMobilizedBodyIndex();
    const Transform& X_BF = plate_->getFrameOnBody();
    std::vector<int> own = {int(lamina)};
    for (MobilizedBodyIndex c : plate_->getCarrierBodies()) own.push_back(int(c));
    auto isOwn = [&](const DecorativeGeometry& g) {
        return std::find(own.begin(), own.end(), g.getBodyId()) != own.end();
    };
    Array_<DecorativeGeometry> kept;
    kept.reserve(geometry.size());
    bool afterLaminaFrame = false, afterJointFrame = false;
    for (const DecorativeGeometry& g : geometry) {
        if (isOwn(g)) {
            // Simbody draws a body's frame first, then its joint frame on the parent.
            afterLaminaFrame = g.getBodyId() == int(lamina) && GeometryKind::of(g).frame;
            afterJointFrame = false;
            continue;
        }
        if (afterLaminaFrame && g.getBodyId() == host && GeometryKind::of(g).frame &&
            g.getTransform().p() == X_BF.p() && g.getTransform().R() == X_BF.R()) {
            afterLaminaFrame = false;
            afterJointFrame = true;
            continue;
        }
        if (afterJointFrame && g.getBodyId() == host && DecorativeLine::isInstanceOf(g) &&
            DecorativeLine::downcast(g).getPoint1() == Vec3(0) &&
            DecorativeLine::downcast(g).getPoint2() == X_BF.p()) {
            afterJointFrame = false;
            continue;
        }
        afterLaminaFrame = afterJointFrame = false;
        kept.push_back(g);
    }
    geometry.swap(kept);
}

void PlateDecorationGenerator::generateDecorations(const State& state,
                                                   Array_<DecorativeGeometry>& geometry) {
    if (options_.hideDefaultGeometry) removeDefaultGeometry(geometry);
    const int nu = options_.gridU, nv = options_.gridV;
    std::vector<Vec3> p_G;
    std::vector<double> w;
    plate_->calcSurfaceGrid(state, nu, nv, p_G, w);

    // Faces: quads of the grid (u fastest), one mesh per colour band.
    const int bands = options_.colorByDeflection ? options_.numColorBands : 1;
    double range = options_.deflectionRange_m;
    if (range == 0)
        for (double wi : w) range = std::max(range, std::abs(wi));
    std::vector<PolygonalMesh> meshes(static_cast<size_t>(bands));
    std::vector<std::vector<int>> vertexOf(size_t(bands), std::vector<int>(p_G.size(), -1));
    for (int iv = 0; iv + 1 < nv; ++iv)
        for (int iu = 0; iu + 1 < nu; ++iu) {
            const int corner[4] = {iv * nu + iu, iv * nu + iu + 1, (iv + 1) * nu + iu + 1,
                                   (iv + 1) * nu + iu};
            int b = 0;
            if (bands > 1) {
                const double wm =
                    0.25 * (w[corner[0]] + w[corner[1]] + w[corner[2]] + w[corner[3]]);
                const double t = range > 0 ? 0.5 * (wm / range + 1) : 0.5;
                b = std::clamp(int(std::floor(t * bands)), 0, bands - 1);
            }
            Array_<int> face;
            for (int c : corner) {
                int& v = vertexOf[size_t(b)][size_t(c)];
                if (v < 0) v = meshes[size_t(b)].addVertex(p_G[size_t(c)]);
                face.push_back(v);
            }
            meshes[size_t(b)].addFace(face);
        }
    for (int b = 0; b < bands; ++b) {
        if (meshes[size_t(b)].getNumFaces() == 0) continue;
        const Vec3 color = bands > 1 ? divergingColor((b + 0.5) / bands) : options_.color;
        geometry.push_back(DecorativeMesh(meshes[size_t(b)])
                               .setColor(color)
                               .setOpacity(options_.opacity)
                               .setBodyId(0));
        emitted_.push_back(meshes[size_t(b)]);
    }

    if (options_.showOutline) {
        // The undeformed border on F, drawn on the lamina (body frame F).
        const Planform& pf = plate_->getPlateModel().getPlanform();
        const int lamina = plate_->getLaminaBody();
        const int seg = 4 * std::max(nu, nv);
        Vec3 prev;
        for (int k = 0; k <= seg; ++k) {
            // Walk the mapped unit square's border: root, trailing edge, tip, leading edge.
            const double s = double(k % seg) / seg * 4;
            const int side = int(s);
            const double f = s - side;
            const double uv[4][2] = {{0, f}, {f, 1}, {1, 1 - f}, {1 - f, 0}};
            double x, y;
            pf.mapToPlane(uv[side][0], uv[side][1], x, y);
            const Vec3 p(x, y, 0);
            if (k > 0)
                geometry.push_back(DecorativeLine(prev, p)
                                       .setColor(options_.outlineColor)
                                       .setLineThickness(2)
                                       .setBodyId(lamina));
            prev = p;
        }
    }
}

void addPlateDecorations(DecorationSubsystem& decorations, const FlexiblePlate& plate,
                         const PlateDecorationOptions& options) {
    decorations.addDecorationGenerator(Stage::Position,
                                       new PlateDecorationGenerator(plate, options));
}

}  // namespace flexfold
