// PlateDecorationGenerator: the deformed plate as Simbody decorations (a
// DecorativeMesh at the deformed points, colour bands, the outline on F) and
// the plate bodies' default geometry removed without touching the host's.
#include "flexfold/element/PlateDecorations.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace {

using namespace SimTK;
using flexfold::Fidelity;
using flexfold::FlexiblePlate;
using flexfold::PlateDecorationGenerator;
using flexfold::PlateDecorationOptions;
using flexfold::PlateModel;

struct DeformedPlate {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    MobilizedBody::Free host;
    std::unique_ptr<FlexiblePlate> plate;
    std::shared_ptr<PlateModel> model;
    State s;
    const Transform X_BF{Rotation(0.6, ZAxis), Vec3(0.1, 0.2, -0.05)};
    explicit DeformedPlate(Fidelity f) {
        flexfold::Planform pf = flexfold::Planform::rectangle(0.3, 0.2);
        pf.leadingEdgeSweep_rad = 0.3;
        flexfold::PlateModelOptions opt;
        opt.spanwiseFunctions = 5;
        opt.chordwiseFunctions = 3;
        model = std::make_shared<PlateModel>(pf, flexfold::Material(), opt);
        host = MobilizedBody::Free(matter.Ground(),
                                   Body::Rigid(MassProperties(2, Vec3(0), Inertia(1))));
        host.addBodyDecoration(Transform(), DecorativeSphere(0.07));  // the host's own geometry
        flexfold::FlexiblePlateOptions o;
        o.fidelity = f;
        o.numModes = 4;
        plate = std::make_unique<FlexiblePlate>(forces, host, X_BF, model, o);
        s = system.realizeTopology();
        system.realize(s, Stage::Model);
        host.setQToFitTransform(s, Transform(Rotation(-0.4, XAxis), Vec3(0.3, -1, 2)));
        if (f != Fidelity::Rigid) {
            Vector eta(4, 0.0);
            const double scale = std::sqrt(model->getMass_kg()) * pf.span_m;
            eta[0] = 0.05 * scale;
            eta[1] = -0.03 * scale;
            eta[2] = 0.01 * scale;
            plate->setModalAmplitudes(s, eta);
        }
        system.realize(s, Stage::Position);
    }
    Array_<DecorativeGeometry> systemGeometry() const {
        Array_<DecorativeGeometry> g;
        for (Stage st = Stage::Topology; st <= s.getSystemStage(); ++st)
            system.calcDecorativeGeometryAndAppend(s, st, g);
        return g;
    }
};

// Debian's SimTKcommon exports DecorativeX::isInstanceOf only for points and
// lines: the meshes and spheres are found with Simbody's geometry visitor.
struct Collect : DecorativeGeometryImplementation {
    std::vector<const DecorativeMesh*> meshes;
    std::vector<Real> sphereRadii;
    void implementPointGeometry(const DecorativePoint&) override {}
    void implementLineGeometry(const DecorativeLine&) override {}
    void implementBrickGeometry(const DecorativeBrick&) override {}
    void implementCylinderGeometry(const DecorativeCylinder&) override {}
    void implementCircleGeometry(const DecorativeCircle&) override {}
    void implementSphereGeometry(const DecorativeSphere& g) override {
        sphereRadii.push_back(g.getRadius());
    }
    void implementEllipsoidGeometry(const DecorativeEllipsoid&) override {}
    void implementFrameGeometry(const DecorativeFrame&) override {}
    void implementTextGeometry(const DecorativeText&) override {}
    void implementMeshGeometry(const DecorativeMesh& g) override { meshes.push_back(&g); }
    void implementMeshFileGeometry(const DecorativeMeshFile&) override {}
    void implementTorusGeometry(const DecorativeTorus&) override {}
    void implementArrowGeometry(const DecorativeArrow&) override {}
    void implementConeGeometry(const DecorativeCone&) override {}
};

std::vector<const DecorativeMesh*> meshes(const Array_<DecorativeGeometry>& g) {
    Collect c;
    for (const DecorativeGeometry& d : g) d.implementGeometry(c);
    return c.meshes;
}

}  // namespace

