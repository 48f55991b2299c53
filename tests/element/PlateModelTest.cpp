// Tests of the assumed-mode plate model (PlateModel) and its numerical helpers
// (Gauss-Legendre quadrature, beam functions), each against an independent
// value: published plate and beam frequencies, closed forms, a second
// formulation computed here in the test, or a convergence property.
#include "flexfold/element/PlateModel.h"

#include "element/internal/BeamFunctions.h"
#include "element/internal/Quadrature.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

using flexfold::BasisKind;
using flexfold::ChordwiseReference;
using flexfold::FieldValue;
using flexfold::Material;
using flexfold::ModalData;
using flexfold::Planform;
using flexfold::PlateModel;
using flexfold::PlateModelOptions;
using testing::HasSubstr;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

PlateModelOptions options(BasisKind kind, int ns, int nc) {
    PlateModelOptions o;
    o.basis = kind;
    o.spanwiseFunctions = ns;
    o.chordwiseFunctions = nc;
    return o;
}

Material material(double nu) {
    Material m;  // E = 10 GPa, rho = 1600, h = 2 mm
    m.poissonRatio = nu;
    return m;
}

// The paper's Section 4 outer plate: root chord 0.8 m at the wing root, inner
// span 0.4 m, LE swept aft by 27 deg and TE swept forward by 4 deg.
Planform section4OuterPlate() {
    Planform p;
    p.span_m = 0.2;
    p.rootChord_m = 0.8 - 0.4 * (std::tan(27 * kDeg) + std::tan(4 * kDeg));
    p.leadingEdgeSweep_rad = 27 * kDeg;
    p.trailingEdgeSweep_rad = -4 * kDeg;
    return p;
}

// A planform whose spanwise fibres enter through the trailing edge and leave
// through the leading edge (both edges swept aft): H1 is not smooth across
// y = c_root, which the model must handle.
Planform aftSweptPlanform() {
    Planform p;
    p.span_m = 1.0;
    p.rootChord_m = 0.5;
    p.leadingEdgeSweep_rad = 30 * kDeg;
    p.trailingEdgeSweep_rad = 15 * kDeg;
    return p;
}

// Tensor Gauss integration over the planform written here, independently of
// the model: x-slices, each integrated from the leading to the trailing edge.
double integrateOverPlanform(const Planform& pf, int n,
                             const std::function<double(double, double)>& f) {
    const flexfold::internal::GaussRule r = flexfold::internal::gaussLegendre(n);
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        const double x = 0.5 * pf.span_m * (1 + r.nodes[i]);
        const double y0 = x * std::tan(pf.leadingEdgeSweep_rad);
        const double y1 = pf.rootChord_m + x * std::tan(pf.trailingEdgeSweep_rad);
        double inner = 0;
        for (int j = 0; j < n; ++j)
            inner += r.weights[j] * f(x, 0.5 * (y0 + y1) + 0.5 * (y1 - y0) * r.nodes[j]);
        sum += r.weights[i] * 0.5 * (y1 - y0) * inner;
    }
    return 0.5 * pf.span_m * sum;
}

// Composite Simpson rule on [lo, hi] (even number of intervals).
double simpson(const std::function<double(double)>& f, double lo, double hi, int intervals) {
    const double h = (hi - lo) / intervals;
    double s = f(lo) + f(hi);
    for (int k = 1; k < intervals; ++k) s += (k % 2 ? 4.0 : 2.0) * f(lo + k * h);
    return s * h / 3.0;
}

}  // namespace

// ------------------------------------------------------------ quadrature ----

TEST(Quadrature, GaussLegendreIsExactForDegree2nMinus1) {
    for (int n : {1, 2, 3, 5, 8, 13, 20, 40}) {
        const auto r = flexfold::internal::gaussLegendre(n);
        for (int deg = 0; deg <= 2 * n - 1; ++deg) {
            double q = 0;
            for (int i = 0; i < n; ++i) q += r.weights[i] * std::pow(r.nodes[i], deg);
            const double exact = (deg % 2) ? 0.0 : 2.0 / (deg + 1);
            EXPECT_NEAR(q, exact, 1e-14 * std::max(1.0, std::abs(exact))) << n << " " << deg;
        }
    }
    const auto r3 = flexfold::internal::gaussLegendre(3);  // closed form
    EXPECT_NEAR(r3.nodes[2], std::sqrt(0.6), 1e-15);
    EXPECT_NEAR(r3.weights[0], 5.0 / 9.0, 1e-15);
    EXPECT_NEAR(r3.weights[1], 8.0 / 9.0, 1e-15);
}

TEST(Quadrature, HighOrderRuleIntegratesOscillatoryFunction) {
    const auto r = flexfold::internal::gaussLegendre(200, 0.0, 3.0);
    double q = 0;
    for (int i = 0; i < r.size(); ++i) q += r.weights[i] * std::cos(50.0 * r.nodes[i]);
    EXPECT_NEAR(q, std::sin(150.0) / 50.0, 1e-14);
}

TEST(Quadrature, RefusesBadOrder) {
    EXPECT_THROW(
        {
            try {
                flexfold::internal::gaussLegendre(0);
            } catch (const std::invalid_argument& e) {
                EXPECT_THAT(e.what(), HasSubstr("number of points 0"));
                EXPECT_THAT(e.what(), HasSubstr("allowed 1..2000"));
                throw;
            }
        },
        std::invalid_argument);
}

// -------------------------------------------------------- beam functions ----

TEST(BeamFunctions, WaveNumbersMatchPublishedRoots) {
    // Blevins, Formulas for natural frequency and mode shape, Table 8-1.
    const double cf[] = {1.87510406871196, 4.69409113297418, 7.85475743823761, 10.9955407348755,
                         14.1371683910465};
    const double ff[] = {4.73004074486270, 7.85320462409584, 10.9956078380017, 14.1371654912575};
    for (int i = 0; i < 5; ++i)
        EXPECT_NEAR(flexfold::internal::clampedFreeWaveNumber(i + 1), cf[i], 1e-12);
    for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(flexfold::internal::freeFreeWaveNumber(i + 1), ff[i], 1e-12);
    // Large index: the asymptote (2i − 1) π / 2 (clamped-free), (2i + 1) π / 2.
    EXPECT_NEAR(flexfold::internal::clampedFreeWaveNumber(30), 59 * kPi / 2, 1e-12);
    EXPECT_NEAR(flexfold::internal::freeFreeWaveNumber(30), 61 * kPi / 2, 1e-12);
}

