// OffscreenRenderer: small scenes rendered headless, checked pixel by pixel
// against what the camera model predicts (projections computed here,
// independently of the renderer's own code).
#include "flexfold/render/OffscreenRenderer.h"

#include "flexfold/render/FrameReporter.h"

#include <Simbody.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

namespace {

using flexfold::Camera;
using flexfold::GroundGrid;
using flexfold::Image;
using flexfold::OffscreenRenderer;
using flexfold::ScalarColoring;
using flexfold::ShadedSurface;
using Px = std::array<std::uint8_t, 3>;

constexpr int W = 160;
constexpr int H = 120;
const double kFov = 40.0 * SimTK::Pi / 180.0;

// A Simbody system with no default geometry (so an empty scene is empty).
struct World {
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter{system};
    SimTK::GeneralForceSubsystem forces{system};
    World() { matter.setShowDefaultGeometry(false); }
};

std::unique_ptr<OffscreenRenderer> makeRenderer(int aa = 2, SimTK::Vec3 bg = SimTK::Vec3(1)) {
    auto r = std::make_unique<OffscreenRenderer>(W, H, aa, bg);
    GroundGrid g;
    g.show = false;
    r->setGroundGrid(g);
    flexfold::Lighting l;
    l.specular = 0;  // colour classification below needs no white highlight
    r->setLighting(l);
    return r;
}

bool isRed(const Px& p) {
    return p[0] > 90 && p[1] < p[0] / 2 && p[2] < p[0] / 2;
}
bool isGreen(const Px& p) {
    return p[1] > 90 && p[0] < p[1] / 2 && p[2] < p[1] / 2;
}
bool isBlue(const Px& p) {
    return p[2] > 90 && p[0] < p[2] / 2 && p[1] < p[2] / 2;
}
bool isYellow(const Px& p) {
    return p[0] > 90 && p[1] > 90 && p[2] < p[0] / 2 && p[2] < p[1] / 2;
}
bool isWhite(const Px& p) {
    return p[0] == 255 && p[1] == 255 && p[2] == 255;
}

struct Blob {
    int count = 0;
    double meanX = 0, meanY = 0;
    int minX = 1 << 30, maxX = -1, minY = 1 << 30, maxY = -1;
};

template <class Pred>
Blob findPixels(const Image& img, Pred pred) {
    Blob b;
    for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x) {
            if (!pred(img.getPixel(x, y))) continue;
            ++b.count;
            b.meanX += x + 0.5;
            b.meanY += y + 0.5;
            b.minX = std::min(b.minX, x);
            b.maxX = std::max(b.maxX, x);
            b.minY = std::min(b.minY, y);
            b.maxY = std::max(b.maxY, y);
        }
    }
    if (b.count) {
        b.meanX /= b.count;
        b.meanY /= b.count;
    }
    return b;
}

// Independent pinhole projection (vertical field of view, aspect W/H):
// pixel column and row (from the top) of p.
SimTK::Vec2 projectPoint(const SimTK::Vec3& eye, const SimTK::Vec3& target, const SimTK::Vec3& up,
                         double fov, const SimTK::Vec3& p) {
    const SimTK::Vec3 f = (target - eye) / (target - eye).norm();
    SimTK::Vec3 r = SimTK::cross(f, up);
    r /= r.norm();
    const SimTK::Vec3 u = SimTK::cross(r, f);
    const SimTK::Vec3 d = p - eye;
    const double z = SimTK::dot(d, f);
    const double t = std::tan(fov / 2);
    const double aspect = static_cast<double>(W) / H;
    const double nx = SimTK::dot(d, r) / (z * t * aspect);
    const double ny = SimTK::dot(d, u) / (z * t);
    return SimTK::Vec2((nx + 1) / 2 * W, (1 - ny) / 2 * H);
}

// Per process, so that tests run in parallel by CTest never share files;
// removed when the process exits.
struct TempDir {
    std::filesystem::path path = std::filesystem::temp_directory_path() /
                                 ("flexfold-render-test-" + std::to_string(::getpid()));
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
};
const TempDir kTempDir;

std::string tempPath(const std::string& name) {
    const auto& dir = kTempDir.path;
    std::filesystem::create_directories(dir);
    return (dir / name).string();
}

std::string fileBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A plate x in [0, 1], z in [-0.5, 0.5] with deflection y = A x^2.
class BentPlate : public flexfold::SurfaceSource {
public:
    explicit BentPlate(double amplitude) : A(amplitude) {}
    void appendSurfaces(const SimTK::State&, std::vector<ShadedSurface>& out) const override {
        out.push_back(flexfold::makeGridSurface(
            21, 11, [this](double u, double v) { return SimTK::Vec3(u, A * u * u, v - 0.5); },
            [this](double u, double) { return A * u * u; }));
    }
    double A;
};

