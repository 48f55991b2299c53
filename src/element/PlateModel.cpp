#include "flexfold/element/PlateModel.h"

#include "flexfold/util/EnumNames.h"
#include "util/Require.h"

#include "element/internal/BeamFunctions.h"
#include "element/internal/Membrane.h"
#include "element/internal/Quadrature.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexfold {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxFn = PlateModelOptions::kMaxFunctionsPerDirection;
/** Points closer than this (relative to the planform size) to the planform
 * are accepted by evalMode/evalH1/evalH2. */
constexpr double kPointTolerance = 1e-9;

using internal::formatNumber;

[[noreturn]] void fail(const std::string& what) {
    throw std::invalid_argument(what);
}

void requirePositive(const char* who, const char* name, double v, const char* unit) {
    if (!(v > 0) || !std::isfinite(v))
        fail(std::string(who) + ": " + name + " = " + formatNumber(v) + (unit[0] ? " " : "") +
             unit + " is out of range; allowed: a finite value > 0");
}

}  // namespace

// ------------------------------------------------------------- Material ----

double Material::flexuralRigidity() const {
    return youngsModulus_Pa * thickness_m * thickness_m * thickness_m /
           (12.0 * (1.0 - poissonRatio * poissonRatio));
}

double Material::arealDensity() const {
    return density_kg_m3 * thickness_m;
}

void Material::validate() const {
    requirePositive("Material", "youngsModulus_Pa", youngsModulus_Pa, "Pa");
    requirePositive("Material", "density_kg_m3", density_kg_m3, "kg/m^3");
    requirePositive("Material", "thickness_m", thickness_m, "m");
    if (!(poissonRatio > -1.0 && poissonRatio < 0.5))
        fail("Material: poissonRatio = " + formatNumber(poissonRatio) +
             " is out of range; allowed: -1 < nu < 0.5");
}

// ------------------------------------------------------------- Planform ----

Planform Planform::rectangle(double span_m, double chord_m) {
    Planform p;
    p.span_m = span_m;
    p.rootChord_m = chord_m;
    p.leadingEdgeSweep_rad = 0;
    p.trailingEdgeSweep_rad = 0;
    p.validate();
    return p;
}

Planform Planform::fromTipChord(double span_m, double rootChord_m, double tipChord_m,
                                double leadingEdgeSweep_rad) {
    requirePositive("Planform", "span_m", span_m, "m");
    requirePositive("Planform", "rootChord_m", rootChord_m, "m");
    if (!(tipChord_m > 0) || !std::isfinite(tipChord_m))
        fail("Planform: tipChord_m = " + formatNumber(tipChord_m) +
             " m is out of range; allowed: a finite value > 0 (a tip chord <= 0 means the "
             "leading and trailing edges cross)");
    if (!(std::abs(leadingEdgeSweep_rad) < 0.5 * kPi))
        fail("Planform: leadingEdgeSweep_rad = " + formatNumber(leadingEdgeSweep_rad) +
             " rad is out of range; allowed: -pi/2 < sweep < pi/2");
    Planform p;
    p.span_m = span_m;
    p.rootChord_m = rootChord_m;
    p.leadingEdgeSweep_rad = leadingEdgeSweep_rad;
    p.trailingEdgeSweep_rad =
        std::atan(std::tan(leadingEdgeSweep_rad) + (tipChord_m - rootChord_m) / span_m);
    p.validate();
    return p;
}

double Planform::leadingEdgeY(double x) const {
    return x * std::tan(leadingEdgeSweep_rad);
}
double Planform::trailingEdgeY(double x) const {
    return rootChord_m + x * std::tan(trailingEdgeSweep_rad);
}
double Planform::chordAt(double x) const {
    return trailingEdgeY(x) - leadingEdgeY(x);
}
double Planform::tipChord() const {
    return chordAt(span_m);
}
double Planform::area() const {
    return 0.5 * span_m * (rootChord_m + tipChord());
}

void Planform::mapToPlane(double s, double t, double& x, double& y) const {
    x = s * span_m;
    y = leadingEdgeY(x) + t * chordAt(x);
}

void Planform::mapFromPlane(double x, double y, double& s, double& t) const {
    s = x / span_m;
    t = (y - leadingEdgeY(x)) / chordAt(x);
}

bool Planform::contains(double x, double y, double tol) const {
    const double L = std::max({span_m, rootChord_m, tipChord()}) * tol;
    if (!(x >= -L && x <= span_m + L)) return false;
    const double xc = std::min(std::max(x, 0.0), span_m);
    return y >= leadingEdgeY(xc) - L && y <= trailingEdgeY(xc) + L;
}

void Planform::validate() const {
    requirePositive("Planform", "span_m", span_m, "m");
    requirePositive("Planform", "rootChord_m", rootChord_m, "m");
    if (!(std::abs(leadingEdgeSweep_rad) < 0.5 * kPi))
        fail("Planform: leadingEdgeSweep_rad = " + formatNumber(leadingEdgeSweep_rad) +
             " rad is out of range; allowed: -pi/2 < sweep < pi/2");
    if (!(std::abs(trailingEdgeSweep_rad) < 0.5 * kPi))
        fail("Planform: trailingEdgeSweep_rad = " + formatNumber(trailingEdgeSweep_rad) +
             " rad is out of range; allowed: -pi/2 < sweep < pi/2");
    const double ct = tipChord();
    if (!(ct > 0)) {
        const double dc = std::tan(trailingEdgeSweep_rad) - std::tan(leadingEdgeSweep_rad);
        fail(
            "Planform: tip chord = root chord + span (tan(trailing-edge sweep) - "
            "tan(leading-edge sweep)) = " +
            formatNumber(ct) + " m is out of range; allowed: > 0 (the leading and trailing edges " +
            "cross at x = " + formatNumber(-rootChord_m / dc) + " m, inside the span " +
            formatNumber(span_m) + " m)");
    }
}

// ------------------------------------------------------ options, names ----

namespace {
// The model file's spelling; the first name of each table is the default.
constexpr EnumName<BasisKind> kBasisNames[] = {{BasisKind::Polynomial, "polynomial"},
                                               {BasisKind::BeamFunctions, "beam"},
                                               {BasisKind::Paper, "paper"}};
constexpr EnumName<ChordwiseReference> kChordwiseNames[] = {
    {ChordwiseReference::LeadingEdge, "leading_edge"}, {ChordwiseReference::MidChord, "mid_chord"}};
constexpr EnumName<ForeshorteningModel> kForeshorteningNames[] = {
    {ForeshorteningModel::FibreWise, "fibre"}, {ForeshorteningModel::Membrane, "membrane"}};
}  // namespace

const char* toString(BasisKind kind) {
    return enumToString(kBasisNames, kind);
}
BasisKind basisKindFromString(const std::string& name) {
    return enumFromString(kBasisNames, name, "basis");
}
std::vector<std::string> basisKindNames() {
    return enumNames(kBasisNames);
}

const char* toString(ChordwiseReference reference) {
    return enumToString(kChordwiseNames, reference);
}
ChordwiseReference chordwiseReferenceFromString(const std::string& name) {
    return enumFromString(kChordwiseNames, name, "chordwise reference");
}
std::vector<std::string> chordwiseReferenceNames() {
    return enumNames(kChordwiseNames);
}

const char* toString(ForeshorteningModel model) {
    return enumToString(kForeshorteningNames, model);
}
ForeshorteningModel foreshorteningModelFromString(const std::string& name) {
    return enumFromString(kForeshorteningNames, name, "foreshortening model");
}
std::vector<std::string> foreshorteningModelNames() {
    return enumNames(kForeshorteningNames);
}

