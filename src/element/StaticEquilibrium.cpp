#include "flexfold/element/StaticEquilibrium.h"

#include <Eigen/Dense>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexfold {

using namespace SimTK;

namespace {

std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return b;
}

void requireIn(const char* name, double v, double lo, bool loOpen, double hi, const char* range) {
    const bool ok = std::isfinite(v) && (loOpen ? v > lo : v >= lo) && v <= hi;
    if (!ok)
        throw std::invalid_argument(std::string("StaticSolveOptions: ") + name + " = " + num(v) +
                                    " is outside the allowed range " + range);
}

double maxAbs(const Eigen::VectorXd& v) {
    return v.size() ? v.cwiseAbs().maxCoeff() : 0.0;
}

// The constrained accelerations at rest of the free mobilities and what goes
// with them, for one configuration.
struct Residual {
    Eigen::VectorXd udot;   // u̇_f at rest
    Eigen::VectorXd force;  // f_f − G_fᵀ λ
    double constraintError = 0;
};

class Evaluator {
public:
    Evaluator(const MultibodySystem& system, const State& s)
        : system_(system), matter_(system.getMatterSubsystem()) {
        for (UIndex u : matter_.getFreeUIndex(s)) freeU_.push_back(int(u));
    }
    int numFree() const { return int(freeU_.size()); }
    const std::vector<int>& freeU() const { return freeU_; }

    /** u = 0, realize(Dynamics), u̇_f = M_ff⁻¹ (f_f − G_fᵀ λ) with G_f u̇_f = 0. */
    Residual eval(State& s) {
        ++count;
        s.updU() = 0;
        system_.realize(s, Stage::Dynamics);
        const int nf = numFree();
        Residual r;
        r.constraintError = s.getNQErr() ? max(abs(s.getQErr())) : 0.0;
        Vector gJ;
        matter_.multiplyBySystemJacobianTranspose(s, system_.getRigidBodyForces(s, Stage::Dynamics),
                                                  gJ);
        const Vector& fm = system_.getMobilityForces(s, Stage::Dynamics);
        Matrix M, G;
        matter_.calcM(s, M);
        matter_.calcG(s, G);
        const int m = G.nrow();
        Eigen::VectorXd g(nf);
        Eigen::MatrixXd Mf(nf, nf), Gf(m, nf);
        for (int i = 0; i < nf; ++i) {
            const int ui = freeU_[size_t(i)];
            g[i] = gJ[ui] + fm[ui];
            for (int j = 0; j < nf; ++j) Mf(i, j) = M(ui, freeU_[size_t(j)]);
            for (int k = 0; k < m; ++k) Gf(k, i) = G(k, ui);
        }
        if (!g.allFinite() || !Mf.allFinite() || !Gf.allFinite())
            throw std::runtime_error(
                "solveStaticEquilibrium: the forces, mass matrix or constraint Jacobian at rest are "
                "not finite");
        const Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (Mf + Mf.transpose()));
        if (llt.info() != Eigen::Success)
            throw std::runtime_error(
                "solveStaticEquilibrium: the mass matrix of the free mobilities is not positive "
                "definite (a massless chain?); the accelerations at rest are undefined");
        r.udot = llt.solve(g);
        r.force = g;
        if (m > 0) {
            const Eigen::MatrixXd Y = llt.solve(Gf.transpose());  // M⁻¹ Gᵀ
            const Eigen::MatrixXd A = Gf * Y;
            // Redundant constraints make A singular: the minimum-norm λ.
            const Eigen::VectorXd lambda =
                Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(A).solve(Gf * r.udot);
            r.udot -= Y * lambda;
            r.force -= Gf.transpose() * lambda;
        }
        return r;
    }

    /** Holonomic constraint rows P restricted to the free mobilities (state at Position). */
    Eigen::MatrixXd freeP(const State& s) const {
        Matrix P;
        matter_.calcP(s, P);
        const int nf = numFree();
        Eigen::MatrixXd Pf(P.nrow(), nf);
        for (int k = 0; k < P.nrow(); ++k)
            for (int i = 0; i < nf; ++i) Pf(k, i) = P(k, freeU_[size_t(i)]);
        return Pf;
    }

    /** δq = N δu for a change δu of the free mobilities (state at Position). */
    Vector qChange(const State& s, const Eigen::VectorXd& duFree) const {
        Vector du(s.getNU(), 0.0), dq;
        for (int i = 0; i < numFree(); ++i) du[freeU_[size_t(i)]] = duFree[i];
        matter_.multiplyByN(s, false, du, dq);
        return dq;
    }

    int count = 0;