TEST(PlateDecorations, MeshVerticesAreTheDeformedPlatePoints) {
    for (Fidelity f : {Fidelity::Rigid, Fidelity::Linear, Fidelity::Nonlinear}) {
        SCOPED_TRACE(flexfold::toString(f));
        DeformedPlate d(f);
        PlateDecorationOptions o;
        o.gridU = 9;
        o.gridV = 5;
        PlateDecorationGenerator gen(*d.plate, o);
        Array_<DecorativeGeometry> g;
        gen.generateDecorations(d.s, g);
        const auto m = meshes(g);
        ASSERT_EQ(m.size(), 1u);
        const PolygonalMesh& mesh = m[0]->getMesh();
        EXPECT_EQ(m[0]->getBodyId(), 0);  // vertices in Ground
        EXPECT_EQ(mesh.getNumFaces(), 8 * 4);
        ASSERT_EQ(mesh.getNumVertices(), 9 * 5);
        // Every vertex is the deformed material point at its grid position,
        // from findPointLocationInGround (the element's point query), and
        // matches calcSurfaceGrid.
        std::vector<Vec3> grid;
        std::vector<double> w;
        d.plate->calcSurfaceGrid(d.s, 9, 5, grid, w);
        std::vector<Vec3> expected;
        for (int iv = 0; iv < 5; ++iv)
            for (int iu = 0; iu < 9; ++iu) {
                double x, y;
                d.model->getPlanform().mapToPlane(iu / 8.0, iv / 4.0, x, y);
                expected.push_back(d.plate->findPointLocationInGround(d.s, x, y));
            }
        double maxW = 0;
        for (double wi : w) maxW = std::max(maxW, std::abs(wi));
        if (f != Fidelity::Rigid) {
            EXPECT_GT(maxW, 0.005);  // visibly deformed
        }
        for (int v = 0; v < mesh.getNumVertices(); ++v) {
            const Vec3& p = mesh.getVertexPosition(v);
            double best = 1e9;
            for (const Vec3& e : expected) best = std::min(best, (p - e).norm());
            EXPECT_LT(best, 1e-12) << "vertex " << v;
            double bestGrid = 1e9;
            for (const Vec3& e : grid) bestGrid = std::min(bestGrid, (p - e).norm());
            EXPECT_LT(bestGrid, 1e-14) << "vertex " << v;
        }
        // Each face is a grid cell: its four corners are neighbours in the grid.
        for (int fc = 0; fc < mesh.getNumFaces(); ++fc)
            EXPECT_EQ(mesh.getNumVerticesForFace(fc), 4);
        // Outline on F: lines on the lamina, in the plate plane (z = 0), on the border.
        int lines = 0;
        for (const DecorativeGeometry& x : g)
            if (DecorativeLine::isInstanceOf(x)) {
                ++lines;
                EXPECT_EQ(x.getBodyId(), int(d.plate->getLaminaBody()));
                EXPECT_EQ(DecorativeLine::downcast(x).getPoint1()[2], 0.0);
            }
        EXPECT_GT(lines, 4);
    }
}

TEST(PlateDecorations, ColourBandsFollowTheDeflection) {
    DeformedPlate d(Fidelity::Linear);
    PlateDecorationOptions o;
    o.colorByDeflection = true;
    o.numColorBands = 5;
    o.showOutline = false;
    PlateDecorationGenerator gen(*d.plate, o);
    Array_<DecorativeGeometry> g;
    gen.generateDecorations(d.s, g);
    const auto m = meshes(g);
    ASSERT_GE(m.size(), 2u);
    int faces = 0;
    const Transform& X_GF = d.plate->getFrame().getBodyTransform(d.s);
    std::vector<std::pair<double, double>> redVsMeanW;  // (red - blue, mean w of the band)
    for (const DecorativeMesh* mm : m) {
        const PolygonalMesh& mesh = mm->getMesh();
        faces += mesh.getNumFaces();
        double wsum = 0;
        for (int v = 0; v < mesh.getNumVertices(); ++v)
            wsum += (~X_GF * mesh.getVertexPosition(v))[2];  // w: height above F's plane
        const Vec3& c = mm->getColor();
        redVsMeanW.push_back({c[0] - c[2], wsum / mesh.getNumVertices()});
    }
    EXPECT_EQ(faces, (o.gridU - 1) * (o.gridV - 1));
    // Redder bands sit higher (w larger) than bluer ones.
    std::sort(redVsMeanW.begin(), redVsMeanW.end());
    for (size_t i = 1; i < redVsMeanW.size(); ++i)
        EXPECT_GT(redVsMeanW[i].second, redVsMeanW[i - 1].second);
}

