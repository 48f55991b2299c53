// Rigid bodies carried by the plate (PlateModelOptions::carriedMasses): the
// Ritz model against the clamped-free Euler-Bernoulli beam with a tip mass
// and rotary inertia (its characteristic equation solved here), the Simbody
// element's mass properties, linearised frequencies and kinetic energy
// against direct sums, and the refusals.
#include "flexfold/element/EquivalentMechanism.h"
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/Linearization.h"
#include "flexfold/element/PlateModel.h"
#include "flexfold/references/CalculixDriver.h"
#include "flexfold/references/DirectModel.h"
#include "flexfold/references/RigidSegmentGrid.h"
#include "flexfold/references/RigidSegmentPlate.h"

#include "element/internal/Quadrature.h"
#include "support/TestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

// Using-declarations, not the SimTK using-directive: its operator templates
// would capture Eigen's expressions instantiated in this namespace.
using SimTK::Body;
using SimTK::GeneralForceSubsystem;
using SimTK::Inertia;
using SimTK::MassProperties;
using SimTK::Mat33;
using SimTK::MobilizedBody;
using SimTK::MultibodySystem;
using SimTK::Rotation;
using SimTK::SimbodyMatterSubsystem;
using SimTK::SpatialVec;
using SimTK::Stage;
using SimTK::State;
using SimTK::Transform;
using SimTK::Vec3;
using SimTK::Vector;
using flexfold::BasisKind;
using flexfold::CarriedMass;
using flexfold::Fidelity;
using flexfold::FlexiblePlate;
using flexfold::FlexiblePlateOptions;
using flexfold::Material;
using flexfold::ModalData;
using flexfold::Planform;
using flexfold::PlateModel;
using flexfold::PlateModelOptions;
using testing::HasSubstr;

Material material(double nu) {
    Material m;  // E = 10 GPa, rho = 1600, h = 2 mm
    m.poissonRatio = nu;
    return m;
}

CarriedMass carried(double x, double y, double m, std::array<double, 3> d,
                    std::array<double, 6> I) {
    CarriedMass c;
    c.x_m = x;
    c.y_m = y;
    c.mass_kg = m;
    c.centreOffset_m = d;
    c.inertia_kg_m2 = I;
    return c;
}

// ------------------------------------------------ beam with a tip body ----
// Clamped at x = 0, tip mass M_t and rotary inertia J_t (about the bending
// axis) at x = L. With W = A (cosh βx − cos βx) + B (sinh βx − sin βx) (the
// clamp), the tip conditions EI W''' = −ω² M_t W and EI W'' = ω² J_t W'
// (from the variation of ½∫EI w''² − ½∫ρA ẇ² − ½ M_t ẇ(L)² − ½ J_t ẇ'(L)²),
// with ω² = EI β⁴/ρA, s = βL, μ = M_t/(ρAL), j = J_t/(ρAL³), give
//   [(S − sn) + s μ (C − c)] A + [(C + c) + s μ (S − sn)] B = 0,
//   [(C + c) − s³ j (S + sn)] A + [(S + sn) − s³ j (C − c)] B = 0,
// C = cosh s, S = sinh s, c = cos s, sn = sin s; the determinant vanishes at
// the eigenvalues (μ = j = 0: 1 + cosh s cos s = 0). λ = s² = ω L² √(ρA/EI).
double tipBodyDeterminant(double s, double mu, double j) {
    const double C = std::cosh(s), S = std::sinh(s), c = std::cos(s), sn = std::sin(s);
    const double a11 = (S - sn) + s * mu * (C - c), a12 = (C + c) + s * mu * (S - sn);
    const double a21 = (C + c) - s * s * s * j * (S + sn), a22 = (S + sn) - s * s * s * j * (C - c);
    return (a11 * a22 - a12 * a21) / (C * C);  // scaled: the sign is what counts
}

std::vector<double> tipBodyBeamLambdas(double mu, double j, int count) {
    std::vector<double> lambdas;
    const double ds = 1e-3;
    double s0 = 0.05, f0 = tipBodyDeterminant(s0, mu, j);
    while (int(lambdas.size()) < count && s0 < 40) {
        const double s1 = s0 + ds, f1 = tipBodyDeterminant(s1, mu, j);
        if ((f0 < 0) != (f1 < 0)) {
            double lo = s0, hi = s1, flo = f0;
            for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
                const double mid = 0.5 * (lo + hi), fm = tipBodyDeterminant(mid, mu, j);
                if ((fm < 0) == (flo < 0)) {
                    lo = mid;
                    flo = fm;
                } else {
                    hi = mid;
                }
            }
            const double s = 0.5 * (lo + hi);
            lambdas.push_back(s * s);
        }
        s0 = s1;
        f0 = f1;
    }
    return lambdas;
}

TEST(CarriedMass, BeamCharacteristicEquationGivesTheKnownRoots) {
    // Without a tip body: 3.51602, 22.0345, 61.6972 (Blevins, Table 8-1).
    const auto bare = tipBodyBeamLambdas(0, 0, 3);
    ASSERT_EQ(bare.size(), 3u);
    EXPECT_NEAR(bare[0], 3.51602, 1e-5);
    EXPECT_NEAR(bare[1], 22.0345, 1e-4);
    EXPECT_NEAR(bare[2], 61.6972, 1e-4);
    // Tip mass ratio μ: Rayleigh's quotient with the static tip-load shape,
    // λ₁² ≤ 3/(μ + 33/140), an upper bound that tightens as μ grows.
    for (double mu : {0.5, 1.0, 2.0}) {
        const double lam = tipBodyBeamLambdas(mu, 0, 1).at(0);
        const double rayleigh = std::sqrt(3.0 / (mu + 33.0 / 140.0));
        std::printf("mu = %.1f: lambda_1 = %.6f, Rayleigh bound %.6f\n", mu, lam, rayleigh);
        EXPECT_LT(lam, rayleigh);
        EXPECT_GT(lam, 0.997 * rayleigh);
        // μ = 1: β₁L = 1.24792, the tabulated value (Laura, Pombo & Susemihl,
        // J. Sound Vib. 37 (1974); Blevins, Formulas for Natural Frequency
        // and Mode Shape, the cantilever with a tip mass).
        if (mu == 1.0) EXPECT_NEAR(std::sqrt(lam), 1.24792, 2e-5);
    }
}