void CarriedMass::validate(const std::string& which) const {
    auto finite = [&](const char* name, double v, const char* unit) {
        if (!std::isfinite(v))
            fail(which + ": " + name + " = " + formatNumber(v) + " " + unit +
                 " is not finite; allowed: a finite value");
    };
    finite("x_m", x_m, "m");
    finite("y_m", y_m, "m");
    if (!(mass_kg > 0) || !std::isfinite(mass_kg))
        fail(which + ": mass_kg = " + formatNumber(mass_kg) +
             " kg is out of range; allowed: a finite value > 0");
    const char* offsetNames[3] = {"centreOffset_m[0] (x)", "centreOffset_m[1] (y)",
                                  "centreOffset_m[2] (z)"};
    for (int k = 0; k < 3; ++k) finite(offsetNames[k], centreOffset_m[size_t(k)], "m");
    const char* inertiaNames[6] = {"Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"};
    for (int k = 0; k < 6; ++k) {
        const double v = inertia_kg_m2[size_t(k)];
        if (!std::isfinite(v))
            fail(which + ": inertia_kg_m2[" + std::to_string(k) + "] (" + inertiaNames[k] +
                 ") = " + formatNumber(v) + " kg m^2 is not finite; allowed: a finite value");
    }
    const double Ixx = inertia_kg_m2[0], Iyy = inertia_kg_m2[1], Izz = inertia_kg_m2[2];
    const double tr = Ixx + Iyy + Izz;
    const double tol = 1e-12 * std::max(std::abs(Ixx) + std::abs(Iyy) + std::abs(Izz), 1e-300);
    for (int k = 0; k < 3; ++k)
        if (inertia_kg_m2[size_t(k)] < 0)
            fail(which + ": inertia_kg_m2[" + std::to_string(k) + "] (" + inertiaNames[k] +
                 ") = " + formatNumber(inertia_kg_m2[size_t(k)]) +
                 " kg m^2 is negative; allowed: principal-axis moments >= 0");
    const double mom[3] = {Ixx, Iyy, Izz};
    for (int k = 0; k < 3; ++k)
        if (mom[k] > tr - mom[k] + tol)
            fail(which + ": inertia " + inertiaNames[k] + " = " + formatNumber(mom[k]) +
                 " kg m^2 exceeds the sum of the other two moments (" +
                 formatNumber(tr - mom[k]) +
                 " kg m^2): not a physical inertia; allowed: each moment <= the sum of the other "
                 "two (triangle inequality)");
    // Physical iff the second moment J = ½ tr(I) 1 − I is positive semi-definite.
    Eigen::Matrix3d I;
    I << Ixx, inertia_kg_m2[3], inertia_kg_m2[4], inertia_kg_m2[3], Iyy, inertia_kg_m2[5],
        inertia_kg_m2[4], inertia_kg_m2[5], Izz;
    const Eigen::Matrix3d J = 0.5 * tr * Eigen::Matrix3d::Identity() - I;
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(J).eigenvalues();
    if (ev.minCoeff() < -tol) {
        const Eigen::Vector3d pm =
            Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
        fail(which + ": inertia (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) = (" + formatNumber(Ixx) + ", " +
             formatNumber(Iyy) + ", " + formatNumber(Izz) + ", " + formatNumber(inertia_kg_m2[3]) +
             ", " + formatNumber(inertia_kg_m2[4]) + ", " + formatNumber(inertia_kg_m2[5]) +
             ") kg m^2 is not a physical inertia: its principal moments (" + formatNumber(pm[0]) +
             ", " + formatNumber(pm[1]) + ", " + formatNumber(pm[2]) +
             ") break the triangle inequality; allowed: principal moments >= 0, each at most "
             "the sum of the other two");
    }
}

void PlateModelOptions::validate() const {
    if (basis != BasisKind::BeamFunctions && basis != BasisKind::Paper &&
        basis != BasisKind::Polynomial)
        fail("PlateModelOptions: basis = " + std::to_string(static_cast<int>(basis)) +
             " is not a BasisKind; allowed: BeamFunctions, Paper, Polynomial");
    if (chordwiseReference != ChordwiseReference::LeadingEdge &&
        chordwiseReference != ChordwiseReference::MidChord)
        fail("PlateModelOptions: chordwiseReference = " +
             std::to_string(static_cast<int>(chordwiseReference)) +
             " is not a ChordwiseReference; allowed: LeadingEdge, MidChord");
    auto checkCount = [](const char* name, int n) {
        if (n < 1 || n > kMaxFn)
            fail(std::string("PlateModelOptions: ") + name + " = " + std::to_string(n) +
                 " is out of range; allowed: 1.." + std::to_string(kMaxFn) +
                 " (at least one function per direction, so at least one mode)");
    };
    checkCount("spanwiseFunctions", spanwiseFunctions);
    checkCount("chordwiseFunctions", chordwiseFunctions);
    if (foreshortening != ForeshorteningModel::FibreWise &&
        foreshortening != ForeshorteningModel::Membrane)
        fail("PlateModelOptions: foreshortening = " +
             std::to_string(static_cast<int>(foreshortening)) +
             " is not a ForeshorteningModel; allowed: FibreWise, Membrane");
    auto checkInPlane = [](const char* name, int n) {
        if (n < 1 || n > kMaxFn)
            fail(std::string("PlateModelOptions: ") + name + " = " + std::to_string(n) +
                 " is out of range; allowed: 1.." + std::to_string(kMaxFn));
    };
    checkInPlane("inPlaneSpanwiseFunctions", inPlaneSpanwiseFunctions);
    checkInPlane("inPlaneChordwiseFunctions", inPlaneChordwiseFunctions);
    if (membraneModes < 0 || membraneModes > kMaxMembraneModes)
        fail("PlateModelOptions: membraneModes = " + std::to_string(membraneModes) +
             " is out of range; allowed: 0 (automatic) or 1.." + std::to_string(kMaxMembraneModes) +
             " (and at most the basis size)");
    auto checkOrder = [](const char* name, int order, const char* countName, int count) {
        if (order == 0) return;
        const int minOrder = count + 2;
        if (order < minOrder || order > kMaxQuadratureOrder)
            fail(std::string("PlateModelOptions: ") + name + " = " + std::to_string(order) +
                 " is out of range; allowed: 0 (automatic) or " + std::to_string(minOrder) + ".." +
                 std::to_string(kMaxQuadratureOrder) + " (at least " + countName +
                 " + 2 = " + std::to_string(minOrder) +
                 " points are needed to integrate the products " + "of the chosen functions)");
    };
    checkOrder("quadratureOrderSpan", quadratureOrderSpan, "spanwiseFunctions", spanwiseFunctions);
    checkOrder("quadratureOrderChord", quadratureOrderChord, "chordwiseFunctions",
               chordwiseFunctions);
    for (size_t k = 0; k < carriedMasses.size(); ++k)
        carriedMasses[k].validate("PlateModelOptions: carriedMasses[" + std::to_string(k) + "]");
}

// ------------------------------------------------------------ the basis ----

namespace {

/** Values and two derivatives of every 1-D function of one direction. */
struct Values1D {
    double f[kMaxFn], d1[kMaxFn], d2[kMaxFn];
};

enum class Family {
    ClampedFreeBeam,    // X_i, i = 1..n
    FreeFreeWithRigid,  // 1, √3(1−2t), then elastic Y_1..Y_{n−2}
    FreeFreeElastic,    // elastic Y_1..Y_n
    ClampedPolynomial,  // √(2i+5) s² P_i^(0,4)(2s−1): the span of s² P_i(2s−1), orthonormal
    Legendre            // √(2j+1) P_j(2t−1), orthonormal on [0, 1]
};

/** One direction's family of shape functions on [0, 1]. */
class Basis1D {
public:
    Basis1D(Family family, int count) : family_(family), count_(count) {
        if (family == Family::ClampedFreeBeam)
            for (int i = 1; i <= count; ++i) clamped_.emplace_back(i);
        if (family == Family::FreeFreeElastic)
            for (int i = 1; i <= count; ++i) free_.emplace_back(i);
        if (family == Family::FreeFreeWithRigid)
            for (int i = 1; i <= count - 2; ++i) free_.emplace_back(i);
    }
    int size() const { return count_; }
    Family family() const { return family_; }
    /** Largest wave number (beam families), 0 for polynomials. */
    double maxWaveNumber() const {
        if (!clamped_.empty()) return clamped_.back().getWaveNumber();
        if (!free_.empty()) return free_.back().getWaveNumber();
        return 0.0;
    }

