#pragma once
/** @file
 * The plate's assumed-mode (Rayleigh-Ritz) model: planform, material, mode
 * basis, quadrature, the area integrals that the Simbody element needs, and
 * the Ritz eigenproblem.
 *
 * Frame F (the plate's floating frame): origin on the hinge line at the root
 * leading edge, x along the span (away from the hinge), y along the hinge
 * line (from the root leading edge towards the trailing edge), z normal to
 * the undeformed plate. Units: SI throughout (m, kg, s, Pa, rad).
 *
 * Transverse deflection w(x, y, t) = Σ_j φ_j(x, y) η_j(t) with φ_j the
 * mass-normalised Ritz modes (∫ m φ_i φ_j dA = δ_ij). Kirchhoff bending
 * energy  V = ½ ∫ D [(w,xx + w,yy)² − 2(1−ν)(w,xx w,yy − w,xy²)] dA.
 * Foreshortening (second-order in-plane displacement), fibre-wise model:
 *   U = −½ Σ_ij η_i η_j (H1_ij e_x + H2_ij e_y),
 *   H1_ij(x, y) = ∫ φ_i,x φ_j,x dx' along the spanwise fibre (constant y)
 *                 from where it enters the plate (the root for y within the
 *                 root chord),
 *   H2_ij(x, y) = ∫_{y_ref(x)}^{y} φ_i,y φ_j,y dy' (signed) from the chordwise
 *                 reference line (leading edge or mid-chord).
 * Membrane model (ForeshorteningModel::Membrane): U = Σ_ij η_i η_j
 * U_ij makes the membrane energy of the von Kármán strain
 * ε = sym ∇U + ½ ∇w ⊗ ∇w stationary (plane stress, U = 0 on the root edge,
 * free elsewhere); the energy left at that minimum is the quartic potential
 * V4(η) = ½ ∫ εᵀ A ε dA, A = E h/(1−ν²) [[1 ν 0][ν 1 0][0 0 (1−ν)/2]].
 * See docs/membrane-foreshortening.md.
 * See docs/plate-model.md (bases, mapping, quadrature, validation,
 * convergence), docs/theory.md for the derivation and docs/notation.md for
 * symbols. Reference: Leissa, Vibration of Plates (NASA SP-160, 1969) for
 * the validation values; the folding-wing paper for H1, H2.
 *
 * This layer knows nothing of Simbody; Eigen is used for the numerics.
 */
#include "flexfold/element/SimTKSafeEigen.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace flexfold {

/** Isotropic plate material. Throws std::invalid_argument from validate(). */
struct Material {
    double youngsModulus_Pa = 10e9;  ///< E > 0
    double poissonRatio = 0.3;       ///< ν in (−1, 0.5)
    double density_kg_m3 = 1600;     ///< ρ > 0
    double thickness_m = 0.002;      ///< h > 0
    /** D = E h³ / (12 (1 − ν²)) [N m]. */
    double flexuralRigidity() const;
    /** m = ρ h [kg/m²]. */
    double arealDensity() const;
    /** Throws std::invalid_argument naming the bad value and the allowed range. */
    void validate() const;
};

/** Quadrilateral planform whose root edge lies on the hinge line (x = 0).
 * Leading edge y_LE(x) = x tan(Λ_LE), trailing edge
 * y_TE(x) = c_root + x tan(Λ_TE); a sweep angle is positive when the edge
 * moves aft (towards +y) going outboard. The rectangle has both sweeps 0. */
struct Planform {
    double rootChord_m = 0.8;          ///< c_root > 0
    double span_m = 0.2;               ///< a > 0
    double leadingEdgeSweep_rad = 0;   ///< Λ_LE in (−π/2, π/2)
    double trailingEdgeSweep_rad = 0;  ///< Λ_TE in (−π/2, π/2)

    static Planform rectangle(double span_m, double chord_m);
    /** From the tip chord instead of the trailing-edge sweep. */
    static Planform fromTipChord(double span_m, double rootChord_m, double tipChord_m,
                                 double leadingEdgeSweep_rad);