class Appender : public SimTK::DecorationGenerator {
public:
    std::vector<SimTK::DecorativeGeometry> items;
    void generateDecorations(const SimTK::State&,
                             SimTK::Array_<SimTK::DecorativeGeometry>& g) override {
        for (const auto& d : items) g.push_back(d);
    }
};

// A DecorativeGeometry kind that Simbody's implementation knows nothing of.
class DecorativeSpring : public SimTK::DecorativeGeometry {
public:
    DecorativeSpring() = default;
};

// ------------------------------------------------------------------ tests

TEST(OffscreenRenderer, EmptySceneIsBackgroundEverywhere) {
    World w;
    SimTK::State s = w.system.realizeTopology();
    w.system.realize(s, SimTK::Stage::Position);
    const Px bg = {51, 102, 153};
    for (int aa : {1, 2, 3}) {
        auto r = makeRenderer(aa, SimTK::Vec3(51, 102, 153) / 255.0);
        const Image img = r->render(w.system, s);
        ASSERT_EQ(img.width, W);
        ASSERT_EQ(img.height, H);
        int wrong = 0;
        for (int y = 0; y < H; ++y) {
            for (int x = 0; x < W; ++x) wrong += img.getPixel(x, y) != bg;
        }
        EXPECT_EQ(wrong, 0) << "antialiasing " << aa;
    }
}

TEST(OffscreenRenderer, RedBrickOnABodyLandsWhereTheProjectionSays) {
    World w;
    SimTK::Body::Rigid body(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::Inertia(1)));
    const SimTK::Vec3 p_BC(0.2, 0, 0);  // brick centre in the body frame
    body.addDecoration(SimTK::Transform(p_BC),
                       SimTK::DecorativeBrick(SimTK::Vec3(0.12)).setColor(SimTK::Red));
    SimTK::MobilizedBody::Free free(w.matter.Ground(), body);
    SimTK::State s = w.system.realizeTopology();
    const SimTK::Transform X_GB(SimTK::Rotation(0.5, SimTK::ZAxis), SimTK::Vec3(0.3, 0.4, -0.2));
    free.setQToFitTransform(s, X_GB);
    w.system.realize(s, SimTK::Stage::Position);

    const SimTK::Vec3 eye(1.0, 1.5, 4.0), target(0), up(0, 1, 0);
    auto r = makeRenderer();
    r->setCamera(Camera::lookAt(eye, target, up, kFov));
    const Image img = r->render(w.system, s);

    // Centre of the brick in Ground, by hand: X_GB * p_BC.
    const double c = std::cos(0.5), sn = std::sin(0.5);
    const SimTK::Vec3 p_GC(0.3 + c * 0.2, 0.4 + sn * 0.2, -0.2);
    const SimTK::Vec2 px = projectPoint(eye, target, up, kFov, p_GC);
    ASSERT_TRUE(px[0] > 10 && px[0] < W - 10 && px[1] > 10 && px[1] < H - 10);
    EXPECT_TRUE(isRed(img.getPixel(static_cast<int>(px[0]), static_cast<int>(px[1]))))
        << "predicted centre (" << px[0] << ", " << px[1] << ")";
    const Blob red = findPixels(img, isRed);
    EXPECT_GT(red.count, 40);
    EXPECT_NEAR(red.meanX, px[0], 2.0);
    EXPECT_NEAR(red.meanY, px[1], 2.0);
    // Everything red lies within the projected brick's reach (half
    // diagonal 0.21 m at about 4 m: under 12 px).
    EXPECT_LT(std::max(px[0] - red.minX, red.maxX - px[0]), 12.0);
    EXPECT_LT(std::max(px[1] - red.minY, red.maxY - px[1]), 12.0);
    // Far corners are background.
    EXPECT_TRUE(isWhite(img.getPixel(0, 0)));
    EXPECT_TRUE(isWhite(img.getPixel(W - 1, H - 1)));
    EXPECT_TRUE(isWhite(img.getPixel(W - 1, 0)));
    EXPECT_TRUE(isWhite(img.getPixel(0, H - 1)));

    // The renderer's own projection helper agrees with the hand computation.
    SimTK::Vec2 px2;
    ASSERT_TRUE(r->getLastView().project(p_GC, W, H, px2));
    EXPECT_NEAR(px2[0], px[0], 1e-9);
    EXPECT_NEAR(px2[1], px[1], 1e-9);
}