// Strip 1 m × 0.05 m, ν = 0 (a plate strip then bends as a beam of modulus
// E), one chordwise function: the Ritz model is the beam's. The tip body
// sits at the tip mid-chord; its rotary inertia about y is J_t.
PlateModel tipBodyStrip(double mu, double j, int ns) {
    const Planform pf = Planform::rectangle(1.0, 0.05);
    const Material mat = material(0.0);
    const double rhoAL = mat.arealDensity() * pf.area();
    PlateModelOptions o;
    o.basis = BasisKind::Polynomial;
    o.spanwiseFunctions = ns;
    o.chordwiseFunctions = 1;
    const double Jt = j * rhoAL * 1.0;  // L = 1
    // A rod along x: I = (0, J_t, J_t) is flat (Izz = Ixx + Iyy).
    o.carriedMasses = {carried(1.0, 0.025, mu * rhoAL, {0, 0, 0}, {0, Jt, Jt, 0, 0, 0})};
    return PlateModel(pf, mat, o);
}

TEST(CarriedMass, TipBodyStripMatchesTheEulerBernoulliBeamWithTipMassAndRotaryInertia) {
    for (double j : {0.0, 0.05}) {
        for (double mu : {0.5, 1.0, 2.0}) {
            const auto ref = tipBodyBeamLambdas(mu, j, 3);
            ASSERT_EQ(ref.size(), 3u);
            std::printf("tip body mu = %.1f, j = %.2f: beam lambda = %.5f %.5f %.5f\n", mu, j,
                        ref[0], ref[1], ref[2]);
            for (int ns : {4, 6, 8, 10, 12}) {
                const PlateModel pm = tipBodyStrip(mu, j, ns);
                std::printf("   ns = %2d: errors %+.2e %+.2e %+.2e\n", ns,
                            pm.getLambda(0) / ref[0] - 1, pm.getLambda(1) / ref[1] - 1,
                            ns >= 3 ? pm.getLambda(2) / ref[2] - 1 : 0.0);
                if (ns == 10)
                    for (int i = 0; i < 3; ++i)
                        EXPECT_NEAR(pm.getLambda(i) / ref[i], 1.0, 1e-6)
                            << "mu " << mu << " j " << j << " mode " << i;
            }
        }
    }
}

// ------------------------------------------------------- Simbody model ----

Planform sweptPlanform() {
    Planform p;
    p.span_m = 0.3;
    p.rootChord_m = 0.2;
    p.leadingEdgeSweep_rad = 0.35;
    p.trailingEdgeSweep_rad = 0.1;
    return p;
}

// A compact body off the mid-chord (rotary inertia about all three axes,
// Izz < Ixx + Iyy: it has extent along z) and a flat one.
std::vector<CarriedMass> twoBodies() {
    return {carried(0.3, 0.17, 0.05, {0.01, -0.005, 0}, {2e-5, 3e-5, 4e-5, 5e-6, 0, 0}),
            carried(0.15, 0.12, 0.03, {0, 0.01, 0}, {1e-5, 2e-5, 3e-5, -3e-6, 0, 0})};
}

std::shared_ptr<const PlateModel> sweptPlateWith(const std::vector<CarriedMass>& bodies,
                                                 bool membrane = false) {
    PlateModelOptions o;
    if (membrane) {
        o.foreshortening = flexfold::ForeshorteningModel::Membrane;
        o.membraneModes = 6;
    }
    o.spanwiseFunctions = 6;
    o.chordwiseFunctions = 4;
    o.carriedMasses = bodies;
    return std::make_shared<PlateModel>(sweptPlanform(), material(0.3), o);
}

// Σ m r, Σ m r rᵀ + J (about F's origin) of a rigid body.
void addBody(double m, const Vec3& rC, const Mat33& I_C, double& M, Vec3& f, Mat33& E) {
    M += m;
    f += m * rC;
    const Mat33 J = 0.5 * (I_C(0, 0) + I_C(1, 1) + I_C(2, 2)) * Mat33(1) - I_C;
    E += m * rC * ~rC + J;
}

Mat33 inertiaOf(const CarriedMass& b) {
    const auto& I = b.inertia_kg_m2;
    return Mat33(I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2]);
}

