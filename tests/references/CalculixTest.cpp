// Tests of the CalculiX (ccx) driver: the deck it writes, its error paths,
// and ccx's results against independent values (Leissa's plate frequencies,
// Euler-Bernoulli beam frequencies and Southwell coefficients, the elastica,
// Maxwell-Betti reciprocity). Tests that run ccx skip when it is missing
// (fail in CI: FLEXFOLD_REQUIRE_TOOL).
#include "flexfold/references/CalculixDriver.h"

#include "support/ScratchDir.h"
#include "support/TestSupport.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>

using namespace flexfold;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The work folders of the tests that choose where ccx runs, removed at exit.
const flexfold::test::ScratchDir scratch("flexfold-calculix-test-");

#define REQUIRE_CCX()                                    \
    FLEXFOLD_REQUIRE_TOOL(CalculixDriver::isAvailable(), \
                          "ccx (Debian package calculix-ccx) not installed")

Material aluminium(double h, double nu) {
    Material m;
    m.youngsModulus_Pa = 70e9;
    m.poissonRatio = nu;
    m.density_kg_m3 = 2700;
    m.thickness_m = h;
    return m;
}

double flexuralRigidity(const Material& m) {
    return m.youngsModulus_Pa * std::pow(m.thickness_m, 3) /
           (12 * (1 - m.poissonRatio * m.poissonRatio));
}

// lambda = omega a^2 sqrt(rho h / D), a = span.
double lambdaOf(double omega, const Planform& p, const Material& m) {
    return omega * p.span_m * p.span_m *
           std::sqrt(m.density_kg_m3 * m.thickness_m / flexuralRigidity(m));
}

// A narrow strip, span 1 m, chord 0.05 m, h = 5 mm, nu = 0: a beam with
// EI = D c.
Planform narrowStrip() {
    return Planform::rectangle(1.0, 0.05);
}

// Cantilever beam functions on [0, 1] (beta_n roots of cos b cosh b = -1).
const double kBeta[3] = {1.8751040687119611, 4.6940911329741745, 7.8547574382376126};
double beamPhi(int n, double x) {
    const double b = kBeta[n];
    const double s = (std::sinh(b) - std::sin(b)) / (std::cosh(b) + std::cos(b));
    return std::cosh(b * x) - std::cos(b * x) - s * (std::sinh(b * x) - std::sin(b * x));
}
double beamPhiPrime(int n, double x) {
    const double b = kBeta[n];
    const double s = (std::sinh(b) - std::sin(b)) / (std::cosh(b) + std::cos(b));
    return b * (std::sinh(b * x) + std::sin(b * x) - s * (std::cosh(b * x) - std::cos(b * x)));
}
double simpson(const std::function<double(double)>& f, int n = 2000) {
    const double h = 1.0 / n;
    double s = f(0) + f(1);
    for (int k = 1; k < n; ++k) s += (k % 2 ? 4 : 2) * f(k * h);
    return s * h / 3;
}
// Southwell coefficient of a cantilever beam spinning about an axis
// through its root, perpendicular to the bending plane: first-order
// perturbation with the centrifugal tension T(x) = m Omega^2 (L^2 - x^2)/2,
// K_n = int T phi'^2 / (Omega^2 int m phi^2)  (L = 1).
double southwell(int n) {
    return simpson([n](double x) { return 0.5 * (1 - x * x) * std::pow(beamPhiPrime(n, x), 2); }) /
           simpson([n](double x) { return std::pow(beamPhi(n, x), 2); });
}

std::string messageOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "(no exception)";
}

// Indices of the out-of-plane modes, ascending.
std::vector<int> outOfPlaneModes(const FeFrequencyResult& r) {
    std::vector<int> idx;
    for (int i = 0; i < int(r.omega_rad_s.size()); ++i)
        if (r.isOutOfPlane(i)) idx.push_back(i);
    return idx;
}

}  // namespace

// ------------------------------------------------------------- the deck ----