    double leadingEdgeY(double x) const;
    double trailingEdgeY(double x) const;
    double chordAt(double x) const;
    double tipChord() const;
    double area() const;
    /** Mapped coordinates (s, t) in [0,1]²: x = s a, y = y_LE(x) + t c(x). */
    void mapToPlane(double s, double t, double& x, double& y) const;
    void mapFromPlane(double x, double y, double& s, double& t) const;
    /** True when (x, y) lies in the planform (boundary included), with the
     * tolerance tol relative to the planform size max(span, root chord,
     * tip chord). */
    bool contains(double x, double y, double tol = 1e-12) const;
    /** Throws std::invalid_argument (non-positive sizes, tip chord ≤ 0 or
     * crossing edges, sweep out of range). */
    void validate() const;
};

/** Which family of assumed shape functions builds the Ritz basis. */
enum class BasisKind {
    /** X_i(s) Y_j(t): clamped-free beam functions along the span times
     * free-free beam functions along the chord, the two rigid chordwise
     * functions (1 and linear) first. */
    BeamFunctions,
    /** The reference paper's Eqs. (50)-(58): clamped-free X_i times the
     * elastic free-free Y_j only (no rigid chordwise functions). */
    Paper,
    /** s² P_i(2s−1) along the span (clamp conditions hold) times Legendre
     * P_j(2t−1) along the chord; converges for any Poisson's ratio. (Built
     * as the orthonormal s² P_i^(0,4)(2s−1), which spans the same space, so
     * large bases stay well conditioned.) */
    Polynomial
};

/** "beam", "paper" or "polynomial" (the model-file spelling); fromString
 * throws std::invalid_argument for any other name. */
const char* toString(BasisKind kind);
BasisKind basisKindFromString(const std::string& name);
std::vector<std::string> basisKindNames();

/** Which line the chordwise foreshortening H2 is measured from. */
enum class ChordwiseReference { LeadingEdge, MidChord };

/** "leading_edge" or "mid_chord" (the model-file spelling). */
const char* toString(ChordwiseReference reference);
ChordwiseReference chordwiseReferenceFromString(const std::string& name);
std::vector<std::string> chordwiseReferenceNames();

/** How the second-order in-plane displacement U (foreshortening) is found. */
enum class ForeshorteningModel {
    /** Each spanwise and chordwise fibre shortens on its own (H1, H2): the
     * reference paper's model, exact for a beam. */
    FibreWise,
    /** U makes the membrane energy of the von Kármán strain stationary
     * (in-plane Ritz problem per mode pair); adds the quartic membrane
     * potential V4. Gives the geometric stiffness of the true membrane
     * prestress under any inertial load, torsion modes included. */
    Membrane
};

/** "fibre" or "membrane" (the model-file spelling). */
const char* toString(ForeshorteningModel model);
ForeshorteningModel foreshorteningModelFromString(const std::string& name);
std::vector<std::string> foreshorteningModelNames();

/** A rigid body carried by the plate at a plate point: a tip mass, a store,
 * a winglet. Its mass and rotary inertia are part of the Ritz model (modes,
 * frequencies, the modal integrals of ModalData and so the Simbody element
 * in every fidelity). The body rides the surface: its centre is at
 * P + offset, P = (x_m, y_m) on the mid-surface, and it turns with the
 * surface's tilt (∂w/∂y, −∂w/∂x, 0) and the in-plane rotation
 * ½(∂U_y/∂x − ∂U_x/∂y) of the foreshortening (docs/plate-model.md,
 * "Rigid bodies carried by the plate"). All quantities in F, SI units.
 * Validated by PlateModelOptions::validate (values) and the PlateModel
 * constructor (the point lies in the planform). */
