#include "flexfold/integration/GeneralizedAlphaStepper.h"

#include "integration/internal/ConstrainedAccelerations.h"
#include "integration/internal/DiscreteState.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace flexfold {

using SimTK::Array_;
using SimTK::EventId;
using SimTK::Stage;
using SimTK::State;
using SimTK::System;
using SimTK::Vector;

namespace {

std::string num(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}

void require(bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("GeneralizedAlphaStepper: " + what);
}

constexpr double kInf = std::numeric_limits<double>::infinity();
// A failed Newton iteration refreshes a Jacobian this many steps old or older.
constexpr long kJacobianRefreshAge = 20;
// After a failure at h, later steps stay below h/2, a bound that grows by
// this factor per accepted step.
constexpr double kNewtonLimitGrowth = 1.05;
// The fast path is given up after this many evaluations if it refactored
// G M⁻¹ Gᵀ at more than this share of them.
constexpr long kFastProbe = 200;
constexpr double kFastMaxRefactorShare = 0.25;

}  // namespace

struct GeneralizedAlphaStepper::Impl {
    explicit Impl(const System& s) : sys(s) {}

    const System& sys;

    // Settings.
    double rho = 0.8, acc = 1e-4, ctol = 0, hFixed = 0, hInit = 0, hMax = 0, hMin = 1e-12;
    double newtonTol = 0.1;
    int maxNewton = 6, stepLimit = 0;
    bool interpolate = true;
    // The fast path (ConstrainedAccelerations.h): u̇ of the evaluations from
    // Simbody's operators; cur may then be realized only through Dynamics
    // until something needs its Acceleration stage (realizeCur()).
    bool wantFast = true, fast = false;
    long fastEvals = 0;
    internal::ConstrainedAccelerations ca;
    const SimTK::SimbodyMatterSubsystem* matter = nullptr;
    Vector udotFast;

    // Coefficients of the scheme.
    double am = 0, af = 0, gamma = 0, beta = 0, gp = 0, bp = 0;

    // cur: the accepted state (realized through Acceleration). trial: the
    // step being tried; after acceptance the two are swapped, so trial holds
    // the previous step's state until the next attempt (used to interpolate).
    State cur, trial, rep;
    // trial's (rep's) discrete part equals cur's (the step start's).
    bool trialInSync = true, repInSync = true;
    int numAutoUpdate = 0;
    bool initialized = false, over = false;
    int nq = 0, nu = 0, nz = 0, m = 0;
    std::vector<int> freeU;
    Vector wU, wZ;

    Eigen::VectorXd a, aNew, fN, fPrev, x, r, dx, F;
    Eigen::MatrixXd Fw, FqN, M;
    Eigen::PartialPivLU<Eigen::MatrixXd> lu;
    double hFactored = -1;
    bool haveJacobian = false, jacobianFresh = false, refreshJacobian = false;
    long jacobianAge = 0;   // steps accepted since the iteration matrix's Jacobian
    double hNewton = kInf;  // step above which Newton last failed with a recent Jacobian
    bool havePrev = false;
    double hPrev = 0;
    Vector vU, dq, cN, ej, emptyErr;

    double h = 0;  // step the next attempt will try
    double tRep = kInf, tEv = kInf;
    Array_<EventId> repIds, evIds;

    long steps = 0, attempts = 0, errFails = 0, convFails = 0, newtonIters = 0, jacEvals = 0,
         factorizations = 0, realizations = 0, reportStates = 0, projections = 0;

    void setCoefficients() {
        am = (2 * rho - 1) / (rho + 1);
        af = rho / (rho + 1);
        gamma = 0.5 + af - am;
        beta = 0.25 * (gamma + 0.5) * (gamma + 0.5);
        gp = gamma * (1 - af) / (1 - am);
        bp = beta * (1 - af) / (1 - am);
    }

    double constraintTolerance() const { return ctol > 0 ? ctol : acc; }

    void checkInitialized(const char* what) const {
        if (!initialized)
            throw std::logic_error(std::string("GeneralizedAlphaStepper::") + what +
                                   ": call initialize() first");
    }

