#pragma once
/** @file
 * CalculixDriver: an independent finite-element reference for the plate,
 * computed by CalculiX CrunchiX (`ccx`, Debian package calculix-ccx, 2.20).
 *
 * The driver writes a shell model of a Planform (structured nx × ny mesh of
 * S8R or S4 elements on the mapped quadrilateral x = s a,
 * y = y_LE(x) + t c(x)), clamped on the root edge x = 0 (all six dofs of
 * the root nodes), runs ccx in a private temporary directory, reads the .dat
 * file back and removes the directory. Frame F as in PlateModel.h: x along
 * the span from the hinge line, y along the hinge line, z normal.
 *
 * Analyses:
 *  - calcFrequencies: *FREQUENCY, natural frequencies ω_i [rad/s, Hz] and the
 *    mass-normalised mode shapes at every mid-surface node.
 *  - calcFrequenciesUnderSpin: steady spin at Ω about an axis through F's
 *    origin: *STATIC with NLGEOM under *DLOAD CENTRIF (body force
 *    ρ Ω² (r − (r·e) e)), then a *FREQUENCY step with PERTURBATION about that
 *    prestressed state. ccx includes in the perturbation step (a) the
 *    geometric (stress) stiffness of the membrane prestress and (b) the
 *    centrifugal load stiffness −ρ Ω² (I − e eᵀ) (the "spin softening"), but
 *    no Coriolis coupling. So for deflection w along z:
 *      SpinAxis::PlateNormal (e = z, w along the axis, flapwise):
 *        ω² = ω0² + K Ω² with the beam's Southwell K1 = 1.193
 *        (measured on a strip: 1.1927);
 *      SpinAxis::HingeLine (e = y, w in the plane of rotation, lagwise):
 *        ω² = ω0² + (K − 1) Ω², K1 − 1 = 0.193 (measured 0.1928).
 *    See docs/calculix.md for the measurements behind these statements.
 *  - calcStiffeningSlopes: k_i = d(ω_i²)/d(Ω²) (dimensionless), from a
 *    least-squares line through ω_i²(Ω²) at Ω = 0 and the given spin rates;
 *    modes are matched to the Ω = 0 modes by their shapes (MAC on the nodal
 *    displacements), not by frequency order, so crossings do not swap
 *    slopes.
 *  - calcStaticDeflection: point loads F_z at plate points (distributed to
 *    the element's nodes with the element shape functions, i.e. consistent
 *    nodal loads), linear or geometrically nonlinear (*STATIC with NLGEOM),
 *    z-displacement at requested points (interpolated the same way).
 *
 * Every call is deterministic (ccx run single-threaded). A ccx run that
 * fails, produces no results or exceeds the timeout throws std::runtime_error
 * with ccx's last output lines and the path of the kept working directory
 * (deck and output) for debugging. Bad input throws std::invalid_argument
 * naming the value and the allowed range. A missing `ccx` throws
 * std::runtime_error saying how to install it.
 *
 * Reference: G. Dhondt, CalculiX CrunchiX User's Manual 2.20 (keywords
 * *SHELL SECTION, *FREQUENCY, *STATIC, *DLOAD CENTRIF, *STEP PERTURBATION).
 */
#include "flexfold/element/PlateModel.h"
#include "flexfold/element/SpinAxis.h"

#include <SimTKcommon.h>

#include <iosfwd>
#include <string>
#include <vector>