struct CarriedMass {
    double x_m = 0, y_m = 0;  ///< plate point P in F [m], inside the planform
    double mass_kg = 0;       ///< m > 0, finite
    /** From P to the body's centre of mass, in F [m] (finite). A non-zero
     * z offset (a store below the plate) or inertia products Ixz, Iyz give
     * the modes in-plane momentum, which the equivalent mechanism of the
     * linear and nonlinear fidelities cannot represent (refused there; the
     * Ritz model and the rigid fidelity take it). In those fidelities weld
     * such a body to a PlatePointFrame at P instead (docs/composing.md,
     * "Masses carried by the plate"). */
    std::array<double, 3> centreOffset_m = {0, 0, 0};
    /** Inertia about the body's centre of mass, in F's axes [kg m²]:
     * Ixx, Iyy, Izz, Ixy, Ixz, Iyz (the order of SimTK::Inertia(moments,
     * products)); the products are tensor elements (Ixy = −∫ x y dm). It must
     * be a physical inertia: moments ≥ 0, each at most the sum of the
     * other two, positive semi-definite. Zero: a point mass. */
    std::array<double, 6> inertia_kg_m2 = {0, 0, 0, 0, 0, 0};

    /** Throws std::invalid_argument naming the value and what is allowed;
     * `which` names the body in the message (e.g. "carriedMasses[0]"). */
    void validate(const std::string& which = "CarriedMass") const;
};

struct PlateModelOptions {
    /** Largest number of 1-D functions per direction. */
    static constexpr int kMaxFunctionsPerDirection = 32;
    /** Largest explicit quadrature order per direction. */
    static constexpr int kMaxQuadratureOrder = 400;

    BasisKind basis = BasisKind::Polynomial;
    int spanwiseFunctions = 6;   ///< 1..kMaxFunctionsPerDirection
    int chordwiseFunctions = 5;  ///< 1..kMaxFunctionsPerDirection
    /** Gauss-Legendre points per direction (0 = automatic, converged).
     * An explicit order must be at least the function count in that
     * direction + 2 (so that the mass matrix of the rectangle is integrated
     * exactly with the polynomial basis) and at most kMaxQuadratureOrder. */
    int quadratureOrderSpan = 0;
    int quadratureOrderChord = 0;
    ChordwiseReference chordwiseReference = ChordwiseReference::LeadingEdge;

    /** Largest number of modes the membrane tables are built for. */
    static constexpr int kMaxMembraneModes = 64;
    /** Membrane modes when membraneModes = 0: min(this, basis size). */
    static constexpr int kDefaultMembraneModes = 24;

    ForeshorteningModel foreshortening = ForeshorteningModel::FibreWise;
    /** In-plane Ritz functions per component for the membrane model:
     * s P_a(2s−1) P_b(2t−1), a < inPlaneSpanwiseFunctions,
     * b < inPlaneChordwiseFunctions (each 1..kMaxFunctionsPerDirection).
     * Unused by the fibre-wise model. */
    int inPlaneSpanwiseFunctions = 10;
    int inPlaneChordwiseFunctions = 10;
    /** Number of Ritz modes the membrane forms and the quartic are computed
     * for (cost ∝ pairs², pairs = n(n+1)/2): 0 = automatic,
     * min(kDefaultMembraneModes, basis size); otherwise 1..kMaxMembraneModes
     * and at most the basis size. calcModalData(n) with the membrane model
     * needs n ≤ this. */
    int membraneModes = 0;

    /** Rigid bodies carried by the plate (empty: the bare plate). Each adds
     * its mass and rotary inertia to the Ritz model; cost: none per
     * realization (the Simbody element keeps its size). */
    std::vector<CarriedMass> carriedMasses;

    /** Throws std::invalid_argument naming the bad value and the allowed range. */
    void validate() const;
};

/** Everything the Simbody element needs for the first n Ritz modes, all in F.
 * Foreshortening forms: the moment ∫ m g(x,y) U_α dA = η^T F[k] η with
 *   k = 0: g = 1, α = x;   k = 1: g = 1, α = y;
 *   k = 2: g = x, α = x;   k = 3: g = x, α = y;
 *   k = 4: g = y, α = x;   k = 5: g = y, α = y.
 * (each F[k] symmetric n×n, includes the −½ of U). Carried bodies add the
 * same moments of their material's second-order in-plane displacement. */