TEST(CarriedMass, SimbodyMassPropertiesAreThePlatesPlusTheBodies) {
    // Rigid fidelity also takes a body below the plate with products Ixz.
    std::vector<CarriedMass> bodies = twoBodies();
    for (Fidelity fid : {Fidelity::Rigid, Fidelity::Linear, Fidelity::Nonlinear}) {
        std::vector<CarriedMass> b = bodies;
        if (fid == Fidelity::Rigid)
            b.push_back(carried(0.2, 0.15, 0.02, {0, 0, -0.03}, {1e-5, 1e-5, 1e-5, 0, 2e-6, 0}));
        const auto model = sweptPlateWith(b);
        MultibodySystem system;
        SimbodyMatterSubsystem matter(system);
        GeneralForceSubsystem forces(system);
        const Transform X_GB(Rotation(0.4, Vec3(1, 2, 3).normalize()), Vec3(0.1, -0.2, 0.3));
        MobilizedBody::Weld host(matter.Ground(), X_GB,
                                 Body::Rigid(MassProperties(0.7, Vec3(0.01, 0.02, 0.03),
                                                            Inertia(0.02, 0.025, 0.03))),
                                 Transform());
        FlexiblePlateOptions o;
        o.fidelity = fid;
        o.numModes = 5;
        FlexiblePlate plate(forces, host, model, o);
        State s = system.realizeTopology();
        system.realize(s, Stage::Position);
        // By hand, in the host's frame (= F), then to Ground.
        double M = 0;
        Vec3 f(0);
        Mat33 E(0);
        // Plate lamina by its own quadrature: Σ m r, Σ m r rᵀ.
        const Planform pf = model->getPlanform();
        const double mA = model->getMaterial().arealDensity();
        const auto rs = flexfold::internal::gaussLegendre(20, 0, 1);
        for (int k = 0; k < rs.size(); ++k)
            for (int l = 0; l < rs.size(); ++l) {
                double x, y;
                pf.mapToPlane(rs.nodes[size_t(k)], rs.nodes[size_t(l)], x, y);
                const double dm =
                    mA * rs.weights[size_t(k)] * rs.weights[size_t(l)] * pf.span_m * pf.chordAt(x);
                M += dm;
                f += dm * Vec3(x, y, 0);
                E += dm * Vec3(x, y, 0) * ~Vec3(x, y, 0);
            }
        for (const CarriedMass& c : b) {
            const Vec3 rC(c.x_m + c.centreOffset_m[0], c.y_m + c.centreOffset_m[1],
                          c.centreOffset_m[2]);
            addBody(c.mass_kg, rC, inertiaOf(c), M, f, E);
        }
        // The plate's own mass properties (FlexiblePlate::getMassPropertiesInFrame)
        // are the plate's and the bodies': about F's origin, in F.
        {
            const MassProperties mp = plate.getMassPropertiesInFrame();
            EXPECT_NEAR(mp.getMass(), M, 1e-14 * M) << flexfold::toString(fid);
            EXPECT_LT((mp.getMassCenter() - f / M).norm(), 1e-14) << flexfold::toString(fid);
            const Mat33 Io = (E(0, 0) + E(1, 1) + E(2, 2)) * Mat33(1) - E;
            EXPECT_LT((mp.getInertia().toMat33() - Io).norm(), 1e-13 * Io.norm())
                << flexfold::toString(fid);
        }
        {
            // Simbody's MassProperties inertia is about the body origin: shift it to the centre.
            const Vec3 c(0.01, 0.02, 0.03);
            const Mat33 Io(0.02, 0, 0, 0, 0.025, 0, 0, 0, 0.03);
            addBody(0.7, c, Io - 0.7 * ((~c * c) * Mat33(1) - c * ~c), M, f, E);
        }
        const Vec3 com_F = f / M;
        const Mat33 Ec = E - M * com_F * ~com_F;
        const Mat33 Icentral_F = (Ec(0, 0) + Ec(1, 1) + Ec(2, 2)) * Mat33(1) - Ec;
        const Vec3 com_G = X_GB * com_F;
        const Mat33 Icentral_G = X_GB.R() * Icentral_F * ~X_GB.R();

        EXPECT_NEAR(matter.calcSystemMass(s), M, 1e-13 * M) << flexfold::toString(fid);
        const Vec3 c = matter.calcSystemMassCenterLocationInGround(s);
        EXPECT_LT((c - com_G).norm(), 1e-13) << flexfold::toString(fid);
        const Inertia I = matter.calcSystemCentralInertiaInGround(s);
        const double scale = Icentral_G.norm();
        EXPECT_LT((I.toMat33() - Icentral_G).norm(), 1e-12 * scale) << flexfold::toString(fid);
        std::printf("%s: system mass %.9g kg (by hand %.9g), |dI|/|I| = %.2e\n",
                    flexfold::toString(fid), matter.calcSystemMass(s), M,
                    (I.toMat33() - Icentral_G).norm() / scale);
    }
}

TEST(CarriedMass, LinearisedFrequenciesWithTheHingeWeldedAreTheRitzOnes) {
    const auto model = sweptPlateWith(twoBodies());
    const auto bare = sweptPlateWith({});
    for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear}) {
        MultibodySystem system;
        SimbodyMatterSubsystem matter(system);
        GeneralForceSubsystem forces(system);
        MobilizedBody::Weld host(matter.Ground(), Transform(),
                                 Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))), Transform());
        FlexiblePlateOptions o;
        o.fidelity = fid;
        o.numModes = 5;
        FlexiblePlate plate(forces, host, model, o);
        State s = system.realizeTopology();
        system.realize(s, Stage::Velocity);
        const auto lin = flexfold::linearize(system, s, {&plate});
        ASSERT_EQ(lin.frequencies_Hz.size(), 5u);
        for (int k = 0; k < 5; ++k) {
            const double ritz = model->getNaturalFrequency_Hz(k);
            std::printf("%s mode %d: linearised %.6f Hz, Ritz %.6f Hz (bare plate %.6f Hz)\n",
                        flexfold::toString(fid), k, lin.frequencies_Hz[size_t(k)], ritz,
                        bare->getNaturalFrequency_Hz(k));
            EXPECT_NEAR(lin.frequencies_Hz[size_t(k)] / ritz, 1.0, 1e-6);
        }
        // The bodies lower the frequencies.
        EXPECT_LT(model->getNaturalFrequency_Hz(0), 0.9 * bare->getNaturalFrequency_Hz(0));
    }
}

// ------------------------------------------------------ kinetic energy ----