private:
    const MultibodySystem& system_;
    const SimbodyMatterSubsystem& matter_;
    std::vector<int> freeU_;
};

// Position-level prescribed motion (or none) on every mobilizer: anything
// else has no static equilibrium with its coordinates free.
void checkMotions(const SimbodyMatterSubsystem& matter, const State& s) {
    for (MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
        const MobilizedBody& mb = matter.getMobilizedBody(b);
        if (mb.getNumU(s) == 0) continue;
        const Motion::Method q = mb.getQMotionMethod(s), u = mb.getUMotionMethod(s),
                             ud = mb.getUDotMotionMethod(s);
        const bool free = q == Motion::Free && u == Motion::Free && ud == Motion::Free;
        const bool held = q != Motion::Free && u != Motion::Free && ud != Motion::Free;
        if (!free && !held)
            throw std::invalid_argument(
                "solveStaticEquilibrium: mobilized body " + std::to_string(int(b)) +
                " has a Motion or lock at velocity or acceleration level (its q are free but its "
                "u or u̇ are prescribed); a static equilibrium holds coordinates at rest, so only "
                "position-level prescribed motion (or none) is allowed");
    }
}

void project(const MultibodySystem& system, State& s, double tol) {
    Vector noErrEst;
    ProjectResults results;
    ProjectOptions opt(tol);
    opt.setOption(ProjectOptions::UseInfinityNorm);
    opt.setOption(ProjectOptions::DontThrow);
    system.realize(s, Stage::Time);
    system.prescribeQ(s);
    system.realize(s, Stage::Position);
    system.projectQ(s, noErrEst, opt, results);
    if (results.getExitStatus() != ProjectResults::Succeeded)
        throw std::runtime_error(
            "solveStaticEquilibrium: the position constraints cannot be satisfied to " + num(tol) +
            " (Simbody's projection stopped at error " + num(results.getNormOnExit()) + ")");
}

}  // namespace

void StaticSolveOptions::validate() const {
    requireIn("accelerationTolerance", accelerationTolerance, 0, true, 1e300, "(0, inf)");
    requireIn("constraintTolerance", constraintTolerance, 0, true, 1e-3, "(0, 1e-3]");
    if (maxIterations < 1)
        throw std::invalid_argument("StaticSolveOptions: maxIterations = " +
                                    std::to_string(maxIterations) + " must be at least 1");
    requireIn("finiteDifferenceStep", finiteDifferenceStep, 0, true, 1e-2, "(0, 1e-2]");
    requireIn("maxStep", maxStep, 0, true, 1e300, "(0, inf)");
}

