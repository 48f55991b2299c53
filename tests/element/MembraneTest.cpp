// Membrane-consistent foreshortening against independent values:
// the fibre-wise model where the two must coincide (ν = 0 under spin about
// the hinge line, a narrow strip), CalculiX's stiffening slopes for three
// plates (docs/calculix.md, plus a live coarse run), CalculiX's geometrically
// nonlinear corner twist, the Simbody element's own linearisation, and an
// independent quadrature of the membrane energy and the moment forms.
#include "element/internal/Membrane.h"
#include "flexfold/element/EquivalentMechanism.h"
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/Linearization.h"
#include "flexfold/element/PlateModel.h"
#include "flexfold/references/CalculixDriver.h"
#include "flexfold/references/KaneSpinup.h"
#include "flexfold/studies/Campbell.h"
#include "references/internal/SpinupRun.h"
#include "support/TestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace membrane_test {

using flexfold::BasisKind;
using flexfold::ForeshorteningModel;
using flexfold::Material;
using flexfold::ModalData;
using flexfold::Planform;
using flexfold::PlateModel;
using flexfold::PlateModelOptions;
using testing::HasSubstr;

namespace {

constexpr double kPi = 3.14159265358979323846;

Planform squarePlate() {
    return Planform::rectangle(0.3, 0.3);
}
Planform widePlate() {
    return Planform::rectangle(0.2, 0.8);
}
// Paper Section 4 outer plate (docs/calculix.md).
Planform sweptPlate() {
    const double deg = kPi / 180;
    Planform p;
    p.span_m = 0.2;
    p.rootChord_m = 0.8 - 0.4 * (std::tan(27 * deg) + std::tan(4 * deg));
    p.leadingEdgeSweep_rad = 27 * deg;
    p.trailingEdgeSweep_rad = -4 * deg;
    return p;
}

Material material(double nu) {
    Material m;  // E 10 GPa, ρ 1600 kg/m³, h 2 mm: the issue-8 material
    m.poissonRatio = nu;
    return m;
}

PlateModelOptions options(ForeshorteningModel fs, int ns = 8, int nc = 8, int nIn = 10,
                          int membraneModes = 6) {
    PlateModelOptions o;
    o.spanwiseFunctions = ns;
    o.chordwiseFunctions = nc;
    o.foreshortening = fs;
    o.inPlaneSpanwiseFunctions = nIn;
    o.inPlaneChordwiseFunctions = nIn;
    if (fs == ForeshorteningModel::Membrane) o.membraneModes = membraneModes;
    return o;
}

enum class Axis { HingeLine, PlateNormal };

// First-order stiffening slope k_i = d(ω_i²)/d(Ω²) of mass-normalised mode
// i from the moment forms. In the frame spinning at Ω about an axis e
// through F's origin the centrifugal potential is −½Ω²∫ m |r_⊥|² dA with
// r = (x + U_x, y + U_y, w); to second order in η:
//   hinge line (e = y): −Ω² ηᵀF2η − ½Ω² ηᵀη  →  k = −2 F2_ii − 1,
//   plate normal (e = z): −Ω² ηᵀ(F2 + F5)η   →  k = −2 (F2_ii + F5_ii).
double slope(const ModalData& md, int i, Axis axis) {
    return axis == Axis::HingeLine ? -2 * md.F[2](i, i) - 1 : -2 * (md.F[2](i, i) + md.F[5](i, i));
}

struct Reference {
    const char* plate;
    Axis axis;
    double k[4];
    bool torsionLike[4];
};

// CalculiX, S8R graded 0.99, finest meshes of docs/calculix.md ("Reference
// slopes").
const Reference kReferences[] = {
    {"square", Axis::HingeLine, {0.19667, 0.06327, 4.92141, 0.58166}, {false, true, false, false}},
    {"square",
     Axis::PlateNormal,
     {1.19570, 2.05063, 6.13905, 4.37069},
     {false, true, false, false}},
    {"wide", Axis::HingeLine, {0.19399, 0.18413, 0.15621, 0.14542}, {false, true, false, true}},
    {"wide", Axis::PlateNormal, {1.18325, 1.80211, 3.12548, 5.17080}, {false, true, false, true}},
    {"swept", Axis::HingeLine, {0.19931, 0.20388, 0.28591, 0.53225}, {false, true, false, true}},
    {"swept", Axis::PlateNormal, {1.27080, 2.41707, 4.86358, 8.70179}, {false, true, false, true}},
};

Planform plateByName(const std::string& name) {
    if (name == "square") return squarePlate();
    if (name == "wide") return widePlate();
    return sweptPlate();
}

// U(x, y) = −½ Σ η_i η_j (H1, H2) from evalH.
Eigen::Vector2d inPlane(const PlateModel& pm, const Eigen::VectorXd& eta, double x, double y) {
    const int n = int(eta.size());
    std::vector<double> H1(n * n), H2(n * n);
    pm.evalH(n, x, y, H1.data(), H2.data());
    Eigen::Vector2d U(0, 0);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            U(0) -= 0.5 * eta(i) * eta(j) * H1[i * n + j];
            U(1) -= 0.5 * eta(i) * eta(j) * H2[i * n + j];
        }
    return U;
}