struct FloatingPlate {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    GeneralForceSubsystem forces{system};
    std::unique_ptr<MobilizedBody::Free> host;
    std::unique_ptr<FlexiblePlate> plate;
    State state;
    static constexpr double kHostMass = 0.8;
    FloatingPlate(std::shared_ptr<const PlateModel> model, Fidelity fid, int n) {
        host = std::make_unique<MobilizedBody::Free>(
            matter.Ground(), Transform(),
            Body::Rigid(MassProperties(kHostMass, Vec3(0), Inertia(0.02))), Transform());
        FlexiblePlateOptions o;
        o.fidelity = fid;
        o.numModes = n;
        plate = std::make_unique<FlexiblePlate>(forces, *host, model, o);
        state = system.realizeTopology();
    }
};

// T of the plate and its bodies at η = 0 for F's velocity (v, ω) in F and
// modal rates η̇: continuum ½ ∫ m |v + ω × r + ẇ e_z|² by quadrature, and
// each body ½ m |v_C|² + ½ ω_Cᵀ I ω_C from its first-order motion: centre
// velocity v + ω × r_C + Σ t_j η̇_j with t_j = φ_j e_z + θ_j × d, angular
// velocity ω + Σ θ_j η̇_j with θ_j = (φ_j,y, −φ_j,x, 0).
double directKineticEnergyAtRest(const PlateModel& pm, const Eigen::Vector3d& v,
                                 const Eigen::Vector3d& om, const Eigen::VectorXd& etad) {
    const int n = int(etad.size());
    const Planform& pf = pm.getPlanform();
    const double mA = pm.getMaterial().arealDensity();
    const auto rs = flexfold::internal::gaussLegendre(30, 0, 1);
    double T = 0;
    for (int k = 0; k < rs.size(); ++k)
        for (int l = 0; l < rs.size(); ++l) {
            double x, y;
            pf.mapToPlane(rs.nodes[size_t(k)], rs.nodes[size_t(l)], x, y);
            const double dm =
                mA * rs.weights[size_t(k)] * rs.weights[size_t(l)] * pf.span_m * pf.chordAt(x);
            double wd = 0;
            for (int i = 0; i < n; ++i) wd += pm.evalMode(i, x, y).w * etad(i);
            const Eigen::Vector3d V = v + om.cross(Eigen::Vector3d(x, y, 0)) +
                                      Eigen::Vector3d(0, 0, wd);
            T += 0.5 * dm * V.squaredNorm();
        }
    for (const CarriedMass& b : pm.getOptions().carriedMasses) {
        const Eigen::Vector3d d(b.centreOffset_m[0], b.centreOffset_m[1], b.centreOffset_m[2]);
        const Eigen::Vector3d rC = Eigen::Vector3d(b.x_m, b.y_m, 0) + d;
        Eigen::Vector3d vC = v + om.cross(rC), wC = om;
        for (int i = 0; i < n; ++i) {
            const flexfold::FieldValue f = pm.evalMode(i, b.x_m, b.y_m);
            const Eigen::Vector3d th(f.wy, -f.wx, 0);
            vC += (Eigen::Vector3d(0, 0, f.w) + th.cross(d)) * etad(i);
            wC += th * etad(i);
        }
        const auto& I6 = b.inertia_kg_m2;
        Eigen::Matrix3d I;
        I << I6[0], I6[3], I6[4], I6[3], I6[1], I6[5], I6[4], I6[5], I6[2];
        T += 0.5 * b.mass_kg * vC.squaredNorm() + 0.5 * wC.dot(I * wC);
    }
    return T;
}

TEST(CarriedMass, KineticEnergyOfAFloatingPlateEqualsTheDirectSum) {
    const auto model = sweptPlateWith(twoBodies());
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(-1, 1);
    const int n = 5;
    for (Fidelity fid : {Fidelity::Linear, Fidelity::Nonlinear}) {
        FloatingPlate fp(model, fid, n);
        State& s = fp.state;
        for (int trial = 0; trial < 3; ++trial) {
            // Random pose and velocity of the host (= F), random modal rates, η = 0.
            fp.host->setQToFitTransform(
                s, Transform(Rotation(U(rng) * 3, Vec3(U(rng), U(rng), 1).normalize()),
                             Vec3(U(rng), U(rng), U(rng))));
            fp.host->setUToFitVelocity(
                s, SpatialVec(Vec3(U(rng), U(rng), U(rng)) * 3, Vec3(U(rng), U(rng), U(rng))));
            fp.plate->setUndeformed(s);
            Vector etad(n);
            for (int i = 0; i < n; ++i) etad[i] = 0.3 * U(rng);
            fp.plate->setModalRates(s, etad);
            fp.system.realize(s, Stage::Velocity);
            const double Tsys = fp.system.calcKineticEnergy(s);
            const Rotation& R_GF = fp.plate->getFrame().getBodyRotation(s);
            const Vec3 w_G = fp.plate->getFrame().getBodyAngularVelocity(s);
            const Vec3 v_G = fp.plate->getFrame().getBodyOriginVelocity(s);
            const Vec3 w_F = ~R_GF * w_G, v_F = ~R_GF * v_G;
            const Eigen::Vector3d v(v_F[0], v_F[1], v_F[2]), om(w_F[0], w_F[1], w_F[2]);
            Eigen::VectorXd ed(n);
            for (int i = 0; i < n; ++i) ed(i) = etad[i];
            const double Thost = 0.5 * FloatingPlate::kHostMass * v.squaredNorm() +
                                 0.5 * 0.02 * om.squaredNorm();
            const double Tdirect = Thost + directKineticEnergyAtRest(*model, v, om, ed);
            std::printf("%s trial %d: T = %.12g J, direct %.12g J, rel. diff %.2e\n",
                        flexfold::toString(fid), trial, Tsys, Tdirect, Tsys / Tdirect - 1);
            EXPECT_NEAR(Tsys / Tdirect, 1.0, 1e-11) << flexfold::toString(fid);
        }
    }
}