TEST(BeamFunctions, BoundaryConditionsAndNormalisationHoldForLargeIndex) {
    const auto r = flexfold::internal::gaussLegendre(120, 0.0, 1.0);
    for (int i : {1, 2, 5, 15, 32}) {
        const flexfold::internal::ClampedFreeBeamFunction X(i);
        const double k = X.getWaveNumber();
        const auto v0 = X.eval(0.0), v1 = X.eval(1.0);
        EXPECT_NEAR(v0.f, 0.0, 1e-12);
        EXPECT_NEAR(v0.df, 0.0, 1e-12 * k);
        EXPECT_NEAR(v1.d2f, 0.0, 1e-11 * k * k);  // free end: no moment
        EXPECT_NEAR(std::abs(v1.f), 2.0, 1e-10);  // classical tip value
        double n2 = 0;
        for (int q = 0; q < r.size(); ++q) n2 += r.weights[q] * std::pow(X.eval(r.nodes[q]).f, 2);
        EXPECT_NEAR(n2, 1.0, 1e-12) << "clamped-free " << i;

        const flexfold::internal::FreeFreeBeamFunction Y(i);
        const double l = Y.getWaveNumber();
        EXPECT_NEAR(Y.eval(0.0).d2f, 0.0, 1e-11 * l * l);
        EXPECT_NEAR(Y.eval(1.0).d2f, 0.0, 1e-11 * l * l);
        double m2 = 0, m1 = 0;
        for (int q = 0; q < r.size(); ++q) {
            const double y = Y.eval(r.nodes[q]).f;
            m2 += r.weights[q] * y * y;
            m1 += r.weights[q] * y;
        }
        EXPECT_NEAR(m2, 1.0, 1e-12) << "free-free " << i;
        EXPECT_NEAR(m1, 0.0, 1e-12);  // orthogonal to the rigid translation
    }
}

TEST(BeamFunctions, DerivativesMatchFiniteDifferences) {
    const flexfold::internal::ClampedFreeBeamFunction X(3);
    const flexfold::internal::FreeFreeBeamFunction Y(2);
    const double h = 1e-5;
    for (double u : {0.1, 0.37, 0.8}) {
        EXPECT_NEAR(X.eval(u).df, (X.eval(u + h).f - X.eval(u - h).f) / (2 * h), 1e-6);
        EXPECT_NEAR(X.eval(u).d2f, (X.eval(u + h).df - X.eval(u - h).df) / (2 * h), 1e-5);
        EXPECT_NEAR(Y.eval(u).df, (Y.eval(u + h).f - Y.eval(u - h).f) / (2 * h), 1e-6);
        EXPECT_NEAR(Y.eval(u).d2f, (Y.eval(u + h).df - Y.eval(u - h).df) / (2 * h), 1e-5);
    }
}

// ------------------------------------------- published plate frequencies ----

// Square cantilever plate (CFFF), nu = 0.3. Leissa (1969, NASA SP-160,
// Table 4.60) quotes 3.492, 8.525, 21.43, 27.33, 31.11 from a beam-function
// Ritz solution; converged values are 3.471, 8.506, 21.28, 27.20, 30.96.
TEST(PlateModel, SquareCantileverWithModestBeamBasisMatchesLeissa) {
    const double leissa[] = {3.492, 8.525, 21.43, 27.33, 31.11};
    const PlateModel pm(Planform::rectangle(0.3, 0.3), material(0.3),
                        options(BasisKind::BeamFunctions, 6, 6));
    for (int i = 0; i < 5; ++i) {
        std::printf("square CFFF beam 6x6: lambda_%d = %.4f (Leissa %.3f, error %+.1e)\n", i + 1,
                    pm.getLambda(i), leissa[i], pm.getLambda(i) / leissa[i] - 1);
        // Measured: within 9.5e-5 of Leissa's four digits (mode 1; the
        // others 2.4e-5 ... 5.1e-5); held to about twice that.
        EXPECT_NEAR(pm.getLambda(i) / leissa[i], 1.0, 2e-4) << "mode " << i + 1;
    }
}

TEST(PlateModel, SquareCantileverPolynomialBasisConvergesFromAbove) {
    const double converged[] = {3.471, 8.506, 21.28, 27.20, 30.96};
    std::vector<double> previous(5, 1e300);
    for (int n : {5, 7, 9, 12}) {
        const PlateModel pm(Planform::rectangle(1.0, 1.0), material(0.3),
                            options(BasisKind::Polynomial, n, n));
        std::printf("square CFFF polynomial %2dx%-2d:", n, n);
        for (int i = 0; i < 5; ++i) {
            const double l = pm.getLambda(i);
            std::printf(" %.5f", l);
            EXPECT_LE(l, previous[i] * (1 + 1e-12)) << "mode " << i + 1 << " rose at n = " << n;
            EXPECT_GT(l, converged[i] * (1 - 5e-4)) << "below the converged value";
            previous[i] = l;
        }
        std::printf("\n");
    }
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(previous[i] / converged[i], 1.0, 5e-4);
}

// Euler-Bernoulli cantilever: lambda = (beta L)^2 = 3.516, 22.03, 61.70 when
// nu = 0 (then D c = E I). Span/chord = 10.
TEST(PlateModel, NarrowPlateWithZeroPoissonIsEulerBernoulliBeam) {
    const double beam[] = {3.51602, 22.0345, 61.6972};
    for (BasisKind kind : {BasisKind::Polynomial, BasisKind::BeamFunctions}) {
        const PlateModel pm(Planform::rectangle(1.0, 0.1), material(0.0), options(kind, 8, 3));
        for (int i = 0; i < 3; ++i) {
            std::printf("narrow nu=0 %s: lambda_%d = %.5f (beam %.4f, error %+.1e)\n",
                        toString(kind), i + 1, pm.getLambda(i), beam[i],
                        pm.getLambda(i) / beam[i] - 1);
            // Measured: within 1.3e-6 of the six-digit beam values (lambda_1
            // and the polynomial basis' lambda_3); held to about twice that.
            EXPECT_NEAR(pm.getLambda(i) / beam[i], 1.0, 3e-6) << toString(kind) << i;
        }
    }
    // The beam basis contains the beam modes exactly when nu = 0.
    const PlateModel pb(Planform::rectangle(1.0, 0.1), material(0.0),
                        options(BasisKind::BeamFunctions, 4, 1));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(pb.getLambda(i) / beam[i], 1.0, 1e-5);
}

