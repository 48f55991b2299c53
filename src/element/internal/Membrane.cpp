#include "element/internal/Membrane.h"

#include "element/internal/Quadrature.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace flexfold {
namespace internal {

namespace {

constexpr int kMaxIn1D = 32;  // in-plane functions per direction (PlateModelOptions' limit)

/** The 1-D in-plane functions and their first derivatives. */
struct InPlane1D {
    double f[kMaxIn1D], d[kMaxIn1D];
};

/** √(2a+3) s P_a^(0,2)(2s−1): orthonormal on [0, 1], zero at s = 0. */
void evalSpan(int count, double s, InPlane1D& v) {
    double p[kMaxIn1D], dp[kMaxIn1D];
    evalJacobi(count, 0.0, 2.0, 2.0 * s - 1.0, p, dp, nullptr);
    for (int a = 0; a < count; ++a) {
        const double nrm = std::sqrt(2.0 * a + 3.0);
        v.f[a] = nrm * s * p[a];
        v.d[a] = nrm * (p[a] + 2.0 * s * dp[a]);
    }
}

/** √(2b+1) P_b(2t−1): orthonormal on [0, 1]. */
void evalChord(int count, double t, InPlane1D& v) {
    double p[kMaxIn1D], dp[kMaxIn1D];
    evalLegendre(count, 2.0 * t - 1.0, p, dp, nullptr);
    for (int b = 0; b < count; ++b) {
        const double nrm = std::sqrt(2.0 * b + 1.0);
        v.f[b] = nrm * p[b];
        v.d[b] = 2.0 * nrm * dp[b];
    }
}

/** ζ_p = c_p η_i η_j for the pairs of the first n modes. */
void pairProducts(int n, const double* eta, double* zeta) {
    for (int j = 0; j < n; ++j)
        for (int i = 0; i <= j; ++i) zeta[pairIndex(i, j)] = (i == j ? 1.0 : 2.0) * eta[i] * eta[j];
}

void checkModes(const char* who, int n) {
    if (n < 0 || n > kMaxMembraneModes)
        throw std::invalid_argument(
            std::string("membrane quartic ") + who + ": n = " + std::to_string(n) +
            " is out of range; allowed: 0.." + std::to_string(kMaxMembraneModes));
}

}  // namespace

MembraneSolution solveMembrane(const MembraneGeometry& g, double Eh, double nu, double m, int nsu,
                               int ncu, const MembraneSamples& smp) {
    if (nsu < 1 || nsu > kMaxIn1D || ncu < 1 || ncu > kMaxIn1D)
        throw std::invalid_argument("solveMembrane: in-plane function counts (" +
                                    std::to_string(nsu) + ", " + std::to_string(ncu) +
                                    ") out of range; allowed: 1.." + std::to_string(kMaxIn1D));
    const int Q = static_cast<int>(smp.s.size());
    const int n = static_cast<int>(smp.wx.cols());
    if (n > kMaxMembraneModes)
        throw std::invalid_argument("solveMembrane: " + std::to_string(n) +
                                    " modes; allowed: at most " +
                                    std::to_string(kMaxMembraneModes));
    const int n1 = nsu * ncu, nIn = 2 * n1, np = numPairs(n);
    MembraneSolution sol;
    sol.numModes = n;
    sol.nsu = nsu;
    sol.ncu = ncu;
    sol.geometry = g;

    // Energy density εᵀAε = |L ε|², rows (ε_xx + ν ε_yy, √(1−ν²) ε_yy, √((1−ν)/2) γ),
    // times E h/(1−ν²): every strain is stored as its three scaled rows.
    const double lc = std::sqrt(1.0 - nu * nu), lg = std::sqrt(0.5 * (1.0 - nu));
    const double A0 = Eh / (1.0 - nu * nu);
    Eigen::MatrixXd B(3 * Q, nIn), E(3 * Q, np);
    Eigen::MatrixXd L = Eigen::MatrixXd::Zero(nIn, 6);  // load functionals of the forms
    const double ia = 1.0 / g.span, dc = g.tanTE - g.tanLE;
    for (int k = 0; k < Q; ++k) {
        const double s = smp.s[k], t = smp.t[k], x = s * g.span, c = g.chord(x);
        const double y = g.tanLE * x + t * c;
        const double tx = -(g.tanLE + t * dc) / c, ty = 1.0 / c;
        const double sc = std::sqrt(A0 * smp.dA[k]);
        InPlane1D S, T;
        evalSpan(nsu, s, S);
        evalChord(ncu, t, T);
        const int r = 3 * k;
        for (int a = 0; a < nsu; ++a)
            for (int b = 0; b < ncu; ++b) {
                const int col = a * ncu + b;
                const double psi = S.f[a] * T.f[b];
                const double px = S.d[a] * T.f[b] * ia + S.f[a] * T.d[b] * tx;
                const double py = S.f[a] * T.d[b] * ty;
                // x component: ε_xx = ψ,x, γ = ψ,y; y component: ε_yy = ψ,y, γ = ψ,x.
                B(r, col) = sc * px;
                B(r + 1, col) = 0.0;
                B(r + 2, col) = sc * lg * py;
                B(r, n1 + col) = sc * nu * py;
                B(r + 1, n1 + col) = sc * lc * py;
                B(r + 2, n1 + col) = sc * lg * px;
                const double wm = m * smp.dA[k] * psi;
                L(col, 0) += wm;
                L(n1 + col, 1) += wm;
                L(col, 2) += wm * x;
                L(n1 + col, 3) += wm * x;
                L(col, 4) += wm * y;
                L(n1 + col, 5) += wm * y;
            }
        // Initial strain of pair (i, j): ½ sym(∇φ_i ⊗ ∇φ_j).
        for (int j = 0; j < n; ++j) {
            const double wxj = smp.wx(k, j), wyj = smp.wy(k, j);
            for (int i = 0; i <= j; ++i) {
                const double wxi = smp.wx(k, i), wyi = smp.wy(k, i);
                const double exx = 0.5 * wxi * wxj, eyy = 0.5 * wyi * wyj;
                const double gxy = 0.5 * (wxi * wyj + wyi * wxj);
                const int p = pairIndex(i, j);
                E(r, p) = sc * (exx + nu * eyy);
                E(r + 1, p) = sc * lc * eyy;
                E(r + 2, p) = sc * lg * gxy;
            }
        }
    }
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nIn, nIn);
    K.selfadjointView<Eigen::Lower>().rankUpdate(B.transpose());
    Eigen::LLT<Eigen::MatrixXd> llt(K.selfadjointView<Eigen::Lower>());
    if (llt.info() != Eigen::Success)
        throw std::runtime_error("solveMembrane: the in-plane stiffness (" + std::to_string(nIn) +
                                 " functions) is not positive definite; use fewer in-plane "
                                 "functions or more quadrature points");
    // One right-hand side per pair: K C = −Bᵀ E0.
    sol.coefficients = -(B.transpose() * E);
    llt.solveInPlace(sol.coefficients);
    // Total strain of each pair problem, then W = ∫ eᵀ A e (accurate even when
    // the pair is nearly developable and W ≪ ∫ e0ᵀ A e0).
    E.noalias() += B * sol.coefficients;
    sol.W = Eigen::MatrixXd::Zero(np, np);
    sol.W.selfadjointView<Eigen::Lower>().rankUpdate(E.transpose());
    sol.W = sol.W.selfadjointView<Eigen::Lower>();
    const Eigen::MatrixXd Fp = sol.coefficients.transpose() * L;  // np × 6
    for (int f = 0; f < 6; ++f) {
        sol.F[f].resize(n, n);
        for (int j = 0; j < n; ++j)
            for (int i = 0; i <= j; ++i) sol.F[f](i, j) = sol.F[f](j, i) = Fp(pairIndex(i, j), f);
    }
    return sol;
}