TEST(OffscreenRenderer, DeflectedPlateDrawsInADifferentPlace) {
    World w;
    SimTK::State s = w.system.realizeTopology();
    w.system.realize(s, SimTK::Stage::Position);
    const SimTK::Vec3 eye(0.5, 0.8, 3.0), target(0.5, 0.1, 0), up(0, 1, 0);
    auto renderPlate = [&](double A) {
        auto r = makeRenderer();
        r->setCamera(Camera::lookAt(eye, target, up, kFov));
        ScalarColoring col;
        col.showColorBar = false;
        r->setScalarColoring(col);
        r->addSurfaceSource(std::make_shared<BentPlate>(A));
        return r->render(w.system, s);
    };
    const Image flat = renderPlate(0.0);
    const Image bent = renderPlate(0.4);
    auto drawn = [](const Px& p) { return !isWhite(p); };
    const Blob f = findPixels(flat, drawn);
    const Blob b = findPixels(bent, drawn);
    ASSERT_GT(f.count, 300);
    ASSERT_GT(b.count, 300);
    int differ = 0;
    for (int y = 0; y < H; ++y) {
        for (int x = 0; x < W; ++x)
            differ += drawn(flat.getPixel(x, y)) != drawn(bent.getPixel(x, y));
    }
    EXPECT_GT(differ, 0.2 * std::max(f.count, b.count));

    // Silhouette tops predicted from the boundary of each surface.
    auto topRow = [&](double A) {
        double best = 1e9;
        for (int i = 0; i <= 100; ++i) {
            const double x = i / 100.0;
            for (double z : {-0.5, 0.5})
                best = std::min(best, projectPoint(eye, target, up, kFov, {x, A * x * x, z})[1]);
        }
        return best;
    };
    EXPECT_NEAR(f.minY, topRow(0.0), 2.0);
    EXPECT_NEAR(b.minY, topRow(0.4), 2.0);
    EXPECT_LT(b.minY, f.minY - 5);

    // A point on the bent plate near the tip is drawn in the bent image and
    // is background in the flat one.
    const SimTK::Vec2 q = projectPoint(eye, target, up, kFov, {0.95, 0.4 * 0.95 * 0.95, 0.0});
    EXPECT_TRUE(drawn(bent.getPixel(static_cast<int>(q[0]), static_cast<int>(q[1]))));
    EXPECT_FALSE(drawn(flat.getPixel(static_cast<int>(q[0]), static_cast<int>(q[1]))));
}

TEST(OffscreenRenderer, ImageIsTheRightWayUpAndPresetsOrientTheView) {
    World w;
    auto& ground = w.matter.Ground();
    ground.addBodyDecoration(SimTK::Vec3(0, 0.8, 0),
                             SimTK::DecorativeSphere(0.15).setColor(SimTK::Green));
    ground.addBodyDecoration(SimTK::Vec3(0, -0.8, 0),
                             SimTK::DecorativeSphere(0.15).setColor(SimTK::Blue));
    ground.addBodyDecoration(SimTK::Vec3(0.8, 0, 0),
                             SimTK::DecorativeSphere(0.15).setColor(SimTK::Red));
    SimTK::State s = w.system.realizeTopology();
    w.system.realize(s, SimTK::Stage::Position);

    auto r = makeRenderer();
    r->setCamera(Camera::front());
    Image img = r->render(w.system, s);
    Blob g = findPixels(img, isGreen), b = findPixels(img, isBlue), red = findPixels(img, isRed);
    ASSERT_GT(g.count, 10);
    ASSERT_GT(b.count, 10);
    ASSERT_GT(red.count, 10);
    EXPECT_LT(g.maxY, H / 2);  // marker at the top of the scene: top rows
    EXPECT_GT(b.minY, H / 2);
    EXPECT_GT(red.minX, W / 2);  // +X to the right in the front view

    // Top view (up axis Y): looking down -Y, X to the right, -Z up the image.
    ground.addBodyDecoration(SimTK::Vec3(0, 0, -0.8),
                             SimTK::DecorativeBrick(SimTK::Vec3(0.12)).setColor(SimTK::Yellow));
    s = w.system.realizeTopology();
    w.system.realize(s, SimTK::Stage::Position);
    r->setCamera(Camera::top());
    img = r->render(w.system, s);
    red = findPixels(img, isRed);
    const Blob y = findPixels(img, isYellow);
    ASSERT_GT(y.count, 10);
    EXPECT_GT(red.minX, W / 2);
    EXPECT_LT(y.maxY, H / 2);  // the -Z marker is in the top half

    // Side view: from +X looking along -X; -Z is to the right.
    r->setCamera(Camera::side());
    img = r->render(w.system, s);
    const Blob ys = findPixels(img, isYellow);
    const Blob bs = findPixels(img, isBlue);
    ASSERT_GT(ys.count, 10);
    EXPECT_GT(ys.minX, W / 2);  // the -Z brick is right of centre
    EXPECT_GT(bs.minY, H / 2);  // -Y still at the bottom
}