// With nu = 0.3 a narrow strip can curl across the chord (anticlastic
// curvature), so it bends nearly as a beam of modulus E rather than
// E/(1 − nu^2). In units of the plate's D the two beam values are
// 3.516 sqrt(1 − nu^2) = 3.354 and 3.516.
TEST(PlateModel, NarrowStripWithPoissonMovesTowardsModulusE) {
    const double nu = 0.3;
    const double lambdaPlateModulus = 3.51602, lambdaE = 3.51602 * std::sqrt(1 - nu * nu);
    double previous = 1e300;
    std::vector<double> l1;
    for (int nc = 1; nc <= 5; ++nc) {
        const PlateModel pm(Planform::rectangle(1.0, 0.1), material(nu),
                            options(BasisKind::Polynomial, 8, nc));
        const double l = pm.getLambda(0);
        std::printf(
            "narrow nu=0.3, chordwise functions %d: lambda_1 = %.5f (E beam %.4f, "
            "E/(1-nu^2) beam %.4f)\n",
            nc, l, lambdaE, lambdaPlateModulus);
        EXPECT_GT(l, lambdaE);
        EXPECT_LT(l, lambdaPlateModulus * (1 + 1e-4));
        EXPECT_LE(l, previous * (1 + 1e-12));
        previous = l;
        l1.push_back(l);
    }
    EXPECT_NEAR(l1.front() / lambdaPlateModulus, 1.0, 2e-3);  // no curl: E/(1 − nu^2)
    // With curl the result is much nearer E than E/(1 − nu^2).
    EXPECT_LT(l1.back() - lambdaE, 0.25 * (lambdaPlateModulus - lambdaE));
}

// Convergence of each basis with its size, printed as Markdown tables (they
// are copied into docs/plate-model.md). Checks the monotone (upper-bound)
// decrease and that the polynomial and beam bases approach the same limit.
TEST(PlateModel, ConvergenceReportOfEachBasis) {
    struct Plate {
        const char* name;
        Planform pf;
    };
    const Plate plates[] = {
        {"square CFFF plate, nu = 0.3", Planform::rectangle(1.0, 1.0)},
        {"Section 4 outer plate (27 / -4 deg), nu = 0.3", section4OuterPlate()}};
    for (const Plate& p : plates) {
        std::printf("\n%s: lambda_1..5 against basis size\n\n", p.name);
        std::printf("| basis | n x n | lambda_1 | lambda_2 | lambda_3 | lambda_4 | lambda_5 |\n");
        std::printf("|---|---|---|---|---|---|---|\n");
        std::vector<double> last[3];
        int kindIndex = 0;
        for (BasisKind kind : {BasisKind::Polynomial, BasisKind::BeamFunctions, BasisKind::Paper}) {
            std::vector<double> prev(5, 1e300);
            for (int n : {3, 4, 6, 8, 10}) {
                const PlateModel pm(p.pf, material(0.3), options(kind, n, n));
                std::printf("| %s | %d x %d |", toString(kind), n, n);
                for (int i = 0; i < 5; ++i) {
                    std::printf(" %.4f |", pm.getLambda(i));
                    EXPECT_LE(pm.getLambda(i), prev[i] * (1 + 1e-10));
                    prev[i] = pm.getLambda(i);
                }
                std::printf("\n");
            }
            last[kindIndex++] = prev;
        }
        // Beam and polynomial bases reach the same first two modes to 1%;
        // the paper's set has no chordwise-rigid functions and misses them.
        for (int i = 0; i < 2; ++i) {
            EXPECT_NEAR(last[1][i] / last[0][i], 1.0, 0.01);
            EXPECT_GT(last[2][i], 1.5 * last[0][i]);
        }
    }
}

// ---------------------------------------------------- Ritz upper bound ----

TEST(PlateModel, EnlargingTheBasisNeverRaisesAFrequency) {
    const Planform planforms[] = {Planform::rectangle(0.3, 0.4), section4OuterPlate()};
    for (const Planform& pf : planforms)
        for (BasisKind kind : {BasisKind::Polynomial, BasisKind::BeamFunctions, BasisKind::Paper}) {
            const int sizes[][2] = {{3, 2}, {4, 2}, {4, 3}, {5, 4}, {6, 4}, {6, 5}};
            std::vector<double> prev;
            for (const auto& sz : sizes) {
                const PlateModel pm(pf, material(0.3), options(kind, sz[0], sz[1]));
                for (size_t i = 0; i < prev.size(); ++i)
                    EXPECT_LE(pm.getLambda(static_cast<int>(i)), prev[i] * (1 + 1e-10))
                        << toString(kind) << " " << sz[0] << "x" << sz[1] << " mode " << i;
                prev.clear();
                for (int i = 0; i < pm.getNumModes(); ++i) prev.push_back(pm.getLambda(i));
            }
        }
}

// ------------------------------------------------------ mass properties ----

TEST(PlateModel, TrapezoidMassPropertiesMatchClosedForms) {
    const Planform pf = Planform::fromTipChord(0.5, 0.6, 0.25, 20 * kDeg);
    const Material mat = material(0.3);
    const PlateModel pm(pf, mat, options(BasisKind::Polynomial, 3, 2));
    // Polygon (Green's theorem) formulas over the corners, counter-clockwise.
    const double xs[4] = {0, pf.span_m, pf.span_m, 0};
    const double ys[4] = {0, pf.span_m * std::tan(pf.leadingEdgeSweep_rad),
                          pf.rootChord_m + pf.span_m * std::tan(pf.trailingEdgeSweep_rad),
                          pf.rootChord_m};
    double A = 0, Sx = 0, Sy = 0, Ixx = 0, Iyy = 0, Ixy = 0;  // ∫1, ∫x, ∫y, ∫x², ∫y², ∫xy
    for (int k = 0; k < 4; ++k) {
        const double x0 = xs[k], y0 = ys[k], x1 = xs[(k + 1) % 4], y1 = ys[(k + 1) % 4];
        const double cr = x0 * y1 - x1 * y0;
        A += cr / 2;
        Sx += (x0 + x1) * cr / 6;
        Sy += (y0 + y1) * cr / 6;
        Ixx += (x0 * x0 + x0 * x1 + x1 * x1) * cr / 12;
        Iyy += (y0 * y0 + y0 * y1 + y1 * y1) * cr / 12;
        Ixy += (x0 * y1 + 2 * x0 * y0 + 2 * x1 * y1 + x1 * y0) * cr / 24;
    }
    A = std::abs(A);  // orientation-independent: all signs flip together
    const double sign = (Sx < 0) ? -1 : 1;
    Sx *= sign, Sy *= sign, Ixx *= sign, Iyy *= sign, Ixy *= sign;
    const double m = mat.arealDensity();
    EXPECT_NEAR(pf.area(), A, 1e-15);
    EXPECT_NEAR(pm.getMass_kg(), m * A, 1e-14);
    EXPECT_NEAR(pm.getCenterOfMass()(0), Sx / A, 1e-14);
    EXPECT_NEAR(pm.getCenterOfMass()(1), Sy / A, 1e-14);
    const Eigen::Matrix2d S = pm.getSecondMoment();
    EXPECT_NEAR(S(0, 0), m * Ixx, 1e-15);
    EXPECT_NEAR(S(1, 1), m * Iyy, 1e-15);
    EXPECT_NEAR(S(0, 1), m * Ixy, 1e-15);
    const Eigen::Matrix3d I = pm.getInertiaAboutOrigin();
    EXPECT_NEAR(I(0, 0), m * Iyy, 1e-15);
    EXPECT_NEAR(I(1, 1), m * Ixx, 1e-15);
    EXPECT_NEAR(I(2, 2), m * (Ixx + Iyy), 1e-15);
    EXPECT_NEAR(I(0, 1), -m * Ixy, 1e-15);
    const ModalData md = pm.calcModalData(2);
    EXPECT_NEAR(md.mass_kg, m * A, 1e-14);
    EXPECT_NEAR(md.firstMoment(0), m * Sx, 1e-15);
}