// Membrane energy ½∫ εᵀAε of the field U + δU (δU a callback) with
// ε = sym∇U + ½∇w⊗∇w, by an independent Gauss rule on the rectangle and
// central differences of evalH for ∇U; also the moments ∫ m g U_α.
struct Quadrature {
    double energy = 0;
    double moment[6] = {0, 0, 0, 0, 0, 0};
};
template <class Delta>
Quadrature integrateMembrane(const PlateModel& pm, const Eigen::VectorXd& eta, Delta delta) {
    const Planform& pf = pm.getPlanform();
    const Material& mat = pm.getMaterial();
    const double nu = mat.poissonRatio, A0 = mat.youngsModulus_Pa * mat.thickness_m / (1 - nu * nu);
    const int n = int(eta.size());
    std::vector<double> g, wg;
    flexfold::test::gaussLegendre01(26, g, wg);
    const double a = pf.span_m, c = pf.rootChord_m, dh = 1e-5 * a;
    std::vector<flexfold::FieldValue> fv(n);
    Quadrature q;
    for (size_t i = 0; i < g.size(); ++i)
        for (size_t j = 0; j < g.size(); ++j) {
            const double x = g[i] * a, y = g[j] * c, dA = wg[i] * wg[j] * a * c;
            auto U = [&](double xx, double yy) {
                return Eigen::Vector2d(inPlane(pm, eta, xx, yy) + delta(xx, yy));
            };
            const Eigen::Vector2d Ux = (U(x + dh, y) - U(x - dh, y)) / (2 * dh);
            const Eigen::Vector2d Uy = (U(x, y + dh) - U(x, y - dh)) / (2 * dh);
            pm.evalModes(n, x, y, fv.data());
            double wx = 0, wy = 0;
            for (int k = 0; k < n; ++k) {
                wx += eta(k) * fv[k].wx;
                wy += eta(k) * fv[k].wy;
            }
            const double exx = Ux(0) + 0.5 * wx * wx, eyy = Uy(1) + 0.5 * wy * wy;
            const double gxy = Ux(1) + Uy(0) + wx * wy;
            q.energy += 0.5 * A0 * dA *
                        (exx * exx + 2 * nu * exx * eyy + eyy * eyy + 0.5 * (1 - nu) * gxy * gxy);
            const Eigen::Vector2d U0 = U(x, y);
            const double m = mat.arealDensity() * dA;
            q.moment[0] += m * U0(0);
            q.moment[1] += m * U0(1);
            q.moment[2] += m * x * U0(0);
            q.moment[3] += m * x * U0(1);
            q.moment[4] += m * y * U0(0);
            q.moment[5] += m * y * U0(1);
        }
    return q;
}

Eigen::VectorXd sampleEta(int n, double scale, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> U(-1, 1);
    Eigen::VectorXd eta(n);
    for (int i = 0; i < n; ++i) eta(i) = scale * U(rng) / (1 + i);
    return eta;
}

}  // namespace

// ------------------------------------------------------------- options ----

TEST(Membrane, OptionsAreValidatedWithClearMessages) {
    auto expectThrow = [](PlateModelOptions o, const char* text) {
        try {
            o.validate();
            ADD_FAILURE() << "no exception for " << text;
        } catch (const std::invalid_argument& e) {
            EXPECT_THAT(e.what(), HasSubstr(text));
        }
    };
    PlateModelOptions o = options(ForeshorteningModel::Membrane);
    o.inPlaneSpanwiseFunctions = 0;
    expectThrow(o, "inPlaneSpanwiseFunctions = 0 is out of range; allowed: 1..32");
    o = options(ForeshorteningModel::Membrane);
    o.inPlaneChordwiseFunctions = 33;
    expectThrow(o, "inPlaneChordwiseFunctions = 33 is out of range; allowed: 1..32");
    o = options(ForeshorteningModel::Membrane);
    o.membraneModes = -1;
    expectThrow(o, "membraneModes = -1 is out of range; allowed: 0 (automatic) or 1..64");
    o.membraneModes = 65;
    expectThrow(o, "membraneModes = 65");
    o = options(ForeshorteningModel::Membrane);
    o.foreshortening = static_cast<ForeshorteningModel>(7);
    expectThrow(o, "foreshortening = 7 is not a ForeshorteningModel");

    // More membrane modes than basis functions (4 x 3 = 12).
    o = options(ForeshorteningModel::Membrane, 4, 3, 4, 13);
    try {
        PlateModel pm(squarePlate(), material(0.3), o);
        ADD_FAILURE() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_THAT(
            e.what(),
            HasSubstr("membraneModes = 13 is out of range; allowed: 0 (automatic) or 1..12"));
    }
    EXPECT_STREQ(flexfold::toString(ForeshorteningModel::FibreWise), "fibre");
    EXPECT_STREQ(flexfold::toString(ForeshorteningModel::Membrane), "membrane");
    EXPECT_EQ(PlateModelOptions().foreshortening, ForeshorteningModel::FibreWise);
}