    void eval(double u, Values1D& v) const {
        switch (family_) {
            case Family::ClampedFreeBeam:
                for (int i = 0; i < count_; ++i) store(v, i, clamped_[i].eval(u));
                break;
            case Family::FreeFreeElastic:
                for (int i = 0; i < count_; ++i) store(v, i, free_[i].eval(u));
                break;
            case Family::FreeFreeWithRigid: {
                v.f[0] = 1.0;
                v.d1[0] = v.d2[0] = 0.0;
                if (count_ > 1) {
                    const double r3 = std::sqrt(3.0);
                    v.f[1] = r3 * (1.0 - 2.0 * u);
                    v.d1[1] = -2.0 * r3;
                    v.d2[1] = 0.0;
                }
                for (int i = 2; i < count_; ++i) store(v, i, free_[i - 2].eval(u));
                break;
            }
            case Family::ClampedPolynomial: {
                double p[kMaxFn], dp[kMaxFn], d2p[kMaxFn];
                internal::evalJacobi(count_, 0.0, 4.0, 2.0 * u - 1.0, p, dp, d2p);
                for (int i = 0; i < count_; ++i) {
                    const double nrm = std::sqrt(2.0 * i + 5.0);
                    const double P = p[i], Ps = 2.0 * dp[i], Pss = 4.0 * d2p[i];
                    v.f[i] = nrm * u * u * P;
                    v.d1[i] = nrm * (2.0 * u * P + u * u * Ps);
                    v.d2[i] = nrm * (2.0 * P + 4.0 * u * Ps + u * u * Pss);
                }
                break;
            }
            case Family::Legendre: {
                double p[kMaxFn], dp[kMaxFn], d2p[kMaxFn];
                internal::evalLegendre(count_, 2.0 * u - 1.0, p, dp, d2p);
                for (int i = 0; i < count_; ++i) {
                    const double nrm = std::sqrt(2.0 * i + 1.0);
                    v.f[i] = nrm * p[i];
                    v.d1[i] = nrm * 2.0 * dp[i];
                    v.d2[i] = nrm * 4.0 * d2p[i];
                }
                break;
            }
        }
    }

private:
    static void store(Values1D& v, int i, const internal::Value1D& x) {
        v.f[i] = x.f;
        v.d1[i] = x.df;
        v.d2[i] = x.d2f;
    }
    Family family_;
    int count_;
    std::vector<internal::ClampedFreeBeamFunction> clamped_;
    std::vector<internal::FreeFreeBeamFunction> free_;
};

Family spanFamily(BasisKind k) {
    return k == BasisKind::Polynomial ? Family::ClampedPolynomial : Family::ClampedFreeBeam;
}
Family chordFamily(BasisKind k) {
    switch (k) {
        case BasisKind::BeamFunctions:
            return Family::FreeFreeWithRigid;
        case BasisKind::Paper:
            return Family::FreeFreeElastic;
        case BasisKind::Polynomial:
            break;
    }
    return Family::Legendre;
}

/** The mapping x = s a, y = y_LE(x) + t c(x) and its derivatives. */
struct Mapping {
    double a = 0, c0 = 0, p = 0, q = 0, dc = 0;  // span, root chord, tan Λ_LE, tan Λ_TE, q − p
    explicit Mapping(const Planform& pf)
        : a(pf.span_m),
          c0(pf.rootChord_m),
          p(std::tan(pf.leadingEdgeSweep_rad)),
          q(std::tan(pf.trailingEdgeSweep_rad)),
          dc(q - p) {}
    double chord(double x) const { return c0 + x * dc; }
    /** Derivatives of t(x, y) at mapped point (s, t). */
    struct Derivs {
        double c, tx, ty, txx, txy;
    };
    Derivs derivs(double s, double t) const {
        Derivs d;
        d.c = chord(s * a);
        d.ty = 1.0 / d.c;
        d.tx = -(p + t * dc) / d.c;
        d.txx = -2.0 * dc * d.tx / d.c;
        d.txy = -dc / (d.c * d.c);
        return d;
    }
    /** Where the spanwise fibre at y enters and leaves the planform. */
    double xEnter(double y) const {
        double x = 0.0;
        if (p < 0) x = std::max(x, y / p);
        if (q > 0) x = std::max(x, (y - c0) / q);
        return std::min(x, a);
    }
    double xExit(double y) const {
        double x = a;
        if (p > 0) x = std::min(x, y / p);
        if (q < 0) x = std::min(x, (y - c0) / q);
        return std::max(x, 0.0);
    }
};

/** Field value of Σ coef_ij X_i(s) Y_j(t) in physical derivatives. */
FieldValue combine(const double* coef, int ns, int nc, const Values1D& X, const Values1D& Y,
                   const Mapping::Derivs& d, double a) {
    double f = 0, fs = 0, ft = 0, fss = 0, fst = 0, ftt = 0;
    for (int i = 0; i < ns; ++i) {
        double g = 0, gt = 0, gtt = 0;
        const double* ci = coef + i * nc;
        for (int j = 0; j < nc; ++j) {
            g += ci[j] * Y.f[j];
            gt += ci[j] * Y.d1[j];
            gtt += ci[j] * Y.d2[j];
        }
        f += X.f[i] * g;
        fs += X.d1[i] * g;
        fss += X.d2[i] * g;
        ft += X.f[i] * gt;
        fst += X.d1[i] * gt;
        ftt += X.f[i] * gtt;
    }
    FieldValue v;
    const double ia = 1.0 / a;
    v.w = f;
    v.wx = fs * ia + ft * d.tx;
    v.wy = ft * d.ty;
    v.wxx = fss * ia * ia + 2.0 * fst * d.tx * ia + ftt * d.tx * d.tx + ft * d.txx;
    v.wxy = fst * d.ty * ia + ftt * d.tx * d.ty + ft * d.txy;
    v.wyy = ftt * d.ty * d.ty;
    return v;
}

/** Extra Gauss points that resolve the rational factors 1/c(x) of a tapered
 * mapping: the integrand has a pole at c(x) = 0, s* = −c0/(a dc); the Gauss
 * error falls as ρ^(−2n) with ρ the Bernstein-ellipse parameter of s*. */
int taperExtraPoints(const Mapping& m) {
    if (std::abs(m.dc) * m.a < 1e-14 * m.c0) return 0;
    const double sStar = -m.c0 / (m.a * m.dc);
    const double z = std::abs(2.0 * sStar - 1.0);
    const double rho = z + std::sqrt(std::max(z * z - 1.0, 0.0));
    const double n = 18.0 * std::log(10.0) / (2.0 * std::log(rho));
    return std::min(80, static_cast<int>(std::ceil(n)) + 2);
}

int autoOrder(const Basis1D& b, int taperExtra) {
    if (b.family() == Family::ClampedPolynomial || b.family() == Family::Legendre)
        return b.size() + 4 + taperExtra;
    // Products of two beam functions oscillate with wave number up to 2 k_max
    // on [0, 1], i.e. k_max on [−1, 1]; Gauss needs about k_max points plus
    // a margin for 16 digits.
    return static_cast<int>(std::ceil(b.maxWaveNumber())) + 12 + taperExtra;
}

}  // namespace

// ----------------------------------------------------------- PlateModel ----

struct PlateModel::Impl {
    Impl(const Planform& pf, const PlateModelOptions& opt)
        : map(pf),
          span(spanFamily(opt.basis), opt.spanwiseFunctions),
          chord(chordFamily(opt.basis), opt.chordwiseFunctions) {}

    Mapping map;
    Basis1D span, chord;
    int ns = 0, nc = 0, n = 0;
    int orderSpan = 0, orderChord = 0;
    double m = 0, D = 0, nu = 0;
    double tRef = 0;
    internal::GaussRule ruleS, ruleT;  // on [0, 1]
    internal::GaussRule innerRule;     // on [−1, 1], for evalH1/evalH2

    double mass = 0;
    Eigen::Vector2d first = Eigen::Vector2d::Zero();
    Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
    Eigen::MatrixXd Mb, Kb;             // basis mass and stiffness
    Eigen::VectorXd ab, bb, cb;         // basis participation integrals
    Eigen::VectorXd axb, ayb, hzb;      // in-plane and z-rotation participation (carried bodies)
    // Carried bodies: rigid mass properties and their foreshortening moments
    // (mode space, the first numCarriedFormModes modes).
    double carriedMass = 0;
    Eigen::Vector3d carriedFirst = Eigen::Vector3d::Zero();
    Eigen::Matrix3d carriedSecond = Eigen::Matrix3d::Zero();
    std::array<Eigen::MatrixXd, 6> carriedF;
    std::array<Eigen::MatrixXd, 6> Fb;  // basis foreshortening forms
    Eigen::VectorXd omega2;             // ascending
    Eigen::MatrixXd V;                  // modes (columns), basis coefficients
    bool useMembrane = false;
    internal::MembraneSolution membrane;  // membrane model only

    void assembleMassAndStiffness();
    void addCarriedMasses(const std::vector<CarriedMass>& bodies);
    void evalBasis(double x, double y, std::vector<FieldValue>& out) const;
    void assembleChordwiseForms();
    void assembleSpanwiseForms();
    void solve();
    void fixSigns();
    void buildMembrane(const Material& mat, const PlateModelOptions& opt, int numModes,
                       int taperExtra);