// ------------------------------------------------------ swept planforms ----

TEST(PlateModel, SweptPlanformWithZeroSweepIsTheRectangle) {
    Planform swept;
    swept.span_m = 0.2;
    swept.rootChord_m = 0.4;
    swept.leadingEdgeSweep_rad = 0.0;
    swept.trailingEdgeSweep_rad = 0.0;
    const PlateModel a(swept, material(0.3));
    const PlateModel b(Planform::rectangle(0.2, 0.4), material(0.3));
    const PlateModel c(Planform::fromTipChord(0.2, 0.4, 0.4, 0.0), material(0.3));
    // A tiny sweep changes the frequencies by a tiny amount (continuity of
    // the mapped formulation at zero sweep).
    swept.leadingEdgeSweep_rad = swept.trailingEdgeSweep_rad = 1e-7;
    const PlateModel d(swept, material(0.3));
    for (int i = 0; i < 10; ++i) {
        EXPECT_NEAR(a.getLambda(i), b.getLambda(i), 1e-12 * b.getLambda(i));
        EXPECT_NEAR(c.getLambda(i), b.getLambda(i), 1e-12 * b.getLambda(i));
        EXPECT_NEAR(d.getLambda(i), b.getLambda(i), 1e-5 * b.getLambda(i));
    }
}

TEST(PlateModel, Section4OuterPlateFrequenciesConverge) {
    const Planform pf = section4OuterPlate();
    const int sizes[][2] = {{4, 3}, {6, 5}, {8, 7}, {10, 9}, {12, 11}};
    std::vector<std::vector<double>> lam;
    for (const auto& sz : sizes) {
        const PlateModel pm(pf, material(0.3), options(BasisKind::Polynomial, sz[0], sz[1]));
        std::vector<double> l;
        std::printf("section 4 outer plate, polynomial %2dx%-2d:", sz[0], sz[1]);
        for (int i = 0; i < 6; ++i) {
            l.push_back(pm.getLambda(i));
            std::printf(" %.5f (%.4f Hz)", pm.getLambda(i), pm.getNaturalFrequency_Hz(i));
        }
        std::printf("\n");
        lam.push_back(l);
    }
    // Successive differences shrink (convergence), and the last change is
    // tiny. (Mode 6 is a chordwise-bending mode that converges more slowly.)
    for (int i = 0; i < 5; ++i) {
        const double d1 = lam[1][i] - lam[2][i], d2 = lam[2][i] - lam[3][i],
                     d3 = lam[3][i] - lam[4][i];
        EXPECT_GE(d1, -1e-9);
        EXPECT_GE(d2, -1e-9);
        EXPECT_LT(d3, d1 + 1e-12) << "mode " << i;
        EXPECT_LT(d3 / lam[4][i], 1e-3) << "mode " << i;
    }
    // The beam-function basis converges (slowly, since beam functions cannot
    // meet the free-edge conditions when nu != 0) towards the same values.
    const PlateModel pb(pf, material(0.3), options(BasisKind::BeamFunctions, 10, 8));
    for (int i = 0; i < 4; ++i) {
        std::printf("section 4 outer plate, beam 10x8: lambda_%d = %.5f\n", i + 1, pb.getLambda(i));
        EXPECT_GT(pb.getLambda(i), lam[4][i] * (1 - 1e-4)) << i;
        EXPECT_NEAR(pb.getLambda(i) / lam[4][i], 1.0, i < 2 ? 0.01 : 0.02) << i;
    }
}

// The README's plate-model table, each figure to the digits printed there
// (within half a unit of its last digit): the square CFFF plate with the
// beam basis 6 x 6 and the polynomial basis 12 x 12, the narrow plate with
// nu = 0 (polynomial 8 x 3) and the Southwell coefficient of the narrow
// plate with nu = 0.3 (8 x 3, both bases). Prints each row.
TEST(PlateModel, ReadmeTableToThePrintedDigits) {
    auto expectDigits = [](const char* what, double value, double printed, int decimals) {
        const double halfUnit = 0.5 * std::pow(10.0, -decimals) * (1 + 1e-9);
        std::printf("%s: %.*f (README %.*f)\n", what, decimals + 2, value, decimals, printed);
        EXPECT_NEAR(value, printed, halfUnit) << what;
    };
    const PlateModel beam6(Planform::rectangle(0.3, 0.3), material(0.3),
                           options(BasisKind::BeamFunctions, 6, 6));
    const double beamRow[5] = {3.4917, 8.5246, 21.429, 27.331, 31.111};
    const int beamDecimals[5] = {4, 4, 3, 3, 3};
    for (int i = 0; i < 5; ++i)
        expectDigits("square CFFF, beam 6x6, lambda", beam6.getLambda(i), beamRow[i],
                     beamDecimals[i]);
    const PlateModel poly12(Planform::rectangle(1.0, 1.0), material(0.3),
                            options(BasisKind::Polynomial, 12, 12));
    const double polyRow[5] = {3.47114, 8.50706, 21.2858, 27.1990, 30.9576};
    const int polyDecimals[5] = {5, 5, 4, 4, 4};
    for (int i = 0; i < 5; ++i)
        expectDigits("square CFFF, polynomial 12x12, lambda", poly12.getLambda(i), polyRow[i],
                     polyDecimals[i]);
    const PlateModel narrow(Planform::rectangle(1.0, 0.1), material(0.0),
                            options(BasisKind::Polynomial, 8, 3));
    const double narrowRow[3] = {3.51602, 22.0345, 61.6973};
    const int narrowDecimals[3] = {5, 4, 4};
    for (int i = 0; i < 3; ++i)
        expectDigits("narrow plate nu 0, polynomial 8x3, lambda", narrow.getLambda(i), narrowRow[i],
                     narrowDecimals[i]);
    const double southwell[2] = {1.1993, 1.1980};
    int k = 0;
    for (BasisKind kind : {BasisKind::Polynomial, BasisKind::BeamFunctions}) {
        const PlateModel pm(Planform::rectangle(1.0, 0.1), material(0.3), options(kind, 8, 3));
        const ModalData md = pm.calcModalData(3);
        expectDigits(kind == BasisKind::Polynomial ? "Southwell coefficient, polynomial"
                                                   : "Southwell coefficient, beam",
                     -2.0 * md.F[2](0, 0) / md.Mff(0, 0), southwell[k++], 4);
    }
}