    // trial's (t, q, u, z) are set: prescribe and realize through Acceleration.
    void evaluate() {
        sys.realize(trial, Stage::Time);
        sys.prescribeQ(trial);
        sys.realize(trial, Stage::Position);
        sys.prescribeU(trial);
        if (fast) {
            sys.realize(trial, Stage::Dynamics);
            if (ca.calc(trial, udotFast)) {
                ++fastEvals;
                for (int i = 0; i < nu; ++i) F[i] = udotFast[i];
                // A constraint matrix that has to be refactored at most
                // evaluations (a fast-turning loop) makes the fast path cost
                // what realize(Acceleration) costs, or more: give it up.
                if (fastEvals == kFastProbe &&
                    ca.getNumFactorizations() > kFastMaxRefactorShare * kFastProbe)
                    fast = false;
                return;
            }
            fast = false;  // redundant constraints: Simbody's rank-revealing solve from now on
        }
        sys.realize(trial, Stage::Acceleration);
        ++realizations;
        readDerivatives(trial, F);
    }

    void readDerivatives(const State& s, Eigen::VectorXd& out) const {
        const Vector& ud = s.getUDot();
        for (int i = 0; i < nu; ++i) out[i] = ud[i];
        if (nz) {
            const Vector& zd = s.getZDot();
            for (int i = 0; i < nz; ++i) out[nu + i] = zd[i];
        }
    }

    // The step's state for the unknown x = (u̇ₙ₊₁, żₙ₊₁), into trial.
    void setTrial(double hs, double t1) {
        aNew = ((1 - af) * x + af * fN - am * a) / (1 - am);
        const Vector& q0 = cur.getQ();
        const Vector& u0 = cur.getU();
        for (int i = 0; i < nu; ++i) vU[i] = u0[i] + hs * ((0.5 - beta) * a[i] + beta * aNew[i]);
        sys.multiplyByN(cur, vU, dq);
        trial.setTime(t1);
        {
            Vector& q = trial.updQ();
            for (int i = 0; i < nq; ++i) q[i] = q0[i] + hs * dq[i] + 0.5 * hs * hs * cN[i];
        }
        {
            Vector& u = trial.updU();
            for (int i = 0; i < nu; ++i) u[i] = u0[i] + hs * ((1 - gamma) * a[i] + gamma * aNew[i]);
        }
        if (nz) {
            const Vector& z0 = cur.getZ();
            Vector& z = trial.updZ();
            for (int i = 0; i < nz; ++i)
                z[i] = z0[i] + hs * ((1 - gamma) * a[nu + i] + gamma * aNew[nu + i]);
        }
    }

    // The step starts from the whole accepted State: discrete variables,
    // auto-update variables and their update values, every cache entry. A
    // step changes only trial's t, q, u and z, and the swap at acceptance
    // keeps the two States' discrete parts equal, so the whole State is copied
    // only after something changed cur's: an event handler, or the
    // auto-update swap at the start of each step (Simbody's integrators do
    // that swap there too).
    void startStepFromCur() {
        if (numAutoUpdate > 0) {
            cur.autoUpdateDiscreteVariables();
            discreteChanged();
        }
        if (!trialInSync) {
            trial = cur;
            trialInSync = true;
        }
    }
    void discreteChanged() { trialInSync = repInSync = false; }

    void copyCurToTrial() {
        trial.setTime(cur.getTime());
        trial.updQ() = cur.getQ();
        trial.updU() = cur.getU();
        if (nz) trial.updZ() = cur.getZ();
    }

    // Forward differences of f about cur: ∂f/∂(u, z) and (∂f/∂q) N.
    void computeJacobian() {
        const double sq = std::sqrt(std::numeric_limits<double>::epsilon());
        copyCurToTrial();
        for (int j = 0; j < m; ++j) {
            const bool isU = j < nu;
            const double y = isU ? cur.getU()[j] : cur.getZ()[j - nu];
            const double w = isU ? wU[j] : wZ[j - nu];
            const double d = sq * std::max(std::abs(y), 1 / std::max(w, 1e-300));
            if (isU)
                trial.updU()[j] = y + d;
            else
                trial.updZ()[j - nu] = y + d;
            evaluate();
            Fw.col(j) = (F - fN) / d;
            if (isU)
                trial.updU()[j] = y;
            else
                trial.updZ()[j - nu] = y;
        }
        const Vector& q0 = cur.getQ();
        for (int j = 0; j < nu; ++j) {
            ej = 0;
            ej[j] = 1;
            sys.multiplyByN(cur, ej, dq);
            double qn = 0;
            for (int i = 0; i < nq; ++i)
                if (dq[i] != 0) qn = std::max(qn, std::abs(q0[i]));
            const double d = sq * std::max(qn, 1 / std::max(wU[j], 1e-300));
            {
                Vector& q = trial.updQ();
                for (int i = 0; i < nq; ++i) q[i] = q0[i] + d * dq[i];
            }
            evaluate();
            FqN.col(j) = (F - fN) / d;
        }
        trial.updQ() = q0;
        ++jacEvals;
        haveJacobian = jacobianFresh = true;
        refreshJacobian = false;
        jacobianAge = 0;
        hFactored = -1;
    }

