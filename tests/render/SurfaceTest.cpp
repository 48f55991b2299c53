// ShadedSurface / makeGridSurface, colour maps and the camera model (no GL).
#include "flexfold/render/Camera.h"
#include "flexfold/render/ColorMap.h"
#include "flexfold/render/ShadedSurface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

namespace {

using flexfold::Camera;
using flexfold::CameraView;
using flexfold::ColorMap;
using flexfold::ShadedSurface;

TEST(ShadedSurface, GridOfAPlaneHasTheExpectedTopologyAndNormals) {
    const int nu = 5, nv = 4;
    const ShadedSurface s = flexfold::makeGridSurface(
        nu, nv, [](double u, double v) { return SimTK::Vec3(2 * u, 3 * v, 0.5); },
        [](double u, double v) { return u + 10 * v; });
    ASSERT_EQ(s.vertices_G.size(), 20u);
    ASSERT_EQ(s.normals_G.size(), 20u);
    ASSERT_EQ(s.scalar.size(), 20u);
    EXPECT_EQ(s.triangles.size(), static_cast<size_t>(2 * (nu - 1) * (nv - 1)));
    EXPECT_EQ(s.outlineEdges.size(), static_cast<size_t>(2 * (nu - 1) + 2 * (nv - 1)));
    // Vertex i + nu j is at (u, v) = (i/(nu-1), j/(nv-1)).
    EXPECT_NEAR(s.vertices_G[3 + nu * 2][0], 2 * 0.75, 1e-15);
    EXPECT_NEAR(s.vertices_G[3 + nu * 2][1], 3 * 2.0 / 3.0, 1e-15);
    EXPECT_NEAR(s.scalar[3 + nu * 2], 0.75 + 10 * 2.0 / 3.0, 1e-14);
    for (const auto& n : s.normals_G) {  // dp/du x dp/dv = +z
        EXPECT_NEAR(n[0], 0, 1e-15);
        EXPECT_NEAR(n[1], 0, 1e-15);
        EXPECT_NEAR(n[2], 1, 1e-15);
    }
    // Triangles wind counter-clockwise about the normal and cover the grid.
    double area = 0;
    for (const auto& t : s.triangles) {
        const SimTK::Vec3 c = SimTK::cross(s.vertices_G[t[1]] - s.vertices_G[t[0]],
                                           s.vertices_G[t[2]] - s.vertices_G[t[0]]);
        EXPECT_GT(c[2], 0);
        area += 0.5 * c[2];
    }
    EXPECT_NEAR(area, 6.0, 1e-12);
    // The outline is a closed loop over border vertices only.
    std::multiset<int> ends;
    for (const auto& e : s.outlineEdges) {
        ends.insert(e[0]);
        ends.insert(e[1]);
        for (int k : e) {
            const int i = k % nu, j = k / nu;
            EXPECT_TRUE(i == 0 || i == nu - 1 || j == 0 || j == nv - 1);
        }
    }
    for (int k : ends) EXPECT_EQ(ends.count(k), 2u);
    EXPECT_NO_THROW(s.validate());
}

TEST(ShadedSurface, GridNormalsConvergeAtSecondOrder) {
    // Height field z = 0.3 sin(3x) cos(2y): the exact unit normal is
    // (-z_x, -z_y, 1)/|...|. Central differences converge at second order.
    auto maxError = [](int n) {
        auto z = [](double x, double y) { return 0.3 * std::sin(3 * x) * std::cos(2 * y); };
        const ShadedSurface s = flexfold::makeGridSurface(
            n, n, [&](double u, double v) { return SimTK::Vec3(u, v, z(u, v)); });
        double err = 0;
        for (size_t i = 0; i < s.vertices_G.size(); ++i) {
            const int a = static_cast<int>(i) % n, b = static_cast<int>(i) / n;
            if (a == 0 || b == 0 || a == n - 1 || b == n - 1) continue;
            const double x = s.vertices_G[i][0], y = s.vertices_G[i][1];
            SimTK::Vec3 exact(-0.9 * std::cos(3 * x) * std::cos(2 * y),
                              0.6 * std::sin(3 * x) * std::sin(2 * y), 1);
            exact /= exact.norm();
            err = std::max(err, (s.normals_G[i] - exact).norm());
        }
        return err;
    };
    const double e1 = maxError(11), e2 = maxError(21), e3 = maxError(41);
    EXPECT_LT(e3, 2e-3);
    EXPECT_NEAR(e1 / e2, 4.0, 0.8);
    EXPECT_NEAR(e2 / e3, 4.0, 0.8);
}

TEST(ShadedSurface, GridFromSampledPointsMatchesGridFromFunctions) {
    auto pos = [](double u, double v) { return SimTK::Vec3(u, v, 0.2 * u * u * v); };
    auto w = [](double u, double v) { return 0.2 * u * u * v; };
    const ShadedSurface a = flexfold::makeGridSurface(6, 4, pos, w);
    std::vector<SimTK::Vec3> pts;
    std::vector<double> sc;
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 6; ++i) {
            pts.push_back(pos(i / 5.0, j / 3.0));
            sc.push_back(w(i / 5.0, j / 3.0));
        }
    const ShadedSurface b = flexfold::makeGridSurface(6, 4, pts, sc);
    ASSERT_EQ(a.triangles, b.triangles);
    ASSERT_EQ(a.outlineEdges, b.outlineEdges);
    for (size_t k = 0; k < pts.size(); ++k) {
        EXPECT_NEAR((a.normals_G[k] - b.normals_G[k]).norm(), 0, 1e-15);
        EXPECT_NEAR(a.scalar[k], b.scalar[k], 1e-15);
    }
    try {
        flexfold::makeGridSurface(5, 4, pts, sc);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("needs 20"), std::string::npos) << e.what();
    }
}

