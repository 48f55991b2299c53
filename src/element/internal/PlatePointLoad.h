#pragma once
// Private: loads at a plate point (FlexiblePlate::addPointForce,
// addPointLoad, addPointSpring). The point's mode values, slopes and
// foreshortening integrals are evaluated once; each realization costs O(n²)
// multiply-adds in fixed-size buffers, with no heap allocation.
#include "element/internal/PlateElements.h"
#include "flexfold/element/PlatePointLoad.h"

#include <string>
#include <vector>

namespace flexfold {
namespace internal {

/** φ_i, ∂φ_i/∂x, ∂φ_i/∂y and H1_ij, H2_ij (row-major n×n, nonlinear
 * fidelity only) at one plate point (x, y) in F. */
struct PointFields {
    double x = 0, y = 0;
    std::vector<double> phi, phix, phiy, H1, H2;
    /** Evaluates them for plate d (the point must be in the planform). */
    static PointFields at(const PlateData& d, double x, double y);
    /** "plate point (x, y) m", for messages. */
    std::string describe() const;
};

/** The point's kinematics at state s, and what applying a load needs: η, the
 * rows h1_i = (H1 η)_i, h2_i = (H2 η)_i. Positions need Stage::Position;
 * with velocities = false, v_GP and w_GP are NaN. */
struct PointState {
    PlatePointKinematics kin;
    Buf eta, h1, h2;
};
void calcPointState(const PlateData& d, const PointFields& p, const SimTK::State& s,
                    bool velocities, PointState& out);

/** Applies force P_F and moment M_F (both in F) at the point, in the state
 * ps computed for it, with their virtual work: the force on F at the
 * deformed point and the moment on F, and the modal forces
 * Q_i = P_F·∂p_FP/∂η_i + M_F·(φ_i,y, −φ_i,x, 0) on the carriers. */
void applyPointLoad(const PlateData& d, const PointFields& p, const PointState& ps,
                    const SimTK::State& s, const SimTK::Vec3& P_F, const SimTK::Vec3& M_F,
                    SimTK::Vector_<SimTK::SpatialVec>& bodyForces, SimTK::Vector& mobilityForces);

/** A state-dependent load at a plate point. The load function's vectors are
 * in Ground (Frame::Ground), or in F (Frame::Plate, which addPointForce uses
 * for a direction given in F, so that its force is exactly f(t) times it). */
class PlatePointLoadForce : public SimTK::Force::Custom::Implementation {
public:
    enum class Frame { Ground, Plate };
    struct Spec {
        PointFields point;
        PointLoadFunction load;
        PointEnergyFunction energy;  // may be empty
        Frame frame = Frame::Ground;
    };
    PlatePointLoadForce(std::shared_ptr<const PlateData> d, Spec spec)
        : d_(std::move(d)), spec_(std::move(spec)) {}
    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces,
                   SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;

private:
    std::shared_ptr<const PlateData> d_;
    Spec spec_;
};

/** Linear spring-damper between a plate point and a station of a body. */
class PlatePointSpringForce : public SimTK::Force::Custom::Implementation {
public:
    struct Spec {
        PointFields point;
        SimTK::MobilizedBodyIndex body;
        SimTK::Vec3 station_B = SimTK::Vec3(0);
        double k = 0, L0 = 0, c = 0;
    };
    PlatePointSpringForce(std::shared_ptr<const PlateData> d, Spec spec)
        : d_(std::move(d)), spec_(std::move(spec)) {}
    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces,
                   SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State& state) const override;
    /** Without damping the force depends on q only: Simbody then caches it
     * across velocity changes, as it does the undamped elastic force. */
    bool dependsOnlyOnPositions() const override { return spec_.c == 0; }

private:
    std::shared_ptr<const PlateData> d_;
    Spec spec_;
};

}  // namespace internal
}  // namespace flexfold
