// Cameras that move with a body and the automatic views, rendered headless:
// a flexible plate on a body that rolls about its span axis (its face turns
// away from any Ground-fixed direction) and a body that moves away. Each test
// asserts on the pixels and writes its images to test-renders/ (in the test's
// working folder) for a person to look at.
#include "flexfold/render/Camera.h"
#include "flexfold/render/FrameReporter.h"
#include "flexfold/render/OffscreenRenderer.h"
#include "flexfold/render/PlateSurface.h"

#include <Simbody.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace {

using flexfold::Camera;
using flexfold::CameraView;
using flexfold::Image;
using flexfold::OffscreenRenderer;

constexpr int W = 200;
constexpr int H = 150;
const double kDeg = SimTK::Pi / 180;

std::string renderPath(const std::string& name) {
    const std::filesystem::path dir = "test-renders";
    std::filesystem::create_directories(dir);
    return (dir / name).string();
}

// Fraction of the image that is not the black background (the plate is
// light grey to blue/red; its dark outline alone stays below the threshold).
double litFraction(const Image& img) {
    int n = 0;
    for (size_t i = 0; i < img.rgb.size(); i += 3) {
        if (img.rgb[i] + img.rgb[i + 1] + img.rgb[i + 2] > 150) ++n;
    }
    return double(n) / (img.width * img.height);
}

// Pixels that differ by more than `tol` in some channel, as a fraction.
double differingFraction(const Image& a, const Image& b, int tol = 24) {
    int n = 0;
    for (size_t i = 0; i < a.rgb.size(); i += 3) {
        for (int c = 0; c < 3; ++c) {
            if (std::abs(int(a.rgb[i + c]) - int(b.rgb[i + c])) > tol) {
                ++n;
                break;
            }
        }
    }
    return double(n) / (a.width * a.height);
}

std::unique_ptr<OffscreenRenderer> makeRenderer() {
    auto r = std::make_unique<OffscreenRenderer>(W, H, 2, SimTK::Vec3(0));
    flexfold::GroundGrid g;
    g.show = false;
    r->setGroundGrid(g);
    flexfold::ScalarColoring c;
    c.showColorBar = false;
    r->setScalarColoring(c);
    return r;
}

// A 0.6 m x 0.3 m linear plate, slightly bent, on a free body B = F (the
// plate's frame: span +x, normal +z).
struct PlateWorld {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter{system};
    SimTK::GeneralForceSubsystem forces{system};
    std::shared_ptr<flexfold::PlateModel> model;
    std::unique_ptr<SimTK::MobilizedBody::Free> body;
    std::unique_ptr<flexfold::FlexiblePlate> plate;
    std::shared_ptr<flexfold::PlateSurfaceSource> surface;
    SimTK::State state;

    PlateWorld() {
        matter.setShowDefaultGeometry(false);
        model = std::make_shared<flexfold::PlateModel>(
            flexfold::Planform::fromTipChord(0.6, 0.3, 0.3, 0.0), flexfold::Material());
        body = std::make_unique<SimTK::MobilizedBody::Free>(
            matter.Ground(),
            SimTK::Body::Rigid(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::Inertia(1))));
        flexfold::FlexiblePlateOptions o;
        o.fidelity = flexfold::Fidelity::Linear;
        o.numModes = 3;
        plate = std::make_unique<flexfold::FlexiblePlate>(forces, *body, model, o);
        surface = std::make_shared<flexfold::PlateSurfaceSource>(*plate, 25, 13);
        state = system.realizeTopology();
        system.realize(state, SimTK::Stage::Model);
        SimTK::Vector eta(3, 0.0);
        eta[0] = 0.01 * std::sqrt(model->getMass_kg());
        plate->setModalAmplitudes(state, eta);
    }
    // Pose X_GB: a roll `roll` about the span axis x, then translated by p.
    void setPose(double roll, const SimTK::Vec3& p = SimTK::Vec3(0)) {
        body->setQToFitTransform(state, SimTK::Transform(SimTK::Rotation(roll, SimTK::XAxis), p));
        system.realize(state, SimTK::Stage::Position);
    }
    SimTK::MobilizedBodyIndex index() const { return body->getMobilizedBodyIndex(); }
};