TEST(CalculixDeck, WritesClampedShellModel) {
    const Planform p = Planform::rectangle(0.3, 0.2);
    FeMeshOptions o;
    o.spanwiseElements = 3;
    o.chordwiseElements = 2;
    std::ostringstream deck;
    CalculixDriver::writeDeck(deck, CalculixDriver::DeckKind::Frequency, p, Material(), o, 4);
    const std::string s = deck.str();
    EXPECT_NE(s.find("*ELEMENT, TYPE=S8R, ELSET=EALL"), std::string::npos);
    EXPECT_NE(s.find("*SHELL SECTION, ELSET=EALL, MATERIAL=PLATE\n0.002\n"), std::string::npos);
    EXPECT_NE(s.find("*ELASTIC\n10000000000, 0.3\n*DENSITY\n1600\n"), std::string::npos);
    EXPECT_NE(s.find("*BOUNDARY\nNROOT, 1, 6\n"), std::string::npos);
    EXPECT_NE(s.find("*FREQUENCY\n4\n"), std::string::npos);

    const FeMesh m8 = CalculixDriver::buildMesh(p, o);
    // Serendipity grid: (2nx+1)(2ny+1) points minus the nx ny element centres.
    EXPECT_EQ(m8.nodes.size(), std::size_t(7 * 5 - 6));
    EXPECT_EQ(m8.elements.size(), std::size_t(6));
    EXPECT_EQ(m8.rootNodes.size(), std::size_t(5));
    for (int k : m8.rootNodes) EXPECT_NEAR(m8.nodes[k][0], 0.0, 1e-15);

    o.element = ShellElementType::S4;
    const FeMesh m4 = CalculixDriver::buildMesh(p, o);
    EXPECT_EQ(m4.nodes.size(), std::size_t(4 * 3));
    EXPECT_EQ(m4.elements.front().size(), std::size_t(4));
    EXPECT_EQ(m4.rootNodes.size(), std::size_t(3));
}

TEST(CalculixDeck, SpinDeckIsNonlinearStaticThenPerturbationFrequency) {
    const Planform p = Planform::rectangle(0.3, 0.2);
    std::ostringstream hinge, normal;
    CalculixDriver::writeDeck(hinge, CalculixDriver::DeckKind::SpinFrequency, p, Material(),
                              FeMeshOptions(), 3, SpinAxis::HingeLine, 3.0);
    CalculixDriver::writeDeck(normal, CalculixDriver::DeckKind::SpinFrequency, p, Material(),
                              FeMeshOptions(), 3, SpinAxis::PlateNormal, 3.0);
    const std::string h = hinge.str(), n = normal.str();
    EXPECT_NE(h.find("*STEP, NLGEOM\n*STATIC"), std::string::npos);
    EXPECT_NE(h.find("EALL, CENTRIF, 9, 0., 0., 0., 0., 1., 0."), std::string::npos) << h;
    EXPECT_NE(n.find("EALL, CENTRIF, 9, 0., 0., 0., 0., 0., 1."), std::string::npos);
    EXPECT_NE(h.find("*STEP, PERTURBATION\n*FREQUENCY\n3\n"), std::string::npos);
}

TEST(CalculixDeck, MeshFollowsSweptPlanform) {
    Planform p;
    p.span_m = 0.2;
    p.leadingEdgeSweep_rad = 27 * kPi / 180;
    p.trailingEdgeSweep_rad = -4 * kPi / 180;
    p.rootChord_m =
        0.8 - 0.4 * (std::tan(p.leadingEdgeSweep_rad) - std::tan(p.trailingEdgeSweep_rad));
    FeMeshOptions o;
    o.spanwiseElements = 4;
    o.chordwiseElements = 6;
    o.spanwiseGrading = 0.5;
    o.chordwiseGrading = 0.9;
    const FeMesh mesh = CalculixDriver::buildMesh(p, o);
    // Element areas (corner polygon, straight edges) sum to the trapezoid.
    double area = 0;
    for (const auto& el : mesh.elements) {
        for (int k = 0; k < 4; ++k) {
            const SimTK::Vec2& a = mesh.nodes[el[k]];
            const SimTK::Vec2& b = mesh.nodes[el[(k + 1) % 4]];
            area += 0.5 * (a[0] * b[1] - b[0] * a[1]);  // > 0: counter-clockwise
        }
    }
    const double tipChord = p.rootChord_m + p.span_m * (std::tan(p.trailingEdgeSweep_rad) -
                                                        std::tan(p.leadingEdgeSweep_rad));
    EXPECT_NEAR(area, 0.5 * p.span_m * (p.rootChord_m + tipChord), 1e-14);
    // Every node lies between the edges; the extreme ones on them.
    for (const SimTK::Vec2& q : mesh.nodes) {
        EXPECT_GE(q[1], q[0] * std::tan(p.leadingEdgeSweep_rad) - 1e-14);
        EXPECT_LE(q[1], p.rootChord_m + q[0] * std::tan(p.trailingEdgeSweep_rad) + 1e-14);
    }
    // S8R mid-side nodes sit at the middle of their element edges, and the
    // graded mesh is finer at the root than at the tip.
    for (const auto& el : mesh.elements)
        for (int k = 0; k < 4; ++k) {
            const SimTK::Vec2 mid = 0.5 * (mesh.nodes[el[k]] + mesh.nodes[el[(k + 1) % 4]]);
            EXPECT_NEAR((mesh.nodes[el[4 + k]] - mid).norm(), 0.0, 1e-14);
        }
    const double rootWidth = mesh.nodes[mesh.elements.front()[1]][0];
    const double tipWidth = p.span_m - mesh.nodes[mesh.elements.back()[0]][0];
    EXPECT_LT(rootWidth, 0.6 * tipWidth);
}