// The same at η ≠ 0, from the kinematics of docs/plate-model.md section 8
// taken exactly: plate points at (x + U_x, y + U_y, w), each body's material
// at r_P + R e with R = exp([θ×]), θ = (w_y, −w_x, θ_z), r_P = (x_P + U_x,
// y_P + U_y, w) at P; velocities by central differences along η + τ η̇.
// secondOrder = false drops U and θ_z (the linear fidelity's kinematics).
struct Kinematics {
    const PlateModel& pm;
    bool secondOrder;
    int n;
    // w, ∇w and U at (x, y) for amplitudes eta.
    void field(const Eigen::VectorXd& eta, double x, double y, double& w, double& wx, double& wy,
               double& ux, double& uy) const {
        std::vector<flexfold::FieldValue> f(static_cast<size_t>(n));
        pm.evalModes(n, x, y, f.data());
        w = wx = wy = ux = uy = 0;
        for (int i = 0; i < n; ++i) {
            w += f[size_t(i)].w * eta(i);
            wx += f[size_t(i)].wx * eta(i);
            wy += f[size_t(i)].wy * eta(i);
        }
        if (!secondOrder) return;
        std::vector<double> H1(size_t(n * n)), H2(size_t(n * n));
        pm.evalH(n, x, y, H1.data(), H2.data());
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                ux -= 0.5 * eta(i) * eta(j) * H1[size_t(i * n + j)];
                uy -= 0.5 * eta(i) * eta(j) * H2[size_t(i * n + j)];
            }
    }
    // Pose of body b: centre r_C and rotation R (in F).
    void pose(const CarriedMass& b, const Eigen::VectorXd& eta, Eigen::Vector3d& rC,
              Eigen::Matrix3d& R) const {
        double w, wx, wy, ux, uy;
        field(eta, b.x_m, b.y_m, w, wx, wy, ux, uy);
        double thz = 0;
        if (secondOrder) {
            // θ_z = ½ (∂U_y/∂x − ∂U_x/∂y), one-sided differences inward.
            const double h = 1e-5;
            double a[5], c[5];
            const double sx = pm.getPlanform().contains(b.x_m + 2 * h, b.y_m, 0) ? 1 : -1;
            const double sy = pm.getPlanform().contains(b.x_m, b.y_m + 2 * h, 0) ? 1 : -1;
            double uyx[3], uxy[3];
            for (int k = 0; k < 3; ++k) {
                field(eta, b.x_m + sx * k * h, b.y_m, a[0], a[1], a[2], a[3], uyx[k]);
                field(eta, b.x_m, b.y_m + sy * k * h, c[0], c[1], c[2], uxy[k], c[4]);
            }
            const double dUy_dx = sx * (-3 * uyx[0] + 4 * uyx[1] - uyx[2]) / (2 * h);
            const double dUx_dy = sy * (-3 * uxy[0] + 4 * uxy[1] - uxy[2]) / (2 * h);
            thz = 0.5 * (dUy_dx - dUx_dy);
        }
        const Eigen::Vector3d th(wy, -wx, thz);
        R = th.norm() > 0 ? Eigen::AngleAxisd(th.norm(), th.normalized()).toRotationMatrix()
                          : Eigen::Matrix3d::Identity();
        const Eigen::Vector3d d(b.centreOffset_m[0], b.centreOffset_m[1], b.centreOffset_m[2]);
        rC = Eigen::Vector3d(b.x_m + ux, b.y_m + uy, w) + R * d;
    }
    double kineticEnergy(const Eigen::Vector3d& v, const Eigen::Vector3d& om,
                         const Eigen::VectorXd& eta, const Eigen::VectorXd& etad) const {
        const double tau = 1e-3;  // [s]; the plate's r(η) is quadratic in η
        const Eigen::VectorXd ep = eta + tau * etad, em = eta - tau * etad;
        const Planform& pf = pm.getPlanform();
        const double mA = pm.getMaterial().arealDensity();
        const auto rs = flexfold::internal::gaussLegendre(24, 0, 1);
        double T = 0;
        for (int k = 0; k < rs.size(); ++k)
            for (int l = 0; l < rs.size(); ++l) {
                double x, y;
                pf.mapToPlane(rs.nodes[size_t(k)], rs.nodes[size_t(l)], x, y);
                const double dm = mA * rs.weights[size_t(k)] * rs.weights[size_t(l)] * pf.span_m *
                                  pf.chordAt(x);
                auto at = [&](const Eigen::VectorXd& e) {
                    double w, wx, wy, ux, uy;
                    field(e, x, y, w, wx, wy, ux, uy);
                    return Eigen::Vector3d(x + ux, y + uy, w);
                };
                const Eigen::Vector3d r = at(eta), rd = (at(ep) - at(em)) / (2 * tau);
                T += 0.5 * dm * (v + om.cross(r) + rd).squaredNorm();
            }
        for (const CarriedMass& b : pm.getOptions().carriedMasses) {
            Eigen::Vector3d rC, rCp, rCm;
            Eigen::Matrix3d R, Rp, Rm;
            pose(b, eta, rC, R);
            pose(b, ep, rCp, Rp);
            pose(b, em, rCm, Rm);
            const Eigen::Vector3d vC = v + om.cross(rC) + (rCp - rCm) / (2 * tau);
            const Eigen::Matrix3d W = (Rp - Rm) / (2 * tau) * R.transpose();  // [ω_rel ×]
            const Eigen::Vector3d wC = om + Eigen::Vector3d(W(2, 1), W(0, 2), W(1, 0));
            const auto& I6 = b.inertia_kg_m2;
            Eigen::Matrix3d I;
            I << I6[0], I6[3], I6[4], I6[3], I6[1], I6[5], I6[4], I6[5], I6[2];
            T += 0.5 * b.mass_kg * vC.squaredNorm() + 0.5 * wC.dot(R * I * R.transpose() * wC);
        }
        return T;
    }
};

