// FlexiblePlate's own energies and mass properties: the kinetic energy
// against the System's and a direct quadrature of the continuum, the
// undeformed mass properties against closed forms and a point-mass
// quadrature in the plate frame and on the host body.
#include "flexfold/element/FlexiblePlate.h"
#include "support/TestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace flexfold_test {
using namespace SimTK;
using flexfold::Fidelity;
using flexfold::FlexiblePlate;
using flexfold::FlexiblePlateOptions;
using flexfold::Material;
using flexfold::Planform;
using flexfold::PlateModel;
using flexfold::PlateModelOptions;
using testing::HasSubstr;

namespace {

std::shared_ptr<const PlateModel> trapezoid(double span, double chord, double le, double te) {
    Planform pf = Planform::rectangle(span, chord);
    pf.leadingEdgeSweep_rad = le;
    pf.trailingEdgeSweep_rad = te;
    PlateModelOptions o;
    o.spanwiseFunctions = 5;
    o.chordwiseFunctions = 3;
    return std::make_shared<PlateModel>(pf, Material(), o);
}

// Quadrature points of the planform in F: (x, y) and the mass dm (the
// test's own Gauss-Legendre rule, exact for the polynomial integrands).
struct MassPoint {
    double x, y, dm;
};
std::vector<MassPoint> massPoints(const PlateModel& pm, int order = 12) {
    const Planform& pf = pm.getPlanform();
    const double m = pm.getMaterial().arealDensity();
    std::vector<double> g, w;
    flexfold::test::gaussLegendre01(order, g, w);
    std::vector<MassPoint> pts;
    for (size_t a = 0; a < g.size(); ++a)
        for (size_t b = 0; b < g.size(); ++b) {
            const double x = g[a] * pf.span_m, yle = x * std::tan(pf.leadingEdgeSweep_rad);
            const double c = pf.rootChord_m + x * (std::tan(pf.trailingEdgeSweep_rad) -
                                                   std::tan(pf.leadingEdgeSweep_rad));
            pts.push_back({x, yle + g[b] * c, m * w[a] * w[b] * pf.span_m * c});
        }
    return pts;
}

// Mass, first moment and inertia about the origin of the points placed by X.
void pointMassProperties(const std::vector<MassPoint>& pts, const Transform& X, double& M,
                         Vec3& first, Mat33& I) {
    M = 0;
    first = Vec3(0);
    I = Mat33(0);
    for (const MassPoint& p : pts) {
        const Vec3 r = X * Vec3(p.x, p.y, 0);
        M += p.dm;
        first += p.dm * r;
        I += p.dm * (dot(r, r) * Mat33(1) - r * ~r);
    }
}

double maxDiff(const Mat33& a, const Mat33& b) {
    double e = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) e = std::max(e, std::abs(a(i, j) - b(i, j)));
    return e;
}

}  // namespace

