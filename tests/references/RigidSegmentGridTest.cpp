// RigidSegmentGrid, the rigid-segment model of a plate: its
// frequencies converge to the plate's Ritz frequencies (bending, torsion and
// chordwise modes; an independent formulation) at a measured rate; its
// coupling force is the gradient of its energy (energy conservation of a
// large free vibration); one strip is the beam chain; bad input is refused.
// Measured values: docs/reference-models.md, section 2.4.
#include "flexfold/element/PlateModel.h"
#include "flexfold/references/RigidSegmentGrid.h"
#include "flexfold/references/RigidSegmentPlate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

namespace {

using namespace SimTK;
using flexfold::PlateModel;
using flexfold::RigidSegmentGrid;
using flexfold::RigidSegmentGridPlate;
using testing::HasSubstr;

// A 1 m x 0.5 m aluminium plate, 2 mm thick, with the given Poisson ratio.
std::shared_ptr<const PlateModel> aluminiumPlate(double nu, int spanwise = 10, int chordwise = 8) {
    flexfold::Material m;
    m.youngsModulus_Pa = 70e9;
    m.poissonRatio = nu;
    m.thickness_m = 0.002;
    m.density_kg_m3 = 2700;
    flexfold::PlateModelOptions o;
    o.spanwiseFunctions = spanwise;
    o.chordwiseFunctions = chordwise;
    return std::make_shared<PlateModel>(flexfold::Planform::rectangle(1.0, 0.5), m, o);
}

struct Grid {
    MultibodySystem sys;
    SimbodyMatterSubsystem matter{sys};
    GeneralForceSubsystem forces{sys};
    std::unique_ptr<RigidSegmentGrid> grid;
    State s;
    Grid(const RigidSegmentGridPlate& p, int nx, int ny) {
        MobilizedBody::Weld base(matter.Ground(),
                                 Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
        grid = std::make_unique<RigidSegmentGrid>(forces, base, p, nx, ny);
        s = sys.realizeTopology();
        sys.realize(s, Stage::Position);
    }
};

double logSlope(const std::vector<double>& x, const std::vector<double>& y) {
    double mx = 0, my = 0;
    const double n = double(x.size());
    for (size_t i = 0; i < x.size(); ++i) {
        mx += std::log(x[i]) / n;
        my += std::log(y[i]) / n;
    }
    double sxy = 0, sxx = 0;
    for (size_t i = 0; i < x.size(); ++i) {
        sxy += (std::log(x[i]) - mx) * (std::log(y[i]) - my);
        sxx += (std::log(x[i]) - mx) * (std::log(x[i]) - mx);
    }
    return sxy / sxx;
}

TEST(RigidSegmentGrid, FrequenciesConvergeToTheRitzValues) {
    // The 2:1 plate's first five modes: bending 1, torsion 1, bending 2,
    // torsion 2, bending 3 (ν = 0) on square cells, n_x = 2 n_y. Reference:
    // the Ritz frequencies (10 x 8 polynomials, converged to 2e-4). With
    // ν = 0 the bending modes converge at second order, the torsion modes at
    // 1.5-1.8 (the free-edge twist field); with ν = 0.3 the first mode at
    // first order (the Poisson coupling of the edge strips).
    for (double nu : {0.0, 0.3}) {
        auto plate = aluminiumPlate(nu);
        const RigidSegmentGridPlate gp = RigidSegmentGridPlate::fromPlateModel(*plate);
        EXPECT_NEAR(gp.flexuralRigidity_N_m, plate->getMaterial().flexuralRigidity(), 1e-9);
        std::vector<double> hs;
        const int nm = 5;
        std::vector<std::vector<double>> err(nm);
        for (int ny : {3, 6, 12}) {
            Grid g(gp, 2 * ny, ny);
            const std::vector<double> w = g.grid->calcClampedFrequencies_rad_s(g.s);
            ASSERT_EQ(int(w.size()), 2 * ny * ny);
            hs.push_back(1.0 / ny);
            for (int k = 0; k < nm; ++k) {
                const double ritz = plate->getNaturalFrequency_rad_s(k);
                err[k].push_back(std::abs(w[k] - ritz) / ritz);
                EXPECT_GT(w[k], ritz * (1 - 2e-4))
                    << "the grid is stiffer than the plate, nu " << nu;
                std::printf(
                    "[ measured ] nu %.1f grid %2d x %2d mode %d: %.6f rad/s, Ritz %.6f (%.3e)\n",
                    nu, 2 * ny, ny, k + 1, w[k], ritz, err[k].back());
            }
        }
        for (int k = 0; k < nm; ++k) {
            const double slope = logSlope(hs, err[k]);
            std::printf("[ measured ] nu %.1f mode %d: observed order %.3f\n", nu, k + 1, slope);
            if (nu == 0 && k % 2 == 0)
                EXPECT_NEAR(slope, 2, 0.15) << "bending mode " << k + 1;
            else
                EXPECT_GT(slope, 0.95) << "mode " << k + 1 << ", nu " << nu;
            EXPECT_LT(err[k].back(), 0.02) << "24 x 12 grid, mode " << k + 1;
        }
    }
}

TEST(RigidSegmentGrid, OneStripIsTheBeamChain) {
    // n_y = 1: no coupling force; the chain of a strip of width c and
    // EI = D c (ν = 0 so that the plate is the beam).
    auto plate = aluminiumPlate(0.0);
    const RigidSegmentGridPlate gp = RigidSegmentGridPlate::fromPlateModel(*plate);
    Grid g(gp, 16, 1);
    MultibodySystem sys;
    SimbodyMatterSubsystem matter(sys);
    GeneralForceSubsystem forces(sys);
    MobilizedBody::Weld base(matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
    flexfold::RigidSegmentBeam beam;
    beam.length_m = 1;
    beam.chord_m = 0.5;
    beam.bendingStiffness_N_m2 = gp.flexuralRigidity_N_m * 0.5;
    beam.massPerLength_kg_m = gp.arealDensity_kg_m2 * 0.5;
    const flexfold::RigidSegmentPlate chain(forces, base, beam, 16);
    State s = sys.realizeTopology();
    sys.realize(s, Stage::Position);
    const std::vector<double> a = g.grid->calcClampedFrequencies_rad_s(g.s),
                              b = chain.calcClampedFrequencies_rad_s(s);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], 1e-6 * b[k]);
    EXPECT_EQ(g.grid->getTwistStiffness(1), 0);
}

TEST(RigidSegmentGrid, LargeFreeVibrationConservesEnergy) {
    // Twisted and bent to 10% of the span, released: the coupling force must
    // be the gradient of the potential energy it reports (nonlinear regime).
    auto plate = aluminiumPlate(0.3);
    Grid g(RigidSegmentGridPlate::fromPlateModel(*plate), 8, 4);
    for (int i = 0; i < 4; ++i) {
        std::vector<double> beta(8, 0.0);
        beta[0] = 0.05 + 0.04 * (i - 1.5);
        beta[3] = -0.03 * (i - 1.5) * (i - 1.5);
        g.grid->getStrip(i).setJointAngles(g.s, beta);
    }
    g.sys.realize(g.s, Stage::Dynamics);
    const double E0 = g.sys.calcEnergy(g.s), V0 = g.grid->calcStrainEnergy(g.s);
    EXPECT_GT(V0, 0);
    EXPECT_NEAR(g.sys.calcPotentialEnergy(g.s), V0, 1e-12 * V0) << "the strain energy is all of V";
    RungeKuttaMersonIntegrator integ(g.sys);
    integ.setAccuracy(1e-8);
    integ.initialize(g.s);
    double maxTip = 0, drift = 0;
    while (integ.getTime() < 0.1) {
        integ.stepTo(0.1);
        const State& st = integ.getState();
        drift = std::max(drift, std::abs(g.sys.calcEnergy(st) - E0));
        maxTip = std::max(maxTip, std::abs(g.grid->calcDeflection(st, 1.0, 0.5)));
    }
    EXPECT_GT(maxTip, 0.04);
    EXPECT_LT(drift, 1e-6 * V0);
    std::printf(
        "[ measured ] energy drift %.3g J of V0 = %.4g J over 0.1 s; max |w| at the tip corner "
        "%.3f m\n",
        drift, V0, maxTip);
}

TEST(RigidSegmentGrid, RefusesBadInput) {
    MultibodySystem sys;
    SimbodyMatterSubsystem matter(sys);
    GeneralForceSubsystem forces(sys);
    MobilizedBody::Weld base(matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
    RigidSegmentGridPlate p;
    EXPECT_THAT([&] { RigidSegmentGrid(forces, base, p, 0, 2); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("numSpanwise = 0")));
    EXPECT_THAT([&] { RigidSegmentGrid(forces, base, p, 4, 257); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("numChordwise = 257")));
    p.poissonRatio = 0.5;
    EXPECT_THAT([&] { RigidSegmentGrid(forces, base, p, 4, 2); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("poissonRatio = 0.5")));
    p = RigidSegmentGridPlate();
    p.flexuralRigidity_N_m = 0;
    EXPECT_THAT(
        [&] { RigidSegmentGrid(forces, base, p, 4, 2); },
        testing::ThrowsMessage<std::invalid_argument>(HasSubstr("flexuralRigidity_N_m = 0")));
    flexfold::Material mat;
    const PlateModel tapered(flexfold::Planform::fromTipChord(1, 0.2, 0.1, 0.3), mat);
    EXPECT_THAT([&] { RigidSegmentGridPlate::fromPlateModel(tapered); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("rectangle")));
    const RigidSegmentGrid grid(forces, base, RigidSegmentGridPlate(), 4, 3);
    State s = sys.realizeTopology();
    sys.realize(s, Stage::Position);
    EXPECT_THAT(
        [&] { grid.calcDeflection(s, 0.5, 0.6); },
        testing::ThrowsMessage<std::invalid_argument>(HasSubstr("y = 0.6 m is outside the plate")));
    EXPECT_THAT([&] { grid.getStrip(3); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("strip 3")));
    EXPECT_THAT([&] { grid.getTwistStiffness(5); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("segment 5")));
    grid.getStrip(1).setJointAngles(s, {0.1, 0, 0, 0});
    sys.realize(s, Stage::Position);
    EXPECT_THAT([&] { grid.calcClampedFrequencies_rad_s(s); },
                testing::ThrowsMessage<std::invalid_argument>(HasSubstr("must be zero")));
}

}  // namespace