TEST(Membrane, QueriesOutsideTheMembraneTablesAreRefused) {
    const PlateModel mem(squarePlate(), material(0.3),
                         options(ForeshorteningModel::Membrane, 4, 3, 4, 5));
    EXPECT_EQ(mem.getNumMembraneModes(), 5);
    EXPECT_THAT([&] { mem.calcModalData(6); },
                testing::ThrowsMessage<std::invalid_argument>(
                    HasSubstr("allowed: 1..5 (PlateModelOptions::membraneModes")));
    std::vector<double> H(36);
    EXPECT_THROW(mem.evalH(6, 0.1, 0.1, H.data(), H.data()), std::invalid_argument);
    EXPECT_THROW(mem.evalH1(0, 5, 0.1, 0.1), std::invalid_argument);
    EXPECT_THROW(mem.calcMembraneEnergy(Eigen::VectorXd::Zero(6)), std::invalid_argument);
    EXPECT_THROW(mem.calcMembraneEnergy(Eigen::VectorXd()), std::invalid_argument);
    Eigen::VectorXd bad = Eigen::VectorXd::Zero(3);
    bad(1) = std::nan("");
    EXPECT_THAT(
        [&] { mem.calcMembraneEnergyGradient(bad); },
        testing::ThrowsMessage<std::invalid_argument>(HasSubstr("eta(1) = nan is not finite")));
    // The automatic count.
    const PlateModel autoCount(squarePlate(), material(0.3),
                               options(ForeshorteningModel::Membrane, 4, 3, 4, 0));
    EXPECT_EQ(autoCount.getNumMembraneModes(), 12);
    // The fibre-wise model has no membrane energy.
    const PlateModel fib(squarePlate(), material(0.3),
                         options(ForeshorteningModel::FibreWise, 4, 3));
    EXPECT_EQ(fib.getNumMembraneModes(), 0);
    EXPECT_THAT(
        [&] { fib.calcMembraneEnergy(Eigen::VectorXd::Zero(2)); },
        testing::ThrowsMessage<std::logic_error>(HasSubstr("ForeshorteningModel::Membrane")));
    EXPECT_TRUE(fib.calcModalData(3).membraneQuartic.size() == 0);
    EXPECT_EQ(mem.calcModalData(3).membraneQuartic.rows(), 6);
}

// ------------------------------------------------- where the two agree ----

// ν = 0, rectangle, spanwise loads: the membrane prestress of any load
// t_x(x) (1 + y) is uniaxial, so the membrane solution is the fibre bundle
// and the x-forms F0, F2, F4 must coincide as matrices (the in-plane
// solutions are low-degree polynomials, inside the in-plane basis).
TEST(Membrane, PoissonZeroSpanwiseFormsEqualTheFibreWiseForms) {
    const int n = 6;
    const PlateModel fib(squarePlate(), material(0.0), options(ForeshorteningModel::FibreWise));
    const PlateModel mem(squarePlate(), material(0.0),
                         options(ForeshorteningModel::Membrane, 8, 8, 10, n));
    const ModalData a = fib.calcModalData(n), b = mem.calcModalData(n);
    for (int k : {0, 2, 4}) {
        const double rel = (a.F[k] - b.F[k]).norm() / a.F[k].norm();
        EXPECT_LT(rel, 1e-6) << "F[" << k << "]";
    }
    // So the hinge-line slopes coincide; the plate-normal ones do not (the
    // chordwise load is carried by shear, not by chordwise strings).
    for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(slope(b, i, Axis::HingeLine), slope(a, i, Axis::HingeLine),
                    1e-3 * std::abs(slope(a, i, Axis::HingeLine)));
    }
    EXPECT_GT(std::abs(slope(a, 1, Axis::PlateNormal) / slope(b, 1, Axis::PlateNormal) - 1), 0.5);
    // ...and they are CalculiX's ν = 0 values (docs/calculix.md, converged
    // at 8 x 8 to 1e-4): 0.1927, 0.0995, 5.4781, 0.0998 (FE transverse shear
    // and mesh: 0.3% on the first mode).
    const double fe[4] = {0.1927, 0.0995, 5.4781, 0.0998};
    for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(slope(b, i, Axis::HingeLine) / fe[i], 1.0, 0.01) << "mode " << i + 1;
}

// A narrow strip (1 m x 0.05 m, ν = 0.3) is a beam: both models give the
// same slopes on both axes, and the first one is Southwell's coefficient.
TEST(Membrane, NarrowStripGivesTheSameSlopesEitherWay) {
    const Planform strip = Planform::rectangle(1.0, 0.05);
    PlateModelOptions of = options(ForeshorteningModel::FibreWise, 8, 3);
    PlateModelOptions om = options(ForeshorteningModel::Membrane, 8, 3, 10, 4);
    om.inPlaneChordwiseFunctions = 4;
    const PlateModel fib(strip, material(0.3), of), mem(strip, material(0.3), om);
    const ModalData a = fib.calcModalData(4), b = mem.calcModalData(4);
    for (Axis ax : {Axis::HingeLine, Axis::PlateNormal})
        for (int i = 0; i < 4; ++i)
            EXPECT_NEAR(slope(b, i, ax) / slope(a, i, ax), 1.0, 5e-3) << "mode " << i + 1;
    EXPECT_NEAR(slope(b, 0, Axis::PlateNormal), 1.193, 0.01 * 1.193);
    EXPECT_NEAR(slope(b, 0, Axis::HingeLine), 0.193, 0.03 * 0.193);
}

// ------------------------------------------------------- CalculiX ----

// The README's table: fibre-wise and membrane slopes (5 decimals), in the
// order of kReferences.
const double kReadmeFibre[6][4] = {
    {0.19801, 0.10220, 5.04648, 0.54515}, {1.20044, 5.01643, 7.32952, 15.55516},
    {0.19463, 0.18066, 0.14798, 0.12097}, {1.20835, 4.72072, 14.91163, 32.68348},
    {0.19574, 0.16714, 0.12647, 0.13991}, {1.36709, 5.18985, 17.27070, 38.43113}};
const double kReadmeMembrane[6][4] = {
    {0.19736, 0.06363, 4.93347, 0.57174}, {1.19752, 2.05584, 6.15355, 4.37468},
    {0.19455, 0.18473, 0.15658, 0.14548}, {1.18955, 1.81620, 3.15621, 5.20240},
    {0.19988, 0.20408, 0.28615, 0.53676}, {1.27606, 2.42965, 4.88852, 8.70285}};