TEST(FlexiblePlateEnergy, MassPropertiesOfARectangleAreTheClosedForms) {
    const double a = 0.3, c = 0.8;
    auto model = trapezoid(a, c, 0, 0);
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Weld base(matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
    FlexiblePlate plate(forces, base, model, FlexiblePlateOptions());
    const MassProperties mp = plate.getMassPropertiesInFrame();
    const double M = model->getMaterial().arealDensity() * a * c;
    const Mat33 I = mp.calcInertia().toMat33();
    std::printf("rectangle %.1f x %.1f m: mass %.12g kg (closed form %.12g), centre (%.6g, %.6g), "
                "I_xx %.9g, I_yy %.9g, I_zz %.9g, I_xy %.9g kg m^2\n",
                a, c, mp.getMass(), M, mp.getMassCenter()[0], mp.getMassCenter()[1], I(0, 0),
                I(1, 1), I(2, 2), I(0, 1));
    EXPECT_NEAR(mp.getMass() / M, 1, 1e-14);
    EXPECT_NEAR(mp.getMassCenter()[0], a / 2, 1e-14);
    EXPECT_NEAR(mp.getMassCenter()[1], c / 2, 1e-14);
    EXPECT_NEAR(mp.getMassCenter()[2], 0, 1e-15);
    EXPECT_NEAR(I(0, 0) / (M * c * c / 3), 1, 1e-13);
    EXPECT_NEAR(I(1, 1) / (M * a * a / 3), 1, 1e-13);
    EXPECT_NEAR(I(2, 2) / (M * (a * a + c * c) / 3), 1, 1e-13);
    EXPECT_NEAR(I(0, 1) / (-M * a * c / 4), 1, 1e-13);
    EXPECT_NEAR(I(0, 2), 0, 1e-15);
    EXPECT_NEAR(I(1, 2), 0, 1e-15);
}

TEST(FlexiblePlateEnergy, MassPropertiesOfATrapezoidInFAndOnTheHostBody) {
    // Swept trapezoid (27° / −4°) placed on B at a turned and shifted X_BF:
    // both against point masses placed by the test (in F, and moved to B).
    auto model = trapezoid(0.2, 0.5, 27 * Pi / 180, -4 * Pi / 180);
    const Transform X_BF(Rotation(BodyRotationSequence, 0.4, XAxis, -0.7, YAxis, 1.1, ZAxis),
                         Vec3(0.1, -0.3, 0.25));
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Weld base(matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
    FlexiblePlateOptions o;
    o.fidelity = Fidelity::Linear;
    FlexiblePlate plate(forces, base, X_BF, model, o);
    const auto pts = massPoints(*model);
    for (bool onBody : {false, true}) {
        double M;
        Vec3 first;
        Mat33 I;
        pointMassProperties(pts, onBody ? X_BF : Transform(), M, first, I);
        const MassProperties mp =
            onBody ? plate.getMassPropertiesOnBody() : plate.getMassPropertiesInFrame();
        const double dI = maxDiff(mp.calcInertia().toMat33(), I);
        std::printf("trapezoid %s: mass %.12g kg (quadrature %.12g), centre error %.2e m, "
                    "inertia error %.2e of %.4g kg m^2\n",
                    onBody ? "on B" : "in F", mp.getMass(), M,
                    (mp.getMassCenter() - first / M).norm(), dI, I.norm());
        EXPECT_NEAR(mp.getMass() / M, 1, 1e-13);
        EXPECT_LT((mp.getMassCenter() - first / M).norm(), 1e-14);
        EXPECT_LT(dI, 1e-13 * I.norm());
    }
}

namespace {
// Continuum kinetic energy ½ ∫ m |v + ω × r + U̇ + ẇ e_z|² dA, all in F,
// r = (x + U_x, y + U_y, w); the foreshortening U = −½ ηᵢηⱼ (H1ᵢⱼ, H2ᵢⱼ)
// only when `foreshortening`.
double continuumKineticEnergy(const PlateModel& pm, const Vec3& v, const Vec3& w, const Vector& eta,
                              const Vector& etad, bool foreshortening) {
    const int n = eta.size();
    std::vector<double> H1(size_t(n * n)), H2(size_t(n * n));
    double T = 0;
    for (const MassPoint& p : massPoints(pm, 16)) {
        double wz = 0, wzd = 0, ux = 0, uy = 0, uxd = 0, uyd = 0;
        for (int i = 0; i < n; ++i) {
            const double phi = pm.evalMode(i, p.x, p.y).w;
            wz += phi * eta[i];
            wzd += phi * etad[i];
        }
        if (foreshortening && n > 0) {
            pm.evalH(n, p.x, p.y, H1.data(), H2.data());
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    const double h1 = H1[size_t(i * n + j)], h2 = H2[size_t(i * n + j)];
                    ux -= 0.5 * eta[i] * eta[j] * h1;
                    uy -= 0.5 * eta[i] * eta[j] * h2;
                    uxd -= etad[i] * eta[j] * h1;
                    uyd -= etad[i] * eta[j] * h2;
                }
        }
        const Vec3 V = v + w % Vec3(p.x + ux, p.y + uy, wz) + Vec3(uxd, uyd, wzd);
        T += 0.5 * p.dm * dot(V, V);
    }
    return T;
}
}  // namespace

TEST(FlexiblePlateEnergy, KineticEnergyIsTheSystemsAndTheContinuums) {
    auto model = trapezoid(0.2, 0.4, 27 * Pi / 180, -4 * Pi / 180);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> U(-1, 1);
    for (Fidelity fid : {Fidelity::Rigid, Fidelity::Linear, Fidelity::Nonlinear}) {
        for (double hostMass : {0.0, 3.0}) {
            MultibodySystem system;
            SimbodyMatterSubsystem matter(system);
            GeneralForceSubsystem forces(system);
            const Inertia Ih = hostMass > 0 ? Inertia(0.2, 0.3, 0.4) : Inertia(0);
            MobilizedBody::Free host(matter.Ground(), Transform(),
                                     Body::Rigid(MassProperties(hostMass, Vec3(0), Ih)),
                                     Transform());
            FlexiblePlateOptions o;
            o.fidelity = fid;
            o.numModes = 5;
            const Transform X_BF(Rotation(0.3, YAxis), Vec3(0.05, 0, 0.1));
            FlexiblePlate plate(forces, host, X_BF, model, o);
            State s = system.realizeTopology();
            system.realizeModel(s);
            host.setQToFitRotation(s, Rotation(BodyRotationSequence, U(rng), XAxis, U(rng), YAxis,
                                               U(rng), ZAxis));
            host.setUToFitAngularVelocity(s, Vec3(2 * U(rng), 2 * U(rng), 2 * U(rng)));
            host.setUToFitLinearVelocity(s, Vec3(U(rng), U(rng), U(rng)));
            const int n = plate.getNumModes();
            Vector eta(n), etad(n);
            for (int i = 0; i < n; ++i) {
                eta[i] = 0.0005 * U(rng) / (1 + i);
                etad[i] = 0.05 * U(rng) / (1 + i);
            }
            if (n > 0) {
                plate.setModalAmplitudes(s, eta);
                plate.setModalRates(s, etad);
            }
            system.realize(s, Stage::Velocity);
            const double Tplate = plate.calcKineticEnergy(s);
            // The host body's own energy: mass centre at its origin.
            const Vec3 w_G = host.getBodyAngularVelocity(s), v_G = host.getBodyOriginVelocity(s);
            const Vec3 w_B = ~host.getBodyRotation(s) * w_G;
            const double Thost = 0.5 * hostMass * dot(v_G, v_G) + 0.5 * dot(w_B, Ih * w_B);
            const double Tsys = system.calcKineticEnergy(s);
            const MobilizedBody& F = plate.getFrame();
            const Rotation& R_GF = F.getBodyRotation(s);
            const double Tcont =
                continuumKineticEnergy(*model, ~R_GF * F.getBodyOriginVelocity(s),
                                       ~R_GF * F.getBodyAngularVelocity(s), eta, etad,
                                       fid == Fidelity::Nonlinear);
            std::printf("%s, host %.0f kg: plate T %.12g J, System T - host T %.12g, continuum "
                        "%.12g (relative %.2e)\n",
                        flexfold::toString(fid), hostMass, Tplate, Tsys - Thost, Tcont,
                        Tplate / Tcont - 1);
            EXPECT_NEAR(Tplate / (Tsys - Thost), 1, 1e-12);
            // Exact in rigid and linear fidelity; the nonlinear mechanism is
            // exact to second order in η (its error is third order, about
            // 5e-7 and 5e-6 here, w ≈ 2 mm on a 0.2 m span).
            EXPECT_NEAR(Tplate / Tcont, 1, fid == Fidelity::Nonlinear ? 1e-5 : 1e-12);
        }
    }
}

TEST(FlexiblePlateEnergy, KineticEnergyNeedsVelocityStage) {
    auto model = trapezoid(0.2, 0.4, 0, 0);
    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    MobilizedBody::Pin host(matter.Ground(), Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))));
    FlexiblePlate plate(forces, host, model);
    State s = system.realizeTopology();
    system.realize(s, Stage::Position);
    EXPECT_THAT([&] { plate.calcKineticEnergy(s); },
                testing::ThrowsMessage<std::logic_error>(HasSubstr("not realized to Velocity")));
    State empty;
    EXPECT_THAT([&] { plate.calcKineticEnergy(empty); },
                testing::ThrowsMessage<std::logic_error>(HasSubstr("not realized to Model")));
}

}  // namespace flexfold_test