struct ModalData {
    int numModes = 0;
    double mass_kg = 0;            ///< ∫ m dA (the bare plate)
    Eigen::Vector2d firstMoment;   ///< ∫ m (x, y) dA [kg m] (the bare plate)
    Eigen::Matrix2d secondMoment;  ///< ∫ m r r^T dA (in-plane) [kg m²] (the bare plate)
    /** The carried bodies (PlateModelOptions::carriedMasses), undeformed, as
     * one rigid body in F: mass [kg], first moment Σ m r_C [kg m] and second
     * moment Σ (m r_C r_Cᵀ + J_C) about F's origin [kg m²], J_C = ½ tr(I_C) 1
     * − I_C each body's second moment about its centre. Zero when none. */
    double carriedMass_kg = 0;
    Eigen::Vector3d carriedFirstMoment = Eigen::Vector3d::Zero();
    Eigen::Matrix3d carriedSecondMoment = Eigen::Matrix3d::Zero();
    /** Kinetic-energy (mass) matrix of the modes: ∫ m φ φ^T plus the carried
     * bodies' m t_i·t_j + θ_iᵀ I_C θ_j (t: centre displacement, θ: tilt per
     * unit η); identity for Ritz modes. */
    Eigen::MatrixXd Mff;
    Eigen::MatrixXd K;             ///< bending stiffness (diag ω² for Ritz modes)
    /** Participation of the modes in the rigid motions the plate's normal
     * motion has: a_j = momentum along z per unit η̇_j, c_j = angular
     * momentum about F's x axis, −b_j about its y axis (about F's origin).
     * For the bare plate ∫ m φ, ∫ m x φ, ∫ m y φ; carried bodies add their
     * translation and rotary inertia. */
    Eigen::VectorXd a, b, c;
    /** The other three participations, momentum along x and y and angular
     * momentum about z per unit η̇ (zero unless a carried body's centre is
     * off the plate's plane or it has products Ixz, Iyz): what the
     * equivalent mechanism cannot represent. */
    Eigen::VectorXd ax, ay, hz;
    std::array<Eigen::MatrixXd, 6> F;
    Eigen::VectorXd omega_rad_s;  ///< natural frequencies of the n modes
    /** Which model produced F. */
    ForeshorteningModel foreshortening = ForeshorteningModel::FibreWise;
    /** Membrane model only (empty otherwise): the quartic potential
     * V4(η) = ½ ζᵀ W ζ [J], W symmetric P×P [N/m], P = n(n+1)/2, over the
     * mode pairs p = j(j+1)/2 + i (i ≤ j), ζ_p = η_i η_j (i = j) or
     * 2 η_i η_j (i < j). The W of n modes is the leading block of that of
     * more modes. */
    Eigen::MatrixXd membraneQuartic;
};

/** Value and derivatives of a deflection field at a point. */
struct FieldValue {
    double w = 0, wx = 0, wy = 0, wxx = 0, wyy = 0, wxy = 0;
};

/** The assumed-mode plate. Construction computes the integrals and solves
 * K v = ω² M v in the chosen basis (M includes the carried bodies of
 * PlateModelOptions::carriedMasses); throws std::invalid_argument for bad
 * input (message names the value and what is allowed). Mode indices are
 * 0-based; every query with an index or a point out of range throws
 * std::invalid_argument. Immutable after construction; copies share the
 * precomputed tables and are safe to use from several threads. */
class PlateModel {
public:
    PlateModel(const Planform& planform, const Material& material,
               const PlateModelOptions& options = PlateModelOptions());

    const Planform& getPlanform() const { return planform_; }
    const Material& getMaterial() const { return material_; }
    const PlateModelOptions& getOptions() const { return options_; }

    int getNumBasisFunctions() const;
    /** Gauss-Legendre orders actually used (the automatic choice when the
     * options ask for 0). */
    int getQuadratureOrderSpan() const;
    int getQuadratureOrderChord() const;
    /** Number of Ritz modes available (= basis size). */
    int getNumModes() const;
    /** Natural frequency of Ritz mode i (ascending) [rad/s] and [Hz]. */
    double getNaturalFrequency_rad_s(int i) const;
    double getNaturalFrequency_Hz(int i) const;
    /** λ_i = ω_i a² sqrt(ρh/D), a = span. */
    double getLambda(int i) const;