// The slopes of the first four modes of the three plates of docs/membrane-foreshortening.md under
// spin about the hinge line and the plate normal against CalculiX (the
// recorded finest-mesh values of docs/calculix.md; LiveCalculixReference-
// SlopesAreReproduced reruns them): every slope of the README's table to
// its five decimals; the membrane model within the README's 1.7 % of
// CalculiX (torsion-like modes 0.85 %), and closer than the fibre-wise
// model wherever the two models differ by more than 3 %. Prints the table
// of docs/membrane-foreshortening.md.
TEST(Membrane, StiffeningSlopesAgreeWithCalculix) {
    std::printf(
        "| plate | axis | mode | fibre-wise | membrane | CalculiX | fibre err | membrane err |\n");
    double worst = 0, worstTorsion = 0;
    for (const std::string name : {"square", "wide", "swept"}) {
        const Planform pf = plateByName(name);
        const PlateModel fib(pf, material(0.3), options(ForeshorteningModel::FibreWise));
        const PlateModel mem(pf, material(0.3), options(ForeshorteningModel::Membrane));
        const ModalData a = fib.calcModalData(6), b = mem.calcModalData(6);
        for (size_t r = 0; r < std::size(kReferences); ++r) {
            const Reference& ref = kReferences[r];
            if (name != ref.plate) continue;
            for (int i = 0; i < 4; ++i) {
                const double kf = slope(a, i, ref.axis), km = slope(b, i, ref.axis), ke = ref.k[i];
                const double ef = kf / ke - 1, em = km / ke - 1;
                const char* axis = ref.axis == Axis::HingeLine ? "hinge line" : "plate normal";
                std::printf("| %s | %s | %d | %.5f | %.5f | %.5f | %+.1f%% | %+.2f%% |\n",
                            name.c_str(), axis, i + 1, kf, km, ke, 100 * ef, 100 * em);
                const std::string where = name + " " + axis + " mode " + std::to_string(i + 1);
                EXPECT_NEAR(kf, kReadmeFibre[r][i], 0.5e-5 * (1 + 1e-9)) << where;
                EXPECT_NEAR(km, kReadmeMembrane[r][i], 0.5e-5 * (1 + 1e-9)) << where;
                worst = std::max(worst, std::abs(em));
                if (ref.torsionLike[i]) worstTorsion = std::max(worstTorsion, std::abs(em));
                if (std::abs(km - kf) > 0.03 * std::abs(ke))
                    EXPECT_LT(std::abs(em), std::abs(ef)) << where;
            }
        }
    }
    std::printf("membrane against CalculiX: within %.3f %% (torsion-like modes %.3f %%)\n",
                100 * worst, 100 * worstTorsion);
    EXPECT_LT(worst, 0.0175);          // "within 1.7%"
    EXPECT_LT(worstTorsion, 0.00855);  // "torsion within 0.85%"
}

// A live, coarse CalculiX run (8 x 8 graded, about 1 s): the square plate's
// bending and torsion slopes about the hinge line, within twice their
// measured deviation from the membrane model.
TEST(Membrane, LiveCoarseCalculixRunAgrees) {
    FLEXFOLD_REQUIRE_TOOL(flexfold::CalculixDriver::isAvailable(),
                          "ccx (Debian package calculix-ccx) not installed");
    const flexfold::CalculixDriver ccx;
    const auto fe = ccx.calcStiffeningSlopes(squarePlate(), material(0.3), 2,
                                             flexfold::FeMeshOptions::graded(8, 8),
                                             flexfold::SpinAxis::HingeLine);
    const PlateModel mem(squarePlate(), material(0.3), options(ForeshorteningModel::Membrane));
    const PlateModel fib(squarePlate(), material(0.3), options(ForeshorteningModel::FibreWise));
    const ModalData b = mem.calcModalData(2), a = fib.calcModalData(2);
    // Measured (docs/calculix.md: 8 x 8 graded 0.19836, 0.06489): -0.50 % and
    // -1.94 %; asserted at twice that.
    std::printf("live coarse ccx: k1 %.5f (membrane %.5f), k2 %.5f (membrane %.5f)\n", fe.slope[0],
                slope(b, 0, Axis::HingeLine), fe.slope[1], slope(b, 1, Axis::HingeLine));
    EXPECT_NEAR(slope(b, 0, Axis::HingeLine) / fe.slope[0], 1.0, 0.0101);
    EXPECT_NEAR(slope(b, 1, Axis::HingeLine) / fe.slope[1], 1.0, 0.039);
    EXPECT_GT(slope(a, 1, Axis::HingeLine) / fe.slope[1], 1.4)
        << "the fibre-wise torsion slope is far too stiff";
}