// Kinetic energy of the Simbody model less the host's, F's (v, ω) in F.
double plateKineticEnergy(FloatingPlate& fp, Eigen::Vector3d& v, Eigen::Vector3d& om) {
    const State& s = fp.state;
    fp.system.realize(s, Stage::Velocity);
    const Rotation& R_GF = fp.plate->getFrame().getBodyRotation(s);
    const Vec3 w_F = ~R_GF * fp.plate->getFrame().getBodyAngularVelocity(s);
    const Vec3 v_F = ~R_GF * fp.plate->getFrame().getBodyOriginVelocity(s);
    v = Eigen::Vector3d(v_F[0], v_F[1], v_F[2]);
    om = Eigen::Vector3d(w_F[0], w_F[1], w_F[2]);
    return fp.system.calcKineticEnergy(s) -
           (0.5 * FloatingPlate::kHostMass * v.squaredNorm() + 0.5 * 0.02 * om.squaredNorm());
}

// Flat bodies: the mechanism is exact to second order, like the plate: the
// linear fidelity's error against the exact-rotation kinematics without U
// falls as η² (what it drops is the second-order in-plane motion), the
// nonlinear fidelity's against the second-order kinematics as η³. A body
// with extent along z (J_zz > 0): the linear fidelity's first-order error
// is −2 J_zz ω_z (ω_x w_x + ω_y w_y) at P, as derived.
TEST(CarriedMass, KineticEnergyAtDeflectionFollowsTheDerivedOrders) {
    const std::vector<CarriedMass> flat = {twoBodies()[1],
                                           carried(0.3, 0.17, 0.04, {0.01, 0.005, 0},
                                                   {1e-5, 3e-5, 4e-5, 4e-6, 0, 0})};
    const int n = 5;
    const Eigen::Vector3d v0(0.7, -0.4, 0.5), om0(1.5, -2.0, 2.5);
    Eigen::VectorXd eta0(n), etad(n);
    eta0 << 1.0, -0.4, 0.3, 0.2, -0.1;
    etad << 0.5, 0.8, -0.6, 0.4, 0.3;
    auto errors = [&](const std::vector<CarriedMass>& bodies, Fidelity fid, bool secondOrder,
                      std::vector<double>& err, std::vector<double>& predicted,
                      bool membrane = false) {
        const auto model = sweptPlateWith(bodies, membrane);
        FloatingPlate fp(model, fid, n);
        const double sc = 0.004 * std::sqrt(model->getMass_kg());  // tip deflection ~1 cm
        err.clear();
        predicted.clear();
        for (double A : {0.25, 0.125, 0.0625}) {
            fp.host->setUToFitVelocity(fp.state, SpatialVec(Vec3(om0[0], om0[1], om0[2]),
                                                            Vec3(v0[0], v0[1], v0[2])));
            Vector e(n), ed(n);
            for (int i = 0; i < n; ++i) {
                e[i] = A * sc * eta0(i);
                ed[i] = A * sc * etad(i) * 10;  // rates scale with A: orders in (η, η̇)
            }
            fp.plate->setModalAmplitudes(fp.state, e);
            fp.plate->setModalRates(fp.state, ed);
            Eigen::Vector3d v, om;
            const double Tm = plateKineticEnergy(fp, v, om);
            const Kinematics kin{*model, secondOrder, n};
            Eigen::VectorXd ee(n), eed(n);
            for (int i = 0; i < n; ++i) {
                ee(i) = e[i];
                eed(i) = ed[i];
            }
            const double Td = kin.kineticEnergy(v, om, ee, eed);
            err.push_back((Tm - Td) / Td);
            std::printf("   A = %.4f: T mech %.12g, direct %.12g, diff %.3e\n", A, Tm, Td, Tm - Td);
            double p = 0;
            for (const CarriedMass& b : bodies) {
                const auto& I = b.inertia_kg_m2;
                const double Jzz = 0.5 * (I[0] + I[1] - I[2]);
                double w, wx, wy, ux, uy;
                kin.field(ee, b.x_m, b.y_m, w, wx, wy, ux, uy);
                p += -2 * Jzz * om.z() * (om.x() * wx + om.y() * wy);
            }
            predicted.push_back(p / Td);
        }
    };
    std::vector<double> err, pred;
    errors(flat, Fidelity::Linear, false, err, pred);
    std::printf("flat bodies, linear fidelity: rel. T errors %.3e %.3e %.3e (ratios %.2f %.2f)\n",
                err[0], err[1], err[2], err[0] / err[1], err[1] / err[2]);
    EXPECT_NEAR(err[1] / err[2], 4.0, 0.4);
    errors(flat, Fidelity::Nonlinear, true, err, pred);
    std::printf("flat bodies, nonlinear fidelity: rel. T errors %.3e %.3e %.3e (ratios %.2f %.2f)\n",
                err[0], err[1], err[2], err[0] / err[1], err[1] / err[2]);
    EXPECT_NEAR(err[1] / err[2], 8.0, 1.0);
    errors(flat, Fidelity::Nonlinear, true, err, pred, true);
    std::printf("flat bodies, nonlinear fidelity, membrane foreshortening: rel. T errors %.3e "
                "%.3e %.3e (ratios %.2f %.2f)\n",
                err[0], err[1], err[2], err[0] / err[1], err[1] / err[2]);
    EXPECT_NEAR(err[1] / err[2], 8.0, 1.0);
    // A compact body (a sphere of 40 g and 2 cm radius, J_zz = 3.2e-6 kg m²):
    // the first-order error is the predicted one.
    const std::vector<CarriedMass> compact = {
        carried(0.3, 0.17, 0.04, {0, 0, 0}, {6.4e-6, 6.4e-6, 6.4e-6, 0, 0, 0})};
    errors(compact, Fidelity::Linear, false, err, pred);
    for (int k = 0; k < 3; ++k)
        std::printf("compact body, linear fidelity, A = %.2f: rel. T error %.4e, predicted "
                    "first-order %.4e\n",
                    0.25 * std::pow(0.5, k), err[size_t(k)], pred[size_t(k)]);
    EXPECT_NEAR((err[2] - pred[2]) / pred[2], 0.0, 0.1);
    EXPECT_GT(std::abs(pred[2]), 10 * std::abs(err[2] - pred[2]));
}