    void checkPoint(const char* who, const Planform& pf, double x, double y) const {
        if (!std::isfinite(x) || !std::isfinite(y) || !pf.contains(x, y, kPointTolerance)) {
            const double xc = std::min(std::max(x, 0.0), pf.span_m);
            fail(std::string("PlateModel::") + who + ": point (x, y) = (" + formatNumber(x) + ", " +
                 formatNumber(y) +
                 ") m is outside the planform; allowed: 0 <= x <= " + formatNumber(pf.span_m) +
                 " m and y_LE(x) <= y <= y_TE(x) (at this x: " + formatNumber(pf.leadingEdgeY(xc)) +
                 " <= y <= " + formatNumber(pf.trailingEdgeY(xc)) + " m), tolerance 1e-9 relative");
        }
    }
    /** Component alpha (0 = x, 1 = y) of the membrane U_ij at (x, y). */
    double evalMembranePair(int i, int j, double x, double y, int alpha) const {
        const int n = std::max(i, j) + 1;
        double ux[internal::numPairs(internal::kMaxMembraneModes)];
        double uy[internal::numPairs(internal::kMaxMembraneModes)];
        const double xc = std::min(std::max(x, 0.0), map.a);
        const double s = xc / map.a, t = (y - map.p * xc) / map.chord(xc);
        internal::evalPairDisplacements(membrane, n, s, t, ux, uy);
        const int p = internal::pairIndex(i, j);
        return alpha == 0 ? ux[p] : uy[p];
    }
    FieldValue evalCoefficients(const double* coef, double x, double y) const {
        const double s = x / map.a;
        const double t = (y - map.p * x) / map.chord(x);
        Values1D X, Y;
        span.eval(s, X);
        chord.eval(t, Y);
        return combine(coef, ns, nc, X, Y, map.derivs(s, t), map.a);
    }
};

void PlateModel::Impl::assembleMassAndStiffness() {
    const int Qs = ruleS.size(), Qt = ruleT.size(), Q = Qs * Qt;
    Eigen::MatrixXd Phi(Q, n), B(3 * Q, n);
    const double lc = std::sqrt(1.0 - nu * nu), lw = std::sqrt(2.0 * (1.0 - nu));
    std::vector<Values1D> Xs(Qs), Yt(Qt);
    for (int k = 0; k < Qs; ++k) span.eval(ruleS.nodes[k], Xs[k]);
    for (int l = 0; l < Qt; ++l) chord.eval(ruleT.nodes[l], Yt[l]);
    ab.setZero(n);
    bb.setZero(n);
    cb.setZero(n);
    const double ia = 1.0 / map.a;
    int row = 0;
    for (int k = 0; k < Qs; ++k) {
        const double s = ruleS.nodes[k], x = s * map.a;
        for (int l = 0; l < Qt; ++l, ++row) {
            const double t = ruleT.nodes[l];
            const Mapping::Derivs d = map.derivs(s, t);
            const double y = map.p * x + t * d.c;
            const double dA = ruleS.weights[k] * ruleT.weights[l] * map.a * d.c;
            const double wm = m * dA;
            mass += wm;
            first += wm * Eigen::Vector2d(x, y);
            second(0, 0) += wm * x * x;
            second(0, 1) += wm * x * y;
            second(1, 1) += wm * y * y;
            const double sm = std::sqrt(wm), sk = std::sqrt(D * dA);
            const Values1D& X = Xs[k];
            const Values1D& Y = Yt[l];
            for (int i = 0; i < ns; ++i) {
                for (int j = 0; j < nc; ++j) {
                    const int c = i * nc + j;
                    const double f = X.f[i] * Y.f[j];
                    const double ft = X.f[i] * Y.d1[j];
                    const double fss = X.d2[i] * Y.f[j];
                    const double fst = X.d1[i] * Y.d1[j];
                    const double ftt = X.f[i] * Y.d2[j];
                    const double wxx =
                        fss * ia * ia + 2.0 * fst * d.tx * ia + ftt * d.tx * d.tx + ft * d.txx;
                    const double wxy = fst * d.ty * ia + ftt * d.tx * d.ty + ft * d.txy;
                    const double wyy = ftt * d.ty * d.ty;
                    Phi(row, c) = sm * f;
                    // Kirchhoff energy density κᵀCκ = |Lᵀκ|², C = [[1 ν 0][ν 1 0][0 0 2(1−ν)]].
                    B(3 * row, c) = sk * (wxx + nu * wyy);
                    B(3 * row + 1, c) = sk * lc * wyy;
                    B(3 * row + 2, c) = sk * lw * wxy;
                    ab(c) += wm * f;
                    bb(c) += wm * x * f;
                    cb(c) += wm * y * f;
                }
            }
        }
    }
    second(1, 0) = second(0, 1);
    Mb.noalias() = Phi.transpose() * Phi;
    Kb.noalias() = B.transpose() * B;
}

void PlateModel::Impl::evalBasis(double x, double y, std::vector<FieldValue>& out) const {
    const double s = x / map.a;
    const double t = (y - map.p * x) / map.chord(x);
    Values1D X, Y;
    span.eval(s, X);
    chord.eval(t, Y);
    const Mapping::Derivs d = map.derivs(s, t);
    out.assign(size_t(n), FieldValue());
    for (int i = 0; i < ns; ++i)
        for (int j = 0; j < nc; ++j) {
            FieldValue& v = out[size_t(i * nc + j)];
            v.w = X.f[i] * Y.f[j];
            const double fs = X.d1[i] * Y.f[j], ft = X.f[i] * Y.d1[j];
            v.wx = fs / map.a + ft * d.tx;
            v.wy = ft * d.ty;
        }
}

namespace {
Eigen::Matrix3d inertiaMatrix(const CarriedMass& b) {
    const auto& I = b.inertia_kg_m2;
    Eigen::Matrix3d M;
    M << I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2];
    return M;
}
Eigen::Vector3d offsetOf(const CarriedMass& b) {
    return Eigen::Vector3d(b.centreOffset_m[0], b.centreOffset_m[1], b.centreOffset_m[2]);
}
}  // namespace

// A carried body riding the surface at P, to first order in η per basis
// function: its centre moves by t = w e_z + θ × d, it turns by θ = (w_y,
// −w_x, 0). Its kinetic energy adds m t_i·t_j + θ_iᵀ I θ_j to the mass
// matrix; its momentum per unit rate gives the participations
// (docs/plate-model.md, "Rigid bodies carried by the plate").
void PlateModel::Impl::addCarriedMasses(const std::vector<CarriedMass>& bodies) {
    axb.setZero(n);
    ayb.setZero(n);
    hzb.setZero(n);
    std::vector<FieldValue> v;
    for (const CarriedMass& body : bodies) {
        const double mb = body.mass_kg;
        const Eigen::Vector3d d = offsetOf(body);
        const Eigen::Matrix3d Ic = inertiaMatrix(body);
        const Eigen::Vector3d rC(body.x_m + d.x(), body.y_m + d.y(), d.z());
        evalBasis(body.x_m, body.y_m, v);
        Eigen::MatrixXd T(3, n), Th(3, n);
        for (int c = 0; c < n; ++c) {
            const Eigen::Vector3d th(v[size_t(c)].wy, -v[size_t(c)].wx, 0.0);
            T.col(c) = Eigen::Vector3d(0, 0, v[size_t(c)].w) + th.cross(d);
            Th.col(c) = th;
        }
        Mb.noalias() += mb * T.transpose() * T + Th.transpose() * Ic * Th;
        for (int c = 0; c < n; ++c) {
            const Eigen::Vector3d h = mb * rC.cross(Eigen::Vector3d(T.col(c))) + Ic * Th.col(c);
            ab(c) += mb * T(2, c);
            axb(c) += mb * T(0, c);
            ayb(c) += mb * T(1, c);
            cb(c) += h.x();
            bb(c) -= h.y();
            hzb(c) += h.z();
        }
        carriedMass += mb;
        carriedFirst += mb * rC;
        carriedSecond += mb * rC * rC.transpose() +
                         0.5 * Ic.trace() * Eigen::Matrix3d::Identity() - Ic;
    }
    Mb = 0.5 * (Mb + Mb.transpose()).eval();
}