StaticSolveResult solveStaticEquilibrium(const MultibodySystem& system, State& state,
                                         const StaticSolveOptions& options) {
    const auto t0 = std::chrono::steady_clock::now();
    options.validate();
    if (!system.systemTopologyHasBeenRealized() || state.getSystemStage() < Stage::Model)
        throw std::invalid_argument(
            "solveStaticEquilibrium: the state is not realized to Model stage (call "
            "realizeTopology() and realizeModel() on the System and use its state)");
    for (int i = 0; i < state.getNQ(); ++i)
        if (!std::isfinite(state.getQ()[i]))
            throw std::invalid_argument("solveStaticEquilibrium: q[" + std::to_string(i) +
                                        "] is not finite");
    State s = state;  // the caller's state changes only on success
    system.realize(s, Stage::Instance);
    const SimbodyMatterSubsystem& matter = system.getMatterSubsystem();
    checkMotions(matter, s);

    StaticSolveResult out;
    Evaluator ev(system, s);
    const int nf = ev.numFree();
    out.numFreeCoordinates = nf;
    const double tol = options.accelerationTolerance;

    project(system, s, options.constraintTolerance);
    Residual r = ev.eval(s);
    out.initialResidualNorm = maxAbs(r.udot);
    out.numConstraintEquations = int(ev.freeP(s).rows());
    const double h = options.finiteDifferenceStep;
    while (!(maxAbs(r.udot) <= tol)) {
        if (!r.udot.allFinite())
            throw std::runtime_error("solveStaticEquilibrium: the accelerations at rest are not "
                                     "finite at iteration " +
                                     std::to_string(out.iterations));
        if (out.iterations == options.maxIterations)
            throw std::runtime_error(
                "solveStaticEquilibrium: no convergence in " + std::to_string(out.iterations) +
                " iterations: max |u̇| at rest = " + num(maxAbs(r.udot)) + " (tolerance " +
                num(tol) + ", started at " + num(out.initialResidualNorm) + ")");
        ++out.iterations;
        // Tangent space of the position constraints: δu = Z δy.
        system.realize(s, Stage::Position);
        const Eigen::MatrixXd Pf = ev.freeP(s);
        Eigen::MatrixXd Z;
        if (Pf.rows() == 0) {
            Z = Eigen::MatrixXd::Identity(nf, nf);
        } else {
            const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Pf, Eigen::ComputeFullV);
            const Eigen::VectorXd& sv = svd.singularValues();
            int rank = 0;
            for (int i = 0; i < sv.size(); ++i)
                if (sv[i] > 1e-10 * sv[0]) ++rank;
            Z = svd.matrixV().rightCols(nf - rank);
        }
        const int k = int(Z.cols());
        if (k == 0)
            throw std::runtime_error(
                "solveStaticEquilibrium: the constraints leave no free motion, yet the "
                "accelerations at rest are " +
                num(maxAbs(r.udot)));
        // Jacobian ∂u̇_f/∂y by central differences (constraints not projected:
        // their error is O(h²) along a tangent).
        const Vector q0 = s.getQ();
        Eigen::MatrixXd J(nf, k);
        for (int j = 0; j < k; ++j) {
            const Vector dq = ev.qChange(s, Z.col(j) * h);
            State sp = s, sm = s;
            sp.updQ() = q0 + dq;
            sm.updQ() = q0 - dq;
            const Residual rp = ev.eval(sp), rm = ev.eval(sm);
            J.col(j) = (rp.udot - rm.udot) / (2 * h);
        }
        // Truncated-SVD least squares: it never makes the linearised residual
        // longer (a column-pivoted QR truncation can), and leaves a neutral
        // direction (σ ≈ 0) alone.
        const Eigen::JacobiSVD<Eigen::MatrixXd> svdJ(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
        const Eigen::VectorXd& sj = svdJ.singularValues();
        const Eigen::VectorXd c = svdJ.matrixU().transpose() * (-r.udot);
        Eigen::VectorXd y = Eigen::VectorXd::Zero(k);
        for (int i = 0; i < sj.size(); ++i)
            if (sj[i] > 1e-10 * sj[0]) y += svdJ.matrixV().col(i) * (c[i] / sj[i]);
        Eigen::VectorXd du = Z * y;
        if (!du.allFinite())
            throw std::runtime_error("solveStaticEquilibrium: the Newton step is not finite at "
                                     "iteration " +
                                     std::to_string(out.iterations));
        const double len = maxAbs(du);
        if (len > options.maxStep) du *= options.maxStep / len;
        // Backtracking on |u̇_f|₂ (the Newton step is a descent direction for it).
        system.realize(s, Stage::Position);
        const Vector dq = ev.qChange(s, du);
        const double merit = r.udot.norm();
        double alpha = 1;
        bool accepted = false;
        for (int halving = 0; halving < 30 && !accepted; ++halving, alpha *= 0.5) {
            State st = s;
            st.updQ() = q0 + alpha * dq;
            try {
                project(system, st, options.constraintTolerance);
            } catch (const std::runtime_error&) {
                continue;  // too long a step for the projection: shorten it
            }
            Residual rt = ev.eval(st);
            if (rt.udot.allFinite() && rt.udot.norm() <= (1 - 1e-4 * alpha) * merit) {
                s = st;
                r = rt;
                accepted = true;
            }
        }
        if (!accepted) {
            if (maxAbs(r.udot) <= tol) break;
            throw std::runtime_error(
                "solveStaticEquilibrium: the line search cannot reduce the residual at iteration " +
                std::to_string(out.iterations) + ": max |u̇| at rest = " + num(maxAbs(r.udot)) +
                " (tolerance " + num(tol) +
                "); the tolerance may be below the round-off of the forces, or the Jacobian "
                "step finiteDifferenceStep = " +
                num(h) + " too coarse");
        }
    }
    out.residualNorm = maxAbs(r.udot);
    out.forceResidualNorm = maxAbs(r.force);
    out.constraintError = r.constraintError;
    out.residualEvaluations = ev.count;
    s.updU() = 0;
    system.realize(s, Stage::Dynamics);
    out.potentialEnergy_J = system.calcPotentialEnergy(s);  // at rest
    // Leave the state consistent: free u = 0, prescribed u from the Motions.
    system.realize(s, Stage::Position);
    system.prescribeU(s);
    system.realize(s, Stage::Velocity);
    state = s;  // a State copy keeps its realization only through Instance
    system.realize(state, Stage::Velocity);
    out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

}  // namespace flexfold