TEST(OffscreenRenderer, TwoRendersOfTheSameStateAreByteIdentical) {
    World w;
    SimTK::Body::Rigid body(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::Inertia(1)));
    body.addDecoration(SimTK::Transform(), SimTK::DecorativeSphere(0.1).setColor(SimTK::Orange));
    body.addDecoration(SimTK::Vec3(0, 0.5, 0), SimTK::DecorativeCylinder(0.02, 0.5));
    SimTK::MobilizedBody::Pin pin(w.matter.Ground(), SimTK::Transform(), body,
                                  SimTK::Transform(SimTK::Vec3(0, 1, 0)));
    SimTK::State s = w.system.realizeTopology();
    pin.setAngle(s, 0.7);
    w.system.realize(s, SimTK::Stage::Position);

    auto setup = [](OffscreenRenderer& r) {
        r.setBackgroundGradient(SimTK::Vec3(0.8, 0.85, 0.9), SimTK::Vec3(1));
        r.addSurfaceSource(std::make_shared<BentPlate>(0.3));
        r.addDecoration(SimTK::DecorativeText("label").setTransform(SimTK::Vec3(0, 0.2, 0)));
    };
    OffscreenRenderer r1(W, H, 2);
    setup(r1);
    const std::string a = tempPath("same-a.png"), b = tempPath("same-b.png"),
                      c = tempPath("same-c.png");
    r1.renderToPng(w.system, s, a);
    r1.renderToPng(w.system, s, b);
    OffscreenRenderer r2(W, H, 2);
    setup(r2);
    r2.renderToPng(w.system, s, c);
    const std::string A = fileBytes(a);
    ASSERT_GT(A.size(), 100u);
    EXPECT_EQ(A, fileBytes(b));
    EXPECT_EQ(A, fileBytes(c));
}

TEST(OffscreenRenderer, UnknownGeometryKindIsSkippedWithExactlyOneWarning) {
    World w;
    SimTK::State s = w.system.realizeTopology();
    w.system.realize(s, SimTK::Stage::Position);
    auto gen = std::make_shared<Appender>();
    gen->items.push_back(DecorativeSpring());
    gen->items.push_back(SimTK::DecorativeGeometry());
    gen->items.push_back(SimTK::DecorativeBrick(SimTK::Vec3(0.3)).setColor(SimTK::Red));
    gen->items.push_back(DecorativeSpring());
    std::vector<std::string> messages;
    auto r = makeRenderer();
    r->setWarningSink([&](const std::string& m) { messages.push_back(m); });
    r->addDecorationGenerator(gen);
    r->setCamera(Camera::front());
    Image img = r->render(w.system, s);
    img = r->render(w.system, s);
    ASSERT_EQ(messages.size(), 1u);
    EXPECT_NE(messages[0].find("unknown kind"), std::string::npos) << messages[0];
    EXPECT_EQ(r->getNumWarnings(), 1);
    EXPECT_GT(findPixels(img, isRed).count, 100);  // the rest is still drawn
}

TEST(OffscreenRenderer, MeshFileThatDoesNotLoadIsSkippedWithOneWarning) {
    World w;
    w.matter.Ground().addBodyDecoration(SimTK::Transform(),
                                        SimTK::DecorativeMeshFile("/nonexistent/wing.obj"));
    w.matter.Ground().addBodyDecoration(SimTK::Transform(),
                                        SimTK::DecorativeSphere(0.2).setColor(SimTK::Blue));
    SimTK::State s = w.system.realizeTopology();
    w.system.realize(s, SimTK::Stage::Position);
    std::vector<std::string> messages;
    auto r = makeRenderer();
    r->setWarningSink([&](const std::string& m) { messages.push_back(m); });
    r->render(w.system, s);
    const Image img = r->render(w.system, s);
    ASSERT_EQ(messages.size(), 1u);
    EXPECT_NE(messages[0].find("/nonexistent/wing.obj"), std::string::npos) << messages[0];
    EXPECT_GT(findPixels(img, isBlue).count, 50);
}