TEST(CalculixDeck, RefusesBadInput) {
    const Planform good = Planform::rectangle(0.3, 0.2);
    const Material mat;
    const FeMeshOptions mesh;
    const auto deck = [&](const Planform& p, const Material& m, const FeMeshOptions& o, int n,
                          double omega) {
        return messageOf([&] {
            std::ostringstream s;
            CalculixDriver::writeDeck(s, CalculixDriver::DeckKind::SpinFrequency, p, m, o, n,
                                      SpinAxis::HingeLine, omega);
        });
    };
    FeMeshOptions coarse;
    coarse.spanwiseElements = 1;
    EXPECT_NE(deck(good, mat, coarse, 3, 1).find("spanwise element count 1 must be in [2, 400]"),
              std::string::npos);
    coarse = FeMeshOptions();
    coarse.chordwiseGrading = 1;
    EXPECT_NE(deck(good, mat, coarse, 3, 1).find("chordwise grading 1 must be in [0, 1)"),
              std::string::npos);
    coarse = FeMeshOptions();
    coarse.chordwiseElements = 401;
    EXPECT_NE(deck(good, mat, coarse, 3, 1).find("chordwise element count 401"), std::string::npos);
    EXPECT_NE(deck(good, mat, mesh, 0, 1).find("number of modes 0 must be in [1, 200]"),
              std::string::npos);
    EXPECT_NE(deck(good, mat, mesh, 3, -1).find("spin rate -1 rad/s"), std::string::npos);
    Planform p = good;
    p.span_m = 0;
    EXPECT_NE(deck(p, mat, mesh, 3, 1).find("span 0 m must be > 0"), std::string::npos);
    p = good;
    p.rootChord_m = -0.1;
    EXPECT_NE(deck(p, mat, mesh, 3, 1).find("root chord -0.1 m must be > 0"), std::string::npos);
    p = good;
    p.leadingEdgeSweep_rad = 1.2;
    p.trailingEdgeSweep_rad = -1.2;
    EXPECT_NE(deck(p, mat, mesh, 3, 1).find("tip chord"), std::string::npos);
    Material m = mat;
    m.poissonRatio = 0.5;
    EXPECT_NE(deck(good, m, mesh, 3, 1).find("Poisson's ratio 0.5 must be in (-1, 0.5)"),
              std::string::npos);
    m = mat;
    m.thickness_m = 0;
    EXPECT_NE(deck(good, m, mesh, 3, 1).find("thickness 0 m must be > 0"), std::string::npos);
    m = mat;
    m.density_kg_m3 = NAN;
    EXPECT_NE(deck(good, m, mesh, 3, 1).find("density"), std::string::npos);

    CalculixOptions opt;
    opt.timeout_s = 0;
    EXPECT_NE(messageOf([&] { CalculixDriver d(opt); }).find("timeout 0 s must be > 0"),
              std::string::npos);
    const CalculixDriver driver;
    EXPECT_NE(messageOf([&] {
                  driver.calcStaticDeflection(good, mat, mesh, {{0.4, 0.1, 1.0}}, {}, false);
              }).find("point load at (0.4, 0.1) m lies outside the planform"),
              std::string::npos);
    EXPECT_NE(
        messageOf([&] {
            driver.calcStaticDeflection(good, mat, mesh, {{0.3, 0.1, 1.0}}, {{0.1, 0.25}}, false);
        }).find("output point (0.1, 0.25) m lies outside"),
        std::string::npos);
    EXPECT_NE(messageOf([&] {
                  driver.calcStiffeningSlopes(good, mat, 2, mesh, SpinAxis::HingeLine, {0.1, 6});
              }).find("spin ratio Omega/omega_1 6 must be in (0, 5]"),
              std::string::npos);
    EXPECT_NE(messageOf([&] {
                  driver.calcStiffeningSlopes(good, mat, 2, mesh, SpinAxis::HingeLine, {});
              }).find("at least one spin ratio"),
              std::string::npos);
}