    void factor(double hs) {
        M.setIdentity();
        M.noalias() -= (hs * gp) * Fw;
        M.leftCols(nu).noalias() -= (hs * hs * bp) * FqN;
        lu.compute(M);
        hFactored = hs;
        ++factorizations;
    }

    // Weighted size of the state change caused by a change dxs of x.
    double stateChangeNorm(const Eigen::VectorXd& dxs, double hs) const {
        const double cq = hs * hs * bp, cu = hs * gp;
        double n = 0;
        for (int i : freeU) n = std::max(n, wU[i] * std::max(cq, cu) * std::abs(dxs[i]));
        for (int i = 0; i < nz; ++i) n = std::max(n, wZ[i] * cu * std::abs(dxs[nu + i]));
        return n;
    }

    enum class Attempt { Converged, Failed };

    // One attempt of a step of size hs ending at t1. On Converged, trial is
    // realized at the new state and aNew holds its auxiliary acceleration.
    Attempt attempt(double hs, double t1, int& iterations) {
        iterations = 0;
        if (havePrev && hPrev > 0)
            x = fN + (hs / hPrev) * (fN - fPrev);
        else
            x = fN;
        if (hs != hFactored) factor(hs);
        const double tol = newtonTol * acc;
        double prevNorm = 0;
        for (int k = 0; k < maxNewton; ++k) {
            setTrial(hs, t1);
            try {
                evaluate();
            } catch (const std::exception&) {
                return Attempt::Failed;
            }
            ++newtonIters;
            ++iterations;
            if (!F.allFinite()) return Attempt::Failed;
            r = x - F;
            dx.noalias() = lu.solve(r);
            dx = -dx;
            const double n = stateChangeNorm(dx, hs);
            if (!std::isfinite(n)) return Attempt::Failed;
            if (k == 0) {
                if (n <= tol) return Attempt::Converged;
            } else {
                const double theta = n / prevNorm;
                if (theta >= 0.9) return Attempt::Failed;
                if (n <= tol || theta / (1 - theta) * n <= tol) return Attempt::Converged;
            }
            prevNorm = n;
            x += dx;
        }
        return Attempt::Failed;
    }

    double errorNorm(double hs) const {
        const double c = hs * hs * std::abs(beta - 1.0 / 6);
        double e = 0;
        for (int i : freeU) e = std::max(e, wU[i] * c * std::abs(aNew[i] - a[i]));
        for (int i = 0; i < nz; ++i)
            e = std::max(
                e, wZ[i] * hs * std::abs(beta - 1.0 / 6) * std::abs(aNew[nu + i] - a[nu + i]));
        return e / acc;
    }

    // Projects s onto the constraints (false if that fails), then realizes
    // it through Acceleration (counted) or only through Velocity.
    bool project(State& s, bool throughAcceleration) {
        SimTK::ProjectOptions po(constraintTolerance());
        po.setOption(SimTK::ProjectOptions::LocalOnly);
        po.setOption(SimTK::ProjectOptions::DontThrow);
        SimTK::ProjectResults pr;
        bool changed = false;
        sys.projectQ(s, emptyErr, po, pr);
        if (pr.getExitStatus() != SimTK::ProjectResults::Succeeded) return false;
        if (pr.getAnyChangeMade()) {
            ++projections;
            changed = true;
            sys.realize(s, Stage::Position);
            sys.prescribeU(s);
        }
        sys.realize(s, Stage::Velocity);
        pr.clear();
        sys.projectU(s, emptyErr, po, pr);
        if (pr.getExitStatus() != SimTK::ProjectResults::Succeeded) return false;
        if (pr.getAnyChangeMade()) {
            ++projections;
            changed = true;
        }
        if (throughAcceleration && (changed || s.getSystemStage() < Stage::Acceleration)) {
            sys.realize(s, Stage::Acceleration);
            ++realizations;
        }
        return true;
    }

    // The accepted state through Acceleration, for reporters, event handlers
    // and getState() (the fast path leaves it at Dynamics or Velocity).
    void realizeCur() {
        if (cur.getSystemStage() < Stage::Acceleration) {
            sys.realize(cur, Stage::Acceleration);
            ++realizations;
        }
    }