// F[1], F[3], F[5] (α = y): −½ ∫ m g H2 dA with H2 = X_p X_q / c · ∫_{t_ref}^{t} Y_p' Y_q' dt'.
// With dA = a c ds dt the chord cancels: −½ m a Σ_s w_s X_p X_q Σ_t w_t g IY(t).
void PlateModel::Impl::assembleChordwiseForms() {
    const int Qs = ruleS.size(), Qt = ruleT.size();
    // IY[l](j, j') = ∫_{t_ref}^{t_l} Y_j' Y_j'' dt' (signed), inner Gauss rule.
    std::vector<Eigen::MatrixXd> IY(Qt, Eigen::MatrixXd::Zero(nc, nc));
    const internal::GaussRule inner = internal::gaussLegendre(orderChord);
    for (int l = 0; l < Qt; ++l) {
        const double t = ruleT.nodes[l];
        const double half = 0.5 * (t - tRef), mid = 0.5 * (t + tRef);
        for (int g = 0; g < inner.size(); ++g) {
            Values1D Y;
            chord.eval(mid + half * inner.nodes[g], Y);
            const double w = half * inner.weights[g];
            for (int j = 0; j < nc; ++j)
                for (int jj = 0; jj < nc; ++jj) IY[l](j, jj) += w * Y.d1[j] * Y.d1[jj];
        }
    }
    for (int k : {1, 3, 5}) Fb[k].setZero(n, n);
    Eigen::MatrixXd S1(nc, nc), Sx(nc, nc), Sy(nc, nc), A(ns, ns);
    for (int k = 0; k < Qs; ++k) {
        const double s = ruleS.nodes[k], x = s * map.a, c = map.chord(x);
        S1.setZero();
        Sx.setZero();
        Sy.setZero();
        for (int l = 0; l < Qt; ++l) {
            const double t = ruleT.nodes[l], y = map.p * x + t * c;
            const double w = ruleT.weights[l];
            S1 += w * IY[l];
            Sx += (w * x) * IY[l];
            Sy += (w * y) * IY[l];
        }
        Values1D X;
        span.eval(s, X);
        const double coef = -0.5 * m * map.a * ruleS.weights[k];
        for (int i = 0; i < ns; ++i)
            for (int ii = 0; ii < ns; ++ii) A(i, ii) = coef * X.f[i] * X.f[ii];
        for (int i = 0; i < ns; ++i)
            for (int ii = 0; ii < ns; ++ii) {
                const double aii = A(i, ii);
                Fb[1].block(i * nc, ii * nc, nc, nc) += aii * S1;
                Fb[3].block(i * nc, ii * nc, nc, nc) += aii * Sx;
                Fb[5].block(i * nc, ii * nc, nc, nc) += aii * Sy;
            }
    }
}

// F[0], F[2], F[4] (α = x): −½ ∫ m g H1 dA. Exchanging the order of the two
// integrals along each spanwise fibre (constant y, from x_e(y) to x_o(y)):
//   ∫ g(x) ∫_{x_e}^{x} f(x') dx' dx = ∫ f(x') G(x') dx',  G(x') = ∫_{x'}^{x_o} g dx,
// with f = φ_p,x φ_q,x and G in closed form for g = 1, x, y. The planform is
// cut into bands between the y of its four corners, so that x_e(y), x_o(y)
// are linear in each band and the integrand is smooth there (exponential
// Gauss convergence for every sweep combination).
void PlateModel::Impl::assembleSpanwiseForms() {
    for (int k : {0, 2, 4}) Fb[k].setZero(n, n);
    const double c0 = map.c0, a = map.a;
    std::vector<double> ys = {0.0, c0, map.p * a, c0 + map.q * a};
    std::sort(ys.begin(), ys.end());
    const double scale = std::max(a, c0);
    // Along a fibre (v, spanwise) the integrand varies like the spanwise
    // products; across the band (u) like the chordwise ones, plus the
    // spanwise variation carried by the sheared edges x_e(y), x_o(y).
    const int nu_ = orderChord + orderSpan / 2, nv = orderSpan;
    const internal::GaussRule ru = internal::gaussLegendre(nu_, 0.0, 1.0);
    const internal::GaussRule rv = internal::gaussLegendre(nv, 0.0, 1.0);
    const int Q = nu_ * nv;
    Eigen::MatrixXd PhiX(Q, n);
    Eigen::MatrixXd WG(Q, 3), weighted(Q, n);
    const double ia = 1.0 / a;
    for (size_t b = 0; b + 1 < ys.size(); ++b) {
        const double y0 = ys[b], y1 = ys[b + 1], dy = y1 - y0;
        if (dy <= 1e-13 * scale) continue;
        int row = 0;
        for (int iu = 0; iu < nu_; ++iu) {
            const double y = y0 + ru.nodes[iu] * dy;
            const double xe = map.xEnter(y), xo = map.xExit(y), L = std::max(xo - xe, 0.0);
            for (int iv = 0; iv < nv; ++iv, ++row) {
                const double x = xe + rv.nodes[iv] * L;
                const double w = ru.weights[iu] * rv.weights[iv] * dy * L * m * (-0.5);
                WG(row, 0) = w * (xo - x);
                WG(row, 1) = w * 0.5 * (xo * xo - x * x);
                WG(row, 2) = w * y * (xo - x);
                const double s = x * ia, c = map.chord(x), t = (y - map.p * x) / c;
                const Mapping::Derivs d = map.derivs(s, t);
                Values1D X, Y;
                span.eval(s, X);
                chord.eval(t, Y);
                for (int i = 0; i < ns; ++i)
                    for (int j = 0; j < nc; ++j)
                        PhiX(row, i * nc + j) = X.d1[i] * Y.f[j] * ia + X.f[i] * Y.d1[j] * d.tx;
            }
        }
        for (int g = 0; g < 3; ++g) {
            weighted.noalias() = WG.col(g).asDiagonal() * PhiX;
            Fb[2 * g].noalias() += PhiX.transpose() * weighted;
        }
    }
    for (int k : {0, 2, 4}) Fb[k] = 0.5 * (Fb[k] + Fb[k].transpose()).eval();
}

// The membrane integrals need a finer rule than the bending ones: products of
// four mode slopes (the quartic) and of an in-plane gradient with two slopes.
void PlateModel::Impl::buildMembrane(const Material& mat, const PlateModelOptions& opt,
                                     int numModes, int taperExtra) {
    const int nsu = opt.inPlaneSpanwiseFunctions, ncu = opt.inPlaneChordwiseFunctions;
    const bool swept = std::abs(map.p) + std::abs(map.q) > 0;
    int qs, qt;
    if (span.family() == Family::ClampedPolynomial) {
        qs = std::max({2 * ns + 1, ns + (nsu + 1) / 2 + 1, nsu}) + 2 + taperExtra;
        qt = std::max({2 * nc, nc + (ncu + 1) / 2, ncu}) + 2 + (swept ? 4 : 0);
    } else {
        qs = std::max(2 * orderSpan, orderSpan + nsu + 2);
        qt = std::max(2 * orderChord, orderChord + ncu + 2);
    }
    const internal::GaussRule rs = internal::gaussLegendre(qs, 0.0, 1.0);
    const internal::GaussRule rt = internal::gaussLegendre(qt, 0.0, 1.0);
    internal::MembraneSamples smp;
    const int Q = qs * qt;
    smp.s.resize(Q);
    smp.t.resize(Q);
    smp.dA.resize(Q);
    smp.wx.resize(Q, numModes);
    smp.wy.resize(Q, numModes);
    int row = 0;
    for (int k = 0; k < qs; ++k) {
        const double s = rs.nodes[k];
        Values1D X;
        span.eval(s, X);
        for (int l = 0; l < qt; ++l, ++row) {
            const double t = rt.nodes[l];
            Values1D Y;
            chord.eval(t, Y);
            const Mapping::Derivs d = map.derivs(s, t);
            smp.s[row] = s;
            smp.t[row] = t;
            smp.dA[row] = rs.weights[k] * rt.weights[l] * map.a * d.c;
            for (int i = 0; i < numModes; ++i) {
                const FieldValue v = combine(V.col(i).data(), ns, nc, X, Y, d, map.a);
                smp.wx(row, i) = v.wx;
                smp.wy(row, i) = v.wy;
            }
        }
    }
    internal::MembraneGeometry g;
    g.span = map.a;
    g.rootChord = map.c0;
    g.tanLE = map.p;
    g.tanTE = map.q;
    membrane = internal::solveMembrane(g, mat.youngsModulus_Pa * mat.thickness_m, mat.poissonRatio,
                                       m, nsu, ncu, smp);
}