TEST(OffscreenRenderer, EveryDecorationKindDrawsWithoutWarnings) {
    // A small OBJ file for DecorativeMeshFile.
    const std::string obj = tempPath("tetra.obj");
    {
        std::ofstream out(obj);
        out << "v 0 0 0\nv 0.4 0 0\nv 0 0.4 0\nv 0 0 0.4\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    }
    const std::string stl = tempPath("tetra.stl");
    {
        std::ofstream out(stl);
        const char* facets[4][3] = {{"0 0 0", "0 0.4 0", "0.4 0 0"},
                                    {"0 0 0", "0.4 0 0", "0 0 0.4"},
                                    {"0 0 0", "0 0 0.4", "0 0.4 0"},
                                    {"0.4 0 0", "0 0.4 0", "0 0 0.4"}};
        out << "solid tetra\n";
        for (const auto& f : facets) {
            out << "facet normal 0 0 0\nouter loop\n";
            for (const char* v : f) out << "vertex " << v << "\n";
            out << "endloop\nendfacet\n";
        }
        out << "endsolid tetra\n";
    }
    SimTK::PolygonalMesh box = SimTK::PolygonalMesh::createBrickMesh(SimTK::Vec3(0.2, 0.1, 0.3));
    SimTK::Decorations composite;
    composite.addDecoration(SimTK::Transform(SimTK::Vec3(-0.2, 0, 0)),
                            SimTK::DecorativeSphere(0.1));
    composite.addDecoration(SimTK::Transform(SimTK::Vec3(0.2, 0, 0)),
                            SimTK::DecorativeBrick(SimTK::Vec3(0.1)));
    const std::vector<std::pair<std::string, SimTK::DecorativeGeometry>> kinds = {
        {"point", SimTK::DecorativePoint(SimTK::Vec3(0.1, 0, 0))},
        {"line", SimTK::DecorativeLine(SimTK::Vec3(-0.4, -0.3, 0), SimTK::Vec3(0.4, 0.3, 0))
                     .setLineThickness(2)},
        {"brick", SimTK::DecorativeBrick(SimTK::Vec3(0.3, 0.2, 0.1))},
        {"cylinder", SimTK::DecorativeCylinder(0.2, 0.3)},
        {"circle", SimTK::DecorativeCircle(0.3)},
        {"sphere", SimTK::DecorativeSphere(0.3)},
        {"ellipsoid", SimTK::DecorativeEllipsoid(SimTK::Vec3(0.4, 0.2, 0.1))},
        {"frame", SimTK::DecorativeFrame(0.4)},
        {"text", SimTK::DecorativeText("Abc").setIsScreenText(false)},
        {"screen text", SimTK::DecorativeText("screen").setIsScreenText(true)},
        {"mesh", SimTK::DecorativeMesh(box)},
        {"mesh file (obj)", SimTK::DecorativeMeshFile(obj)},
        {"mesh file (stl)", SimTK::DecorativeMeshFile(stl)},
        {"torus", SimTK::DecorativeTorus(0.3, 0.08)},
        {"arrow", SimTK::DecorativeArrow(SimTK::Vec3(-0.3, 0, 0), SimTK::Vec3(0.3, 0.2, 0), 0.15)},
        {"cone",
         SimTK::DecorativeCone(SimTK::Vec3(0, -0.2, 0), SimTK::UnitVec3(0, 1, 0), 0.4, 0.2)},
        {"composite", composite},
        {"wireframe sphere",
         SimTK::DecorativeSphere(0.3).setRepresentation(SimTK::DecorativeGeometry::DrawWireframe)},
        {"point-cloud sphere",
         SimTK::DecorativeSphere(0.3).setRepresentation(SimTK::DecorativeGeometry::DrawPoints)},
        {"transparent brick", SimTK::DecorativeBrick(SimTK::Vec3(0.3)).setOpacity(0.5)},
    };
    const SimTK::Vec3 eye(1.0, 0.8, 2.0);
    for (const auto& k : kinds) {
        std::vector<std::string> messages;
        auto r = makeRenderer();
        r->setWarningSink([&](const std::string& m) { messages.push_back(m); });
        r->setCamera(Camera::lookAt(eye, SimTK::Vec3(0), SimTK::Vec3(0, 1, 0), kFov));
        const Image img = r->renderScene({k.second}, {});
        const Blob drawn = findPixels(img, [](const Px& p) { return !isWhite(p); });
        EXPECT_GT(drawn.count, 5) << k.first;
        EXPECT_TRUE(messages.empty()) << k.first << ": " << (messages.empty() ? "" : messages[0]);
    }
    // Hidden geometry draws nothing.
    auto r = makeRenderer();
    r->setCamera(Camera::lookAt(eye, SimTK::Vec3(0), SimTK::Vec3(0, 1, 0), kFov));
    const Image img = r->renderScene(
        {SimTK::DecorativeSphere(0.3).setRepresentation(SimTK::DecorativeGeometry::Hide)}, {});
    EXPECT_EQ(findPixels(img, [](const Px& p) { return !isWhite(p); }).count, 0);
}

TEST(OffscreenRenderer, TransparentGeometryBlendsWithTheBackground) {
    auto r = makeRenderer();
    r->setCamera(Camera::front());
    const Image img = r->renderScene(
        {SimTK::DecorativeBrick(SimTK::Vec3(0.3)).setColor(SimTK::Red).setOpacity(0.4)}, {});
    const Px c = img.getPixel(W / 2, H / 2);
    EXPECT_GT(c[0], 200);  // red over white
    EXPECT_GT(c[1], 90);   // lets the white show through ...
    EXPECT_LT(c[1], 230);  // ... but is tinted
    EXPECT_NEAR(c[1], c[2], 3);
}

TEST(OffscreenRenderer, FollowBodyKeepsTheBodyAtTheImageCentre) {
    World w;
    SimTK::Body::Rigid body(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::Inertia(1)));
    body.addDecoration(SimTK::Transform(),
                       SimTK::DecorativeBrick(SimTK::Vec3(0.1)).setColor(SimTK::Red));
    SimTK::MobilizedBody::Slider slider(w.matter.Ground(), SimTK::Transform(), body,
                                        SimTK::Transform());
    w.matter.Ground().addBodyDecoration(
        SimTK::Vec3(0, -0.5, 0),
        SimTK::DecorativeBrick(SimTK::Vec3(3, 0.02, 0.5)).setColor(SimTK::Blue));
    SimTK::State s = w.system.realizeTopology();
    auto r = makeRenderer();
    r->setCamera(Camera::followBody(slider.getMobilizedBodyIndex(), SimTK::Vec3(0, 0.5, 3)));
    for (double x : {-1.5, 0.0, 2.0}) {
        slider.setQ(s, x);
        w.system.realize(s, SimTK::Stage::Position);
        const Image img = r->render(w.system, s);
        const Blob red = findPixels(img, isRed);
        ASSERT_GT(red.count, 20) << x;
        EXPECT_NEAR(red.meanX, W / 2.0, 1.5) << x;
        EXPECT_NEAR(red.meanY, H / 2.0, 1.5) << x;
        EXPECT_NEAR(r->getLastView().target_G[0], x, 1e-12);
    }
}

