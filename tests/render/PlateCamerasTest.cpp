// The plate cameras (PlateCameras.h) on a plate that is a small part of a
// large model: a swept plate on the side of a 20 m host body. Both cameras
// look at the planform's centre of area, which projects to the image centre,
// and frame the plate (it fills a good part of the image, wholly inside it)
// rather than the host model, at any pose of the host. The images go to
// test-renders/ in the test's working folder.
#include "flexfold/render/PlateCameras.h"

#include "flexfold/render/OffscreenRenderer.h"
#include "flexfold/render/PlateSurface.h"

#include <Simbody.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

namespace {

using flexfold::Camera;
using flexfold::CameraView;

constexpr int W = 200;
constexpr int H = 150;

// Images for a person to look at, in test-renders/ of the working folder.
std::string renderPath(const std::string& name) {
    std::filesystem::create_directories("test-renders");
    return "test-renders/" + name;
}

// Planform: span 1 m, root chord 0.6 m, tip chord 0.3 m, leading edge swept
// 20 deg aft, so that its centre of area is neither the middle of the root
// chord nor of its bounding box.
constexpr double kSpan = 1.0, kRootChord = 0.6, kTipChord = 0.3;
const double kSweep = 20 * SimTK::Pi / 180;

double leadingEdgeY(double x) {
    return x * std::tan(kSweep);
}
double chordAt(double x) {
    return kRootChord + (kTipChord - kRootChord) * x / kSpan;
}

// Centre of area of the quadrilateral (0, 0), (a, y_LE(a)), (a, y_LE(a) +
// c_tip), (0, c_root) (docs/notation.md: F's y runs aft along the root
// chord), by the shoelace formula.
SimTK::Vec3 centreOfArea_F() {
    const double px[4] = {0, kSpan, kSpan, 0};
    const double py[4] = {0, leadingEdgeY(kSpan), leadingEdgeY(kSpan) + kTipChord, kRootChord};
    double A = 0, cx = 0, cy = 0;
    for (int i = 0; i < 4; ++i) {
        const int j = (i + 1) % 4;
        const double cross = px[i] * py[j] - px[j] * py[i];
        A += 0.5 * cross;
        cx += (px[i] + px[j]) * cross;
        cy += (py[i] + py[j]) * cross;
    }
    return SimTK::Vec3(cx / (6 * A), cy / (6 * A), 0);
}

// A 20 m long host body (a free body drawn as a 20 m x 0.4 m x 0.4 m brick
// about its origin) carrying the plate at X_BF, its root 1 m out from the
// host's side (the cameras look from inboard and above: a host next to the
// root would hide the root), slightly bent.
struct HostWithPlate {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter{system};
    SimTK::GeneralForceSubsystem forces{system};
    std::unique_ptr<SimTK::MobilizedBody::Free> host;
    std::unique_ptr<flexfold::FlexiblePlate> plate;
    std::shared_ptr<flexfold::PlateSurfaceSource> surface;
    SimTK::State state;

    HostWithPlate() {
        matter.setShowDefaultGeometry(false);
        SimTK::Body::Rigid body(SimTK::MassProperties(1000, SimTK::Vec3(0), SimTK::Inertia(1e4)));
        body.addDecoration(SimTK::Transform(), SimTK::DecorativeBrick(SimTK::Vec3(10, 0.2, 0.2))
                                                   .setColor(SimTK::Vec3(0.6, 0.6, 0.65)));
        host = std::make_unique<SimTK::MobilizedBody::Free>(matter.Ground(), body);
        auto model = std::make_shared<flexfold::PlateModel>(
            flexfold::Planform::fromTipChord(kSpan, kRootChord, kTipChord, kSweep),
            flexfold::Material());
        flexfold::FlexiblePlateOptions o;
        o.fidelity = flexfold::Fidelity::Linear;
        o.numModes = 3;
        // Span along the host's +y, 4 m aft of its middle.
        const SimTK::Transform X_BF(SimTK::Rotation(SimTK::Pi / 2, SimTK::ZAxis),
                                    SimTK::Vec3(-4, 1.2, 0));
        plate = std::make_unique<flexfold::FlexiblePlate>(forces, *host, X_BF, model, o);
        surface = std::make_shared<flexfold::PlateSurfaceSource>(*plate, 21, 11);
        state = system.realizeTopology();
        system.realize(state, SimTK::Stage::Model);
        SimTK::Vector eta(3, 0.0);
        eta[0] = 0.02 * std::sqrt(model->getMass_kg());
        plate->setModalAmplitudes(state, eta);
    }
    void setHostPose(const SimTK::Transform& X_GB) {
        host->setQToFitTransform(state, X_GB);
        system.realize(state, SimTK::Stage::Position);
    }
};

struct Framing {
    SimTK::Vec2 centre;  ///< pixel of the planform's centre of area
    double minX = 1e300, maxX = -1e300, minY = 1e300, maxY = -1e300;  ///< of the deformed plate
    bool allProjected = true;
};

// Where the plate lands in the image the renderer drew last.
Framing frame(const HostWithPlate& w, const CameraView& view) {
    Framing f;
    const SimTK::Transform X_GF = w.plate->getFrame().getBodyTransform(w.state);
    f.allProjected = view.project(X_GF * centreOfArea_F(), W, H, f.centre);
    for (int i = 0; i <= 10; ++i)
        for (int j = 0; j <= 10; ++j) {
            const double x = kSpan * i / 10.0, y = leadingEdgeY(x) + chordAt(x) * j / 10.0;
            SimTK::Vec2 px;
            if (!view.project(w.plate->findPointLocationInGround(w.state, x, y), W, H, px)) {
                f.allProjected = false;
                continue;
            }
            f.minX = std::min(f.minX, px[0]);
            f.maxX = std::max(f.maxX, px[0]);
            f.minY = std::min(f.minY, px[1]);
            f.maxY = std::max(f.maxY, px[1]);
        }
    return f;
}

// A renderer on a black background without the ground grid or colour bar:
// with the same camera, an image with the plate's surface and one without
// differ exactly where the plate is seen.
std::unique_ptr<flexfold::OffscreenRenderer> makeRenderer(const Camera& camera) {
    auto r = std::make_unique<flexfold::OffscreenRenderer>(W, H, 1, SimTK::Vec3(0));
    flexfold::GroundGrid g;
    g.show = false;
    r->setGroundGrid(g);
    flexfold::ScalarColoring c;
    c.showColorBar = false;
    r->setScalarColoring(c);
    r->setCamera(camera);
    return r;
}

double fractionSeen(const flexfold::Image& withPlate, const flexfold::Image& without) {
    long n = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) n += withPlate.getPixel(x, y) != without.getPixel(x, y);
    return double(n) / (W * H);
}

