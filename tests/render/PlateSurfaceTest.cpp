// PlateSurfaceSource: the plate's drawn fields against independent values.
#include "flexfold/render/PlateSurface.h"

#include "flexfold/render/OffscreenRenderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

namespace flexfold_test {
using namespace SimTK;
using namespace flexfold;

TEST(PlateSurface, StrainEnergyDensityIntegratesToTheStrainEnergy) {
    Planform pf = Planform::fromTipChord(0.2, 0.5, 0.4, 0.3);
    auto model = std::make_shared<PlateModel>(pf, Material());
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Weld root(matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
    FlexiblePlateOptions o;
    o.fidelity = Fidelity::Linear;
    o.numModes = 4;
    FlexiblePlate plate(forces, root, model, o);
    State s = system.realizeTopology();
    system.realize(s, Stage::Model);
    Vector eta(4);
    const double sc = 0.01 * std::sqrt(model->getMass_kg());
    eta[0] = sc;
    eta[1] = -0.6 * sc;
    eta[2] = 0.3 * sc;
    eta[3] = 0.2 * sc;
    plate.setModalAmplitudes(s, eta);
    system.realize(s, Stage::Position);
    const int nu = 161, nv = 121;
    PlateSurfaceSource src(plate, nu, nv, PlateColoring::StrainEnergyDensity, true);
    std::vector<ShadedSurface> surfaces;
    src.appendSurfaces(s, surfaces);
    ASSERT_EQ(surfaces.size(), 2u);
    const ShadedSurface& plateSurf = surfaces[0];
    // Trapezoid rule on the mapped grid: dA = a c(x) ds dt.
    double E = 0;
    for (int iv = 0; iv < nv; ++iv)
        for (int iu = 0; iu < nu; ++iu) {
            const double wu = (iu == 0 || iu == nu - 1) ? 0.5 : 1.0,
                         wv = (iv == 0 || iv == nv - 1) ? 0.5 : 1.0;
            const double x = pf.span_m * iu / (nu - 1.0);
            E += wu * wv * plateSurf.scalar[iv * nu + iu] * pf.span_m * pf.chordAt(x) /
                 ((nu - 1.0) * (nv - 1.0));
        }
    // ½ ηᵀ K η with K = diag(ω²) of the Ritz modes.
    double Eexact = 0;
    for (int i = 0; i < 4; ++i)
        Eexact += 0.5 * std::pow(model->getNaturalFrequency_rad_s(i) * eta[i], 2);
    EXPECT_NEAR(E / Eexact, 1.0, 2e-3);
    // The undeformed outline: the border of the grid, lines only, in the plane z = 0.
    const ShadedSurface& outline = surfaces[1];
    EXPECT_TRUE(outline.triangles.empty());
    EXPECT_EQ(outline.outlineEdges.size(), size_t(2 * (nu - 1) + 2 * (nv - 1)));
    for (const Vec3& p : outline.vertices_G) EXPECT_NEAR(p[2], 0.0, 1e-15);
    // Deflection colouring (the default) is w itself.
    PlateSurfaceSource byW(plate, 5, 4);
    std::vector<ShadedSurface> sw;
    byW.appendSurfaces(s, sw);
    ASSERT_EQ(sw.size(), 1u);
    EXPECT_NEAR(sw[0].scalar[4], plate.calcDeflection(s, pf.span_m, pf.leadingEdgeY(pf.span_m)),
                1e-12);
    EXPECT_THROW(PlateSurfaceSource(plate, 1, 4), std::invalid_argument);
}

// Images of these tests go to test-renders/ in the working folder.
std::string renderPath(const std::string& name) {
    std::filesystem::create_directories("test-renders");
    return "test-renders/" + name;
}

// Fraction of the image that is not the black background.
double litFraction(const Image& img) {
    int n = 0;
    for (size_t i = 0; i < img.rgb.size(); i += 3)
        if (img.rgb[i] + img.rgb[i + 1] + img.rgb[i + 2] > 150) ++n;
    return double(n) / (img.width * img.height);
}

// A plate on a free body at a general pose, in the given fidelity, bent in
// its first two modes (nothing to bend in rigid fidelity).
struct PosedPlate {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    std::shared_ptr<PlateModel> model =
        std::make_shared<PlateModel>(Planform::fromTipChord(0.8, 0.3, 0.2, 0.1), Material());
    MobilizedBody::Free body{matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1)))};
    std::unique_ptr<FlexiblePlate> plate;
    State s;
    explicit PosedPlate(Fidelity f, double bend = 0.04) {
        matter.setShowDefaultGeometry(false);
        FlexiblePlateOptions o;
        o.fidelity = f;
        o.numModes = 3;
        plate = std::make_unique<FlexiblePlate>(forces, body, model, o);
        s = system.realizeTopology();
        system.realize(s, Stage::Model);
        body.setQToFitTransform(s,
                                Transform(Rotation(0.4, UnitVec3(1, 2, 3)), Vec3(0.1, -0.2, 0.3)));
        if (f != Fidelity::Rigid) {
            Vector eta(3, 0.0);
            eta[0] = bend * std::sqrt(model->getMass_kg());
            eta[1] = -0.3 * bend * std::sqrt(model->getMass_kg());
            plate->setModalAmplitudes(s, eta);
        }
        system.realize(s, Stage::Position);
    }
};