TEST(OffscreenRenderer, AutoFitFramesTheWholeScene) {
    auto r = makeRenderer();
    for (const Camera& cam :
         {Camera::isometric(), Camera::front(), Camera::side(), Camera::top()}) {
        r->setCamera(cam);
        const Image img = r->renderScene({SimTK::DecorativeBrick(SimTK::Vec3(8, 3, 2))
                                              .setColor(SimTK::Red)
                                              .setTransform(SimTK::Vec3(100, 20, -50))},
                                         {});
        const Blob red = findPixels(img, isRed);
        ASSERT_GT(red.count, 100);
        EXPECT_GT(red.minX, 0);
        EXPECT_LT(red.maxX, W - 1);
        EXPECT_GT(red.minY, 0);
        EXPECT_LT(red.maxY, H - 1);
        EXPECT_GT(std::max((red.maxX - red.minX) / double(W), (red.maxY - red.minY) / double(H)),
                  0.6);
    }
}

TEST(OffscreenRenderer, FrozenAutomaticViewDoesNotDriftInAnAnimation) {
    OffscreenRenderer r(W, H, 1);
    r.setCamera(Camera::isometric());
    auto at = [](double x) {
        return std::vector<SimTK::DecorativeGeometry>{SimTK::DecorativeBrick(SimTK::Vec3(0.2))
                                                          .setColor(SimTK::Red)
                                                          .setTransform(SimTK::Vec3(x, 0, 0))};
    };
    r.renderScene(at(0), {});
    const SimTK::Vec3 eye0 = r.getLastView().eye_G;
    r.renderScene(at(1), {});
    EXPECT_GT((r.getLastView().eye_G - eye0).norm(), 0.5);  // auto-fit follows the scene
    r.setFreezeAutomaticView(true);
    const Image first = r.renderScene(at(0), {});
    r.renderScene(at(0.3), {});
    EXPECT_NEAR((r.getLastView().eye_G - eye0).norm(), 0, 1e-12);  // frozen at the first frame
    EXPECT_EQ(r.renderScene(at(0), {}), first);                    // grid did not move either
    r.setFreezeAutomaticView(false);
    r.renderScene(at(1), {});
    EXPECT_GT((r.getLastView().eye_G - eye0).norm(), 0.5);
}

TEST(OffscreenRenderer, ColourBarIsDrawnAtTheRightEdgeForScalarSurfaces) {
    World w;
    SimTK::State s = w.system.realizeTopology();
    w.system.realize(s, SimTK::Stage::Position);
    auto renderWith = [&](bool bar) {
        auto r = makeRenderer();
        r->setCamera(Camera::lookAt({0.5, 0.8, 3.0}, {0.5, 0.1, 0}, {0, 1, 0}, kFov));
        ScalarColoring col;
        col.showColorBar = bar;
        col.label = "w";
        r->setScalarColoring(col);
        r->addSurfaceSource(std::make_shared<BentPlate>(0.2));
        Image img = r->render(w.system, s);
        EXPECT_NEAR(r->getLastScalarRange()[0], -0.2, 1e-12);
        EXPECT_NEAR(r->getLastScalarRange()[1], 0.2, 1e-12);
        return img;
    };
    const Image with = renderWith(true), without = renderWith(false);
    int inside = 0, outside = 0;
    for (int y = 0; y < H; ++y) {
        for (int x = 0; x < W; ++x) {
            if (with.getPixel(x, y) == without.getPixel(x, y)) continue;
            (x >= W * 2 / 3 ? inside : outside) += 1;
        }
    }
    EXPECT_GT(inside, 100);
    EXPECT_EQ(outside, 0);
}