// ------------------------------------------------------------ CalculiX ----
// The swept plate with a point mass at its tip mid-chord (half the plate's
// mass) against a CalculiX shell model with a *MASS element at that node:
// the first four frequencies, and the same comparison without the mass.
TEST(CarriedMass, SweptPlateWithAPointMassMatchesCalculix) {
    FLEXFOLD_REQUIRE_TOOL(flexfold::CalculixDriver::isAvailable(),
                          "ccx (Debian package calculix-ccx) not installed");
    const Planform pf = sweptPlanform();
    const Material mat = material(0.3);
    const double xt = pf.span_m, yt = pf.leadingEdgeY(xt) + 0.5 * pf.tipChord();
    const double mass = 0.5 * mat.arealDensity() * pf.area();
    const flexfold::FeMeshOptions mesh = flexfold::FeMeshOptions::graded(16, 16);
    const flexfold::CalculixDriver driver;
    for (bool withMass : {false, true}) {
        std::vector<flexfold::FePointMass> fm;
        PlateModelOptions o;
        o.spanwiseFunctions = 10;
        o.chordwiseFunctions = 8;
        if (withMass) {
            fm.push_back({xt, yt, mass});
            o.carriedMasses = {carried(xt, yt, mass, {0, 0, 0}, {0, 0, 0, 0, 0, 0})};
        }
        const PlateModel pm(pf, mat, o);
        const flexfold::FeFrequencyResult fe = driver.calcFrequencies(pf, mat, 6, mesh, fm);
        std::vector<double> feOut;
        for (int i = 0; i < 6; ++i)
            if (fe.isOutOfPlane(i)) feOut.push_back(fe.frequencies_Hz[size_t(i)]);
        ASSERT_GE(feOut.size(), 4u);
        for (int i = 0; i < 4; ++i) {
            const double e = pm.getNaturalFrequency_Hz(i) / feOut[size_t(i)] - 1;
            std::printf("swept plate %s: mode %d Ritz %.5f Hz, CalculiX %.5f Hz, diff %+.3f %%\n",
                        withMass ? "with tip mass" : "bare", i + 1, pm.getNaturalFrequency_Hz(i),
                        feOut[size_t(i)], 100 * e);
            EXPECT_NEAR(e, 0.0, 0.005) << (withMass ? "with mass, mode " : "bare, mode ") << i;
        }
    }
    // A point mass off the mesh's nodes is refused.
    try {
        driver.calcFrequencies(pf, mat, 2, mesh, {{0.5 * xt, 0.123456, 0.01}});
        ADD_FAILURE() << "not refused";
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(e.what(), HasSubstr("is not a node of the mesh"));
    }
}

// ---------------------------------------------------------- bad inputs ----

void expectRefused(const std::function<void()>& f, const std::vector<std::string>& parts) {
    try {
        f();
        ADD_FAILURE() << "not refused";
    } catch (const std::invalid_argument& e) {
        for (const std::string& p : parts) EXPECT_THAT(e.what(), HasSubstr(p));
    }
}