// ------------------------------------------------ quadrature convergence ----

TEST(PlateModel, DefaultQuadratureIsConverged) {
    struct Case {
        Planform pf;
        BasisKind kind;
        int ns, nc;
    };
    const Case cases[] = {
        {Planform::rectangle(1.0, 1.0), BasisKind::Polynomial, 8, 8},
        {Planform::rectangle(1.0, 1.0), BasisKind::BeamFunctions, 8, 6},
        {section4OuterPlate(), BasisKind::Polynomial, 6, 5},
        {section4OuterPlate(), BasisKind::BeamFunctions, 6, 5},
        {section4OuterPlate(), BasisKind::Paper, 5, 4},
        {aftSweptPlanform(), BasisKind::Polynomial, 6, 5},
        {Planform::fromTipChord(1.0, 1.0, 0.15, 10 * kDeg), BasisKind::Polynomial, 6, 4},
    };
    for (const Case& c : cases) {
        const PlateModel a(c.pf, material(0.3), options(c.kind, c.ns, c.nc));
        PlateModelOptions o = options(c.kind, c.ns, c.nc);
        o.quadratureOrderSpan = a.getQuadratureOrderSpan() + 12;
        o.quadratureOrderChord = a.getQuadratureOrderChord() + 12;
        const PlateModel b(c.pf, material(0.3), o);
        for (int i = 0; i < a.getNumModes(); ++i)
            EXPECT_NEAR(a.getLambda(i) / b.getLambda(i), 1.0, 1e-8)
                << toString(c.kind) << " mode " << i;
        const int n = std::min(6, a.getNumModes());
        const ModalData ma = a.calcModalData(n), mb = b.calcModalData(n);
        for (int k = 0; k < 6; ++k)
            EXPECT_LT((ma.F[k] - mb.F[k]).norm(), 1e-8 * (mb.F[k].norm() + 1e-300))
                << toString(c.kind) << " F[" << k << "]";
        EXPECT_LT((ma.b - mb.b).norm(), 1e-8 * mb.b.norm() + 1e-14);
    }
}

// ------------------------------------------------------------ the modes ----

TEST(PlateModel, ModeDerivativesMatchFiniteDifferencesOnASweptPlate) {
    const Planform pf = aftSweptPlanform();
    const PlateModel pm(pf, material(0.3), options(BasisKind::Polynomial, 5, 4));
    const double h = 1e-5;
    for (int i : {0, 1, 4}) {
        for (const auto& st : {std::pair<double, double>{0.3, 0.4}, {0.7, 0.8}, {0.5, 0.1}}) {
            double x, y;
            pf.mapToPlane(st.first, st.second, x, y);
            const FieldValue v = pm.evalMode(i, x, y);
            auto w = [&](double dx, double dy) { return pm.evalMode(i, x + dx, y + dy); };
            const double scale = std::abs(v.wxx) + std::abs(v.wyy) + std::abs(v.wxy) + 1;
            EXPECT_NEAR(v.wx, (w(h, 0).w - w(-h, 0).w) / (2 * h), 1e-6 * scale);
            EXPECT_NEAR(v.wy, (w(0, h).w - w(0, -h).w) / (2 * h), 1e-6 * scale);
            EXPECT_NEAR(v.wxx, (w(h, 0).wx - w(-h, 0).wx) / (2 * h), 1e-6 * scale);
            EXPECT_NEAR(v.wyy, (w(0, h).wy - w(0, -h).wy) / (2 * h), 1e-6 * scale);
            EXPECT_NEAR(v.wxy, (w(h, 0).wy - w(-h, 0).wy) / (2 * h), 1e-6 * scale);
            EXPECT_NEAR(v.wxy, (w(0, h).wx - w(0, -h).wx) / (2 * h), 1e-6 * scale);
        }
    }
}

// The Ritz modes, evaluated through evalMode (whose derivatives are checked
// above), integrated here in physical coordinates: mass-orthonormal and with
// Kirchhoff energy ω² — the mapped (s, t) formulation is exact for the
// trapezoid.
TEST(PlateModel, ModesAreMassOrthonormalAndRayleighQuotientIsOmegaSquared) {
    const Planform pf = section4OuterPlate();
    const Material mat = material(0.3);
    const PlateModel pm(pf, mat, options(BasisKind::Polynomial, 6, 5));
    const double m = mat.arealDensity(), D = mat.flexuralRigidity(), nu = mat.poissonRatio;
    const int n = 5;
    for (int i = 0; i < n; ++i)
        for (int j = i; j < n; ++j) {
            const double mij = integrateOverPlanform(pf, 40, [&](double x, double y) {
                return m * pm.evalMode(i, x, y).w * pm.evalMode(j, x, y).w;
            });
            const double kij = integrateOverPlanform(pf, 40, [&](double x, double y) {
                const FieldValue a = pm.evalMode(i, x, y), b = pm.evalMode(j, x, y);
                return D * (a.wxx * b.wxx + a.wyy * b.wyy + nu * (a.wxx * b.wyy + a.wyy * b.wxx) +
                            2 * (1 - nu) * a.wxy * b.wxy);
            });
            const double w2 = std::pow(pm.getNaturalFrequency_rad_s(i), 2);
            EXPECT_NEAR(mij, i == j ? 1.0 : 0.0, 1e-10) << i << "," << j;
            EXPECT_NEAR(kij, i == j ? w2 : 0.0, 1e-9 * w2) << i << "," << j;
        }
}