// ------------------------------------------------------- running ccx -------

TEST(CalculixDriver, MissingExecutableIsReported) {
    CalculixOptions opt;
    opt.executable = "/nonexistent/ccx";
    const CalculixDriver driver(opt);
    const std::string msg =
        messageOf([&] { driver.calcFrequencies(Planform::rectangle(0.3, 0.2), Material(), 2); });
    EXPECT_NE(msg.find("'/nonexistent/ccx' was not found"), std::string::npos) << msg;
    EXPECT_NE(msg.find("calculix-ccx"), std::string::npos) << msg;
}

TEST(CalculixDriver, FailedRunKeepsDeckAndReportsExitCode) {
    const fs::path parent = scratch.freshDir("fail");
    CalculixOptions opt;
    opt.executable = "/bin/false";  // exits 1 without output
    opt.workDirectoryParent = parent.string();
    const std::string msg = messageOf(
        [&] { CalculixDriver(opt).calcFrequencies(Planform::rectangle(0.3, 0.2), Material(), 2); });
    EXPECT_NE(msg.find("exited with code 1"), std::string::npos) << msg;
    const auto at = msg.find("kept in ");
    ASSERT_NE(at, std::string::npos) << msg;
    const std::string dir = msg.substr(at + 8, msg.find('\n', at) - at - 8);
    EXPECT_TRUE(fs::exists(fs::path(dir) / "job.inp")) << dir;
}

TEST(CalculixDriver, TimeoutKillsCcxWithClearError) {
    REQUIRE_CCX();
    const fs::path parent = scratch.freshDir("timeout");
    CalculixOptions opt;
    opt.timeout_s = 0.02;
    opt.workDirectoryParent = parent.string();
    FeMeshOptions big;  // seconds of work, killed after 20 ms
    big.spanwiseElements = big.chordwiseElements = 40;
    const std::string msg = messageOf([&] {
        CalculixDriver(opt).calcFrequencies(Planform::rectangle(0.3, 0.3), Material(), 5, big);
    });
    EXPECT_NE(msg.find("exceeded the timeout of 0.02 s"), std::string::npos) << msg;
}

TEST(CalculixDriver, SuccessfulRunLeavesNoDirectory) {
    REQUIRE_CCX();
    const fs::path parent = scratch.freshDir("clean");
    CalculixOptions opt;
    opt.workDirectoryParent = parent.string();
    FeMeshOptions o;
    o.spanwiseElements = o.chordwiseElements = 2;
    CalculixDriver(opt).calcFrequencies(Planform::rectangle(0.3, 0.3), Material(), 1, o);
    EXPECT_TRUE(fs::is_empty(parent));
}

// ------------------------------------------------------ frequencies --------

// Leissa (1969), square CFFF plate, nu = 0.3: lambda = 3.492, 8.525, 21.43,
// 27.33, 31.11.
TEST(CalculixFrequency, SquareCantileverMatchesLeissa) {
    REQUIRE_CCX();
    const Planform p = Planform::rectangle(1.0, 1.0);
    const Material m = aluminium(0.01, 0.3);
    const double leissa[5] = {3.492, 8.525, 21.43, 27.33, 31.11};
    const CalculixDriver driver;
    FeMeshOptions s8r;  // 8 x 8 S8R
    FeMeshOptions s4;
    s4.element = ShellElementType::S4;
    s4.spanwiseElements = s4.chordwiseElements = 16;
    // The README: 8 x 8 S8R within 0.75 % of Leissa (largest: mode 1, +0.753 %);
    // 16 x 16 S4 within 1.5 % (largest: mode 5, +1.26 %).
    for (const FeMeshOptions& o : {s8r, s4}) {
        const bool isS4 = o.element == ShellElementType::S4;
        const FeFrequencyResult r = driver.calcFrequencies(p, m, 5, o);
        double worst = 0;
        for (int i = 0; i < 5; ++i) {
            EXPECT_TRUE(r.isOutOfPlane(i));
            const double e = lambdaOf(r.omega_rad_s[i], p, m) / leissa[i] - 1;
            worst = std::max(worst, std::abs(e));
            EXPECT_NEAR(e, 0.0, isS4 ? 0.015 : 0.00755)
                << "mode " << i + 1 << (isS4 ? " S4" : " S8R");
            EXPECT_NEAR(r.frequencies_Hz[i], r.omega_rad_s[i] / (2 * kPi), 1e-12);
        }
        std::printf("square CFFF %s: within %.3f %% of Leissa\n", isS4 ? "S4 16x16" : "S8R 8x8",
                    100 * worst);
    }
}