namespace flexfold {

/** Shell element family. ccx expands both into 3-D solids: S8R → C3D20R
 * (8-node quadratic, reduced integration), S4 → C3D8I (incompatible modes). */
enum class ShellElementType { S8R, S4 };

/** Structured mesh of the planform (elements along the span and the chord). */
struct FeMeshOptions {
    int spanwiseElements = 8;   ///< n_x in [2, 400]
    int chordwiseElements = 8;  ///< n_y in [2, 400]
    ShellElementType element = ShellElementType::S8R;
    /** Mesh grading g in [0, 1): element boundaries at mapped coordinate
     * u_k = (1 − g) k/n + g G(k/n), refined towards the clamped root along
     * the span (G = 1 − cos(πu/2)) and towards both free edges along the
     * chord (G = (1 − cos πu)/2). 0 = uniform. Grading concentrates elements
     * at the root corners, where (for ν ≠ 0) the bending and membrane
     * fields are singular and limit the convergence of uniform meshes. */
    double spanwiseGrading = 0;
    double chordwiseGrading = 0;
    /** S8R mesh graded in both directions: the reference meshes of
     * docs/calculix.md (grading 0.99 converges the stiffening slopes of the
     * square plate to ~0.3% at 16 × 16). */
    static FeMeshOptions graded(int spanwise, int chordwise, double grading = 0.99);
    /** Throws std::invalid_argument naming the bad value and the range. */
    void validate() const;
};

/** How the driver finds and runs ccx. */
struct CalculixOptions {
    /** Path of the ccx program; empty: search PATH for `ccx`. */
    std::string executable;
    /** Wall-clock limit of one ccx run [s], > 0. */
    double timeout_s = 600;
    /** Keep every working directory (not only failed ones). */
    bool keepWorkDirectory = false;
    /** Parent of the working directories; empty: the system temp directory. */
    std::string workDirectoryParent;
};

/** One point force normal to the plate, at (x, y) in F. */
struct FePointLoad {
    double x_m = 0, y_m = 0;  ///< point on the planform [m]
    double forceZ_N = 0;      ///< force along +z [N]
};

/** A point mass (*MASS element: translational inertia only) at a mesh node
 * (x, y) in F: the point must be a node of the mesh (within 1e-9 of the
 * planform size), e.g. a corner or, with an even element count, a
 * mid-edge point. */
struct FePointMass {
    double x_m = 0, y_m = 0;  ///< mesh node [m]
    double mass_kg = 0;       ///< > 0, finite
};

/** The mid-surface mesh as written to the deck (shell nodes only). */
struct FeMesh {
    Planform planform;
    FeMeshOptions options;
    std::vector<SimTK::Vec2> nodes;          ///< (x, y) of node k+1 [m]
    std::vector<std::vector<int>> elements;  ///< 0-based node indices (4 or 8)
    std::vector<int> rootNodes;              ///< nodes on x = 0
};

/** Natural frequencies (ascending) and out-of-plane mode shapes. */
struct FeFrequencyResult {
    std::vector<double> eigenvalue_rad2_s2;  ///< ω_i² as ccx printed it
    std::vector<double> omega_rad_s;         ///< ω_i
    std::vector<double> frequencies_Hz;      ///< ω_i / 2π
    /** Displacement (u_x, u_y, w) of mode i at shell node k, modeShapes[i][k],
     * in ccx's mass normalisation (uᵀ M u = 1 over the expanded solid), sign
     * arbitrary. */
    std::vector<std::vector<SimTK::Vec3>> modeShapes;
    /** w of mode i at node k (the z components of modeShapes). */
    std::vector<std::vector<double>> modeShapeW;
    /** Largest in-plane displacement of mode i over the nodes divided by its
     * largest |w|: ~1e-10 for bending (out-of-plane) modes, ≫ 1 for in-plane
     * modes. */
    std::vector<double> inPlaneRatio;
    /** True when mode i is an out-of-plane (bending/torsion) mode:
     * inPlaneRatio < 1. */
    bool isOutOfPlane(int i) const;
    FeMesh mesh;
    double spin_rad_s = 0;  ///< Ω of the prestress (0 for calcFrequencies)
    /** w of mode i at a plate point (x, y), interpolated with the element's
     * shape functions; throws std::invalid_argument outside the planform. */
    double evalModeW(int i, double x_m, double y_m) const;
};

/** Stiffening slopes k_i = d(ω_i²)/d(Ω²) for the first modes. */
struct FeStiffeningResult {
    SpinAxis axis = SpinAxis::HingeLine;
    std::vector<double> spinRates_rad_s;  ///< Ω used (0 first)
    std::vector<double> omega0_rad_s;     ///< ω_i(0)
    std::vector<double> slope;            ///< k_i (dimensionless)
    /** ω_i² at each spin rate, after shape matching: omega2[j][i]. */
    std::vector<std::vector<double>> omega2_rad2_s2;
    /** For each spin rate j and mode i: index of the spun mode matched to
     * mode i, and its MAC with the Ω = 0 shape (1 = same shape), the MAC
     * taken on all three displacement components at every node. */
    std::vector<std::vector<int>> matchedIndex;
    std::vector<std::vector<double>> matchedMac;
    /** Largest |ω_i² − fitted line| / ω_i²(0) over the spin rates. */
    std::vector<double> fitResidual;
    FeFrequencyResult unspun;  ///< the Ω = 0 analysis
};

/** Static deflection at requested points. */
struct FeStaticResult {
    std::vector<double> displacementZ_m;      ///< w at each requested point
    std::vector<double> nodeDisplacementZ_m;  ///< w at every shell node
    FeMesh mesh;
    bool nlgeom = false;
};

/** Drives ccx; see the file comment. Cheap to copy; holds only options. */
class CalculixDriver {
public:
    explicit CalculixDriver(const CalculixOptions& options = CalculixOptions());