TEST(PlateSurface, EveryFidelityDrawsThroughTheRenderer) {
    for (Fidelity f : {Fidelity::Rigid, Fidelity::Linear, Fidelity::Nonlinear}) {
        PosedPlate w(f);
        auto source = std::make_shared<PlateSurfaceSource>(*w.plate, 21, 11);
        std::vector<ShadedSurface> surfaces;
        source->appendSurfaces(w.s, surfaces);
        ASSERT_EQ(surfaces.size(), 1u) << toString(f);
        const ShadedSurface& surf = surfaces[0];
        ASSERT_EQ(surf.vertices_G.size(), size_t(21 * 11));
        // Every vertex is the plate's own deformed point (rigid: the flat plate).
        const Transform X_GF = w.plate->getFrame().getBodyTransform(w.s);
        const Planform& pf = w.model->getPlanform();
        for (int p : {0, 10, 20, 115, 230}) {
            double x, y;
            pf.mapToPlane((p % 21) / 20.0, (p / 21) / 10.0, x, y);
            const Vec3 expected = w.plate->findPointLocationInGround(w.s, x, y);
            EXPECT_NEAR((surf.vertices_G[p] - expected).norm(), 0, 1e-12) << toString(f) << p;
            if (f == Fidelity::Rigid) {
                EXPECT_NEAR((~X_GF * surf.vertices_G[p] - Vec3(x, y, 0)).norm(), 0, 1e-12);
                EXPECT_EQ(surf.scalar[p], 0.0);
            }
        }
        OffscreenRenderer r(160, 120, 2, Vec3(0));
        GroundGrid g;
        g.show = false;
        r.setGroundGrid(g);
        r.addSurfaceSource(source);
        r.setCamera(Camera::isometric().setUpAxis(ZAxis));
        const Image img = r.render(w.system, w.s);
        img.writePng(renderPath(std::string("plate-") + toString(f) + ".png"));
        EXPECT_GT(litFraction(img), 0.08) << toString(f);
    }
}