// S8R converges from above towards the converged Ritz values of the README
// (3.471, 8.506, 21.28, 27.20, 30.96): the error shrinks at every refinement.
TEST(CalculixFrequency, SquareCantileverConvergesUnderMeshRefinement) {
    REQUIRE_CCX();
    const Planform p = Planform::rectangle(1.0, 1.0);
    const Material m = aluminium(0.01, 0.3);
    const double converged[5] = {3.471, 8.506, 21.28, 27.20, 30.96};
    const CalculixDriver driver;
    std::vector<std::vector<double>> err;
    for (int n : {4, 8, 16}) {
        FeMeshOptions o;
        o.spanwiseElements = o.chordwiseElements = n;
        const FeFrequencyResult r = driver.calcFrequencies(p, m, 5, o);
        err.emplace_back();
        for (int i = 0; i < 5; ++i)
            err.back().push_back(std::abs(lambdaOf(r.omega_rad_s[i], p, m) / converged[i] - 1));
    }
    for (int i = 0; i < 5; ++i) {
        EXPECT_LT(err[1][i], err[0][i]) << "mode " << i + 1;
        EXPECT_LT(err[2][i], err[1][i]) << "mode " << i + 1;
        EXPECT_LT(err[2][i], 0.007) << "mode " << i + 1;
    }
}

// With nu = 0.3 the clamped root corners are singular points of the plate
// solution; a mesh graded towards them converges much faster: 8 x 8 graded
// beats 16 x 16 uniform against the converged Kirchhoff value 3.471 of the
// first mode (the shell's transverse shear, h/a = 0.01, lowers the FE limit
// by about 0.1%, so the comparison is made where the errors are larger).
TEST(CalculixFrequency, GradedMeshConvergesFaster) {
    REQUIRE_CCX();
    const Planform p = Planform::rectangle(1.0, 1.0);
    const Material m = aluminium(0.01, 0.3);
    const CalculixDriver driver;
    FeMeshOptions uniform;
    uniform.spanwiseElements = uniform.chordwiseElements = 16;
    const FeMeshOptions graded = FeMeshOptions::graded(8, 8);
    const FeFrequencyResult u = driver.calcFrequencies(p, m, 1, uniform);
    const FeFrequencyResult g = driver.calcFrequencies(p, m, 1, graded);
    const double eu = lambdaOf(u.omega_rad_s[0], p, m) / 3.471 - 1;
    const double eg = lambdaOf(g.omega_rad_s[0], p, m) / 3.471 - 1;
    EXPECT_LT(std::abs(eg), 0.5 * std::abs(eu));
    EXPECT_LT(std::abs(eg), 0.003);
}

// Euler-Bernoulli cantilever: lambda = 3.516, 22.03, 61.70 (nu = 0, so that
// D c = EI).
TEST(CalculixFrequency, NarrowPlateMatchesEulerBernoulli) {
    REQUIRE_CCX();
    const Planform p = narrowStrip();
    const Material m = aluminium(0.005, 0.0);
    FeMeshOptions o;
    o.spanwiseElements = 20;
    o.chordwiseElements = 2;
    const FeFrequencyResult r = CalculixDriver().calcFrequencies(p, m, 6, o);
    const std::vector<int> bending = outOfPlaneModes(r);
    ASSERT_GE(bending.size(), std::size_t(3));
    const double eb[3] = {3.516, 22.03, 61.70};
    for (int n = 0; n < 3; ++n)
        EXPECT_NEAR(lambdaOf(r.omega_rad_s[bending[n]], p, m) / eb[n], 1.0, 0.01)
            << "mode " << n + 1;

    // The shapes are the beam functions: MAC of w along the mid-chord line.
    for (int n = 0; n < 3; ++n) {
        std::vector<double> fe, beam;
        for (int k = 0; k <= 40; ++k) {
            const double x = k / 40.0;
            fe.push_back(r.evalModeW(bending[n], x, 0.025));
            beam.push_back(beamPhi(n, x));
        }
        EXPECT_GT(calcModalAssurance(fe, beam), 0.9999) << "mode " << n + 1;
    }
    // Interpolation reproduces the nodal values at the nodes.
    for (std::size_t k = 0; k < r.mesh.nodes.size(); k += 7)
        EXPECT_NEAR(r.evalModeW(0, r.mesh.nodes[k][0], r.mesh.nodes[k][1]), r.modeShapeW[0][k],
                    1e-12 * std::abs(r.modeShapeW[0].back()) + 1e-15);
}