    // Free u and the weights of the error norm, from the State's Instance stage.
    void readInstanceInfo(const State& s) {
        Array_<SimTK::SystemUIndex> fu;
        sys.getFreeUIndex(s, fu);
        freeU.clear();
        for (SimTK::SystemUIndex i : fu) freeU.push_back(int(i));
        wU = s.getUWeights();
        wZ = s.getZWeights();
    }

    void restartHistory() {
        readDerivatives(cur, fN);
        a = fN;
        havePrev = false;
        jacobianFresh = false;
    }

    void computeNdotU() {
        if (cur.getSystemStage() < Stage::Acceleration) {  // the fast path's cur
            matter->multiplyByNDot(cur, false, cur.getU(), cN);
            return;
        }
        // Ṅ u = q̈ − N u̇ at the start of the step (zero where N is constant).
        Vector& tmp = vU;
        const Vector& ud = cur.getUDot();
        for (int i = 0; i < nu; ++i) tmp[i] = ud[i];
        sys.multiplyByN(cur, tmp, dq);
        const Vector& qdd = cur.getQDotDot();
        for (int i = 0; i < nq; ++i) cN[i] = qdd[i] - dq[i];
    }

    void findNextScheduled() {
        tRep = tEv = kInf;
        repIds.clear();
        evIds.clear();
        sys.calcTimeOfNextScheduledReport(cur, tRep, repIds, false);
        sys.calcTimeOfNextScheduledEvent(cur, tEv, evIds, false);
    }

    // Reports due in (t0, t1] of the step just accepted (trial holds the
    // step's start, cur its end).
    void reportWithin(double t0, double t1) {
        int guard = 0;
        while (tRep <= t1 && ++guard < 1000000) {
            if (tRep >= t1 - 1e-14 * std::max(1.0, std::abs(t1))) {
                realizeCur();
                sys.reportEvents(cur, SimTK::Event::Cause::Scheduled, repIds);
                repIds.clear();
                tRep = kInf;
                sys.calcTimeOfNextScheduledReport(cur, tRep, repIds, false);
                break;
            }
            makeInterpolatedState(t0, t1, tRep);
            sys.reportEvents(rep, SimTK::Event::Cause::Scheduled, repIds);
            const double last = tRep;
            repIds.clear();
            tRep = kInf;
            sys.calcTimeOfNextScheduledReport(rep, tRep, repIds, false);
            if (!(tRep > last)) break;
        }
    }

    void makeInterpolatedState(double t0, double t1, double t) {
        const double hs = t1 - t0;
        const double th = (t - t0) / hs;
        if (!repInSync) {  // the discrete state in force during the step: its start's
            rep = trial;
            repInSync = true;
        }
        const double h00 = (2 * th - 3) * th * th + 1, h10 = ((th - 2) * th + 1) * th,
                     h01 = (3 - 2 * th) * th * th, h11 = (th - 1) * th * th;
        rep.setTime(t);
        {
            const Vector &q0 = trial.getQ(), &q1 = cur.getQ(), &qd0 = trial.getQDot(),
                         &qd1 = cur.getQDot();
            Vector& q = rep.updQ();
            for (int i = 0; i < nq; ++i)
                q[i] = h00 * q0[i] + hs * h10 * qd0[i] + h01 * q1[i] + hs * h11 * qd1[i];
        }
        {
            // u̇ at the two ends: the step's start (fPrev) and end (fN), as
            // evaluated (the fast path leaves the States below Acceleration).
            const Vector &u0 = trial.getU(), &u1 = cur.getU();
            Vector& u = rep.updU();
            for (int i = 0; i < nu; ++i)
                u[i] = h00 * u0[i] + hs * h10 * fPrev[i] + h01 * u1[i] + hs * h11 * fN[i];
        }
        if (nz) {
            const Vector &z0 = trial.getZ(), &z1 = cur.getZ();
            Vector& z = rep.updZ();
            for (int i = 0; i < nz; ++i)
                z[i] = h00 * z0[i] + hs * h10 * fPrev[nu + i] + h01 * z1[i] +
                       hs * h11 * fN[nu + i];
        }
        sys.realize(rep, Stage::Time);
        sys.prescribeQ(rep);
        sys.realize(rep, Stage::Position);
        sys.prescribeU(rep);
        project(rep, false);
        ++reportStates;
    }