TEST(OffscreenRenderer, GroundGridDrawsBelowTheScene) {
    auto r = makeRenderer();
    r->setCamera(Camera::lookAt({0, 1.0, 3.0}, {0, 0, 0}, {0, 1, 0}, kFov));
    const Image off = r->renderScene({SimTK::DecorativeSphere(0.3).setColor(SimTK::Red)}, {});
    GroundGrid g;  // automatic: just below the lowest point of the scene
    r->setGroundGrid(g);
    const Image on = r->renderScene({SimTK::DecorativeSphere(0.3).setColor(SimTK::Red)}, {});
    int changedTop = 0, changedBottom = 0;
    for (int y = 0; y < H; ++y) {
        for (int x = 0; x < W; ++x) {
            if (on.getPixel(x, y) != off.getPixel(x, y))
                (y < H / 2 - 10 ? changedTop : changedBottom) += 1;
        }
    }
    EXPECT_GT(changedBottom, 200);
    // The grid plane is below the sphere, seen from above: it never reaches
    // far above the horizon row of the sphere's centre.
    EXPECT_LT(changedTop, changedBottom / 4);
}

TEST(OffscreenRenderer, StateBelowPositionIsRealizedOnACopy) {
    World w;
    SimTK::Body::Rigid body(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::Inertia(1)));
    body.addDecoration(SimTK::Transform(), SimTK::DecorativeSphere(0.2).setColor(SimTK::Red));
    SimTK::MobilizedBody::Slider slider(w.matter.Ground(), SimTK::Transform(), body,
                                        SimTK::Transform());
    SimTK::State s = w.system.realizeTopology();
    slider.setQ(s, 0.5);
    w.system.realizeModel(s);
    auto r = makeRenderer();
    r->setCamera(Camera::front().setAutoFit(false).setDistance(3.0));
    const Image early = r->render(w.system, s);
    EXPECT_EQ(s.getSystemStage(), SimTK::Stage::Model);  // caller's state untouched
    w.system.realize(s, SimTK::Stage::Position);
    EXPECT_EQ(early, r->render(w.system, s));
    EXPECT_GT(findPixels(early, isRed).meanX, W / 2 + 5);
}

TEST(OffscreenRenderer, NonFinitePlacementIsSkippedWithOneWarning) {
    World w;
    SimTK::Body::Rigid body(SimTK::MassProperties(1, SimTK::Vec3(0), SimTK::Inertia(1)));
    body.addDecoration(SimTK::Transform(),
                       SimTK::DecorativeBrick(SimTK::Vec3(0.2)).setColor(SimTK::Red));
    SimTK::MobilizedBody::Slider slider(w.matter.Ground(), SimTK::Transform(), body,
                                        SimTK::Transform());
    w.matter.Ground().addBodyDecoration(SimTK::Vec3(0, 1, 0),
                                        SimTK::DecorativeSphere(0.2).setColor(SimTK::Blue));
    SimTK::State s = w.system.realizeTopology();
    slider.setQ(s, SimTK::NaN);
    w.system.realize(s, SimTK::Stage::Position);
    std::vector<std::string> messages;
    auto r = makeRenderer();
    r->setWarningSink([&](const std::string& m) { messages.push_back(m); });
    r->setCamera(Camera::front().setAutoFit(false).setDistance(4));
    Image img = r->render(w.system, s);
    img = r->render(w.system, s);
    ASSERT_EQ(messages.size(), 1u);
    EXPECT_NE(messages[0].find("not finite"), std::string::npos) << messages[0];
    EXPECT_EQ(findPixels(img, isRed).count, 0);
    EXPECT_GT(findPixels(img, isBlue).count, 20);
}

TEST(OffscreenRenderer, SeveralRenderersInOneThreadDoNotDisturbEachOther) {
    const std::vector<SimTK::DecorativeGeometry> scene = {
        SimTK::DecorativeSphere(0.3).setColor(SimTK::Red),
        SimTK::DecorativeBrick(SimTK::Vec3(0.2)).setTransform(SimTK::Vec3(0.5, 0, 0))};
    OffscreenRenderer small(80, 60, 2), big(W, H, 3);
    const Image s1 = small.renderScene(scene, {});
    const Image b1 = big.renderScene(scene, {});
    const Image s2 = small.renderScene(scene, {});
    big.setImageSize(100, 50);
    const Image b2 = big.renderScene(scene, {});
    big.setImageSize(W, H);
    const Image b3 = big.renderScene(scene, {});
    EXPECT_EQ(s1, s2);
    EXPECT_EQ(b1, b3);
    EXPECT_EQ(b2.width, 100);
    EXPECT_EQ(b2.height, 50);
    EXPECT_GT(findPixels(b2, isRed).count, 50);
}