// ------------------------------------------------------------ spin ---------

TEST(CalculixSpin, ZeroSpinReproducesTheFrequencyStep) {
    REQUIRE_CCX();
    const Planform p = Planform::rectangle(0.3, 0.3);
    FeMeshOptions o;
    o.spanwiseElements = o.chordwiseElements = 4;
    const CalculixDriver driver;
    const FeFrequencyResult a = driver.calcFrequencies(p, Material(), 4, o);
    const FeFrequencyResult b =
        driver.calcFrequenciesUnderSpin(p, Material(), 4, o, SpinAxis::PlateNormal, 0.0);
    for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(b.eigenvalue_rad2_s2[i] / a.eigenvalue_rad2_s2[i], 1.0, 1e-6);
}

// A narrow strip under steady spin. About the plate normal the deflection w
// is along the spin axis (flapwise): d(omega^2)/d(Omega^2) = K_n, the
// Southwell coefficient (1.193, 6.478). About the hinge line w lies in the
// plane of rotation (lagwise): K_n - 1, because ccx's perturbation step
// includes the centrifugal load stiffness -rho Omega^2 (I - e e^T).
TEST(CalculixSpin, BeamStiffeningSlopesFlapwiseAndLagwise) {
    REQUIRE_CCX();
    const Planform p = narrowStrip();
    const Material m = aluminium(0.005, 0.0);
    FeMeshOptions o;
    o.spanwiseElements = 20;
    o.chordwiseElements = 2;
    const double K1 = southwell(0), K2 = southwell(1);
    EXPECT_NEAR(K1, 1.1933, 1e-4);  // the published first-mode value
    const CalculixDriver driver;
    const FeStiffeningResult normal =
        driver.calcStiffeningSlopes(p, m, 2, o, SpinAxis::PlateNormal);
    const FeStiffeningResult hinge = driver.calcStiffeningSlopes(p, m, 2, o, SpinAxis::HingeLine);
    std::printf(
        "strip slopes: normal %.5f, %.5f (Southwell %.5f, %.5f); hinge line %.5f, %.5f "
        "(%.5f, %.5f)\n",
        normal.slope[0], normal.slope[1], K1, K2, hinge.slope[0], hinge.slope[1], K1 - 1, K2 - 1);
    // The README's figures, 1.1927 and 0.1928, to their digits; each slope
    // within twice its measured deviation from beam theory.
    EXPECT_NEAR(normal.slope[0], 1.1927, 0.5e-4);
    EXPECT_NEAR(hinge.slope[0], 0.1928, 0.5e-4);
    EXPECT_NEAR(normal.slope[0] / K1, 1.0, 1e-3);
    EXPECT_NEAR(normal.slope[1] / K2, 1.0, 1e-5);
    EXPECT_NEAR(hinge.slope[0] / (K1 - 1), 1.0, 6e-3);
    EXPECT_NEAR(hinge.slope[1] / (K2 - 1), 1.0, 1e-4);
    for (const FeStiffeningResult* r : {&normal, &hinge}) {
        ASSERT_EQ(r->spinRates_rad_s.size(), std::size_t(3));
        EXPECT_NEAR(r->spinRates_rad_s[2], 0.2 * r->omega0_rad_s[0], 1e-12);
        for (int i = 0; i < 2; ++i) {
            EXPECT_LT(r->fitResidual[i], 1e-4);  // omega^2 is linear in Omega^2
            for (std::size_t j = 1; j < r->matchedMac.size(); ++j) {
                EXPECT_EQ(r->matchedIndex[j][i], i);
                EXPECT_GT(r->matchedMac[j][i], 0.999);
            }
        }
    }
    // The axes differ by the spin softening alone (the strip's prestress is
    // the same spanwise tension about either axis).
    EXPECT_NEAR(normal.slope[0] - hinge.slope[0], 1.0, 0.01);
}

