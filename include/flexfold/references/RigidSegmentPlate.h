#pragma once
/** @file
 * RigidSegmentPlate: a geometrically exact Simbody model of a beam-like plate
 * built from rigid segments joined by rotational springs, the model a
 * Simbody user builds without flexfold. It is a reference for FlexiblePlate:
 * it converges to the inextensible Euler-Bernoulli elastica (every
 * geometric-stiffening effect included, at any deflection) as the number of
 * segments grows, with no assumed modes and no foreshortening model.
 *
 * Discretisation ("lumped flexibility at the element midpoints"): the span
 * L is cut into n elements of length ℓ = L/n; element j's bending
 * flexibility is lumped into a Pin joint at its midpoint x_j = (j − ½) ℓ,
 * j = 1..n, with a Force::MobilityLinearSpring of stiffness EI/ℓ. Between
 * the joints are rigid segments of the plate's strip: the root half segment
 * [0, ℓ/2] welded to F, n − 1 full segments [x_j, x_j + ℓ], and the tip half
 * segment [L − ℓ/2, L]. Each segment is a thin lamina of mass μ × length
 * (μ = ρ h c the mass per length) with its centre of mass at mid-length and
 * mid-chord and the lamina inertia (I_zz = I_xx + I_yy). The joints turn about
 * −y_F, so a positive joint angle moves the tip towards +z_F. Strain energy
 * V = Σ ½ (EI/ℓ) β_j², β_j the joint angles; for small deflections the
 * frequencies converge to the beam's at O(1/n²) (docs/reference-models.md).
 *
 * The plate is a rectangle (no sweep) whose root edge lies on F's y axis,
 * chord c along +y_F from F's origin (the plate convention of PlateModel.h).
 * Bending stiffness EI = D c (the plate's cylindrical rigidity times the
 * chord: exact for a beam-like plate with Poisson's ratio 0; with ν ≠ 0 a
 * narrow strip is softer, between D c (1 − ν²) and D c). No twist, no
 * chordwise bending: the reference is for beam-like plates.
 *
 * Units: SI. Throws std::invalid_argument for bad input (the message names
 * the value and the allowed range).
 */
#include "flexfold/element/PlateModel.h"
#include "flexfold/references/KaneSpinup.h"

#include "SimTKsimbody.h"

#include <memory>
#include <vector>

namespace flexfold {

/** A beam-like plate's data for the segment model. */
struct RigidSegmentBeam {
    double length_m = 10;                  ///< L > 0
    double chord_m = 0.1;                  ///< c > 0
    double bendingStiffness_N_m2 = 1.4e4;  ///< EI > 0
    double massPerLength_kg_m = 1.2;       ///< μ > 0
    /** y_F of the strip's leading edge [m] (0: the plate convention; the
     * strips of RigidSegmentGrid sit side by side). Finite. */
    double chordOffset_m = 0;
    /** From a rectangular PlateModel: L = span, c = chord, EI = D c,
     * μ = ρ h c. Throws std::invalid_argument for a swept planform. */
    static RigidSegmentBeam fromPlateModel(const PlateModel& plate);
    /** The Kane beam of SpinStudies.h. */
    static RigidSegmentBeam fromKaneBeam(const KaneBeam& beam);
    void validate() const;
};

class RigidSegmentPlate {
public:
    /** Largest number of segments. */
    static constexpr int kMaxSegments = 4096;

    /** Builds the chain on `frame` (its floating frame F) in frame's system:
     * numSegments Pin joints with their springs. Throws std::invalid_argument
     * for bad data or numSegments outside [1, kMaxSegments]. */
    RigidSegmentPlate(SimTK::GeneralForceSubsystem& forces, SimTK::MobilizedBody& frame,
                      const RigidSegmentBeam& beam, int numSegments);

    int getNumSegments() const { return n_; }
    double getSegmentLength() const { return beam_.length_m / n_; }
    /** EI/ℓ [N m/rad]. */
    double getJointStiffness() const;
    const RigidSegmentBeam& getBeam() const { return beam_; }
    /** The n moving segments, root first (the root half segment is
     * getRootSegment(), welded to F). */
    const std::vector<SimTK::MobilizedBodyIndex>& getSegmentBodies() const { return segments_; }
    SimTK::MobilizedBodyIndex getRootSegment() const { return root_; }

    /** Joint angles β_j [rad] (state at Position). */
    std::vector<double> getJointAngles(const SimTK::State& state) const;
    /** Sets the joint angles (size n). */
    void setJointAngles(SimTK::State& state, const std::vector<double>& beta) const;
    /** Deformed location in F of the material point with undeformed
     * position (x, y) in F (0 ≤ x ≤ L, y0 ≤ y ≤ y0 + c, y0 the chord offset); state at Position. */
    SimTK::Vec3 findPointLocationInFrame(const SimTK::State& state, double x_m, double y_m) const;
    /** Its z component: the deflection normal to the undeformed plate, in F [m]. */
    double calcDeflection(const SimTK::State& state, double x_m, double y_m) const;
    /** Σ ½ (EI/ℓ) β_j² [J]. */
    double calcStrainEnergy(const SimTK::State& state) const;
    /** Natural frequencies of the chain with F held fixed, linearised about
     * the straight configuration [rad/s], ascending (n of them): K v = ω² M v
     * with M the chain block of Simbody's calcM and K = (EI/ℓ) 1. The state
     * must be at Position with all joint angles zero. */
    std::vector<double> calcClampedFrequencies_rad_s(const SimTK::State& state) const;

private:
    const SimTK::SimbodyMatterSubsystem* matter_ = nullptr;
    RigidSegmentBeam beam_;
    int n_ = 0;
    SimTK::MobilizedBodyIndex frame_, root_;
    std::vector<SimTK::MobilizedBodyIndex> segments_;
};

/** The Kane-Ryan-Banerjee spin-up of SpinStudies.h (same beam, schedule,
 * hub on −y_F, report times, tip point (L, c/2), divergence criteria) with
 * the rigid-segment model of numSegments joints, integrated with
 * options.integration. options.fidelity, options.numModes and
 * options.accuracy (the direct model's) are ignored. */
SpinupResult runRigidSegmentSpinup(const SpinupOptions& options, int numSegments);

}  // namespace flexfold