TEST(OffscreenRenderer, BadArgumentsAreRefusedWithClearMessages) {
    auto expectThrow = [](auto&& f, const std::string& fragment) {
        try {
            f();
            ADD_FAILURE() << "expected an exception mentioning '" << fragment << "'";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
        }
    };
    expectThrow([] { OffscreenRenderer(0, 10); }, "0 x 10");
    expectThrow([] { OffscreenRenderer(10, 9000); }, "[1, 8192]");
    expectThrow([] { OffscreenRenderer(10, 10, 5); }, "antialiasing factor 5");
    expectThrow([] { OffscreenRenderer(10, 10, 2, SimTK::Vec3(1.5, 0, 0)); }, "1.5");
    expectThrow([] { OffscreenRenderer(6000, 100, 3); }, "18000");
    expectThrow([] { Camera::lookAt({0, 0, 1}, {0, 0, 0}, {0, 1, 0}, 4.0); }, "field of view 4");
    expectThrow([] { Camera::lookAt({0, 0, 0}, {0, 0, 0}, {0, 1, 0}, 1.0); }, "distinct");
    expectThrow([] { Camera::front().setFitMargin(0.5); }, "margin 0.5");
    OffscreenRenderer r(W, H, 1);
    ShadedSurface bad;
    bad.vertices_G = {SimTK::Vec3(0), SimTK::Vec3(1, 0, 0), SimTK::Vec3(0, 1, 0)};
    bad.triangles = {{0, 1, 3}};
    expectThrow([&] { r.renderScene({}, {bad}); }, "vertex index 3");
    GroundGrid g;
    g.opacity = 0;
    expectThrow([&] { r.setGroundGrid(g); }, "opacity 0");
    ScalarColoring c;
    c.range = ScalarColoring::Range::Fixed;
    c.fixedMin = 1;
    c.fixedMax = 1;
    expectThrow([&] { r.setScalarColoring(c); }, "min < max");
}

// Extent of the dark (caption) pixels in the rectangle [x0, x1) x [y0, y1).
Blob darkPixels(const Image& img, int x0, int y0, int x1, int y1) {
    Blob b;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            const Px p = img.getPixel(x, y);
            if (p[0] + p[1] + p[2] > 300) continue;
            ++b.count;
            b.minX = std::min(b.minX, x);
            b.maxX = std::max(b.maxX, x);
            b.minY = std::min(b.minY, y);
            b.maxY = std::max(b.maxY, y);
        }
    return b;
}

TEST(OffscreenRenderer, CaptionGrowsWithTheImageAndStaysLegibleInAContactSheet) {
    // Capitals and digits: a glyph is the font's full 7 rows.
    const std::string caption = "MODE 1: 12.34 HZ";
    std::vector<std::string> paths;
    for (const auto& size : std::vector<std::array<int, 2>>{{160, 120}, {480, 360}, {1280, 960}}) {
        const int w = size[0], h = size[1];
        OffscreenRenderer r(w, h, 2);
        GroundGrid g;
        g.show = false;
        r.setGroundGrid(g);
        r.setCaption(caption);
        const Image img = r.renderScene({}, {});
        const Blob text = darkPixels(img, 0, 0, w, h / 4);
        ASSERT_GT(text.count, 0) << w;
        const int glyphHeight = text.maxY - text.minY + 1;
        EXPECT_GE(glyphHeight, 0.035 * h) << w << " x " << h;
        EXPECT_LE(glyphHeight, 0.06 * h) << w << " x " << h;
        EXPECT_LT(text.maxX, w) << w;
        if (w == 480) {
            paths.push_back(tempPath("caption-a.png"));
            img.writePng(paths.back());
            paths.push_back(tempPath("caption-b.png"));
            img.writePng(paths.back());
        }
    }
    // The mode-shape sheet's layout (flexfold render-modes): 480 x 360
    // images as 240 px thumbnails, two columns; the caption keeps its share.
    const Image sheet = flexfold::makeContactSheet(paths, 2, 240, tempPath("caption-sheet.png"));
    const Blob text = darkPixels(sheet, 4, 4, 4 + 240, 4 + 180 / 4);
    ASSERT_GT(text.count, 0);
    EXPECT_GE(text.maxY - text.minY + 1, 0.035 * 180);

    // A caption longer than the image is wide shrinks to fit (down to one
    // pixel per font pixel).
    OffscreenRenderer r(320, 240, 2);
    GroundGrid g;
    g.show = false;
    r.setGroundGrid(g);
    r.setCaption("fold-0-40-0  nonlinear  t = 1.25 s  x 10");  // 40 glyphs
    const Image img = r.renderScene({}, {});
    const Blob text2 = darkPixels(img, 0, 0, 320, 60);
    ASSERT_GT(text2.count, 0);
    EXPECT_LT(text2.maxX, 320 - 2);
    EXPECT_GE(text2.maxY - text2.minY + 1, 7);
}

}  // namespace