// ------------------------------------------------------------ static -------

// Tip load P on the strip: linear w = P L^3 / (3 EI); geometrically
// nonlinear with P L^2 / EI = 1, the elastica's 0.30172 L (Bisshopp and
// Drucker 1945).
TEST(CalculixStatic, TipLoadMatchesBeamTheoryAndElastica) {
    REQUIRE_CCX();
    const Planform p = narrowStrip();
    const Material m = aluminium(0.005, 0.0);
    const double EI = flexuralRigidity(m) * p.rootChord_m;
    FeMeshOptions o;
    o.spanwiseElements = 10;
    o.chordwiseElements = 2;
    const CalculixDriver driver;
    const std::vector<FePointLoad> tip{{1.0, 0.025, EI}};
    const std::vector<SimTK::Vec2> at{{1.0, 0.025}, {0.5, 0.0}};
    const FeStaticResult lin = driver.calcStaticDeflection(p, m, o, tip, at, false);
    EXPECT_NEAR(lin.displacementZ_m[0] / (1.0 / 3.0), 1.0, 0.002);
    EXPECT_NEAR(lin.displacementZ_m[1] / (5.0 / 48.0), 1.0, 0.002);  // P x^2 (3L - x)/(6EI)
    const FeStaticResult nl = driver.calcStaticDeflection(p, m, o, tip, at, true);
    EXPECT_TRUE(nl.nlgeom);
    EXPECT_NEAR(nl.displacementZ_m[0] / 0.30172, 1.0, 0.002);
}

// Maxwell-Betti: w at B under a unit load at A equals w at A under a unit
// load at B, for points inside elements (consistent loads and the
// interpolation of w are transposes of each other).
TEST(CalculixStatic, ReciprocityAtArbitraryPoints) {
    REQUIRE_CCX();
    Planform p = Planform::rectangle(0.3, 0.3);
    p.leadingEdgeSweep_rad = 0.3;
    FeMeshOptions o;
    o.spanwiseElements = o.chordwiseElements = 4;
    o.spanwiseGrading = o.chordwiseGrading = 0.6;
    const CalculixDriver driver;
    const SimTK::Vec2 A(0.21, 0.17), B(0.27, 0.28);
    const double wBA =
        driver.calcStaticDeflection(p, Material(), o, {{A[0], A[1], 1.0}}, {B}, false)
            .displacementZ_m[0];
    const double wAB =
        driver.calcStaticDeflection(p, Material(), o, {{B[0], B[1], 1.0}}, {A}, false)
            .displacementZ_m[0];
    EXPECT_GT(std::abs(wBA), 1e-4);
    EXPECT_NEAR(wAB / wBA, 1.0, 1e-5);
}

// Opposite corner loads twist the square cantilever: antisymmetric
// deflection; at small load NLGEOM equals the linear result, at a corner
// deflection of ~3 thicknesses the membrane stiffens the twist (hardening).
TEST(CalculixStatic, CornerTwistIsAntisymmetricAndHardens) {
    REQUIRE_CCX();
    const double a = 0.3;
    const Planform p = Planform::rectangle(a, a);
    const Material m;  // E 10 GPa, nu 0.3, h 2 mm
    FeMeshOptions o;
    o.spanwiseElements = o.chordwiseElements = 6;
    const CalculixDriver driver;
    const std::vector<SimTK::Vec2> corners{{a, 0}, {a, a}};
    const auto twist = [&](double F, bool nl) {
        return driver.calcStaticDeflection(p, m, o, {{a, 0, F}, {a, a, -F}}, corners, nl)
            .displacementZ_m;
    };
    const std::vector<double> smallLin = twist(0.03, false), smallNl = twist(0.03, true);
    EXPECT_NEAR(smallLin[1] / smallLin[0], -1.0, 1e-6);  // ccx prints 7 digits
    EXPECT_NEAR(smallNl[0] / smallLin[0], 1.0, 0.005);
    const std::vector<double> bigLin = twist(1.8, false), bigNl = twist(1.8, true);
    EXPECT_GT(bigLin[0], 2.5 * m.thickness_m);
    EXPECT_NEAR(bigNl[1] / bigNl[0], -1.0, 1e-6);
    EXPECT_LT(bigNl[0], 0.95 * bigLin[0]);
}