    // Handles the scheduled events due at cur's time; false: terminate.
    bool handleScheduledEvents() {
        realizeCur();
        SimTK::HandleEventsOptions ho(constraintTolerance());
        SimTK::HandleEventsResults hr;
        sys.handleEvents(cur, SimTK::Event::Cause::Scheduled, evIds, ho, hr);
        discreteChanged();  // whatever the handlers reported
        if (hr.getExitStatus() == SimTK::HandleEventsResults::Failed)
            throw std::runtime_error("GeneralizedAlphaStepper: an event handler failed at t = " +
                                     num(cur.getTime()) + ": " + hr.getMessage());
        if (hr.getAnyChangeMade()) {
            sys.realize(cur, Stage::Acceleration);
            ++realizations;
            readInstanceInfo(cur);  // a lock or a disabled constraint changes them
            ca.invalidate();
            restartHistory();
            refreshJacobian = true;  // the handler may have changed the dynamics
        }
        return hr.getExitStatus() != SimTK::HandleEventsResults::ShouldTerminate;
    }
};

GeneralizedAlphaStepper::GeneralizedAlphaStepper(const System& system)
    : impl_(std::make_unique<Impl>(system)) {
    impl_->setCoefficients();
}

GeneralizedAlphaStepper::~GeneralizedAlphaStepper() = default;

void GeneralizedAlphaStepper::setSpectralRadius(double rhoInf) {
    require(rhoInf >= 0 && rhoInf <= 1,
            "spectral radius rho_inf = " + num(rhoInf) + " is outside [0, 1]");
    impl_->rho = rhoInf;
    impl_->setCoefficients();
    impl_->hFactored = -1;
}

void GeneralizedAlphaStepper::setAccuracy(double accuracy) {
    require(accuracy > 0 && accuracy <= 1, "accuracy = " + num(accuracy) + " is outside (0, 1]");
    impl_->acc = accuracy;
}

void GeneralizedAlphaStepper::setConstraintTolerance(double tolerance) {
    require(tolerance >= 0 && tolerance <= 1,
            "constraint tolerance = " + num(tolerance) + " is outside [0, 1] (0: the accuracy)");
    impl_->ctol = tolerance;
}

void GeneralizedAlphaStepper::setFixedStepSize(double h_s) {
    require(h_s > 0 && std::isfinite(h_s),
            "fixed step size h = " + num(h_s) + " s must be positive and finite");
    impl_->hFixed = h_s;
}

void GeneralizedAlphaStepper::setInitialStepSize(double h_s) {
    require(h_s > 0 && std::isfinite(h_s),
            "initial step size h = " + num(h_s) + " s must be positive and finite");
    impl_->hInit = h_s;
}

void GeneralizedAlphaStepper::setMaximumStepSize(double h_s) {
    require(h_s > 0 && std::isfinite(h_s),
            "maximum step size h = " + num(h_s) + " s must be positive and finite");
    impl_->hMax = h_s;
}

void GeneralizedAlphaStepper::setMinimumStepSize(double h_s) {
    require(h_s >= 0 && std::isfinite(h_s),
            "minimum step size h = " + num(h_s) + " s must be non-negative and finite");
    impl_->hMin = h_s;
}

void GeneralizedAlphaStepper::setNewtonTolerance(double f) {
    require(f > 0 && f <= 1,
            "Newton tolerance = " + num(f) + " (fraction of the accuracy) is outside (0, 1]");
    impl_->newtonTol = f;
}

void GeneralizedAlphaStepper::setMaxNewtonIterations(int n) {
    require(n >= 1 && n <= 100,
            "maximum Newton iterations = " + std::to_string(n) + " is outside 1..100");
    impl_->maxNewton = n;
}

void GeneralizedAlphaStepper::setInternalStepLimit(int n) {
    require(n >= 0,
            "internal step limit = " + std::to_string(n) + " must be non-negative (0: none)");
    impl_->stepLimit = n;
}

void GeneralizedAlphaStepper::setAllowInterpolation(bool allow) {
    impl_->interpolate = allow;
}

void GeneralizedAlphaStepper::setUseFastAccelerations(bool use) {
    impl_->wantFast = use;
}

double GeneralizedAlphaStepper::getSpectralRadius() const {
    return impl_->rho;
}
double GeneralizedAlphaStepper::getAccuracy() const {
    return impl_->acc;
}

void GeneralizedAlphaStepper::initialize(const State& initial) {
    start(initial, true);
}

void GeneralizedAlphaStepper::resume(const State& state) {
    start(state, false);
}