void PlateModel::Impl::solve() {
    // The bases are orthonormal in 1-D, so Mb is well conditioned (identity
    // times the mass for the rectangle); the Cholesky-reduced problem is safe.
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(
        Kb, Mb, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
    if (es.info() != Eigen::Success)
        throw std::runtime_error(
            "PlateModel: the Ritz eigenproblem failed (mass matrix not "
            "positive definite)");
    omega2 = es.eigenvalues();
    V = es.eigenvectors();
    for (int i = 0; i < n; ++i) {
        if (!(omega2(i) > 0) || !std::isfinite(omega2(i)))
            throw std::runtime_error("PlateModel: Ritz eigenvalue " + std::to_string(i) + " = " +
                                     formatNumber(omega2(i)) +
                                     " is not positive (ill-conditioned basis)");
        // Re-normalise against Mb (the solver's normalisation is already close).
        const double nrm = std::sqrt(V.col(i).dot(Mb * V.col(i)));
        V.col(i) /= nrm;
    }
}

// Deterministic signs: the first of these samples whose |w| exceeds 1e-6 of
// the largest sample is made positive: tip mid-chord, tip leading edge, tip
// trailing edge, mid-span mid-chord, mid-span leading edge.
void PlateModel::Impl::fixSigns() {
    const double st[5][2] = {{1, 0.5}, {1, 0}, {1, 1}, {0.5, 0.5}, {0.5, 0}};
    for (int i = 0; i < n; ++i) {
        double w[5], wmax = 0;
        for (int k = 0; k < 5; ++k) {
            const double x = st[k][0] * map.a;
            const double y = map.p * x + st[k][1] * map.chord(x);
            w[k] = evalCoefficients(V.col(i).data(), x, y).w;
            wmax = std::max(wmax, std::abs(w[k]));
        }
        for (int k = 0; k < 5; ++k)
            if (std::abs(w[k]) > 1e-6 * wmax) {
                if (w[k] < 0) V.col(i) = -V.col(i);
                break;
            }
    }
}

namespace {
// The Kirchhoff limits of PlateModel.h, with the ratios in the messages.
void checkThinPlate(const Planform& pf, const Material& mat, std::vector<std::string>& warnings) {
    const double h = mat.thickness_m, a = pf.span_m;
    const double c = std::min(pf.rootChord_m, pf.tipChord());
    const double size = std::max({a, pf.rootChord_m, pf.tipChord()});
    const std::string dims = "thickness h = " + formatNumber(h) + " m, span a = " +
                             formatNumber(a) + " m, smallest chord c = " + formatNumber(c) + " m";
    if (h / a > PlateModel::kMaxThicknessToSpan)
        fail("PlateModel: h/a = " + formatNumber(h / a) + " (" + dims +
             ") is above the thin-plate limit " + formatNumber(PlateModel::kMaxThicknessToSpan) +
             " of the Kirchhoff model (shear deformation and rotary inertia neglected)");
    if (h >= c)
        fail("PlateModel: h/c = " + formatNumber(h / c) + " (" + dims +
             "): the plate is thicker than its chord, which is no plate; allowed: h < c");
    if (h / size < PlateModel::kMinThicknessToSize)
        fail("PlateModel: h / max(a, c) = " + formatNumber(h / size) + " (" + dims +
             ") is below " + formatNumber(PlateModel::kMinThicknessToSize) +
             ": a film, whose deflections are many thicknesses, where membrane stretching "
             "(not in the model) governs");
    if (h / a > PlateModel::kWarnThicknessToSpan)
        warnings.push_back("h/a = " + formatNumber(h / a) + " (" + dims + ") is above " +
                           formatNumber(PlateModel::kWarnThicknessToSpan) +
                           ": the Kirchhoff model neglects shear and rotary inertia, so its "
                           "bending frequencies come out high by a per cent or more");
    if (h / c > PlateModel::kWarnThicknessToChord)
        warnings.push_back("h/c = " + formatNumber(h / c) + " (" + dims + ") is above " +
                           formatNumber(PlateModel::kWarnThicknessToChord) +
                           ": chordwise bending and twist modes lose accuracy (shear "
                           "neglected)");
    if (h / size < PlateModel::kWarnThicknessToSize)
        warnings.push_back("h / max(a, c) = " + formatNumber(h / size) + " (" + dims +
                           ") is below " + formatNumber(PlateModel::kWarnThicknessToSize) +
                           ": deflections beyond about the thickness bring membrane stretching "
                           "that the bending model leaves out");
}
}  // namespace

const std::vector<std::string>& PlateModel::getWarnings() const {
    return warnings_;
}

PlateModel::PlateModel(const Planform& planform, const Material& material,
                       const PlateModelOptions& options)
    : planform_(planform), material_(material), options_(options) {
    planform_.validate();
    material_.validate();
    options_.validate();
    checkThinPlate(planform_, material_, warnings_);
    auto impl = std::make_shared<Impl>(planform_, options_);
    Impl& I = *impl;
    I.ns = options_.spanwiseFunctions;
    I.nc = options_.chordwiseFunctions;
    I.n = I.ns * I.nc;
    I.m = material_.arealDensity();
    I.D = material_.flexuralRigidity();
    I.nu = material_.poissonRatio;
    I.tRef = options_.chordwiseReference == ChordwiseReference::MidChord ? 0.5 : 0.0;
    const int extra = taperExtraPoints(I.map);
    I.orderSpan =
        options_.quadratureOrderSpan > 0 ? options_.quadratureOrderSpan : autoOrder(I.span, extra);
    const bool swept = std::abs(I.map.p) + std::abs(I.map.q) > 0;
    I.orderChord = options_.quadratureOrderChord > 0 ? options_.quadratureOrderChord
                                                     : autoOrder(I.chord, swept ? 2 : 0);
    I.ruleS = internal::gaussLegendre(I.orderSpan, 0.0, 1.0);
    I.ruleT = internal::gaussLegendre(I.orderChord, 0.0, 1.0);
    I.innerRule = internal::gaussLegendre(std::max(I.orderSpan, I.orderChord));
    I.useMembrane = options_.foreshortening == ForeshorteningModel::Membrane;
    int numMembraneModes = 0;
    if (I.useMembrane) {
        if (options_.membraneModes > I.n)
            fail("PlateModelOptions: membraneModes = " + std::to_string(options_.membraneModes) +
                 " is out of range; allowed: 0 (automatic) or 1.." + std::to_string(I.n) +
                 " (the basis size spanwiseFunctions x chordwiseFunctions)");
        numMembraneModes = options_.membraneModes > 0
                               ? options_.membraneModes
                               : std::min(PlateModelOptions::kDefaultMembraneModes, I.n);
    }
    for (size_t k = 0; k < options_.carriedMasses.size(); ++k) {
        const CarriedMass& b = options_.carriedMasses[k];
        if (!planform_.contains(b.x_m, b.y_m, kPointTolerance)) {
            const double xc = std::min(std::max(b.x_m, 0.0), planform_.span_m);
            fail("PlateModelOptions: carriedMasses[" + std::to_string(k) + "] point (x_m, y_m) = (" +
                 formatNumber(b.x_m) + ", " + formatNumber(b.y_m) +
                 ") m is outside the planform; allowed: 0 <= x <= " +
                 formatNumber(planform_.span_m) + " m and y_LE(x) <= y <= y_TE(x) (at this x: " +
                 formatNumber(planform_.leadingEdgeY(xc)) + " <= y <= " +
                 formatNumber(planform_.trailingEdgeY(xc)) + " m)");
        }
    }
    I.assembleMassAndStiffness();
    I.addCarriedMasses(options_.carriedMasses);
    if (!I.useMembrane) {
        I.assembleChordwiseForms();
        I.assembleSpanwiseForms();
    }
    I.solve();
    I.fixSigns();
    if (I.useMembrane) I.buildMembrane(material_, options_, numMembraneModes, extra);
    impl_ = impl;
    // The carried bodies' foreshortening moments need the modes' H fields
    // at their points (evalH), so they come last.
    addCarriedForms(I);
}

namespace {
/** ∂H/∂x or ∂H/∂y (all pairs, n×n row-major) at (x, y) by a central
 * difference, one-sided (second order) where the planform ends. */
void differentiateH(const PlateModel& pm, int n, double x, double y, bool alongX, bool first,
                    std::vector<double>& out) {
    const Planform& pf = pm.getPlanform();
    const double h = 1e-5 * std::max({pf.span_m, pf.rootChord_m, pf.tipChord()});
    std::vector<double> A(size_t(n) * n), B(size_t(n) * n), C(size_t(n) * n);
    auto at = [&](double s, std::vector<double>& H) {
        const double xs = alongX ? x + s : x, ys = alongX ? y : y + s;
        if (first)
            pm.evalH(n, xs, ys, H.data(), nullptr);
        else
            pm.evalH(n, xs, ys, nullptr, H.data());
    };
    auto inside = [&](double s) {
        return alongX ? pf.contains(x + s, y, 0.0) : pf.contains(x, y + s, 0.0);
    };
    out.assign(size_t(n) * n, 0.0);
    if (inside(h) && inside(-h)) {
        at(h, A);
        at(-h, B);
        for (size_t k = 0; k < out.size(); ++k) out[k] = (A[k] - B[k]) / (2 * h);
        return;
    }
    const double sgn = inside(2 * h) ? 1.0 : -1.0;
    at(0, A);
    at(sgn * h, B);
    at(sgn * 2 * h, C);
    for (size_t k = 0; k < out.size(); ++k) out[k] = sgn * (-3 * A[k] + 4 * B[k] - C[k]) / (2 * h);
}
}  // namespace

// The second-order in-plane displacement of a carried body's material point
// e (from P, in-plane part): δ = U(P) + θ_z e_z × e − ½ (∇w·e) ∇w, with the
// in-plane rotation θ_z = ½ (∂U_y/∂x − ∂U_x/∂y). Its moments Σ m g δ_α with
// g = 1, x, y go into F[k] like the plate's (docs/plate-model.md).
void PlateModel::addCarriedForms(Impl& I) const {
    const std::vector<CarriedMass>& bodies = options_.carriedMasses;
    const int nf = I.useMembrane ? I.membrane.numModes : I.n;
    for (auto& F : I.carriedF) F.setZero(nf, nf);
    if (bodies.empty()) return;
    std::vector<double> H1(size_t(nf) * nf), H2(size_t(nf) * nf), dH1dy, dH2dx;
    std::vector<FieldValue> v(static_cast<size_t>(nf));
    using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    for (const CarriedMass& b : bodies) {
        const double x = b.x_m, y = b.y_m, mb = b.mass_kg;
        evalH(nf, x, y, H1.data(), H2.data());
        differentiateH(*this, nf, x, y, false, true, dH1dy);
        differentiateH(*this, nf, x, y, true, false, dH2dx);
        evalModes(nf, x, y, v.data());
        const Eigen::MatrixXd QU[2] = {-0.5 * Eigen::Map<const Mat>(H1.data(), nf, nf),
                                       -0.5 * Eigen::Map<const Mat>(H2.data(), nf, nf)};
        Eigen::MatrixXd Theta = -0.25 * (Eigen::Map<const Mat>(dH2dx.data(), nf, nf) -
                                         Eigen::Map<const Mat>(dH1dy.data(), nf, nf));
        Theta = 0.5 * (Theta + Theta.transpose()).eval();
        Eigen::MatrixXd g(2, nf);
        for (int i = 0; i < nf; ++i) g.col(i) << v[size_t(i)].wx, v[size_t(i)].wy;
        Eigen::MatrixXd G[2][2];
        for (int a = 0; a < 2; ++a)
            for (int c = 0; c < 2; ++c) {
                const Eigen::MatrixXd P = g.row(a).transpose() * g.row(c);
                G[a][c] = 0.5 * (P + P.transpose());
            }
        const Eigen::Vector3d d3 = offsetOf(b);
        const Eigen::Matrix3d Ic = inertiaMatrix(b);
        const Eigen::Matrix3d Jc = 0.5 * Ic.trace() * Eigen::Matrix3d::Identity() - Ic;
        const Eigen::Vector2d dm = mb * d3.head<2>();
        const Eigen::Matrix2d E = mb * d3.head<2>() * d3.head<2>().transpose() +
                                  Jc.topLeftCorner<2, 2>();
        const Eigen::Vector2d Jdm(-dm.y(), dm.x());
        Eigen::Matrix2d EJt;  // (E Jᵀ)_γα = Σ_β E_γβ J_αβ, J = [[0 −1][1 0]]
        EJt << -E(0, 1), E(0, 0), -E(1, 1), E(1, 0);
        Eigen::MatrixXd S[2], T[2][2];
        for (int a = 0; a < 2; ++a) {
            S[a] = mb * QU[a] + Jdm[a] * Theta - 0.5 * (dm[0] * G[0][a] + dm[1] * G[1][a]);
            for (int c = 0; c < 2; ++c)
                T[c][a] = dm[c] * QU[a] + EJt(c, a) * Theta -
                          0.5 * (E(c, 0) * G[0][a] + E(c, 1) * G[1][a]);
        }
        I.carriedF[0] += S[0];
        I.carriedF[1] += S[1];
        I.carriedF[2] += x * S[0] + T[0][0];
        I.carriedF[3] += x * S[1] + T[0][1];
        I.carriedF[4] += y * S[0] + T[1][0];
        I.carriedF[5] += y * S[1] + T[1][1];
    }
}

int PlateModel::getNumBasisFunctions() const {
    return impl_->n;
}
int PlateModel::getNumMembraneModes() const {
    return impl_->useMembrane ? impl_->membrane.numModes : 0;
}
int PlateModel::getNumModes() const {
    return impl_->n;
}
int PlateModel::getQuadratureOrderSpan() const {
    return impl_->orderSpan;
}
int PlateModel::getQuadratureOrderChord() const {
    return impl_->orderChord;
}

namespace {
void checkModeIndex(const char* who, int i, int n) {
    if (i < 0 || i >= n)
        fail(std::string("PlateModel::") + who + ": mode index " + std::to_string(i) +
             " is out of range; allowed: 0.." + std::to_string(n - 1));
}
}  // namespace

double PlateModel::getNaturalFrequency_rad_s(int i) const {
    checkModeIndex("getNaturalFrequency_rad_s", i, impl_->n);
    return std::sqrt(impl_->omega2(i));
}

double PlateModel::getNaturalFrequency_Hz(int i) const {
    checkModeIndex("getNaturalFrequency_Hz", i, impl_->n);
    return std::sqrt(impl_->omega2(i)) / (2.0 * kPi);
}

double PlateModel::getLambda(int i) const {
    checkModeIndex("getLambda", i, impl_->n);
    const double a = planform_.span_m;
    return std::sqrt(impl_->omega2(i)) * a * a * std::sqrt(impl_->m / impl_->D);
}

double PlateModel::getMass_kg() const {
    return impl_->mass;
}
Eigen::Vector2d PlateModel::getCenterOfMass() const {
    return impl_->first / impl_->mass;
}
Eigen::Matrix2d PlateModel::getSecondMoment() const {
    return impl_->second;
}

Eigen::Matrix3d PlateModel::getInertiaAboutOrigin() const {
    const Eigen::Matrix2d& S = impl_->second;
    Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
    I(0, 0) = S(1, 1);
    I(1, 1) = S(0, 0);
    I(2, 2) = S(0, 0) + S(1, 1);
    I(0, 1) = I(1, 0) = -S(0, 1);
    return I;
}

ModalData PlateModel::calcModalData(int n) const {
    const Impl& I = *impl_;
    if (n < 1 || n > I.n)
        fail("PlateModel::calcModalData: number of modes n = " + std::to_string(n) +
             " is out of range; allowed: 1.." + std::to_string(I.n) +
             " (the basis size spanwiseFunctions x chordwiseFunctions)");
    if (I.useMembrane && n > I.membrane.numModes)
        fail("PlateModel::calcModalData: number of modes n = " + std::to_string(n) +
             " is out of range for the membrane foreshortening model; allowed: 1.." +
             std::to_string(I.membrane.numModes) +
             " (PlateModelOptions::membraneModes; raise it to use more modes)");
    const Eigen::MatrixXd Vn = I.V.leftCols(n);
    ModalData md;
    md.numModes = n;
    md.mass_kg = I.mass;
    md.firstMoment = I.first;
    md.secondMoment = I.second;
    auto project = [&](const Eigen::MatrixXd& A) {
        Eigen::MatrixXd P = Vn.transpose() * A * Vn;
        return Eigen::MatrixXd(0.5 * (P + P.transpose()));
    };
    md.Mff = project(I.Mb);
    md.K = project(I.Kb);
    md.a = Vn.transpose() * I.ab;
    md.b = Vn.transpose() * I.bb;
    md.c = Vn.transpose() * I.cb;
    md.ax = Vn.transpose() * I.axb;
    md.ay = Vn.transpose() * I.ayb;
    md.hz = Vn.transpose() * I.hzb;
    md.carriedMass_kg = I.carriedMass;
    md.carriedFirstMoment = I.carriedFirst;
    md.carriedSecondMoment = I.carriedSecond;
    md.omega_rad_s = I.omega2.head(n).cwiseSqrt();
    if (I.useMembrane) {
        md.foreshortening = ForeshorteningModel::Membrane;
        for (int k = 0; k < 6; ++k) md.F[k] = I.membrane.F[k].topLeftCorner(n, n);
        const int np = internal::numPairs(n);
        md.membraneQuartic = I.membrane.W.topLeftCorner(np, np);
    } else {
        for (int k = 0; k < 6; ++k) md.F[k] = project(I.Fb[k]);
    }
    for (int k = 0; k < 6; ++k) md.F[k] += I.carriedF[k].topLeftCorner(n, n);
    return md;
}

FieldValue PlateModel::evalMode(int i, double x, double y) const {
    checkModeIndex("evalMode", i, impl_->n);
    impl_->checkPoint("evalMode", planform_, x, y);
    return impl_->evalCoefficients(impl_->V.col(i).data(), x, y);
}

void PlateModel::evalModes(int n, double x, double y, FieldValue* out) const {
    const Impl& I = *impl_;
    if (n < 1 || n > I.n)
        fail("PlateModel::evalModes: number of modes n = " + std::to_string(n) +
             " is out of range; allowed: 1.." + std::to_string(I.n));
    I.checkPoint("evalModes", planform_, x, y);
    const double s = x / I.map.a;
    const double t = (y - I.map.p * x) / I.map.chord(x);
    Values1D X, Y;
    I.span.eval(s, X);
    I.chord.eval(t, Y);
    const Mapping::Derivs d = I.map.derivs(s, t);
    for (int i = 0; i < n; ++i) out[i] = combine(I.V.col(i).data(), I.ns, I.nc, X, Y, d, I.map.a);
}

double PlateModel::evalH1(int i, int j, double x, double y) const {
    const Impl& I = *impl_;
    checkModeIndex("evalH1", i, I.useMembrane ? I.membrane.numModes : I.n);
    checkModeIndex("evalH1", j, I.useMembrane ? I.membrane.numModes : I.n);
    I.checkPoint("evalH1", planform_, x, y);
    if (I.useMembrane) return -2.0 * I.evalMembranePair(i, j, x, y, 0);
    const double xe = I.map.xEnter(y);
    if (!(x > xe)) return 0.0;
    const double half = 0.5 * (x - xe), mid = 0.5 * (x + xe);
    const double* ci = I.V.col(i).data();
    const double* cj = I.V.col(j).data();
    double h = 0;
    for (int g = 0; g < I.innerRule.size(); ++g) {
        const double xg = mid + half * I.innerRule.nodes[g];
        const FieldValue fi = I.evalCoefficients(ci, xg, y);
        const double wxj = (i == j) ? fi.wx : I.evalCoefficients(cj, xg, y).wx;
        h += I.innerRule.weights[g] * fi.wx * wxj;
    }
    return h * half;
}

double PlateModel::evalH2(int i, int j, double x, double y) const {
    const Impl& I = *impl_;
    checkModeIndex("evalH2", i, I.useMembrane ? I.membrane.numModes : I.n);
    checkModeIndex("evalH2", j, I.useMembrane ? I.membrane.numModes : I.n);
    I.checkPoint("evalH2", planform_, x, y);
    if (I.useMembrane) return -2.0 * I.evalMembranePair(i, j, x, y, 1);
    const double yRef = I.map.p * x + I.tRef * I.map.chord(x);
    const double half = 0.5 * (y - yRef), mid = 0.5 * (y + yRef);
    const double* ci = I.V.col(i).data();
    const double* cj = I.V.col(j).data();
    double h = 0;
    for (int g = 0; g < I.innerRule.size(); ++g) {
        const double yg = mid + half * I.innerRule.nodes[g];
        const FieldValue fi = I.evalCoefficients(ci, x, yg);
        const double wyj = (i == j) ? fi.wy : I.evalCoefficients(cj, x, yg).wy;
        h += I.innerRule.weights[g] * fi.wy * wyj;
    }
    return h * half;  // signed: negative length when y < y_ref
}

void PlateModel::evalH(int n, double x, double y, double* H1, double* H2) const {
    const Impl& I = *impl_;
    if (n < 1 || n > I.n)
        fail("PlateModel::evalH: number of modes n = " + std::to_string(n) +
             " is out of range; allowed: 1.." + std::to_string(I.n));
    if (I.useMembrane && n > I.membrane.numModes)
        fail("PlateModel::evalH: number of modes n = " + std::to_string(n) +
             " is out of range for the membrane foreshortening model; allowed: 1.." +
             std::to_string(I.membrane.numModes) + " (PlateModelOptions::membraneModes)");
    I.checkPoint("evalH", planform_, x, y);
    if (I.useMembrane) {
        double ux[internal::numPairs(internal::kMaxMembraneModes)];
        double uy[internal::numPairs(internal::kMaxMembraneModes)];
        const double xc = std::min(std::max(x, 0.0), I.map.a);
        const double s = xc / I.map.a, t = (y - I.map.p * xc) / I.map.chord(xc);
        internal::evalPairDisplacements(I.membrane, n, s, t, ux, uy);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const int p = internal::pairIndex(i, j);
                if (H1) H1[i * n + j] = -2.0 * ux[p];
                if (H2) H2[i * n + j] = -2.0 * uy[p];
            }
        return;
    }
    constexpr int kStack = 128;
    double stackBuf[kStack];
    std::vector<double> heapBuf;
    double* slope = stackBuf;
    if (n > kStack) {
        heapBuf.resize(n);
        slope = heapBuf.data();
    }
    // One fibre integral for all pairs: H = Σ_g w_g s_i(g) s_j(g).
    auto integrate = [&](double* H, bool spanwise, double lo, double hi) {
        for (int k = 0; k < n * n; ++k) H[k] = 0.0;
        const double half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo);
        if (half == 0.0) return;
        for (int g = 0; g < I.innerRule.size(); ++g) {
            const double u = mid + half * I.innerRule.nodes[g];
            const double xg = spanwise ? u : x, yg = spanwise ? y : u;
            const double s = xg / I.map.a, t = (yg - I.map.p * xg) / I.map.chord(xg);
            Values1D X, Y;
            I.span.eval(s, X);
            I.chord.eval(t, Y);
            const Mapping::Derivs d = I.map.derivs(s, t);
            for (int i = 0; i < n; ++i) {
                const FieldValue v = combine(I.V.col(i).data(), I.ns, I.nc, X, Y, d, I.map.a);
                slope[i] = spanwise ? v.wx : v.wy;
            }
            const double w = half * I.innerRule.weights[g];
            for (int i = 0; i < n; ++i) {
                const double wi = w * slope[i];
                for (int j = i; j < n; ++j) H[i * n + j] += wi * slope[j];
            }
        }
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < i; ++j) H[i * n + j] = H[j * n + i];
    };
    if (H1) {
        const double xe = I.map.xEnter(y);
        integrate(H1, true, xe, std::max(x, xe));
    }
    if (H2) integrate(H2, false, I.map.p * x + I.tRef * I.map.chord(x), y);
}