void evalPairDisplacements(const MembraneSolution& sol, int n, double s, double t, double* ux,
                           double* uy) {
    InPlane1D S, T;
    evalSpan(sol.nsu, s, S);
    evalChord(sol.ncu, t, T);
    const int n1 = sol.nsu * sol.ncu, np = numPairs(n);
    double psi[kMaxIn1D * kMaxIn1D];
    for (int a = 0; a < sol.nsu; ++a)
        for (int b = 0; b < sol.ncu; ++b) psi[a * sol.ncu + b] = S.f[a] * T.f[b];
    const Eigen::Map<const Eigen::VectorXd> P(psi, n1);
    for (int p = 0; p < np; ++p) {
        const double* c = sol.coefficients.col(p).data();
        ux[p] = Eigen::Map<const Eigen::VectorXd>(c, n1).dot(P);
        uy[p] = Eigen::Map<const Eigen::VectorXd>(c + n1, n1).dot(P);
    }
}

double calcMembraneEnergy(const double* W, int ldW, int n, const double* eta) {
    checkModes("energy", n);
    double zeta[numPairs(kMaxMembraneModes)];
    pairProducts(n, eta, zeta);
    const int np = numPairs(n);
    double v = 0;
    for (int q = 0; q < np; ++q) {
        const double* Wq = W + size_t(q) * ldW;
        double y = 0;
        for (int p = 0; p < np; ++p) y += Wq[p] * zeta[p];
        v += zeta[q] * y;
    }
    return 0.5 * v;
}