void GeneralizedAlphaStepper::start(const State& initial, bool fresh) {
    Impl& d = *impl_;
    d.initialized = false;
    d.over = false;
    d.cur = initial;
    d.sys.realize(d.cur, Stage::Instance);
    require(d.cur.getNEventTriggers() == 0,
            "the system has " + std::to_string(d.cur.getNEventTriggers()) +
                " event triggers (witness functions), which this stepper does not localize; use a "
                "Simbody Integrator");
    d.nq = d.cur.getNQ();
    d.nu = d.cur.getNU();
    d.nz = d.cur.getNZ();
    d.m = d.nu + d.nz;
    try {
        d.sys.realize(d.cur, Stage::Time);
        d.sys.prescribe(d.cur);
        d.sys.project(d.cur, d.constraintTolerance());
        if (fresh) {
            SimTK::HandleEventsOptions ho(d.constraintTolerance());
            SimTK::HandleEventsResults hr;
            Array_<EventId> none;
            d.sys.handleEvents(d.cur, SimTK::Event::Cause::Initialization, none, ho, hr);
            if (hr.getExitStatus() == SimTK::HandleEventsResults::Failed)
                throw std::runtime_error("an initialization event handler failed: " +
                                         hr.getMessage());
            if (hr.getExitStatus() == SimTK::HandleEventsResults::ShouldTerminate) d.over = true;
            d.sys.realize(d.cur, Stage::Acceleration);
            // As Simbody's integrators do: the auto-update discrete variables
            // (Measure::Delay, Minimum, ...) take their first update values,
            // which are then computed again from them.
            d.cur.autoUpdateDiscreteVariables();
            d.cur.invalidateAllCacheAtOrAbove(Stage::Instance);
        }
        // resume: the State is one a step of another method ended with; its
        // auto-update values are swapped in at the start of the next step.
        d.sys.realize(d.cur, Stage::Acceleration);
    } catch (const std::invalid_argument&) {
        throw;
    } catch (const std::exception& e) {
        throw std::invalid_argument(
            std::string("GeneralizedAlphaStepper: the initial state cannot be prepared (") +
            e.what() + ")");
    }
    d.trial = d.cur;
    d.rep = d.cur;
    d.trialInSync = d.repInSync = true;
    d.numAutoUpdate = internal::countAutoUpdateDiscreteVariables(d.cur);
    d.readInstanceInfo(d.cur);
    // The fast path needs a MultibodySystem; z derivatives (Measure::Integrate)
    // and the update values of auto-update variables are computed at
    // realize(Acceleration), so a System with either keeps full realizations.
    const bool multibody = d.ca.bind(d.sys);
    d.fast = d.wantFast && multibody && d.nz == 0 && d.numAutoUpdate == 0;
    d.matter = d.ca.getMatter();
    d.udotFast.resize(d.nu);
    if (fresh) d.fastEvals = 0;
    const int m = d.m;
    for (Eigen::VectorXd* v : {&d.a, &d.aNew, &d.fN, &d.fPrev, &d.x, &d.r, &d.dx, &d.F})
        v->setZero(m);
    d.Fw.setZero(m, m);
    d.FqN.setZero(m, d.nu);
    d.M.setZero(m, m);
    d.vU.resize(d.nu);
    d.ej.resize(d.nu);
    d.dq.resize(d.nq);
    d.cN.resize(d.nq);
    d.haveJacobian = d.jacobianFresh = d.refreshJacobian = false;
    d.jacobianAge = 0;
    d.hNewton = kInf;
    d.hFactored = -1;
    d.restartHistory();
    if (fresh) {
        d.steps = d.attempts = d.errFails = d.convFails = d.newtonIters = d.jacEvals =
            d.factorizations = 0;
        d.realizations = d.reportStates = d.projections = 0;
    }
    d.h = d.hFixed > 0 ? d.hFixed : d.hInit > 0 ? d.hInit : 1e-4;
    if (d.hMax > 0) d.h = std::min(d.h, d.hMax);
    d.initialized = true;
    if (fresh) {  // reports due at the initial time (resume: already given)
        double t0r = kInf;
        Array_<EventId> ids;
        d.sys.calcTimeOfNextScheduledReport(d.cur, t0r, ids, true);
        if (t0r <= d.cur.getTime())
            d.sys.reportEvents(d.cur, SimTK::Event::Cause::Scheduled, ids);
    }
    d.findNextScheduled();
}

