#pragma once
// The constrained accelerations u̇ of a MultibodySystem from Simbody's public
// operators, with a factor of G M⁻¹ Gᵀ kept from call to call (across Newton
// iterations and steps) while it stays accurate, for
// GeneralizedAlphaStepper's evaluations (docs/integration.md, section 7).
//
// For a State realized through Dynamics (prescribed motion applied):
//   u̇₀ = the accelerations ignoring constraints (applied forces, prescribed
//        u̇ of Motions and locks honoured; calcAccelerationIgnoringConstraints)
//   u̇ −= M⁻¹ Gᵀ λ₀        (the previous call's multipliers: a warm start)
//   repeat: e = G u̇ − b (calcConstraintAccelerationErrors)
//           λ = (G M⁻¹ Gᵀ)⁻¹ e  with the kept LU
//           u̇ −= M⁻¹ Gᵀ λ       (multiplyByGTranspose, multiplyByMInv; M⁻¹
//                                 of the free mobilities, prescribed u̇ kept)
// until e is at round-off of |G u̇| + |b|: iterative refinement, so a factor
// of a nearby configuration gives the same u̇ as an exact one, only with more
// sweeps; when a sweep reduces e by less than kRefactorContraction the
// matrix is rebuilt and refactored at this State. The matrix is Simbody's
// own (m columns of Gᵀ, M⁻¹, G); its rank is checked at each factorization.
//
// Every constraint of the System is in G: closed loops, the plate's
// foreshortening, Motion-free constraints of any kind (holonomic,
// nonholonomic, acceleration-only). No heap allocation per call once the
// sizes are set (Simbody's operators may allocate internally).
#include "SimTKsimbody.h"

#include <Eigen/Dense>

namespace flexfold::internal {

class ConstrainedAccelerations {
public:
    /** false if the System is not a MultibodySystem. Resets the counters. */
    bool bind(const SimTK::System& system);

    /** u̇ into udot (resized once) for s realized through Dynamics. Returns
     * false when G M⁻¹ Gᵀ is rank deficient (redundant constraints: the
     * caller should realize Acceleration instead, as Simbody solves those
     * with a rank-revealing factorization) or the refinement does not
     * converge. */
    bool calc(const SimTK::State& s, SimTK::Vector& udot);

    /** The kept factor is dropped (the next call refactors). */
    void invalidate() { haveFactor_ = haveLambda_ = false; }

    /** The bound System's matter subsystem (null before bind()). */
    const SimTK::SimbodyMatterSubsystem* getMatter() const { return matter_; }

    long getNumFactorizations() const { return factorizations_; }
    long getNumSweeps() const { return sweeps_; }

private:
    bool factor(const SimTK::State& s);

    const SimTK::MultibodySystem* mbs_ = nullptr;
    const SimTK::SimbodyMatterSubsystem* matter_ = nullptr;
    int m_ = -1, nu_ = -1;
    bool haveFactor_ = false, haveLambda_ = false;
    SimTK::Vector err_, lambda_, lambdaSum_, f_, mf_, bias_, col_, gcol_;
    SimTK::Vector_<SimTK::SpatialVec> A_GB_;
    Eigen::MatrixXd A_;
    Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
    Eigen::VectorXd rhs_, sol_;
    long factorizations_ = 0, sweeps_ = 0, calls_ = 0;
    int staleRun_ = 0;  // consecutive calls whose kept factor had to be refreshed
};

}  // namespace flexfold::internal