namespace {
/** Size and finiteness of η for the membrane energy queries. */
void checkMembraneEta(const char* who, const Eigen::VectorXd& eta, bool membrane,
                      int numMembraneModes) {
    if (!membrane)
        throw std::logic_error(std::string("PlateModel::") + who +
                               ": the membrane energy exists only with "
                               "PlateModelOptions::foreshortening = ForeshorteningModel::Membrane "
                               "(this model uses the fibre-wise foreshortening)");
    const int n = static_cast<int>(eta.size());
    if (n < 1 || n > numMembraneModes)
        fail(std::string("PlateModel::") + who + ": eta.size() = " + std::to_string(n) +
             " is out of range; allowed: 1.." + std::to_string(numMembraneModes) +
             " (PlateModelOptions::membraneModes)");
    for (int i = 0; i < n; ++i)
        if (!std::isfinite(eta(i)))
            fail(std::string("PlateModel::") + who + ": eta(" + std::to_string(i) +
                 ") = " + formatNumber(eta(i)) + " is not finite; allowed: finite values");
}
}  // namespace

double PlateModel::calcMembraneEnergy(const Eigen::VectorXd& eta) const {
    const Impl& I = *impl_;
    checkMembraneEta("calcMembraneEnergy", eta, I.useMembrane, I.membrane.numModes);
    return internal::calcMembraneEnergy(I.membrane.W.data(), int(I.membrane.W.rows()),
                                        int(eta.size()), eta.data());
}