GeneralizedAlphaStepper::Status GeneralizedAlphaStepper::stepTo(double tFinal) {
    Impl& d = *impl_;
    d.checkInitialized("stepTo");
    require(!std::isnan(tFinal) && tFinal >= d.cur.getTime(),
            "stepTo(" + num(tFinal) + "): the final time is before the current time " +
                num(d.cur.getTime()));
    if (d.over) return Status::Terminated;
    const bool adaptive = d.hFixed <= 0;
    int stepsHere = 0;
    while (d.cur.getTime() < tFinal) {
        if (d.stepLimit > 0 && stepsHere >= d.stepLimit) {
            d.realizeCur();
            return Status::ReachedStepLimit;
        }
        const double t0 = d.cur.getTime();
        double tStop = std::min(tFinal, d.tEv);
        if (!d.interpolate) tStop = std::min(tStop, d.tRep);
        d.startStepFromCur();
        if (d.refreshJacobian || !d.haveJacobian) d.computeJacobian();
        d.computeNdotU();
        double hWant = d.hFixed > 0 ? d.hFixed : d.h;
        if (d.hMax > 0) hWant = std::min(hWant, d.hMax);
        for (;;) {
            double hs = hWant;
            bool hitsStop = false;
            const double rem = tStop - t0;
            if (hs >= rem * (1 - 1e-9)) {
                hs = rem;
                hitsStop = true;
            } else if (adaptive && hs > 0.5 * rem) {
                hs = 0.5 * rem;  // two near-equal steps rather than one and a sliver
            }
            const double t1 = hitsStop ? tStop : t0 + hs;
            ++d.attempts;
            int its = 0;
            const Impl::Attempt res = d.attempt(hs, t1, its);
            double err = 0;
            bool ok = res == Impl::Attempt::Converged;
            if (!ok) {
                ++d.convFails;
                // An old Jacobian is refreshed; with a recent one the step is
                // too long for the iteration to contract: halve it and keep
                // later steps below it for a while.
                if (!d.jacobianFresh && d.jacobianAge >= kJacobianRefreshAge) {
                    d.computeJacobian();
                    continue;
                }
                hWant = 0.5 * hs;
                d.hNewton = hWant;
            } else {
                err = adaptive ? d.errorNorm(hs) : 0;
                if (err > 1) {
                    ++d.errFails;
                    ok = false;
                    hWant = hs * std::max(0.2, 0.9 * std::cbrt(1 / err));
                } else if (!d.project(d.trial, !d.fast)) {
                    ++d.convFails;
                    ok = false;
                    hWant = 0.5 * hs;
                } else if (d.fast && d.trial.getSystemStage() < Stage::Dynamics) {
                    d.evaluate();  // the projection moved the state: its u̇
                }
            }
            if (!ok) {
                if (hWant < d.hMin || hWant <= 0)
                    throw std::runtime_error(
                        "GeneralizedAlphaStepper: a step failed at t = " + num(t0) +
                        " with the step size " + num(hs) + " s at the minimum " + num(d.hMin) +
                        " s (" +
                        (res == Impl::Attempt::Converged ? "error test or projection"
                                                         : "Newton did not converge") +
                        ")");
                continue;
            }
            // Accept.
            if (its > 3) d.refreshJacobian = true;
            d.fPrev = d.fN;
            if (d.trial.getSystemStage() >= Stage::Acceleration)
                d.readDerivatives(d.trial, d.fN);
            else
                d.fN = d.F;  // the fast path's u̇ of the accepted state
            d.a = d.aNew;
            d.hPrev = hs;
            d.havePrev = true;
            d.jacobianFresh = false;
            ++d.jacobianAge;
            std::swap(d.cur, d.trial);
            ++d.steps;
            ++stepsHere;
            if (adaptive) {
                double grow =
                    err > 0 ? std::min(2.0, std::max(0.2, 0.9 * std::cbrt(1 / err))) : 2.0;
                if (grow >= 1 && grow < 1.2) grow = 1;  // keep h (and the factorization) steady
                const double hNew = hs * grow;
                d.h = hs < hWant ? std::max(hNew, hWant) : hNew;  // a stop shortened the step
                d.hNewton *= kNewtonLimitGrowth;                  // probe longer steps again slowly
                d.h = std::min(d.h, d.hNewton);
            }
            break;
        }
        const double t1 = d.cur.getTime();
        if (d.tEv <= t1) {
            if (!d.handleScheduledEvents()) {
                d.over = true;
                d.reportWithin(t0, t1);
                d.realizeCur();
                return Status::Terminated;
            }
        }
        d.reportWithin(t0, t1);
        d.tEv = kInf;
        d.evIds.clear();
        d.sys.calcTimeOfNextScheduledEvent(d.cur, d.tEv, d.evIds, false);
    }
    d.realizeCur();
    return Status::ReachedFinalTime;
}

