#pragma once
/** @file
 * RigidSegmentGrid: a rigid-segment model of a rectangular Kirchhoff plate
 * in plain Simbody: n_y spanwise strips side by side, each a
 * RigidSegmentPlate chain of n_x segments on Pin joints (spanwise bending),
 * coupled chordwise by one Force::Custom that carries the plate's chordwise
 * bending, Poisson and twisting energy. The plate model a Simbody user
 * builds without flexfold, for a plate rather than a beam: it converges to
 * the plate's Ritz frequencies (bending, torsion and chordwise modes) as the
 * grid is refined (docs/reference-models.md, section 2.4).
 *
 * Grid: strip i = 1..n_y covers y ∈ [(i−1) b, i b], b = c/n_y, and is a
 * chain with joints at the element midpoints x_j = (j − ½) ℓ, ℓ = L/n_x
 * (RigidSegmentPlate). Segment j of strip i (j = 1..n_x, the tip one half
 * long) has slope angle φ_ij = Σ_{k≤j} β_ik and a node N_ij, the material
 * point at the segment's mid-length and the strip's mid-chord. The strain
 * energy, with the plate's D = E h³/(12(1−ν²)) and ν, is
 *
 *   V = Σ_ij ½ (D b/ℓ) β_ij²                                   (w_xx², the Pin springs)
 *     + Σ_{i<n_y} Σ_j ½ k_t,j (φ_{i+1,j} − φ_ij)²              (2(1−ν) w_xy²)
 *     + Σ_{1<i<n_y} Σ_j D A_j [½ s_ij²/b⁴ + ν κ_ij s_ij/b²]     (w_yy², 2ν w_xx w_yy)
 *
 * with s_ij = n_ij·(N_{i+1,j} − 2 N_ij + N_{i−1,j}) the second difference of
 * the nodes across the chord along the normal n_ij of segment (i, j) (b² w_yy,
 * geometrically exact: zero for any cylindrical bending about y),
 * κ_ij = (β_ij + β_i,j+1)/(2ℓ) the spanwise curvature at the node
 * (β_i,n+1 = 0), ℓ_j the segment length, and the stiffnesses calibrated so
 * that a uniform twist w = τxy and a uniform chordwise curvature are exact:
 *   k_t,j = 2 (1−ν) D ℓ_j c / ((n_y − 1) b²),   A_j = ℓ_j c/(n_y − 2).
 * n_y = 1 is the beam chain; n_y = 2 has twist but no chordwise bending.
 *
 * The strips cannot roll about x, so chordwise bending is carried by the
 * relative deflection of the strips (a finite-difference plate across the
 * chord, geometrically exact spanwise). Units: SI. Throws
 * std::invalid_argument for bad input (the message names the value and the
 * allowed range).
 */
#include "flexfold/element/PlateModel.h"
#include "flexfold/references/RigidSegmentPlate.h"

#include "SimTKsimbody.h"

#include <memory>
#include <vector>

namespace flexfold {

/** A rectangular plate's data for the grid model. */
struct RigidSegmentGridPlate {
    double span_m = 1;                  ///< L > 0
    double chord_m = 0.5;               ///< c > 0
    double flexuralRigidity_N_m = 100;  ///< D > 0
    double poissonRatio = 0.3;          ///< ν in (−1, 0.5)
    double arealDensity_kg_m2 = 10;     ///< ρ h > 0
    /** From a rectangular PlateModel (D, ν, ρh of its material). Throws
     * std::invalid_argument for a swept or tapered planform. */
    static RigidSegmentGridPlate fromPlateModel(const PlateModel& plate);
    void validate() const;
};

class RigidSegmentGrid {
public:
    /** Largest number of strips and of segments per strip. */
    static constexpr int kMaxChordwise = 256;

    /** Builds numChordwise strips of numSpanwise segments on `frame` (the
     * plate's floating frame F) and their coupling force. Throws
     * std::invalid_argument for bad data, numSpanwise outside
     * [1, RigidSegmentPlate::kMaxSegments] or numChordwise outside
     * [1, kMaxChordwise]. */
    RigidSegmentGrid(SimTK::GeneralForceSubsystem& forces, SimTK::MobilizedBody& frame,
                     const RigidSegmentGridPlate& plate, int numSpanwise, int numChordwise);

    int getNumSpanwise() const { return nx_; }
    int getNumChordwise() const { return int(strips_.size()); }
    const RigidSegmentGridPlate& getPlate() const { return plate_; }
    /** Strip i (0-based, from the leading edge y = 0). */
    const RigidSegmentPlate& getStrip(int i) const;
    /** Twist spring k_t,j of segment j (1-based) [N m/rad]; 0 when n_y = 1. */
    double getTwistStiffness(int segment) const;

    /** Deformed location in F of the material point (x, y), 0 ≤ x ≤ L,
     * 0 ≤ y ≤ c (the strip holding y; on a strip boundary the outer one). */
    SimTK::Vec3 findPointLocationInFrame(const SimTK::State& state, double x_m, double y_m) const;
    /** Its z component [m]. */
    double calcDeflection(const SimTK::State& state, double x_m, double y_m) const;
    /** V of the file comment [J] (state at Position). */
    double calcStrainEnergy(const SimTK::State& state) const;
    /** Natural frequencies with F held, linearised about the flat plate
     * [rad/s], ascending: K v = ω² M v, M the grid block of Simbody's calcM,
     * K = −∂f/∂q by central differences of the generalized applied forces
     * (every force in the system, so the coupling force is what is
     * linearised). The state must be at Position with all joint angles zero
     * and all speeds zero. */
    std::vector<double> calcClampedFrequencies_rad_s(const SimTK::State& state) const;

private:
    const SimTK::SimbodyMatterSubsystem* matter_ = nullptr;
    const SimTK::GeneralForceSubsystem* forces_ = nullptr;
    RigidSegmentGridPlate plate_;
    int nx_ = 0;
    std::vector<std::unique_ptr<RigidSegmentPlate>> strips_;
    SimTK::ForceIndex coupling_;
};

}  // namespace flexfold