void expectFramesThePlate(const std::string& cameraName) {
    HostWithPlate w;
    const Camera camera = flexfold::cameraFromName(cameraName, w.plate.get(), SimTK::ZAxis);
    const auto renderer = makeRenderer(camera), hostOnly = makeRenderer(camera);
    renderer->addSurfaceSource(w.surface);
    const SimTK::Transform poses[] = {
        SimTK::Transform(SimTK::Vec3(3, -2, 1)),
        SimTK::Transform(SimTK::Rotation(SimTK::BodyRotationSequence, 0.4, SimTK::XAxis, -0.7,
                                         SimTK::YAxis, 1.1, SimTK::ZAxis),
                         SimTK::Vec3(-5, 8, 2))};
    for (int k = 0; k < 2; ++k) {
        w.setHostPose(poses[k]);
        const flexfold::Image img = renderer->render(w.system, w.state);
        img.writePng(renderPath("plate-camera-" + cameraName + "-" + std::to_string(k) + ".png"));
        const double seen = fractionSeen(img, hostOnly->render(w.system, w.state));
        const Framing f = frame(w, renderer->getLastView());
        ASSERT_TRUE(f.allProjected) << cameraName << ": a plate point is behind the eye";
        std::printf(
            "%s: centre of area at pixel (%.2f, %.2f); plate spans x %.1f..%.1f, y %.1f..%.1f "
            "(%.0f %% of the width, %.0f %% of the height), seen in %.0f %% of the image\n",
            cameraName.c_str(), f.centre[0], f.centre[1], f.minX, f.maxX, f.minY, f.maxY,
            100 * (f.maxX - f.minX) / W, 100 * (f.maxY - f.minY) / H, 100 * seen);
        EXPECT_GT(seen, 0.05) << cameraName << ": the plate covers little of the image";
        EXPECT_NEAR(f.centre[0], W / 2.0, 2.0) << cameraName;
        EXPECT_NEAR(f.centre[1], H / 2.0, 2.0) << cameraName;
        EXPECT_GT(std::max((f.maxX - f.minX) / W, (f.maxY - f.minY) / H), 0.4)
            << cameraName << ": the plate is a speck";
        // ... and wholly in the image.
        EXPECT_GE(f.minX, 0) << cameraName;
        EXPECT_LE(f.maxX, W) << cameraName;
        EXPECT_GE(f.minY, 0) << cameraName;
        EXPECT_LE(f.maxY, H) << cameraName;
    }
}

TEST(PlateCameras, OnPlateLooksAtThePlanformCentreAndFramesThePlate) {
    expectFramesThePlate("on-plate");
}

TEST(PlateCameras, FollowPlateLooksAtThePlanformCentreAndFramesThePlateNotTheHost) {
    expectFramesThePlate("follow-plate");
}

// The on-plate camera rides in F: looking from behind the trailing edge
// (+y), inboard (-x) and the +z side, with F's normal up the image.
TEST(PlateCameras, OnPlateLooksFromBehindTheTrailingEdgeInboardAndAbove) {
    HostWithPlate w;
    const Camera cam = flexfold::makeCameraOnPlate(*w.plate);
    EXPECT_EQ(cam.getKind(), Camera::Kind::FixedInBody);
    EXPECT_EQ(cam.getFollowedBody(), w.plate->getFrame().getMobilizedBodyIndex());
    const SimTK::Vec3 d = cam.getViewDirection();  // F = B, at the identity pose
    EXPECT_LT(d[0], 0);
    EXPECT_GT(d[1], 0);
    EXPECT_GT(d[2], 0);
    const Camera follow = flexfold::makeCameraFollowingPlate(*w.plate);
    EXPECT_EQ(follow.getKind(), Camera::Kind::FollowFace);
    EXPECT_FALSE(follow.getAutoFit()) << "fitted to the scene, host model and all";
    const SimTK::Vec3 f = follow.getViewDirection();
    EXPECT_LT(f[0], 0);
    EXPECT_GT(f[1], 0);
    EXPECT_GT(f[2], 0);
}

}  // namespace