TEST(PlateModel, ModalDataProjectionsMatchDirectIntegrals) {
    const Planform pf = section4OuterPlate();
    const Material mat = material(0.3);
    const PlateModel pm(pf, mat, options(BasisKind::BeamFunctions, 5, 4));
    const int n = 6;
    const ModalData md = pm.calcModalData(n);
    EXPECT_EQ(md.numModes, n);
    EXPECT_LT((md.Mff - Eigen::MatrixXd::Identity(n, n)).norm(), 1e-11);
    for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(md.K(i, i), std::pow(md.omega_rad_s(i), 2), 1e-10 * md.K(i, i));
        EXPECT_NEAR(md.omega_rad_s(i), pm.getNaturalFrequency_rad_s(i), 1e-12 * md.omega_rad_s(i));
        for (int j = 0; j < n; ++j)
            if (j != i) EXPECT_NEAR(md.K(i, j), 0.0, 1e-9 * md.K(n - 1, n - 1));
        const double m = mat.arealDensity();
        const double a = integrateOverPlanform(
            pf, 50, [&](double x, double y) { return m * pm.evalMode(i, x, y).w; });
        const double b = integrateOverPlanform(
            pf, 50, [&](double x, double y) { return m * x * pm.evalMode(i, x, y).w; });
        const double c = integrateOverPlanform(
            pf, 50, [&](double x, double y) { return m * y * pm.evalMode(i, x, y).w; });
        EXPECT_NEAR(md.a(i), a, 1e-10);
        EXPECT_NEAR(md.b(i), b, 1e-10);
        EXPECT_NEAR(md.c(i), c, 1e-10);
    }
}

TEST(PlateModel, ModeSignsAreDeterministic) {
    const Planform pf = section4OuterPlate();
    const PlateModel a(pf, material(0.3)), b(pf, material(0.3));
    const double xt = pf.span_m, yt = pf.leadingEdgeY(xt) + 0.5 * pf.tipChord();
    EXPECT_GT(a.evalMode(0, xt, yt).w, 0.0);  // first bending: tip mid-chord up
    for (int i = 0; i < a.getNumModes(); ++i)
        EXPECT_EQ(a.evalMode(i, 0.1, 0.3).w, b.evalMode(i, 0.1, 0.3).w);
}

TEST(PlateModel, EvalModesMatchesEvalMode) {
    const Planform pf = section4OuterPlate();
    const PlateModel pm(pf, material(0.3));
    FieldValue out[8];
    pm.evalModes(8, 0.15, 0.3, out);
    for (int i = 0; i < 8; ++i) {
        const FieldValue v = pm.evalMode(i, 0.15, 0.3);
        EXPECT_DOUBLE_EQ(out[i].w, v.w);
        EXPECT_DOUBLE_EQ(out[i].wxy, v.wxy);
    }
}

TEST(PlateModel, PolynomialBasisStaysWellConditioned) {
    // A 10 x 8 polynomial basis (80 functions, degree 11 along the span).
    const PlateModel pm(section4OuterPlate(), material(0.3), options(BasisKind::Polynomial, 10, 8));
    const ModalData md = pm.calcModalData(pm.getNumModes());
    EXPECT_LT((md.Mff - Eigen::MatrixXd::Identity(80, 80)).cwiseAbs().maxCoeff(), 1e-10);
    for (int i = 1; i < pm.getNumModes(); ++i) {
        EXPECT_TRUE(std::isfinite(pm.getLambda(i)));
        EXPECT_GE(pm.getLambda(i), pm.getLambda(i - 1));
    }
}

// Static tip deflection of a narrow nu = 0 plate under uniform pressure p:
// the beam value p L⁴ / (8 D) (q = p c, E I = D c).
TEST(PlateModel, StaticSolutionMatchesBeamUnderUniformLoad) {
    const Material mat = material(0.0);
    const double L = 1.0, c = 0.05, p = 10.0;
    const PlateModel pm(Planform::rectangle(L, c), mat, options(BasisKind::Polynomial, 6, 1));
    const int n = pm.getNumModes();
    const ModalData md = pm.calcModalData(n);
    const Eigen::VectorXd Q = p / mat.arealDensity() * md.a;  // ∫ p φ dA
    const Eigen::VectorXd eta = pm.solveStatic(Q);
    double tip = 0;
    for (int i = 0; i < n; ++i) tip += pm.evalMode(i, L, 0.5 * c).w * eta(i);
    EXPECT_NEAR(tip / (p * std::pow(L, 4) / (8 * mat.flexuralRigidity())), 1.0, 1e-10);
}

// --------------------------------------------------- foreshortening ----

// Southwell coefficient of the first cantilever mode: ω² = ω0² + K Ω² under
// spin about the plate normal through the root, K = ∫ m x H1_11 / ∫ m φ1² =
// 1.1933 for a uniform beam.
TEST(PlateModel, SouthwellCoefficientOfNarrowPlate) {
    for (BasisKind kind : {BasisKind::Polynomial, BasisKind::BeamFunctions}) {
        const PlateModel pm(Planform::rectangle(1.0, 0.1), material(0.3), options(kind, 8, 3));
        const ModalData md = pm.calcModalData(3);
        const double K = -2.0 * md.F[2](0, 0) / md.Mff(0, 0);
        std::printf("Southwell coefficient (%s): %.5f (beam 1.1933, error %+.2e)\n", toString(kind),
                    K, K / 1.1933 - 1);
        // The plate (nu = 0.3) is not quite the beam: measured +0.50 %
        // (polynomial) and +0.40 % (beam basis); held to about twice that.
        EXPECT_NEAR(K / 1.1933, 1.0, kind == BasisKind::Polynomial ? 0.010 : 0.008)
            << toString(kind);
    }
}