    /** Rigid mass properties of the planform, in F (the bare plate: the
     * carried bodies are in calcModalData's carried* fields). */
    double getMass_kg() const;
    Eigen::Vector2d getCenterOfMass() const;
    Eigen::Matrix2d getSecondMoment() const;  ///< ∫ m r r^T dA
    /** Inertia about F's origin, 3×3 (thin lamina: I_zz = I_xx + I_yy). */
    Eigen::Matrix3d getInertiaAboutOrigin() const;

    /** Modal data for the first n Ritz modes (1 ≤ n ≤ getNumModes()). */
    ModalData calcModalData(int n) const;

    /** Mode i (mass-normalised) and its derivatives at (x, y) in F.
     * Throws std::invalid_argument for i out of range or a point outside the
     * planform (tolerance 1e-9 of the planform size). No heap allocation. */
    FieldValue evalMode(int i, double x, double y) const;
    /** Modes 0..n−1 at (x, y) into out[0..n−1] (one basis evaluation for
     * all of them); same checks as evalMode. No heap allocation. */
    void evalModes(int n, double x, double y, FieldValue* out) const;
    /** H1_ij and H2_ij (fibre-wise foreshortening fields) at (x, y). With
     * the membrane model these are −2 U_ij (x and y components), so that
     * U = −½ Σ_ij η_i η_j (H1_ij e_x + H2_ij e_y) holds for both models
     * (i, j < getNumMembraneModes()). */
    double evalH1(int i, int j, double x, double y) const;
    double evalH2(int i, int j, double x, double y) const;
    /** All H1_ij and H2_ij, 0 ≤ i, j < n, at (x, y), into the row-major n×n
     * arrays H1 and H2 (either may be null): one pass along each fibre for
     * all pairs, much cheaper than n² calls of evalH1/evalH2. Same checks as
     * evalMode (and n ≤ getNumMembraneModes() for the membrane model); no
     * heap allocation for n ≤ 128. */
    void evalH(int n, double x, double y, double* H1, double* H2) const;

    /** Membrane model: the number of modes its tables cover (0 for the
     * fibre-wise model). */
    int getNumMembraneModes() const;
    /** Membrane model: the quartic membrane energy V4(η) [J] of the first
     * n = eta.size() modes (1 ≤ n ≤ getNumMembraneModes()), its gradient
     * ∂V4/∂η [N·m per unit η] and Hessian. Throws std::logic_error for the
     * fibre-wise model, std::invalid_argument for a bad size or a
     * non-finite η. */
    double calcMembraneEnergy(const Eigen::VectorXd& eta) const;
    Eigen::VectorXd calcMembraneEnergyGradient(const Eigen::VectorXd& eta) const;
    Eigen::MatrixXd calcMembraneEnergyHessian(const Eigen::VectorXd& eta) const;

    /** Static deflection amplitudes η for a generalized load vector Q
     * (Q_i = ∫ p φ_i dA), first n modes: η = K⁻¹ Q. */
    Eigen::VectorXd solveStatic(const Eigen::VectorXd& Q) const;

    /** Thin-plate (Kirchhoff) limits, checked at construction with h the
     * thickness, a the span and c the smaller of the root and tip chords:
     * refused (std::invalid_argument naming the ratio) when h/a > 0.1, h ≥ c
     * (not a plate) or h / max(a, c) < 1e-6 (a film: any deflection is many
     * thicknesses, where membrane stretching the model leaves out governs);
     * warned of (getWarnings()) when h/a > 0.05 (shear and rotary inertia
     * neglected: the bending frequencies come out high by about a per cent
     * and more), h/c > 0.1 (the same for chordwise bending and twist) or
     * h / max(a, c) < 1e-4. */
    static constexpr double kMaxThicknessToSpan = 0.1, kWarnThicknessToSpan = 0.05,
                            kWarnThicknessToChord = 0.1, kMinThicknessToSize = 1e-6,
                            kWarnThicknessToSize = 1e-4;
    /** What construction found questionable but allowed, one sentence each. */
    const std::vector<std::string>& getWarnings() const;

private:
    Planform planform_;
    Material material_;
    PlateModelOptions options_;
    std::vector<std::string> warnings_;
    struct Impl;
    void addCarriedForms(Impl& impl) const;
    std::shared_ptr<const Impl> impl_;
};

}  // namespace flexfold