TEST(Camera, FollowFaceKeepsThePlateFaceInViewWhereFollowBodyGoesEdgeOn) {
    PlateWorld w;
    // A Ground-fixed view direction d; the rolled plate's normal
    // (0, -sin r, cos r) is perpendicular to d at r = atan(1/0.3) = 73.3 deg.
    const SimTK::Vec3 d(0.2, 0.3, 1.0);
    const double edgeOn = std::atan2(1.0, 0.3);
    auto oldCam = makeRenderer(), newCam = makeRenderer();
    oldCam->addSurfaceSource(w.surface);
    newCam->addSurfaceSource(w.surface);
    oldCam->setCamera(Camera::followBody(w.index(), d).setAutoFit(true));
    const SimTK::Vec3 d_B(-0.35, -0.55, 1.0);
    newCam->setCamera(Camera::followFace(w.index(), d_B, SimTK::Vec3(0.3, -0.15, 0)));
    double minOld = 1, minNew = 1, newAtZero = 0;
    std::vector<std::string> oldPaths, newPaths;
    std::vector<double> rolls;
    for (int k = 0; k <= 8; ++k) rolls.push_back(k * 22.5 * kDeg);
    rolls.push_back(edgeOn);
    std::sort(rolls.begin(), rolls.end());
    for (double roll : rolls) {
        w.setPose(roll, SimTK::Vec3(0.1, 0.2, -0.3));
        const Image a = oldCam->render(w.system, w.state);
        const Image b = newCam->render(w.system, w.state);
        const std::string tag = std::to_string(int(std::lround(roll / kDeg)));
        oldPaths.push_back(renderPath("camera-follow-body-" + tag + ".png"));
        newPaths.push_back(renderPath("camera-follow-face-" + tag + ".png"));
        a.writePng(oldPaths.back());
        b.writePng(newPaths.back());
        minOld = std::min(minOld, litFraction(a));
        minNew = std::min(minNew, litFraction(b));
        if (roll == 0) newAtZero = litFraction(b);
        // The view direction is the body's d_B carried into Ground.
        const SimTK::Vec3 dir = newCam->getLastView().eye_G - newCam->getLastView().target_G;
        const SimTK::Vec3 expected = SimTK::Rotation(roll, SimTK::XAxis) * d_B / d_B.norm();
        EXPECT_NEAR((dir / dir.norm() - expected).norm(), 0, 1e-9) << tag;
    }
    flexfold::makeContactSheet(oldPaths, 5, 120, renderPath("camera-follow-body-sheet.png"));
    flexfold::makeContactSheet(newPaths, 5, 120, renderPath("camera-follow-face-sheet.png"));
    EXPECT_LT(minOld, 0.01);  // the Ground-fixed offset sees the plate edge-on
    EXPECT_GT(minNew, 0.05);  // the face stays in view at every roll angle
    EXPECT_GT(minNew, 0.6 * newAtZero);
}

TEST(Camera, FixedInBodyRidesWithTheBody) {
    PlateWorld w;
    const SimTK::Vec3 eye_B(0.1, -0.9, 0.9), target_B(0.3, -0.15, 0), up_B(0, 0, 1);
    auto onBoard = makeRenderer(), inGround = makeRenderer();
    onBoard->addSurfaceSource(w.surface);
    inGround->addSurfaceSource(w.surface);
    onBoard->setCamera(Camera::fixedInBody(w.index(), eye_B, target_B, up_B, 40 * kDeg));
    inGround->setCamera(Camera::lookAt(eye_B, target_B, up_B, 40 * kDeg));
    // The plate's tip trailing corner, in B (the bend moves with B).
    double tipX, tipY;
    w.model->getPlanform().mapToPlane(1.0, 1.0, tipX, tipY);
    const SimTK::Vec3 tip_B(tipX, tipY, w.plate->calcDeflection(w.state, tipX, tipY));
    w.setPose(0);
    const Image first = onBoard->render(w.system, w.state);
    const Image firstGround = inGround->render(w.system, w.state);
    first.writePng(renderPath("camera-fixed-in-body-0.png"));
    EXPECT_LT(differingFraction(first, firstGround), 1e-3);  // the same pose at the start
    SimTK::Vec2 px0;
    ASSERT_TRUE(onBoard->getLastView().project(tip_B, W, H, px0));
    const SimTK::Vec3 p(0.4, -0.7, 1.1);
    for (double roll : {50 * kDeg, 140 * kDeg}) {
        w.setPose(roll, p);
        const Image img = onBoard->render(w.system, w.state);
        const Image ground = inGround->render(w.system, w.state);
        const std::string tag = std::to_string(int(std::lround(roll / kDeg)));
        img.writePng(renderPath("camera-fixed-in-body-" + tag + ".png"));
        ground.writePng(renderPath("camera-ground-fixed-" + tag + ".png"));
        // The body-fixed camera sees the same picture; a Ground-fixed one
        // sees the plate move.
        EXPECT_LT(differingFraction(img, first), 0.005) << tag;
        EXPECT_GT(differingFraction(ground, first), 0.05) << tag;
        const SimTK::Transform X_GB(SimTK::Rotation(roll, SimTK::XAxis), p);
        SimTK::Vec2 px;
        ASSERT_TRUE(onBoard->getLastView().project(X_GB * tip_B, W, H, px));
        EXPECT_NEAR((px - px0).norm(), 0, 1e-6) << tag;
        EXPECT_NEAR((onBoard->getLastView().eye_G - X_GB * eye_B).norm(), 0, 1e-12);
    }
}