TEST(PlateSurface, DeformationScaleMultipliesTheDisplacementNotTheColour) {
    PosedPlate w(Fidelity::Nonlinear, 0.02);
    PlateSurfaceSource trueShape(*w.plate, 15, 9, PlateColoring::Deflection, true);
    PlateSurfaceSource scaled(*w.plate, 15, 9, PlateColoring::Deflection, true);
    EXPECT_EQ(scaled.getDeformationScale(), 1.0);
    scaled.setDeformationScale(10);
    std::vector<ShadedSurface> a, b;
    trueShape.appendSurfaces(w.s, a);
    scaled.appendSurfaces(w.s, b);
    ASSERT_EQ(a.size(), 2u);
    ASSERT_EQ(b.size(), 2u);
    const Transform X_GF = w.plate->getFrame().getBodyTransform(w.s);
    const Planform& pf = w.model->getPlanform();
    double largest = 0;
    for (size_t p = 0; p < a[0].vertices_G.size(); ++p) {
        double x, y;
        pf.mapToPlane((p % 15) / 14.0, double(p / 15) / 8.0, x, y);
        const Vec3 p0 = X_GF * Vec3(x, y, 0);  // the undeformed point
        const Vec3 u1 = a[0].vertices_G[p] - p0, uk = b[0].vertices_G[p] - p0;
        EXPECT_NEAR((uk - 10 * u1).norm(), 0, 1e-12) << p;
        EXPECT_EQ(a[0].scalar[p], b[0].scalar[p]);  // colours stay the true deflection
        largest = std::max(largest, u1.norm());
    }
    EXPECT_GT(largest, 1e-3);  // the test plate is really deformed
    // The undeformed outline does not scale.
    for (size_t p = 0; p < a[1].vertices_G.size(); ++p)
        EXPECT_NEAR((a[1].vertices_G[p] - b[1].vertices_G[p]).norm(), 0, 1e-15);

    // Rendered from the side (along the chord), the tip moves k times as far.
    auto tipRow = [&](double k) {
        auto src = std::make_shared<PlateSurfaceSource>(*w.plate, 41, 9);
        src->setDeformationScale(k);
        OffscreenRenderer r(240, 180, 2, Vec3(1));  // white: the plate's edges show dark
        GroundGrid g;
        g.show = false;
        r.setGroundGrid(g);
        r.addSurfaceSource(src);
        const Vec3 mid = X_GF * Vec3(0.4, -0.15, 0);
        const Vec3 normal = X_GF.R() * Vec3(0, 0, 1), chord = X_GF.R() * Vec3(0, -1, 0);
        r.setCamera(Camera::lookAt(mid - 3 * chord, mid, normal, 20 * SimTK::Pi / 180));
        const Image img = r.render(w.system, w.s);
        img.writePng(renderPath("plate-deformation-x" + std::to_string(int(k)) + ".png"));
        // Near the tip (x = 0.9 a, away from the tip edge's own column): the
        // rows of the k-scaled points across the chord, from the camera's
        // own projection, against the plate's pixels in that column.
        double x, yMid;
        pf.mapToPlane(0.9, 0.5, x, yMid);
        const Vec3 mid0 = X_GF * Vec3(x, yMid, 0);
        const Vec3 midDeformed = w.plate->findPointLocationInGround(w.s, x, yMid);
        Vec2 undeformed, deformed;
        EXPECT_TRUE(r.getLastView().project(mid0, 240, 180, undeformed));
        EXPECT_TRUE(r.getLastView().project(mid0 + k * (midDeformed - mid0), 240, 180, deformed));
        double lo = 1e9, hi = -1e9;
        for (int j = 0; j <= 20; ++j) {
            double xj, y;
            pf.mapToPlane(0.9, j / 20.0, xj, y);
            const Vec3 p0 = X_GF * Vec3(xj, y, 0);
            Vec2 px;
            EXPECT_TRUE(r.getLastView().project(
                p0 + k * (w.plate->findPointLocationInGround(w.s, xj, y) - p0), 240, 180, px));
            lo = std::min(lo, px[1]);
            hi = std::max(hi, px[1]);
        }
        EXPECT_TRUE(deformed[0] >= 0 && deformed[0] < 240) << deformed[0];
        const int col = std::min(239, std::max(0, int(deformed[0])));
        int top = 180, bottom = -1;
        for (int row = 0; row < 180; ++row) {
            const auto px = img.getPixel(col, row);
            if (px[0] + px[1] + px[2] < 600) {
                top = std::min(top, row);
                bottom = std::max(bottom, row);
            }
        }
        EXPECT_LE(top, bottom) << k;
        EXPECT_NEAR(top, lo, 2.5) << k;
        EXPECT_NEAR(bottom + 1, hi, 2.5) << k;
        return deformed[1] - undeformed[1];
    };
    const double d1 = tipRow(1), d10 = tipRow(10);
    EXPECT_GT(std::abs(d10), 20.0);  // visible only when scaled
    EXPECT_NEAR(d10 / d1, 10.0, 0.3);

    EXPECT_THROW(scaled.setDeformationScale(0), std::invalid_argument);
    EXPECT_THROW(scaled.setDeformationScale(-2), std::invalid_argument);
    EXPECT_THROW(scaled.setDeformationScale(NAN), std::invalid_argument);
    EXPECT_EQ(PlateSurfaceSource::formatDeformationScale(10), "deformation x 10");
    EXPECT_EQ(PlateSurfaceSource::formatDeformationScale(1), "");
}

}  // namespace flexfold_test