const State& GeneralizedAlphaStepper::getState() const {
    impl_->checkInitialized("getState");
    return impl_->cur;
}
double GeneralizedAlphaStepper::getTime() const {
    impl_->checkInitialized("getTime");
    return impl_->cur.getTime();
}
double GeneralizedAlphaStepper::getPredictedNextStepSize() const {
    return impl_->hFixed > 0 ? impl_->hFixed : impl_->h;
}
bool GeneralizedAlphaStepper::isSimulationOver() const {
    return impl_->over;
}
long GeneralizedAlphaStepper::getNumStepsTaken() const {
    return impl_->steps;
}
long GeneralizedAlphaStepper::getNumStepsAttempted() const {
    return impl_->attempts;
}
long GeneralizedAlphaStepper::getNumErrorTestFailures() const {
    return impl_->errFails;
}
long GeneralizedAlphaStepper::getNumConvergenceFailures() const {
    return impl_->convFails;
}
long GeneralizedAlphaStepper::getNumNewtonIterations() const {
    return impl_->newtonIters;
}
long GeneralizedAlphaStepper::getNumJacobianEvaluations() const {
    return impl_->jacEvals;
}
long GeneralizedAlphaStepper::getNumFactorizations() const {
    return impl_->factorizations;
}
long GeneralizedAlphaStepper::getNumRealizations() const {
    return impl_->realizations;
}
long GeneralizedAlphaStepper::getNumInterpolatedReports() const {
    return impl_->reportStates;
}
long GeneralizedAlphaStepper::getNumProjections() const {
    return impl_->projections;
}
long GeneralizedAlphaStepper::getNumFastEvaluations() const {
    return impl_->fastEvals;
}
long GeneralizedAlphaStepper::getNumConstraintFactorizations() const {
    return impl_->ca.getNumFactorizations();
}
bool GeneralizedAlphaStepper::isUsingFastAccelerations() const {
    return impl_->fast;
}

double GeneralizedAlphaStepper::measureStiffness() {
    Impl& d = *impl_;
    d.checkInitialized("measureStiffness");
    if (!d.haveJacobian) {
        d.startStepFromCur();
        d.computeJacobian();
    }
    return estimateLargestEigenvalueMagnitude();
}

double GeneralizedAlphaStepper::estimateLargestEigenvalueMagnitude() const {
    const Impl& d = *impl_;
    if (!d.initialized || !d.haveJacobian) return 0;
    // The linearized first-order dynamics about the Jacobian's state, in
    // (δq̂, δu, δz) with δq = N δq̂: d/dt δq̂ = δu, d/dt (δu, δz) = FqN δq̂ +
    // Fw (δu, δz).
    const int nu = d.nu, m = d.m, n = nu + m;
    if (n == 0) return 0;
    if (!d.Fw.allFinite() || !d.FqN.allFinite()) return kInf;
    constexpr int kDenseLimit = 400;
    if (n <= kDenseLimit) {  // every eigenvalue (a few ms at the limit)
        Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
        J.block(0, nu, nu, nu).setIdentity();
        J.block(nu, 0, m, nu) = d.FqN;
        J.block(nu, nu, m, m) = d.Fw;
        const Eigen::EigenSolver<Eigen::MatrixXd> es(J, false);
        if (es.info() == Eigen::Success) return es.eigenvalues().cwiseAbs().maxCoeff();
    }
    // Power iteration: the geometric mean of the growth per application over
    // an even window gives |λ|max also for a complex pair (an oscillating
    // mode), whose norms alternate from one application to the next; it
    // converges as the ratio of the two largest |λ| and so may come out
    // somewhat low.
    Eigen::VectorXd x(n), y(n);
    for (int i = 0; i < n; ++i) x[i] = 1.0 + 0.37 * std::sin(1.7 * i + 0.3);  // no special direction
    x /= x.norm();
    constexpr int kIterations = 200, kWindow = 100;
    double logGrowth = 0;
    for (int k = 0; k < kIterations; ++k) {
        y.head(nu) = x.segment(nu, nu);
        y.tail(m).noalias() = d.FqN * x.head(nu);
        y.tail(m).noalias() += d.Fw * x.tail(m);
        const double g = y.norm();
        if (!(g > 0)) return 0;
        if (k >= kIterations - kWindow) logGrowth += std::log(g);
        x = y / g;
    }
    return std::exp(logGrowth / kWindow);
}

}  // namespace flexfold