TEST(Camera, GrowingViewNeverLosesAModelThatMovesAway) {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter(system);
    matter.setShowDefaultGeometry(false);
    SimTK::Body::Rigid rigid(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::Inertia(1)));
    rigid.addDecoration(SimTK::Transform(),
                        SimTK::DecorativeBrick(SimTK::Vec3(0.2)).setColor(SimTK::Red));
    SimTK::MobilizedBody::Slider slider(matter.Ground(), SimTK::Transform(), rigid,
                                        SimTK::Transform());
    matter.Ground().addBodyDecoration(
        SimTK::Transform(SimTK::Vec3(0, -0.4, 0)),
        SimTK::DecorativeBrick(SimTK::Vec3(0.2)).setColor(SimTK::Blue));
    SimTK::State s = system.realizeTopology();
    auto isRed = [](const Image& img) {
        int n = 0;
        for (size_t i = 0; i < img.rgb.size(); i += 3)
            if (img.rgb[i] > 90 && img.rgb[i + 1] < img.rgb[i] / 2 &&
                img.rgb[i + 2] < img.rgb[i] / 2)
                ++n;
        return n;
    };
    auto isBlue = [](const Image& img) {
        int n = 0;
        for (size_t i = 0; i < img.rgb.size(); i += 3)
            if (img.rgb[i + 2] > 90 && img.rgb[i] < img.rgb[i + 2] / 2 &&
                img.rgb[i + 1] < img.rgb[i + 2] / 2)
                ++n;
        return n;
    };
    auto frozen = makeRenderer(), growing = makeRenderer();
    frozen->setBackground(SimTK::Vec3(1));
    growing->setBackground(SimTK::Vec3(1));
    frozen->setAutomaticView(OffscreenRenderer::AutomaticView::Frozen);
    growing->setAutomaticView(OffscreenRenderer::AutomaticView::Growing);
    EXPECT_EQ(growing->getAutomaticView(), OffscreenRenderer::AutomaticView::Growing);
    double lastDistance = 0;
    int frozenRedAtEnd = -1;
    for (int k = 0; k <= 10; ++k) {
        const double x = 0.6 * k;  // the red cube moves 6 m away along x
        slider.setQ(s, x);
        system.realize(s, SimTK::Stage::Position);
        const Image a = frozen->render(system, s);
        const Image b = growing->render(system, s);
        EXPECT_GT(isRed(b), 4) << x;   // the moving model stays in view
        EXPECT_GT(isBlue(b), 4) << x;  // and so does where it started
        const CameraView& v = growing->getLastView();
        const double dist = (v.eye_G - v.target_G).norm();
        EXPECT_GE(dist, lastDistance - 1e-12) << x;  // the view only widens
        lastDistance = dist;
        if (k == 0) EXPECT_EQ(a, b);  // both start from the same automatic view
        if (k == 10) {
            frozenRedAtEnd = isRed(a);
            a.writePng(renderPath("camera-auto-frozen-end.png"));
            b.writePng(renderPath("camera-auto-growing-end.png"));
        }
    }
    EXPECT_EQ(frozenRedAtEnd, 0);  // a frozen view has lost it
}

TEST(Camera, BodyCamerasRefuseBadArguments) {
    const SimTK::MobilizedBodyIndex none;
    EXPECT_THROW(
        Camera::fixedInBody(none, SimTK::Vec3(0, 0, 1), SimTK::Vec3(0), SimTK::Vec3(0, 1, 0), 0.5),
        std::invalid_argument);
    const SimTK::MobilizedBodyIndex one(1);
    EXPECT_THROW(
        Camera::fixedInBody(one, SimTK::Vec3(0), SimTK::Vec3(0), SimTK::Vec3(0, 1, 0), 0.5),
        std::invalid_argument);
    EXPECT_THROW(
        Camera::fixedInBody(one, SimTK::Vec3(0, 0, 1), SimTK::Vec3(0), SimTK::Vec3(0, 0, 1), 0.5),
        std::invalid_argument);
    EXPECT_THROW(
        Camera::fixedInBody(one, SimTK::Vec3(0, 0, 1), SimTK::Vec3(0), SimTK::Vec3(0, 1, 0), 4.0),
        std::invalid_argument);
    EXPECT_THROW(Camera::followFace(none), std::invalid_argument);
    EXPECT_THROW(Camera::followFace(one, SimTK::Vec3(0)), std::invalid_argument);
    try {
        Camera::followFace(one, SimTK::Vec3(NAN, 0, 1));
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("view direction"), std::string::npos);
    }
    EXPECT_TRUE(Camera::followFace(one).followsBody());
    EXPECT_TRUE(
        Camera::fixedInBody(one, SimTK::Vec3(0, 0, 1), SimTK::Vec3(0), SimTK::Vec3(0, 1, 0), 0.5)
            .followsBody());
    EXPECT_FALSE(Camera::isometric().followsBody());
}

}  // namespace