// The full CalculiX comparison rerun: the recorded reference slopes of
// docs/calculix.md (kReferences: S8R graded 0.99 at the finest meshes there,
// square 32 x 32, wide 24 x 32, swept 24 x 40, spin ratios 0.1 and 0.2) and
// the corner-twist deflections (12 x 12 graded, linear and NLGEOM) that
// StiffeningSlopesAgreeWithCalculix and CornerTwistHardensLikeCalculixNlgeom
// compare with are reproduced by a live ccx run to their printed digits.
// About 1-3 min of ccx (labelled slow). Prints the figures and the time.
TEST(Membrane, LiveCalculixReferencesAreReproduced) {
    FLEXFOLD_REQUIRE_TOOL(flexfold::CalculixDriver::isAvailable(),
                          "ccx (Debian package calculix-ccx) not installed");
    const auto t0 = std::chrono::steady_clock::now();
    const flexfold::CalculixDriver ccx;
    for (const Reference& ref : kReferences) {
        const std::string name = ref.plate;
        const flexfold::FeMeshOptions mesh =
            name == "square" ? flexfold::FeMeshOptions::graded(32, 32)
            : name == "wide" ? flexfold::FeMeshOptions::graded(24, 32)
                             : flexfold::FeMeshOptions::graded(24, 40);
        const auto fe =
            ccx.calcStiffeningSlopes(plateByName(name), material(0.3), 4, mesh,
                                     ref.axis == Axis::HingeLine ? flexfold::SpinAxis::HingeLine
                                                                 : flexfold::SpinAxis::PlateNormal);
        const char* axis = ref.axis == Axis::HingeLine ? "hinge line" : "plate normal";
        std::printf("live ccx %s %s:", name.c_str(), axis);
        for (int i = 0; i < 4; ++i) {
            std::printf(" %.5f (recorded %.5f)", fe.slope[size_t(i)], ref.k[i]);
            EXPECT_NEAR(fe.slope[size_t(i)], ref.k[i], 0.5e-5 * (1 + 1e-9))
                << name << " " << axis << " mode " << i + 1;
        }
        std::printf("\n");
    }
    // Corner twist of the square, +F at (a, 0), -F at (a, a), w at (a, 0) [mm].
    const double a = 0.3;
    const double rows[][3] = {{0.4, 1.3377, 1.3165},
                              {0.8, 2.6753, 2.5287},
                              {1.2, 4.0130, 3.6011},
                              {1.6, 5.3507, 4.5470},
                              {2.0, 6.6884, 5.3912}};
    for (const auto& row : rows) {
        const std::vector<flexfold::FePointLoad> loads{{a, 0, row[0]}, {a, a, -row[0]}};
        const std::vector<SimTK::Vec2> at{{a, 0}};
        const flexfold::FeMeshOptions mesh = flexfold::FeMeshOptions::graded(12, 12);
        const double lin =
            1e3 * ccx.calcStaticDeflection(squarePlate(), material(0.3), mesh, loads, at, false)
                      .displacementZ_m[0];
        const double nl =
            1e3 * ccx.calcStaticDeflection(squarePlate(), material(0.3), mesh, loads, at, true)
                      .displacementZ_m[0];
        std::printf(
            "live ccx corner twist F = %.1f N: linear %.4f mm (recorded %.4f), NLGEOM "
            "%.4f mm (recorded %.4f)\n",
            row[0], lin, row[1], nl, row[2]);
        EXPECT_NEAR(lin, row[1], 0.5e-4 * (1 + 1e-9)) << "F = " << row[0];
        EXPECT_NEAR(nl, row[2], 0.5e-4 * (1 + 1e-9)) << "F = " << row[0];
    }
    std::printf("live CalculiX reference run: %.1f s wall\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

// Convergence with the in-plane basis: the square plate's torsion slope
// (the most sensitive one) settles as the in-plane basis grows.
TEST(Membrane, SlopesConvergeWithTheInPlaneBasis) {
    std::vector<double> k;
    const int sizes[] = {4, 6, 8, 10, 12};
    for (int nIn : sizes) {
        const PlateModel mem(squarePlate(), material(0.3),
                             options(ForeshorteningModel::Membrane, 8, 8, nIn, 2));
        k.push_back(slope(mem.calcModalData(2), 1, Axis::HingeLine));
    }
    const double kRef = k.back();
    std::printf("square torsion slope, in-plane 4/6/8/10/12: %.5f %.5f %.5f %.5f %.5f\n", k[0],
                k[1], k[2], k[3], k[4]);
    EXPECT_GT(std::abs(k[0] / kRef - 1), 0.02);  // 4 x 4 is visibly too coarse
    EXPECT_LT(std::abs(k[1] / kRef - 1), 0.005);
    // docs/membrane-foreshortening.md: 8 x 8 is 0.11 % and 10 x 10 0.05 % from
    // 12 x 12; asserted at twice that.
    EXPECT_LT(std::abs(k[2] / kRef - 1), 0.0022);
    EXPECT_LT(std::abs(k[3] / kRef - 1), 0.001);
    EXPECT_LT(std::abs(k[2] / kRef - 1), std::abs(k[1] / kRef - 1));
    // The first (bending) slope is settled to five digits at 10 x 10.
    const PlateModel m10(squarePlate(), material(0.3),
                         options(ForeshorteningModel::Membrane, 8, 8, 10, 2));
    const PlateModel m12(squarePlate(), material(0.3),
                         options(ForeshorteningModel::Membrane, 8, 8, 12, 2));
    const double k10 = slope(m10.calcModalData(2), 0, Axis::HingeLine),
                 k12 = slope(m12.calcModalData(2), 0, Axis::HingeLine);
    std::printf("square bending slope, in-plane 10/12: %.6f %.6f\n", k10, k12);
    EXPECT_NEAR(k10, k12, 0.5e-5);
}

// ------------------------------------------ independent quadrature ----

// The moment forms, the quartic and evalH describe one field: the moments
// ∫ m g U_α and the membrane energy ½∫ εᵀAε integrated independently (own
// Gauss rule, ∇U by central differences of evalH) match ηᵀF[k]η and V4(η).
// U vanishes on the root, and is stationary against in-plane variations.
TEST(Membrane, FormsQuarticAndFieldAgreeWithIndependentQuadrature) {
    const int n = 5;
    const Planform pf = Planform::rectangle(0.3, 0.2);
    const PlateModel pm(pf, material(0.3), options(ForeshorteningModel::Membrane, 6, 5, 8, n));
    const ModalData md = pm.calcModalData(n);
    const Eigen::VectorXd eta = sampleEta(n, 0.05 * std::sqrt(pm.getMass_kg()) * 0.002, 3);
    auto none = [](double, double) { return Eigen::Vector2d(0, 0); };
    const Quadrature q = integrateMembrane(pm, eta, none);
    for (int k = 0; k < 6; ++k) {
        const double form = eta.dot(md.F[k] * eta);
        EXPECT_NEAR(q.moment[k], form, 1e-8 * std::abs(form) + 1e-14) << "F[" << k << "]";
    }
    const double V4 = pm.calcMembraneEnergy(eta);
    EXPECT_GT(V4, 0);
    EXPECT_NEAR(q.energy / V4, 1.0, 1e-5);
    // U = 0 on the root edge.
    EXPECT_LT(inPlane(pm, eta, 0.0, 0.13).norm(), 1e-18);
    // evalH1/evalH2 agree with the bulk evalH.
    std::vector<double> H1(n * n), H2(n * n);
    pm.evalH(n, 0.21, 0.07, H1.data(), H2.data());
    EXPECT_NEAR(pm.evalH1(1, 3, 0.21, 0.07), H1[1 * n + 3],
                1e-15 + 1e-12 * std::abs(H1[1 * n + 3]));
    EXPECT_NEAR(pm.evalH2(3, 1, 0.21, 0.07), H2[3 * n + 1],
                1e-15 + 1e-12 * std::abs(H2[3 * n + 1]));
    // Stationarity: an in-plane variation δU (in the in-plane basis' span,
    // zero on the root) changes the energy only to second order.
    const double Usc = inPlane(pm, eta, 0.3, 0.2).norm();
    for (int variant = 0; variant < 2; ++variant) {
        auto delta = [&](double d) {
            return [=](double x, double y) {
                const double s = x / 0.3, t = y / 0.2;
                return variant == 0 ? Eigen::Vector2d(d * s * t, d * s * s)
                                    : Eigen::Vector2d(d * s * (1 - t * t), -d * s * t);
            };
        };
        const double d = 0.3 * Usc;
        const double Ep = integrateMembrane(pm, eta, delta(d)).energy,
                     Em = integrateMembrane(pm, eta, delta(-d)).energy;
        const double second = Ep + Em - 2 * q.energy;
        EXPECT_GT(second, 0);
        EXPECT_LT(std::abs(Ep - Em), 1e-4 * second) << "variant " << variant;
    }
}

// ∇V4 and the Hessian against central differences; V4 is a quartic form
// (ηᵀ∇V4 = 4 V4); the quartic of fewer modes is the leading block.
TEST(Membrane, QuarticGradientAndHessianAreConsistent) {
    const int n = 6;
    const PlateModel pm(sweptPlate(), material(0.3),
                        options(ForeshorteningModel::Membrane, 5, 5, 6, n));
    const Eigen::VectorXd eta = sampleEta(n, 1e-3, 5);
    const double V = pm.calcMembraneEnergy(eta);
    const Eigen::VectorXd g = pm.calcMembraneEnergyGradient(eta);
    const Eigen::MatrixXd H = pm.calcMembraneEnergyHessian(eta);
    EXPECT_NEAR(eta.dot(g) / (4 * V), 1.0, 1e-12);
    EXPECT_NEAR((H - H.transpose()).norm() / H.norm(), 0.0, 1e-13);
    EXPECT_NEAR((H * eta - 3 * g).norm() / g.norm(), 0.0, 1e-12);  // ∇V4 homogeneous of degree 3
    const double h = 1e-6 * eta.norm();
    for (int i = 0; i < n; ++i) {
        Eigen::VectorXd ep = eta, em = eta;
        ep(i) += h;
        em(i) -= h;
        const double fd = (pm.calcMembraneEnergy(ep) - pm.calcMembraneEnergy(em)) / (2 * h);
        EXPECT_NEAR(fd, g(i), 1e-7 * g.norm()) << i;
        const Eigen::VectorXd fdH =
            (pm.calcMembraneEnergyGradient(ep) - pm.calcMembraneEnergyGradient(em)) / (2 * h);
        EXPECT_LT((fdH - H.col(i)).norm(), 1e-7 * H.norm()) << i;
    }
    const ModalData md4 = pm.calcModalData(4), md6 = pm.calcModalData(6);
    EXPECT_LT((md4.membraneQuartic - md6.membraneQuartic.topLeftCorner(10, 10)).norm(),
              1e-14 * md6.membraneQuartic.norm());
    EXPECT_NEAR(pm.calcMembraneEnergy(eta.head(4)) /
                    (0.5 *
                     [&] {
                         Eigen::VectorXd z(10);
                         for (int j = 0; j < 4; ++j)
                             for (int i = 0; i <= j; ++i)
                                 z(j * (j + 1) / 2 + i) = (i == j ? 1 : 2) * eta(i) * eta(j);
                         return z.dot(md4.membraneQuartic * z);
                     }()),
                1.0, 1e-12);
    // Positive semi-definite (it is an energy).
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(md6.membraneQuartic);
    EXPECT_GT(es.eigenvalues().minCoeff(), -1e-10 * es.eigenvalues().maxCoeff());
}

// The element-level entry point: addMembraneForce accumulates −∇V4 into a
// modal force and returns V4; mapped to the carrier coordinates ζ = S η of
// the equivalent mechanism as described in docs/membrane-foreshortening.md
// (f_ζ = S⁻ᵀ f_η), it is the gradient of V4(S⁻¹ζ) with respect to ζ.
TEST(Membrane, AddMembraneForceInCarrierCoordinates) {
    const int n = 5;
    const PlateModel pm(widePlate(), material(0.3),
                        options(ForeshorteningModel::Membrane, 5, 4, 6, n));
    const ModalData md = pm.calcModalData(n);
    const flexfold::EquivalentMechanism mech = flexfold::EquivalentMechanism::build(md, {}, true);
    const Eigen::MatrixXd& W = md.membraneQuartic;
    const Eigen::VectorXd eta = sampleEta(n, 2e-3, 9);
    const Eigen::VectorXd z = mech.S * eta;
    Eigen::VectorXd f = Eigen::VectorXd::Constant(n, 1.5);  // accumulates
    const double V =
        flexfold::internal::addMembraneForce(W.data(), int(W.rows()), n, eta.data(), f.data());
    EXPECT_NEAR(V / pm.calcMembraneEnergy(eta), 1.0, 1e-13);
    const Eigen::VectorXd fEta = f - Eigen::VectorXd::Constant(n, 1.5);
    const Eigen::VectorXd fZeta = mech.Sinv.transpose() * fEta;
    auto energyOfZ = [&](const Eigen::VectorXd& zz) {
        const Eigen::VectorXd e = mech.Sinv * zz;
        return flexfold::internal::calcMembraneEnergy(W.data(), int(W.rows()), n, e.data());
    };
    const double h = 1e-6 * z.norm();
    for (int k = 0; k < n; ++k) {
        Eigen::VectorXd zp = z, zm = z;
        zp(k) += h;
        zm(k) -= h;
        EXPECT_NEAR(-(energyOfZ(zp) - energyOfZ(zm)) / (2 * h), fZeta(k), 1e-7 * fZeta.norm()) << k;
    }
}

// A cantilever bending mode is nearly developable, a twist is not: the
// quartic stiffens twist far more than bending at equal deflection.
TEST(Membrane, TwistStoresMembraneEnergyBendingHardlyAny) {
    const PlateModel pm(squarePlate(), material(0.3),
                        options(ForeshorteningModel::Membrane, 6, 6, 8, 2));
    const double tip0 = pm.evalMode(0, 0.3, 0.0).w, tip1 = pm.evalMode(1, 0.3, 0.0).w;
    Eigen::VectorXd bend(2), twist(2);
    bend << 0.004 / tip0, 0;
    twist << 0, 0.004 / tip1;  // 2 thicknesses at the tip corner each
    EXPECT_GT(pm.calcMembraneEnergy(twist), 100 * pm.calcMembraneEnergy(bend));  // about 630
}

// --------------------------------------------------- quartic hardening ----

// Static twist of the 0.3 m square (opposite tip-corner loads +F at (a, 0),
// −F at (a, a)) up to 3 thicknesses: K η + ∇V4(η) = Q by Newton, against
// CalculiX with NLGEOM (docs/calculix.md: 12 x 12 graded S8R, w at (a, 0)).
TEST(Membrane, CornerTwistHardensLikeCalculixNlgeom) {
    const int n = 36;
    const PlateModel pm(squarePlate(), material(0.3),
                        options(ForeshorteningModel::Membrane, 6, 6, 10, n));
    const double a = 0.3, h = 0.002;
    Eigen::VectorXd phiA(n), phiB(n), om2(n);
    for (int i = 0; i < n; ++i) {
        phiA(i) = pm.evalMode(i, a, 0).w;
        phiB(i) = pm.evalMode(i, a, a).w;
        om2(i) = std::pow(pm.getNaturalFrequency_rad_s(i), 2);
    }
    struct Row {
        double F, wLin_mm, wNl_mm;
    };
    const Row rows[] = {{0.4, 1.3377, 1.3165},
                        {0.8, 2.6753, 2.5287},
                        {1.2, 4.0130, 3.6011},
                        {1.6, 5.3507, 4.5470},
                        {2.0, 6.6884, 5.3912}};
    Eigen::VectorXd eta = Eigen::VectorXd::Zero(n);
    for (const Row& r : rows) {
        const Eigen::VectorXd Q = r.F * (phiA - phiB);
        const double wLin = phiA.dot(Q.cwiseQuotient(om2));
        int it = 0;
        for (; it < 30; ++it) {
            const Eigen::VectorXd res =
                om2.cwiseProduct(eta) + pm.calcMembraneEnergyGradient(eta) - Q;
            const Eigen::MatrixXd J =
                Eigen::MatrixXd(om2.asDiagonal()) + pm.calcMembraneEnergyHessian(eta);
            const Eigen::VectorXd d = J.ldlt().solve(res);
            eta -= d;
            if (d.norm() < 1e-12 * eta.norm()) break;
        }
        ASSERT_LT(it, 30) << "Newton did not converge at F = " << r.F;
        const double wNl = phiA.dot(eta);
        std::printf(
            "F = %.1f N: linear %.3f h (FE %.3f h), nonlinear %.3f h (FE %.3f h), ratio %.4f (FE "
            "%.4f)\n",
            r.F, wLin / h, r.wLin_mm * 1e-3 / h, wNl / h, r.wNl_mm * 1e-3 / h, wNl / wLin,
            r.wNl_mm / r.wLin_mm);
        // Measured: linear -0.60 %, nonlinear -0.40 ... -0.61 %, ratio within
        // 0.21 %; asserted at about twice that.
        EXPECT_NEAR(wLin / (r.wLin_mm * 1e-3), 1.0, 0.012) << "F = " << r.F;
        EXPECT_NEAR(wNl / (r.wNl_mm * 1e-3), 1.0, 0.0125) << "F = " << r.F;
        EXPECT_NEAR((wNl / wLin) / (r.wNl_mm / r.wLin_mm), 1.0, 0.0045) << "F = " << r.F;
        if (r.F == 2.0) {
            EXPECT_NEAR(wNl / h, 2.685, 0.5e-3);  // the README's figures
            EXPECT_NEAR(r.wNl_mm * 1e-3 / h, 2.696, 0.5e-3);
        }
    }
}

// ------------------------------------------------- the Simbody element ----

// FlexiblePlate built on the membrane model: nothing in the mechanism
// changes, and its own linearisation about the steady spin reproduces the
// slope of the forms (and CalculiX's torsion slope).
TEST(Membrane, FlexiblePlateLinearisationGivesTheMembraneSlope) {
    using namespace SimTK;
    auto model = std::make_shared<PlateModel>(squarePlate(), material(0.3),
                                              options(ForeshorteningModel::Membrane, 6, 6, 8, 4));
    const ModalData md = model->calcModalData(4);
    const double w0 = model->getNaturalFrequency_rad_s(0);
    for (int mode : {0, 1}) {
        std::vector<double> O2, W2;
        for (double r : {0.0, 0.15, 0.3}) {
            MultibodySystem system;
            SimbodyMatterSubsystem matter(system);
            GeneralForceSubsystem forces(system);
            const Rotation R(UnitVec3(0, 1, 0), ZAxis);  // Pin about the hinge line (y)
            MobilizedBody::Pin hinge(matter.Ground(), Transform(R),
                                     Body::Rigid(MassProperties(0, Vec3(0), Inertia(0))),
                                     Transform(R));
            flexfold::FlexiblePlateOptions o;
            o.numModes = 4;
            flexfold::FlexiblePlate plate(forces, hinge, model, o);
            Motion::Steady(hinge, r * w0);
            State s = system.realizeTopology();
            system.realize(s, Stage::Velocity);
            const auto lin = flexfold::linearize(system, s, {&plate});
            const double w = 2 * Pi * lin.frequencies_Hz.at(mode);
            O2.push_back(r * r * w0 * w0);
            W2.push_back(w * w);
        }
        const double k = (W2.back() - W2.front()) / (O2.back() - O2.front());
        EXPECT_NEAR(k, slope(md, mode, Axis::HingeLine),
                    0.01 * std::abs(slope(md, mode, Axis::HingeLine)) + 2e-4)
            << "mode " << mode + 1;
        EXPECT_NEAR(k, kReferences[0].k[mode], 0.10 * kReferences[0].k[mode])
            << "mode " << mode + 1;
    }
}

// The Kane-Ryan-Banerjee spin-up benchmark with the membrane
// model: for the beam-like plate (ν = 0, one chordwise function) the
// membrane field is the fibre-wise one, so the spin-up must give the same tip
// history as the fibre-wise run of runSpinup, with or without the quartic
// membrane potential (a developable bending stores no membrane energy).
TEST(Membrane, KaneSpinupIsUnchangedForTheBeamLikePlate) {
    using namespace SimTK;
    flexfold::SpinupOptions fibre;
    fibre.profile.finalRate_rad_s = 6;
    fibre.fidelity = flexfold::Fidelity::Nonlinear;
    fibre.numModes = 4;
    fibre.reportInterval_s = 0.05;
    const flexfold::SpinupResult ref = flexfold::runSpinup(fibre);
    ASSERT_FALSE(ref.diverged) << ref.stopReason;

    const auto beamModel = fibre.beam.makePlateModel();
    PlateModelOptions po = beamModel->getOptions();
    po.foreshortening = ForeshorteningModel::Membrane;
    po.inPlaneChordwiseFunctions = 2;
    const auto model =
        std::make_shared<const PlateModel>(beamModel->getPlanform(), beamModel->getMaterial(), po);
    for (bool quartic : {false, true}) {
        MultibodySystem system;
        SimbodyMatterSubsystem matter(system);
        GeneralForceSubsystem forces(system);
        const Rotation R(UnitVec3(0, -1, 0), ZAxis);  // hub axis -y_F, as runSpinup
        MobilizedBody::Pin hub(matter.Ground(), Transform(R),
                               Body::Rigid(MassProperties(0, Vec3(0), Inertia(0))), Transform(R));
        flexfold::FlexiblePlateOptions o;
        o.fidelity = flexfold::Fidelity::Nonlinear;
        o.numModes = 4;
        o.membraneEnergy = quartic;
        flexfold::FlexiblePlate plate(forces, hub, model, o);
        Motion::Custom(hub, new flexfold::internal::PrescribedSpinupMotion(fibre.profile));
        State s = system.realizeTopology();
        RungeKuttaMersonIntegrator integ(system);
        integ.setAccuracy(fibre.integration.accuracy);
        integ.initialize(s);
        const double L = fibre.beam.length_m, yTip = 0.5 * fibre.beam.chord_m;
        double maxDiff = 0, minTip = 0;
        for (const flexfold::SpinupSample& smp : ref.history) {
            while (integ.getTime() < smp.t_s * (1 - 1e-14)) integ.stepTo(smp.t_s);
            const double w = plate.calcDeflection(integ.getState(), L, yTip);
            maxDiff = std::max(maxDiff, std::abs(w - smp.tipDeflection_m));
            minTip = std::min(minTip, w);
        }
        std::printf(
            "membrane spin-up (quartic %d): min tip %.6f m (fibre-wise %.6f m), max difference "
            "%.3g m\n",
            int(quartic), minTip, ref.minTipDeflection_m, maxDiff);
        // The README: the fibre-wise history to 6e-6 m (measured 6.1e-6 m, asserted
        // at twice that), min tip -0.575859 m.
        EXPECT_NEAR(minTip, ref.minTipDeflection_m, 2e-6) << "quartic " << quartic;
        EXPECT_NEAR(minTip, -0.575859, 0.5e-6) << "quartic " << quartic;
        EXPECT_LT(maxDiff, 1.25e-5) << "quartic " << quartic;
    }
}

}  // namespace membrane_test