Eigen::VectorXd PlateModel::calcMembraneEnergyGradient(const Eigen::VectorXd& eta) const {
    const Impl& I = *impl_;
    checkMembraneEta("calcMembraneEnergyGradient", eta, I.useMembrane, I.membrane.numModes);
    Eigen::VectorXd force = Eigen::VectorXd::Zero(eta.size());
    internal::addMembraneForce(I.membrane.W.data(), int(I.membrane.W.rows()), int(eta.size()),
                               eta.data(), force.data());
    return -force;
}

Eigen::MatrixXd PlateModel::calcMembraneEnergyHessian(const Eigen::VectorXd& eta) const {
    const Impl& I = *impl_;
    checkMembraneEta("calcMembraneEnergyHessian", eta, I.useMembrane, I.membrane.numModes);
    Eigen::MatrixXd H(eta.size(), eta.size());
    internal::calcMembraneHessian(I.membrane.W.data(), int(I.membrane.W.rows()), int(eta.size()),
                                  eta.data(), H.data());
    return H;
}

Eigen::VectorXd PlateModel::solveStatic(const Eigen::VectorXd& Q) const {
    const Impl& I = *impl_;
    const int n = static_cast<int>(Q.size());
    if (n < 1 || n > I.n)
        fail("PlateModel::solveStatic: load vector size " + std::to_string(n) +
             " is out of range; allowed: 1.." + std::to_string(I.n) + " (number of modes)");
    for (int i = 0; i < n; ++i)
        if (!std::isfinite(Q(i)))
            fail("PlateModel::solveStatic: load Q(" + std::to_string(i) +
                 ") = " + formatNumber(Q(i)) + " is not finite; allowed: finite values");
    return Q.cwiseQuotient(I.omega2.head(n));
}

}  // namespace flexfold