TEST(ShadedSurface, BadInputIsRefused) {
    auto plane = [](double u, double v) { return SimTK::Vec3(u, v, 0); };
    try {
        flexfold::makeGridSurface(1, 5, plane);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("nu = 1"), std::string::npos) << e.what();
    }
    EXPECT_THROW(flexfold::makeGridSurface(3, 3, std::function<SimTK::Vec3(double, double)>()),
                 std::invalid_argument);
    EXPECT_THROW(flexfold::makeGridSurface(3, 3, [](double, double) { return SimTK::Vec3(NAN); }),
                 std::invalid_argument);
    ShadedSurface s = flexfold::makeGridSurface(3, 3, plane);
    s.scalar = {1.0, 2.0};
    try {
        s.validate();
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("scalar has 2"), std::string::npos) << e.what();
    }
    s.scalar.clear();
    s.outlineEdges.push_back({0, 9});
    EXPECT_THROW(s.validate(), std::invalid_argument);
    s.outlineEdges.pop_back();
    s.opacity = 1.5;
    EXPECT_THROW(s.validate(), std::invalid_argument);
}

TEST(ColorMap, EndsAndMiddlesAreTheTabulatedColours) {
    const SimTK::Vec3 v0 = flexfold::evaluateColorMap(ColorMap::Viridis, 0);
    const SimTK::Vec3 v1 = flexfold::evaluateColorMap(ColorMap::Viridis, 1);
    EXPECT_NEAR(v0[0], 68 / 255.0, 1e-12);
    EXPECT_NEAR(v1[2], 37 / 255.0, 1e-12);
    const SimTK::Vec3 mid = flexfold::evaluateColorMap(ColorMap::BlueWhiteRed, 0.5);
    EXPECT_NEAR(mid[0], 247 / 255.0, 1e-12);
    const SimTK::Vec3 cold = flexfold::evaluateColorMap(ColorMap::CoolWarm, 0.0);
    const SimTK::Vec3 warm = flexfold::evaluateColorMap(ColorMap::CoolWarm, 1.0);
    EXPECT_GT(cold[2], cold[0]);
    EXPECT_GT(warm[0], warm[2]);
    // Saturation outside [0, 1]; interpolation in between.
    EXPECT_EQ(flexfold::evaluateColorMap(ColorMap::CoolWarm, -3.0), cold);
    EXPECT_EQ(flexfold::evaluateColorMap(ColorMap::CoolWarm, 7.0), warm);
    const SimTK::Vec3 q = flexfold::evaluateColorMap(ColorMap::Viridis, 1.0 / 16);
    EXPECT_NEAR(q[1], 0.5 * (1 + 45) / 255.0, 1e-12);
    for (ColorMap m : {ColorMap::Viridis, ColorMap::CoolWarm, ColorMap::BlueWhiteRed}) {
        EXPECT_EQ(flexfold::colorMapFromName(flexfold::getColorMapName(m)), m);
    }
    try {
        flexfold::colorMapFromName("jet");
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("viridis"), std::string::npos);
    }
}

