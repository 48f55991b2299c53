#pragma once
// Private: the data shared by a FlexiblePlate handle and its Simbody
// elements, and the custom element implementations.
#include "flexfold/element/FlexiblePlate.h"

#include <array>
#include <mutex>

namespace flexfold {
namespace internal {

/** Upper bound on modes in one plate: fixed-size stack buffers on hot paths. */
constexpr int kMaxModes = kMaxPlateModes;
using Buf = std::array<double, kMaxModes>;
/** In-plane carriers of one plate (the foreshortening constraint has 2 equations each). */
constexpr int kMaxInPlaneCarriers = 8;

struct PlateData {
    std::shared_ptr<const PlateModel> model;
    FlexiblePlateOptions options;
    EquivalentMechanism mech;
    int n = 0;
    SimTK::GeneralForceSubsystem* forces = nullptr;
    const SimTK::SimbodyMatterSubsystem* matter = nullptr;
    /** The host body B and the plate frame on it. */
    SimTK::MobilizedBodyIndex host;
    SimTK::Transform X_BF;
    /** The body whose frame is F: the lamina (welded to B at X_BF). */
    SimTK::MobilizedBodyIndex frame;
    SimTK::MobilizedBodyIndex lamina;
    std::vector<SimTK::MobilizedBodyIndex> carriers;
    /** Carriers' q (= u) offsets from carrier 0's first q: they are created
     * consecutively, so their coordinates are contiguous. zOff[k] is ζ_k's
     * offset (Slider: its q; Translation: its third q). */
    std::vector<int> qOff, zOff;
    /** Number of carrier coordinates (q = u), 0 in rigid fidelity. */
    int numQ = 0;
    /** In-plane (Translation) carriers: carrier index and its q offset. */
    std::vector<int> inPlane, inPlaneQOff;
    /** Carrier k's station in F (its origin when all its q are 0; z = 0). */
    std::vector<SimTK::Vec3> station;
    // Row-major copies of the hot-path matrices (n×n, and nj forms of n×n).
    std::vector<double> K, C, Sinv;
    std::vector<double> Gx, Gy;  // nj*n*n: Gx[r*n*n + i*n + j]
    /** Quartic membrane tensor W (P×P, P = n(n+1)/2, symmetric); empty unless
     * options.membraneEnergy. */
    std::vector<double> W;
    /** What the plate's construction found questionable but allowed. */
    std::vector<std::string> warnings;

    /** First q (= u) index of carrier 0 in this state. */
    int firstCarrierQ(const SimTK::State& s) const;
    int firstCarrierU(const SimTK::State& s) const;

    /** Reads ζ and ζ̇ of all carriers into z, zd (length n). */
    void readZeta(const SimTK::State& s, double* z) const;
    void readZetaDot(const SimTK::State& s, double* zd) const;
    /** η = S⁻¹ ζ. */
    void toModal(const double* z, double* eta) const;

    // Cached foreshortening fields of drawing grids (state independent).
    struct GridCache {
        int nu = 0, nv = 0;
        std::vector<double> x, y;    // grid points in F
        std::vector<double> phi;     // point-major: phi[p*n + i]
        std::vector<double> H1, H2;  // p*n*n + i*n + j
    };
    mutable std::mutex gridMutex;
    mutable std::shared_ptr<const GridCache> grid;
    std::shared_ptr<const GridCache> getGrid(int nu, int nv) const;
};

/** Bending stiffness and modal damping on the carriers; reports ½ ζᵀ Kc ζ. */
class PlateElasticForce : public SimTK::Force::Custom::Implementation {
public:
    explicit PlateElasticForce(std::shared_ptr<const PlateData> d) : d_(std::move(d)) {}
    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces,
                   SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;
    bool dependsOnlyOnPositions() const override { return d_->options.dampingRatio.empty(); }

private:
    std::shared_ptr<const PlateData> d_;
};

/** Holds carrier k's in-plane coordinates at d_k(η) = (ζᵀGx_kζ, ζᵀGy_kζ).
 *
 * Written in terms of the constrained bodies' motion relative to the
 * ancestor F (constrained body 0 is F, body k+1 is carrier k): carrier k's
 * origin is at station_k + (x_k, y_k, ζ_k) in F, so ζ_k is the z of that
 * origin in F and the in-plane coordinates are its x, y offsets. The forces
 * are G^T λ as pairs: on each carrier at its origin and the opposite force on
 * F at the same point, which is the virtual work of λ on the carrier
 * coordinates exactly. Nothing goes through the carriers' q's, so Simbody
 * treats it like its own point constraints (no per-mobilizer q→u
 * conversions, which dominated the cost of a q-based version). */
class PlateForeshorteningConstraint : public SimTK::Constraint::Custom::Implementation {
public:
    PlateForeshorteningConstraint(SimTK::SimbodyMatterSubsystem& matter,
                                  std::shared_ptr<const PlateData> d);
    Implementation* clone() const override { return new PlateForeshorteningConstraint(*this); }

    void calcPositionErrors(
        const SimTK::State& s,
        const SimTK::Array_<SimTK::Transform, SimTK::ConstrainedBodyIndex>& X_AB,
        const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& q,
        SimTK::Array_<SimTK::Real>& perr) const override;
    void calcPositionDotErrors(
        const SimTK::State& s,
        const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& V_AB,
        const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qdot,
        SimTK::Array_<SimTK::Real>& pverr) const override;
    void calcPositionDotDotErrors(
        const SimTK::State& s,
        const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& A_AB,
        const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qdotdot,
        SimTK::Array_<SimTK::Real>& paerr) const override;
    void addInPositionConstraintForces(
        const SimTK::State& s, const SimTK::Array_<SimTK::Real>& lambda,
        SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& F,
        SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qForces) const override;

private:
    std::shared_ptr<const PlateData> d_;
};

/** A generalized force Q(t) on one Ritz mode. (Loads at plate points are
 * PlatePointLoadForce, PlatePointLoad.h.) */
class PlateLoadForce : public SimTK::Force::Custom::Implementation {
public:
    struct Spec {
        int mode = 0;
        TimeFunction f;
    };
    PlateLoadForce(std::shared_ptr<const PlateData> d, Spec spec)
        : d_(std::move(d)), spec_(std::move(spec)) {}
    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces,
                   SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

private:
    std::shared_ptr<const PlateData> d_;
    Spec spec_;
};

}  // namespace internal
}  // namespace flexfold