// H1 along a spanwise fibre, against a Simpson integral of evalMode's slope.
TEST(PlateModel, H1IsTheFibreIntegralOfSlopeProducts) {
    const Planform pf = section4OuterPlate();
    const PlateModel pm(pf, material(0.3), options(BasisKind::Polynomial, 6, 5));
    for (const auto& ij : {std::pair<int, int>{0, 0}, {0, 2}, {3, 1}}) {
        const double x = 0.17, y = 0.3;
        const double ref = simpson(
            [&](double xp) {
                return pm.evalMode(ij.first, xp, y).wx * pm.evalMode(ij.second, xp, y).wx;
            },
            0.0, x, 2000);
        EXPECT_NEAR(pm.evalH1(ij.first, ij.second, x, y), ref, 1e-9 * (std::abs(ref) + 1));
        EXPECT_NEAR(pm.evalH1(ij.first, ij.second, x, y), pm.evalH1(ij.second, ij.first, x, y),
                    1e-12);
    }
    EXPECT_EQ(pm.evalH1(0, 0, 0.0, 0.3), 0.0);  // at the root
    // A fibre that enters through the trailing edge (both edges swept aft).
    const Planform af = aftSweptPlanform();
    const PlateModel pa(af, material(0.3), options(BasisKind::Polynomial, 5, 4));
    const double y = 0.6, xe = (y - af.rootChord_m) / std::tan(af.trailingEdgeSweep_rad);
    const double ref =
        simpson([&](double xp) { return std::pow(pa.evalMode(0, xp, y).wx, 2); }, xe, 0.9, 2000);
    EXPECT_NEAR(pa.evalH1(0, 0, 0.9, y), ref, 1e-9 * ref);
}

TEST(PlateModel, H2IsTheSignedChordwiseIntegralFromTheReferenceLine) {
    const Planform pf = section4OuterPlate();
    for (ChordwiseReference ref : {ChordwiseReference::LeadingEdge, ChordwiseReference::MidChord}) {
        PlateModelOptions o = options(BasisKind::Polynomial, 5, 5);
        o.chordwiseReference = ref;
        const PlateModel pm(pf, material(0.3), o);
        const double x = 0.12, yLE = pf.leadingEdgeY(x), c = pf.chordAt(x);
        const double yRef = ref == ChordwiseReference::MidChord ? yLE + 0.5 * c : yLE;
        for (double y : {yLE + 0.2 * c, yLE + 0.9 * c}) {
            const double v = simpson(
                [&](double yp) { return pm.evalMode(1, x, yp).wy * pm.evalMode(2, x, yp).wy; },
                std::min(y, yRef), std::max(y, yRef), 2000);
            const double expect = y >= yRef ? v : -v;
            EXPECT_NEAR(pm.evalH2(1, 2, x, y), expect, 1e-9 * (std::abs(expect) + 1))
                << toString(ref) << " y=" << y;
        }
        if (ref == ChordwiseReference::MidChord)
            EXPECT_LT(pm.evalH2(1, 1, x, yLE + 0.1 * c), 0.0);  // signed
    }
}

TEST(PlateModel, EvalHOfAllPairsMatchesEvalH1AndEvalH2) {
    PlateModelOptions o = options(BasisKind::Polynomial, 5, 4);
    o.chordwiseReference = ChordwiseReference::MidChord;
    const PlateModel pm(aftSweptPlanform(), material(0.3), o);
    const int n = 5;
    double H1[n * n], H2[n * n];
    for (const auto& p : {std::pair<double, double>{0.7, 0.6}, {0.3, 0.2}, {0.0, 0.3}}) {
        pm.evalH(n, p.first, p.second, H1, H2);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                EXPECT_NEAR(H1[i * n + j], pm.evalH1(i, j, p.first, p.second), 1e-12);
                EXPECT_NEAR(H2[i * n + j], pm.evalH2(i, j, p.first, p.second), 1e-12);
            }
    }
    pm.evalH(n, 0.5, 0.4, nullptr, H2);  // either output may be omitted
    EXPECT_NEAR(H2[1], pm.evalH2(0, 1, 0.5, 0.4), 1e-12);
}

// The six forms F[k] = −½ ∫ m g H dA (computed inside the model by exchanging
// the order of integration along each fibre) against a direct quadrature of
// evalH1 / evalH2 (fibre integrals at each point) done here.
TEST(PlateModel, ForeshorteningFormsMatchQuadratureOfHFields) {
    const Material mat = material(0.3);
    const double m = mat.arealDensity();
    for (ChordwiseReference ref : {ChordwiseReference::LeadingEdge, ChordwiseReference::MidChord}) {
        const Planform pf = section4OuterPlate();  // every fibre enters at the root: smooth H1
        PlateModelOptions o = options(BasisKind::Polynomial, 4, 3);
        o.chordwiseReference = ref;
        const PlateModel pm(pf, mat, o);
        const int n = 4;
        const ModalData md = pm.calcModalData(n);
        for (int i = 0; i < n; ++i)
            for (int j = i; j < n; ++j) {
                const std::function<double(double, double)> g[3] = {
                    [](double, double) { return 1.0; }, [](double x, double) { return x; },
                    [](double, double y) { return y; }};
                for (int k = 0; k < 6; ++k) {
                    const auto& gk = g[k / 2];
                    const double ref1 = integrateOverPlanform(pf, 24, [&](double x, double y) {
                        const double h =
                            (k % 2 == 0) ? pm.evalH1(i, j, x, y) : pm.evalH2(i, j, x, y);
                        return -0.5 * m * gk(x, y) * h;
                    });
                    const double scale = md.F[k].cwiseAbs().maxCoeff();
                    EXPECT_NEAR(md.F[k](i, j), ref1, 1e-9 * scale) << "F[" << k << "] " << i << j;
                    EXPECT_NEAR(md.F[k](j, i), md.F[k](i, j), 1e-14 * scale);
                }
            }
    }
}

// Where H1 has a kink (fibres entering through the swept trailing edge), a
// brute-force midpoint rule converges only algebraically; it must still agree.
TEST(PlateModel, ForeshorteningFormsOnAKinkedPlanform) {
    const Material mat = material(0.3);
    const Planform pf = aftSweptPlanform();
    const PlateModel pm(pf, mat, options(BasisKind::Polynomial, 4, 3));
    const ModalData md = pm.calcModalData(2);
    const int N = 160;
    double f0 = 0, f2 = 0;
    for (int a = 0; a < N; ++a)
        for (int b = 0; b < N; ++b) {
            double x, y;
            pf.mapToPlane((a + 0.5) / N, (b + 0.5) / N, x, y);
            const double dA = pf.span_m * pf.chordAt(x) / (N * N);
            const double h = pm.evalH1(0, 1, x, y);
            f0 += -0.5 * mat.arealDensity() * h * dA;
            f2 += -0.5 * mat.arealDensity() * x * h * dA;
        }
    EXPECT_NEAR(md.F[0](0, 1), f0, 2e-4 * std::abs(f0));
    EXPECT_NEAR(md.F[2](0, 1), f2, 2e-4 * std::abs(f2));
}

