#include "integration/internal/ConstrainedAccelerations.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace flexfold::internal {

using SimTK::Stage;
using SimTK::State;
using SimTK::Vector;

namespace {
// A refinement sweep that shrinks the correction by less than this factor
// means the kept factor is too far from this configuration's matrix: the
// matrix is rebuilt here.
constexpr double kRefactorContraction = 1e-3;
// Converged when the error left in u̇ is at this fraction of |u̇| (a few
// hundred ulps: the round-off of G M⁻¹ Gᵀ's solve itself).
constexpr double kRoundOff = 1e-14;
constexpr int kMaxSweeps = 8;

double normInf(const Vector& v) {
    double n = 0;
    for (int i = 0; i < v.size(); ++i) n = std::max(n, std::abs(v[i]));
    return n;
}
}  // namespace

bool ConstrainedAccelerations::bind(const SimTK::System& system) {
    mbs_ = SimTK::MultibodySystem::isInstanceOf(system)
               ? &SimTK::MultibodySystem::downcast(system)
               : nullptr;
    matter_ = mbs_ ? &mbs_->getMatterSubsystem() : nullptr;
    m_ = nu_ = -1;
    haveFactor_ = haveLambda_ = false;
    factorizations_ = sweeps_ = calls_ = 0;
    staleRun_ = 0;
    return mbs_ != nullptr;
}

bool ConstrainedAccelerations::factor(const State& s) {
    // Simbody's own construction of G M⁻¹ Gᵀ (calcGMInvGt): column j is
    // G M⁻¹ Gᵀ e_j, with G applied through its bias-corrected operator.
    matter_->calcBiasForMultiplyByG(s, bias_);
    lambda_ = 0;
    for (int j = 0; j < m_; ++j) {
        lambda_[j] = 1;
        matter_->multiplyByGTranspose(s, lambda_, f_);
        lambda_[j] = 0;
        matter_->multiplyByMInv(s, f_, mf_);
        matter_->multiplyByG(s, mf_, bias_, gcol_);
        for (int i = 0; i < m_; ++i) A_(i, j) = gcol_[i];
    }
    lu_.compute(A_);
    ++factorizations_;
    // Redundant constraints make the matrix singular; Simbody drops them by a
    // rank-revealing factorization (condition tolerance m ε^(3/4)).
    const double tol = m_ * std::pow(std::numeric_limits<double>::epsilon(), 0.75);
    haveFactor_ = lu_.rcond() > tol;
    return haveFactor_;
}

bool ConstrainedAccelerations::calc(const State& s, Vector& udot) {
    const int nu = s.getNU();
    const int m = s.getNMultipliers();  // constraint equations in use
    if (m != m_ || nu != nu_) {  // first call, or a constraint enabled or disabled
        m_ = m;
        nu_ = nu;
        err_.resize(m);
        lambda_.resize(m);
        lambdaSum_.resize(m);
        haveLambda_ = false;
        bias_.resize(m);
        gcol_.resize(m);
        f_.resize(nu);
        mf_.resize(nu);
        A_.setZero(m, m);
        lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(m);
        rhs_.setZero(m);
        sol_.setZero(m);
        haveFactor_ = false;
    }
    if (udot.size() != nu) udot.resize(nu);
    matter_->calcAccelerationIgnoringConstraints(s, mbs_->getMobilityForces(s, Stage::Dynamics),
                                                 mbs_->getRigidBodyForces(s, Stage::Dynamics),
                                                 udot, A_GB_);
    if (m == 0) return true;
    // A factor that went stale between the last calls is refreshed up front
    // (one sweep then gives Simbody's own solve), except that every fourth
    // such call tries the kept one again.
    ++calls_;
    bool fresh = false;
    if (!haveFactor_ || (staleRun_ >= 2 && calls_ % 4 != 0)) {
        if (!factor(s)) return false;
        fresh = true;
    }
    // Warm start: the multipliers of the previous call (a nearby State: the
    // previous Newton iterate or step) leave a much smaller correction.
    if (haveLambda_ && !fresh) {
        matter_->multiplyByGTranspose(s, lambdaSum_, f_);
        matter_->multiplyByMInv(s, f_, mf_);
        udot -= mf_;
    } else {  // (a fresh factor gives the multipliers in one sweep)
        lambdaSum_ = 0;
        haveLambda_ = true;
    }
    double prev = 0;
    const bool freshAtStart = fresh;  // factored at this State: one sweep is Simbody's own solve
    for (int k = 0; k < kMaxSweeps; ++k) {
        matter_->calcConstraintAccelerationErrors(s, udot, err_);  // G u̇ − b
        for (int i = 0; i < m; ++i) rhs_[i] = err_[i];
        sol_.noalias() = lu_.solve(rhs_);
        for (int i = 0; i < m; ++i) {
            lambda_[i] = sol_[i];
            lambdaSum_[i] += sol_[i];
        }
        matter_->multiplyByGTranspose(s, lambda_, f_);
        matter_->multiplyByMInv(s, f_, mf_);
        udot -= mf_;
        ++sweeps_;
        const double d = normInf(mf_), scale = normInf(udot);
        if (!std::isfinite(d)) {
            haveLambda_ = false;
            return false;
        }
        if (fresh || d <= kRoundOff * scale) {
            staleRun_ = fresh && !freshAtStart ? staleRun_ + 1 : freshAtStart ? staleRun_ : 0;
            return true;
        }
        if (k > 0) {
            // The error left in u̇ is about the next correction, d times the
            // contraction of this sweep.
            const double c = d / prev;
            if (c * d <= kRoundOff * scale) return true;
            if (c > kRefactorContraction) {
                if (!factor(s)) return false;
                fresh = true;
            }
        }
        prev = d;
    }
    haveLambda_ = false;
    return false;
}

}  // namespace flexfold::internal