    const CalculixOptions& getOptions() const { return options_; }

    /** Path of ccx on PATH (or the configured one); empty when not found. */
    static std::string findExecutable(const std::string& configured = std::string());
    /** True when ccx can be found. */
    static bool isAvailable();

    /** Natural frequencies of the clamped plate (first numModes, 1..200),
     * with point masses at mesh nodes (throws std::invalid_argument for a
     * point that is not a node, or a mass that is not finite and > 0). */
    FeFrequencyResult calcFrequencies(const Planform& planform, const Material& material,
                                      int numModes, const FeMeshOptions& mesh = FeMeshOptions(),
                                      const std::vector<FePointMass>& pointMasses = {}) const;

    /** Frequencies about the steady spin Ω = omega_rad_s ≥ 0 (Ω = 0 gives
     * the same prestress-free result through the same two-step deck). */
    FeFrequencyResult calcFrequenciesUnderSpin(const Planform& planform, const Material& material,
                                               int numModes, const FeMeshOptions& mesh,
                                               SpinAxis axis, double omega_rad_s) const;

    /** k_i for the first numModes modes. spinRatios are Ω/ω_1(0) (each in
     * (0, 5], at least one); the default {0.1, 0.2}. */
    FeStiffeningResult calcStiffeningSlopes(const Planform& planform, const Material& material,
                                            int numModes, const FeMeshOptions& mesh, SpinAxis axis,
                                            const std::vector<double>& spinRatios = {0.1,
                                                                                     0.2}) const;

    /** w at outputPoints under the point loads (all points on the planform);
     * nlgeom selects a geometrically nonlinear static step. */
    FeStaticResult calcStaticDeflection(const Planform& planform, const Material& material,
                                        const FeMeshOptions& mesh,
                                        const std::vector<FePointLoad>& loads,
                                        const std::vector<SimTK::Vec2>& outputPoints,
                                        bool nlgeom) const;

    /** Which deck writeDeck produces. */
    enum class DeckKind { Frequency, SpinFrequency, Static, StaticNlgeom };

    /** Write the input deck of one analysis to a stream (for debugging and
     * for running ccx by hand). omega_rad_s and axis matter for
     * SpinFrequency, loads for the static kinds. Validates like the calc
     * functions. */
    static void writeDeck(std::ostream& out, DeckKind kind, const Planform& planform,
                          const Material& material, const FeMeshOptions& mesh, int numModes,
                          SpinAxis axis = SpinAxis::HingeLine, double omega_rad_s = 0,
                          const std::vector<FePointLoad>& loads = {},
                          const std::vector<FePointMass>& pointMasses = {});

    /** The mesh the deck uses (nodes, elements, root nodes). */
    static FeMesh buildMesh(const Planform& planform, const FeMeshOptions& mesh);

private:
    CalculixOptions options_;
};

/** Modal assurance criterion of two shapes sampled at the same points:
 * (aᵀb)² / ((aᵀa)(bᵀb)) in [0, 1]; throws on size mismatch. */
double calcModalAssurance(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace flexfold