// ------------------------------------------------------------ bad input ----

namespace {
template <class F>
void expectInvalid(F f, const std::vector<std::string>& parts) {
    try {
        f();
        ADD_FAILURE() << "no exception";
    } catch (const std::invalid_argument& e) {
        for (const auto& p : parts) EXPECT_THAT(e.what(), HasSubstr(p));
    } catch (...) {
        ADD_FAILURE() << "wrong exception type";
    }
}
}  // namespace

TEST(PlateModelBadInput, MaterialValuesAreRefusedWithValueAndRange) {
    const Planform pf = Planform::rectangle(0.2, 0.4);
    auto build = [&](Material m) { return [=] { PlateModel pm(pf, m); }; };
    Material m;
    m = Material();
    m.thickness_m = 0;
    expectInvalid(build(m), {"thickness_m = 0", "> 0"});
    m = Material();
    m.thickness_m = -0.001;
    expectInvalid(build(m), {"thickness_m = -0.001", "> 0"});
    m = Material();
    m.youngsModulus_Pa = -1e9;
    expectInvalid(build(m), {"youngsModulus_Pa = -1000000000", "> 0"});
    m = Material();
    m.density_kg_m3 = 0;
    expectInvalid(build(m), {"density_kg_m3 = 0", "> 0"});
    m = Material();
    m.density_kg_m3 = std::nan("");
    expectInvalid(build(m), {"density_kg_m3 = nan", "> 0"});
    m = Material();
    m.poissonRatio = 0.5;
    expectInvalid(build(m), {"poissonRatio = 0.5", "-1 < nu < 0.5"});
    m = Material();
    m.poissonRatio = -1.0;
    expectInvalid(build(m), {"poissonRatio = -1", "-1 < nu < 0.5"});
}

TEST(PlateModelBadInput, PlanformValuesAreRefusedWithValueAndRange) {
    expectInvalid([] { Planform::rectangle(0.0, 0.4); }, {"span_m = 0", "> 0"});
    expectInvalid([] { Planform::rectangle(0.2, -0.4); }, {"rootChord_m = -0.4", "> 0"});
    expectInvalid([] { Planform::fromTipChord(0.2, 0.4, 0.0, 0.1); },
                  {"tipChord_m = 0", "> 0", "cross"});
    expectInvalid([] { Planform::fromTipChord(0.2, 0.4, -0.1, 0.1); }, {"tipChord_m = -0.1"});
    Planform p = Planform::rectangle(0.2, 0.4);
    p.leadingEdgeSweep_rad = 70 * kDeg;  // LE crosses the TE before the tip
    p.trailingEdgeSweep_rad = 0;
    expectInvalid([&] { p.validate(); }, {"tip chord", "> 0", "edges cross at x = 0.145"});
    expectInvalid([&] { PlateModel pm(p, Material()); }, {"tip chord"});
    p = Planform::rectangle(0.2, 0.4);
    p.trailingEdgeSweep_rad = 2.0;
    expectInvalid([&] { p.validate(); }, {"trailingEdgeSweep_rad = 2", "-pi/2 < sweep < pi/2"});
}

TEST(PlateModelBadInput, OptionsAreRefusedWithValueAndRange) {
    const Planform pf = Planform::rectangle(0.2, 0.4);
    auto build = [&](PlateModelOptions o) { return [=] { PlateModel pm(pf, Material(), o); }; };
    PlateModelOptions o;
    o.spanwiseFunctions = 0;
    expectInvalid(build(o), {"spanwiseFunctions = 0", "1..32", "at least one mode"});
    o = PlateModelOptions();
    o.chordwiseFunctions = 0;
    expectInvalid(build(o), {"chordwiseFunctions = 0", "1..32"});
    o = PlateModelOptions();
    o.chordwiseFunctions = 40;
    expectInvalid(build(o), {"chordwiseFunctions = 40", "1..32"});
    o = PlateModelOptions();  // 6 spanwise functions need >= 8 points
    o.quadratureOrderSpan = 7;
    expectInvalid(build(o), {"quadratureOrderSpan = 7", "0 (automatic) or 8..400"});
    o = PlateModelOptions();
    o.quadratureOrderChord = -3;
    expectInvalid(build(o), {"quadratureOrderChord = -3", "7..400"});
}

TEST(PlateModelBadInput, QueriesOutOfRangeAreRefused) {
    const Planform pf = section4OuterPlate();
    const PlateModel pm(pf, Material(), options(BasisKind::Polynomial, 3, 2));
    expectInvalid([&] { pm.calcModalData(0); }, {"n = 0", "1..6"});
    expectInvalid([&] { pm.calcModalData(7); }, {"n = 7", "1..6"});
    expectInvalid([&] { pm.getLambda(6); }, {"mode index 6", "0..5"});
    expectInvalid([&] { pm.evalMode(-1, 0.1, 0.3); }, {"mode index -1", "0..5"});
    expectInvalid([&] { pm.solveStatic(Eigen::VectorXd::Zero(9)); }, {"size 9", "1..6"});
    // Points: outside the span, ahead of the swept leading edge, behind the TE.
    expectInvalid([&] { pm.evalMode(0, 0.25, 0.3); }, {"(0.25, 0.3)", "outside the planform"});
    expectInvalid([&] { pm.evalMode(0, 0.2, 0.05); }, {"(0.2, 0.05)", "outside", "y_LE(x)"});
    expectInvalid([&] { pm.evalH1(0, 0, -0.01, 0.3); }, {"evalH1", "outside"});
    expectInvalid([&] { pm.evalH2(0, 0, 0.1, 0.6); }, {"evalH2", "outside"});
    double H[49];
    expectInvalid([&] { pm.evalH(7, 0.1, 0.3, H, H); }, {"evalH", "n = 7", "1..6"});
    expectInvalid([&] { pm.evalH(2, 0.1, 0.0, H, H); }, {"evalH", "outside"});
    // On the boundary and within the 1e-9 relative tolerance: accepted.
    const double x = pf.span_m, y = pf.leadingEdgeY(x);
    EXPECT_NO_THROW(pm.evalMode(0, x, y));
    EXPECT_NO_THROW(pm.evalMode(0, x * (1 + 1e-11), y - 1e-11));
    EXPECT_NO_THROW(pm.evalH2(1, 1, 0.0, pf.rootChord_m));
}