double addMembraneForce(const double* W, int ldW, int n, const double* eta, double* force) {
    checkModes("force", n);
    double zeta[numPairs(kMaxMembraneModes)], y[numPairs(kMaxMembraneModes)];
    pairProducts(n, eta, zeta);
    const int np = numPairs(n);
    double v = 0;
    for (int q = 0; q < np; ++q) {
        const double* Wq = W + size_t(q) * ldW;  // column q = row q (symmetric)
        double acc = 0;
        for (int p = 0; p < np; ++p) acc += Wq[p] * zeta[p];
        y[q] = acc;
        v += zeta[q] * acc;
    }
    // ∂V4/∂η_m = Σ_p y_p ∂ζ_p/∂η_m = 2 Σ_j y_{p(m,j)} η_j.
    for (int mIdx = 0; mIdx < n; ++mIdx) {
        double g = 0;
        for (int j = 0; j < n; ++j) g += y[pairIndex(mIdx, j)] * eta[j];
        force[mIdx] -= 2.0 * g;
    }
    return 0.5 * v;
}

void calcMembraneHessian(const double* W, int ldW, int n, const double* eta, double* H) {
    checkModes("Hessian", n);
    const int np = numPairs(n);
    std::vector<double> zeta(np), y(np, 0.0), WJ(size_t(np) * n, 0.0);
    pairProducts(n, eta, zeta.data());
    for (int q = 0; q < np; ++q) {
        const double* Wq = W + size_t(q) * ldW;
        for (int p = 0; p < np; ++p) y[q] += Wq[p] * zeta[p];
        // (W J)_{q,l} = 2 Σ_k W_{q,p(l,k)} η_k.
        for (int l = 0; l < n; ++l) {
            double acc = 0;
            for (int k = 0; k < n; ++k) acc += Wq[pairIndex(l, k)] * eta[k];
            WJ[size_t(l) * np + q] = 2.0 * acc;
        }
    }
    // H = Jᵀ W J + 2 Y with (Jᵀ X)_{m,l} = 2 Σ_j η_j X_{p(m,j),l}, Y_{mj} = y_{p(m,j)}.
    for (int l = 0; l < n; ++l)
        for (int mIdx = 0; mIdx < n; ++mIdx) {
            double acc = 0;
            for (int j = 0; j < n; ++j) acc += eta[j] * WJ[size_t(l) * np + pairIndex(mIdx, j)];
            H[size_t(l) * n + mIdx] = 2.0 * acc + 2.0 * y[pairIndex(mIdx, l)];
        }
}

}  // namespace internal
}  // namespace flexfold