TEST(CarriedMass, BadInputIsRefused) {
    const Planform pf = sweptPlanform();
    auto build = [&](const CarriedMass& c) {
        return [pf, c] {
            PlateModelOptions o;
            o.spanwiseFunctions = 4;
            o.chordwiseFunctions = 3;
            o.carriedMasses = {carried(0.3, 0.17, 0.05, {0, 0, 0}, {0, 0, 0, 0, 0, 0}), c};
            PlateModel(pf, material(0.3), o);
        };
    };
    const CarriedMass good = carried(0.2, 0.15, 0.1, {0, 0, 0}, {1e-4, 1e-4, 2e-4, 0, 0, 0});
    CarriedMass c = good;
    c.x_m = 0.31;
    expectRefused(build(c), {"carriedMasses[1] point (x_m, y_m) = (0.31, 0.15) m is outside",
                             "allowed: 0 <= x <= 0.3 m"});
    c = good;
    c.y_m = 0.01;  // ahead of the swept leading edge at x = 0.2
    expectRefused(build(c), {"carriedMasses[1] point", "outside the planform"});
    c = good;
    c.mass_kg = -1;
    expectRefused(build(c), {"carriedMasses[1]: mass_kg = -1 kg", "allowed: a finite value > 0"});
    c.mass_kg = 0;
    expectRefused(build(c), {"mass_kg = 0 kg"});
    c.mass_kg = std::nan("");
    expectRefused(build(c), {"mass_kg = nan"});
    c = good;
    c.centreOffset_m[2] = INFINITY;
    expectRefused(build(c), {"centreOffset_m[2] (z) = inf m is not finite"});
    c = good;
    c.inertia_kg_m2[1] = -1e-4;
    expectRefused(build(c), {"inertia_kg_m2[1] (Iyy) = -0.0001 kg m^2 is negative"});
    c = good;
    c.inertia_kg_m2 = {1e-4, 1e-4, 3e-4, 0, 0, 0};
    expectRefused(build(c), {"inertia Izz = 0.0003 kg m^2 exceeds the sum of the other two",
                             "triangle inequality"});
    c = good;
    c.inertia_kg_m2 = {1e-4, 1e-4, 1e-4, 9e-5, 0, 0};  // moments fine, principal ones not
    expectRefused(build(c), {"is not a physical inertia: its principal moments"});
    c = good;
    c.inertia_kg_m2[4] = std::nan("");
    expectRefused(build(c), {"inertia_kg_m2[4] (Ixz) = nan"});

    // A body below the plate: fine in the Ritz model and the rigid fidelity,
    // refused by the equivalent mechanism.
    c = good;
    c.centreOffset_m[2] = -0.02;
    PlateModelOptions o;
    o.spanwiseFunctions = 4;
    o.chordwiseFunctions = 3;
    o.carriedMasses = {c};
    const auto below = std::make_shared<PlateModel>(pf, material(0.3), o);
    EXPECT_GT(below->getNaturalFrequency_Hz(0), 0);
    auto attach = [&](std::shared_ptr<const PlateModel> m, Fidelity fid, int n) {
        return [m, fid, n] {
            MultibodySystem system;
            SimbodyMatterSubsystem matter(system);
            GeneralForceSubsystem forces(system);
            MobilizedBody::Weld host(matter.Ground(), Transform(),
                                     Body::Rigid(MassProperties(1, Vec3(0), Inertia(1))),
                                     Transform());
            FlexiblePlateOptions opt;
            opt.fidelity = fid;
            opt.numModes = n;
            FlexiblePlate plate(forces, host, m, opt);
        };
    };
    EXPECT_NO_THROW(attach(below, Fidelity::Rigid, 4)());
    expectRefused(attach(below, Fidelity::Linear, 4),
                  {"the modes move mass in the plate's plane at first order",
                   "allowed here: carried masses with centreOffset_m[2] = 0 and Ixz = Iyz = 0"});
    c = good;
    c.inertia_kg_m2 = {2e-4, 2e-4, 2e-4, 0, 0, 1e-5};  // Iyz
    o.carriedMasses = {c};
    expectRefused(attach(std::make_shared<PlateModel>(pf, material(0.3), o), Fidelity::Nonlinear,
                         4),
                  {"the modes move mass in the plate's plane"});

    // A tall body (rotary inertia about x and y far above its in-plane
    // second moment): the remainder is no longer a rigid body.
    c = good;
    c.x_m = 0.3;
    c.y_m = 0.17;
    c.mass_kg = 0.01;
    c.inertia_kg_m2 = {0.05, 0.05, 0, 0, 0, 0};
    o.carriedMasses = {c};
    const auto tall = std::make_shared<PlateModel>(pf, material(0.3), o);
    expectRefused(attach(tall, Fidelity::Linear, 6),
                  {"the remainder (plate and carried bodies less the 6 carriers) is not a "
                   "physical rigid body: its central second moments are (",
                   "use fewer modes or a flatter body"});
    EXPECT_NO_THROW(attach(tall, Fidelity::Rigid, 6)());
    // The bare-plate references refuse a plate that carries bodies.
    o.carriedMasses = {good};
    const auto carrying =
        std::make_shared<PlateModel>(Planform::rectangle(0.3, 0.2), material(0.3), o);
    expectRefused([&] { flexfold::DirectModel(carrying, flexfold::DirectHinge::free()); },
                  {"DirectModel: the plate model carries 1 rigid bodies"});
    expectRefused([&] { flexfold::RigidSegmentBeam::fromPlateModel(*carrying); },
                  {"RigidSegmentBeam::fromPlateModel: the plate model carries 1 rigid bodies"});
    expectRefused([&] { flexfold::RigidSegmentGridPlate::fromPlateModel(*carrying); },
                  {"RigidSegmentGridPlate::fromPlateModel: the plate model carries"});
    // A less extreme one: 40 g with J_zz = 2e-4 kg m² (an rms height of 7 cm,
    // a winglet) at the tip: refused with any number of modes.
    c.mass_kg = 0.04;
    c.inertia_kg_m2 = {3e-4, 3e-4, 2e-4, 0, 0, 0};
    o.carriedMasses = {c};
    const auto winglet = std::make_shared<PlateModel>(pf, material(0.3), o);
    for (int n = 1; n <= 6; ++n) {
        bool ok = true;
        try {
            attach(winglet, Fidelity::Linear, n)();
        } catch (const std::invalid_argument&) {
            ok = false;
        }
        std::printf("winglet-like body, %d modes: %s\n", n, ok ? "accepted" : "refused");
    }
    expectRefused(attach(winglet, Fidelity::Linear, 1), {"is not a physical rigid body"});
    // A sphere of 40 g at the tip (6 x 4 basis): radius 1 cm is taken with 8
    // modes, 2 cm with up to 5.
    for (double R : {0.01, 0.02}) {
        const double I = 0.4 * 0.04 * R * R;
        c.inertia_kg_m2 = {I, I, I, 0, 0, 0};
        o.spanwiseFunctions = 6;
        o.chordwiseFunctions = 4;
        o.carriedMasses = {c};
        const auto sphere = std::make_shared<PlateModel>(pf, material(0.3), o);
        const int nOk = R < 0.015 ? 8 : 5;
        EXPECT_NO_THROW(attach(sphere, Fidelity::Linear, nOk)()) << "R = " << R;
        if (R > 0.015)
            expectRefused(attach(sphere, Fidelity::Linear, 6), {"is not a physical rigid body"});
    }
}

}  // namespace