TEST(Camera, PresetsLookAlongTheDocumentedDirections) {
    EXPECT_NEAR((Camera::front().getViewDirection() - SimTK::Vec3(0, 0, 1)).norm(), 0, 1e-15);
    EXPECT_NEAR((Camera::side().getViewDirection() - SimTK::Vec3(1, 0, 0)).norm(), 0, 1e-15);
    EXPECT_NEAR((Camera::top().getViewDirection() - SimTK::Vec3(0, 1, 0)).norm(), 0, 1e-15);
    EXPECT_NEAR(
        (Camera::isometric().getViewDirection() - SimTK::Vec3(1, 1, 1) / std::sqrt(3.0)).norm(), 0,
        1e-15);
    // Z up: the front view looks from -Y, the top view from +Z with +Y up the image.
    Camera f = Camera::front().setUpAxis(SimTK::ZAxis);
    EXPECT_NEAR((f.getViewDirection() - SimTK::Vec3(0, -1, 0)).norm(), 0, 1e-15);
    const CameraView top =
        Camera::top().setUpAxis(SimTK::ZAxis).resolve(SimTK::Vec3(-1), SimTK::Vec3(1), 1.0);
    EXPECT_NEAR((top.getRight() - SimTK::Vec3(1, 0, 0)).norm(), 0, 1e-12);
    EXPECT_NEAR((top.getCameraUp() - SimTK::Vec3(0, 1, 0)).norm(), 0, 1e-12);
}

TEST(Camera, AutoFitPutsEveryCornerInsideTheImageAndOneOnTheMargin) {
    const SimTK::Vec3 lo(-1, 2, -3), hi(4, 3, 1);
    const int w = 160, h = 120;
    for (Camera c : {Camera::isometric(), Camera::front(), Camera::side(), Camera::top()}) {
        c.setFitMargin(1.2);
        const CameraView v = c.resolve(lo, hi, double(w) / h);
        EXPECT_NEAR((v.target_G - 0.5 * (lo + hi)).norm(), 0, 1e-12);
        double worst = 0;  // largest |ndc| over the corners
        for (int k = 0; k < 8; ++k) {
            const SimTK::Vec3 q((k & 1) ? hi[0] : lo[0], (k & 2) ? hi[1] : lo[1],
                                (k & 4) ? hi[2] : lo[2]);
            SimTK::Vec2 px;
            ASSERT_TRUE(v.project(q, w, h, px));
            const double nx = std::abs(2 * px[0] / w - 1), ny = std::abs(2 * px[1] / h - 1);
            worst = std::max({worst, nx, ny});
        }
        EXPECT_NEAR(worst, 1 / 1.2, 1e-9);
        EXPECT_GT(v.near_m, 0);
        EXPECT_GT(v.far_m, v.near_m);
    }
}

TEST(Camera, ProjectionOfTheTargetIsTheImageCentreAndBehindIsRejected) {
    const Camera c = Camera::lookAt({1, 2, 3}, {0.5, 0, -1}, {0, 1, 0}, 0.7);
    const CameraView v = c.resolve(SimTK::Vec3(-1), SimTK::Vec3(1), 4.0 / 3.0);
    SimTK::Vec2 px;
    ASSERT_TRUE(v.project({0.5, 0, -1}, 160, 120, px));
    EXPECT_NEAR(px[0], 80, 1e-9);
    EXPECT_NEAR(px[1], 60, 1e-9);
    EXPECT_FALSE(v.project({2, 4, 8}, 160, 120, px));  // behind the eye
    EXPECT_THROW(Camera::followBody(SimTK::MobilizedBodyIndex(), SimTK::Vec3(1)),
                 std::invalid_argument);
    EXPECT_THROW(Camera::followBody(SimTK::MobilizedBodyIndex(1), SimTK::Vec3(0)),
                 std::invalid_argument);
    EXPECT_THROW(Camera::lookAt({0, 0, 1}, {0, 0, 0}, {0, 0, 1}, 0.7), std::invalid_argument);
    EXPECT_THROW(Camera::front().setDistance(-1), std::invalid_argument);
}

}  // namespace