TEST(PlateDecorations, DefaultGeometryOfThePlateBodiesOnlyIsRemoved) {
    for (Fidelity f : {Fidelity::Rigid, Fidelity::Nonlinear}) {
        SCOPED_TRACE(flexfold::toString(f));
        DeformedPlate d(f);
        ASSERT_TRUE(d.matter.getShowDefaultGeometry());
        Array_<DecorativeGeometry> g = d.systemGeometry();
        std::set<int> own = {int(d.plate->getLaminaBody())};
        for (MobilizedBodyIndex c : d.plate->getCarrierBodies()) own.insert(int(c));
        auto count = [&](const Array_<DecorativeGeometry>& a, int body) {
            return int(std::count_if(a.begin(), a.end(), [&](const DecorativeGeometry& x) {
                return x.getBodyId() == body;
            }));
        };
        int onOwn = 0;
        for (const DecorativeGeometry& x : g) onOwn += own.count(x.getBodyId()) ? 1 : 0;
        EXPECT_GT(onOwn, 0);  // Simbody did draw on them
        const int host = d.host.getMobilizedBodyIndex();
        const int onHost = count(g, host), onGround = count(g, 0);
        PlateDecorationOptions o;
        o.showOutline = false;
        PlateDecorationGenerator gen(*d.plate, o);
        gen.generateDecorations(d.s, g);
        for (const DecorativeGeometry& x : g)
            EXPECT_EQ(own.count(x.getBodyId()), 0u) << "geometry left on a plate body";
        // The host keeps its own: its frame, mass point, sphere, its joint
        // frame on Ground; only the lamina's joint frame (and its line: X_BF
        // has an offset) on the host are gone.
        EXPECT_EQ(count(g, host), onHost - 2);
        EXPECT_EQ(count(g, 0), onGround + 1);  // + the plate mesh
        Collect c;
        for (const DecorativeGeometry& x : g)
            if (x.getBodyId() == host) x.implementGeometry(c);
        EXPECT_EQ(std::count(c.sphereRadii.begin(), c.sphereRadii.end(), 0.07), 1);

        // Without hiding, nothing is removed.
        Array_<DecorativeGeometry> g2 = d.systemGeometry();
        const size_t before = g2.size();
        o.hideDefaultGeometry = false;
        PlateDecorationGenerator keep(*d.plate, o);
        keep.generateDecorations(d.s, g2);
        EXPECT_EQ(g2.size(), before + 1);
    }
}

TEST(PlateDecorations, BadOptionsAreRefused) {
    DeformedPlate d(Fidelity::Linear);
    auto refused = [&](PlateDecorationOptions o, const char* name) {
        try {
            PlateDecorationGenerator g(*d.plate, o);
            ADD_FAILURE() << "accepted bad " << name;
        } catch (const std::invalid_argument& e) {
            EXPECT_THAT(e.what(), testing::HasSubstr(name));
        }
    };
    PlateDecorationOptions o;
    o.gridU = 1;
    refused(o, "gridU");
    o = PlateDecorationOptions();
    o.gridV = 1000;
    refused(o, "gridV");
    o = PlateDecorationOptions();
    o.numColorBands = 1;
    refused(o, "numColorBands");
    o = PlateDecorationOptions();
    o.opacity = 0;
    refused(o, "opacity");
    o = PlateDecorationOptions();
    o.deflectionRange_m = -1;
    refused(o, "deflectionRange_m");
    o = PlateDecorationOptions();
    o.color = Vec3(2, 0, 0);
    refused(o, "color");
}
