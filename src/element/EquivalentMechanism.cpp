#include "flexfold/element/EquivalentMechanism.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace flexfold {

namespace {
std::string str(double v) {
    std::ostringstream os;
    os.precision(6);
    os << v;
    return os.str();
}
}  // namespace

EquivalentMechanism EquivalentMechanism::build(const ModalData& data,
                                               const std::vector<double>& dampingRatio,
                                               bool withForeshortening) {
    const int n = data.numModes;
    if (n < 1)
        throw std::invalid_argument("EquivalentMechanism: number of modes is " + std::to_string(n) +
                                    "; at least 1 is required");
    if (data.Mff.rows() != n || data.K.rows() != n || data.a.size() != n)
        throw std::invalid_argument("EquivalentMechanism: modal data sizes are inconsistent");
    if (!(dampingRatio.empty() || int(dampingRatio.size()) == 1 || int(dampingRatio.size()) == n))
        throw std::invalid_argument("EquivalentMechanism: " + std::to_string(dampingRatio.size()) +
                                    " damping ratios given; expected 0, 1 or " + std::to_string(n));
    for (double z : dampingRatio)
        if (!(z >= 0 && z < 10))
            throw std::invalid_argument("EquivalentMechanism: damping ratio " + str(z) +
                                        " is outside the allowed range [0, 10)");

    EquivalentMechanism m;
    m.numCarriers = n;

    Eigen::LLT<Eigen::MatrixXd> llt(data.Mff);
    if (llt.info() != Eigen::Success)
        throw std::invalid_argument(
            "EquivalentMechanism: the modal mass matrix is not positive definite");
    const Eigen::MatrixXd R = llt.matrixU();
    const auto Rt = R.transpose().triangularView<Eigen::Lower>();
    const Eigen::VectorXd ahat = Rt.solve(data.a);
    const double anorm = ahat.norm();
    if (!(anorm > 1e-14 * std::sqrt(data.mass_kg)))
        throw std::invalid_argument(
            "EquivalentMechanism: the modes have no net mass participation "
            "(a = 0); include the first bending mode");

    // Householder reflection Q with Q ahat = (|ahat|/sqrt n)(1,...,1).
    const Eigen::VectorXd target = Eigen::VectorXd::Constant(n, anorm / std::sqrt(double(n)));
    const Eigen::VectorXd v = ahat - target;
    Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
    if (v.norm() > 1e-14 * anorm) Q -= 2.0 * v * v.transpose() / v.squaredNorm();

    m.carrierMass_kg = anorm * anorm / n;
    const double sm = std::sqrt(m.carrierMass_kg);
    const Eigen::VectorXd px = Q * Rt.solve(data.b) / sm;
    const Eigen::VectorXd py = Q * Rt.solve(data.c) / sm;
    m.carrierPosition_m.resize(n);
    for (int k = 0; k < n; ++k) m.carrierPosition_m[k] = Eigen::Vector2d(px[k], py[k]);
    m.S = Q * R / sm;
    m.Sinv = m.S.inverse();

    // Remainder lamina.
    m.remainderMass_kg = data.mass_kg - n * m.carrierMass_kg;
    m.remainderFirstMoment = data.firstMoment;
    m.remainderSecondMoment = data.secondMoment;
    for (int k = 0; k < n; ++k) {
        const Eigen::Vector2d& p = m.carrierPosition_m[k];
        m.remainderFirstMoment -= m.carrierMass_kg * p;
        m.remainderSecondMoment -= m.carrierMass_kg * p * p.transpose();
    }
    if (!(m.remainderMass_kg > 1e-9 * data.mass_kg))
        throw std::invalid_argument(
            "EquivalentMechanism: the carriers take all of the plate's mass (" +
            str(m.remainderMass_kg) + " kg left); use fewer modes");

    // Stiffness and damping in carrier coordinates.
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
    if (!dampingRatio.empty()) {
        // Modal damping on the Ritz modes of (K, Mff): with Φ the
        // Mff-normalised eigenvectors, C = Mff Φ diag(2 ζ_i ω_i) Φᵀ Mff
        // (= diag(2 ζ ω) for mass-normalised Ritz modes, the usual case).
        Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ges(data.K, data.Mff);
        if (ges.info() != Eigen::Success)
            throw std::invalid_argument(
                "EquivalentMechanism: the modal eigenproblem for damping failed");
        const Eigen::MatrixXd MPhi = data.Mff * ges.eigenvectors();
        for (int i = 0; i < n; ++i) {
            const double z = dampingRatio.size() == 1 ? dampingRatio[0] : dampingRatio[i];
            const double w = std::sqrt(std::max(0.0, ges.eigenvalues()[i]));
            C += 2 * z * w * MPhi.col(i) * MPhi.col(i).transpose();
        }
    }
    m.stiffness = m.Sinv.transpose() * data.K * m.Sinv;
    m.stiffness = 0.5 * (m.stiffness + m.stiffness.transpose()).eval();
    m.damping = m.Sinv.transpose() * C * m.Sinv;

    if (withForeshortening) {
        // Only three carriers (the non-collinear triple spanning the largest
        // triangle) move in the plane: six moment equations need six
        // unknowns, and Simbody's constraint cost grows with the number of
        // constraint equations. For each pair (i, j) and direction α,
        // A g = f with A = Pᵀ W over the chosen carriers, P = [1 px py],
        // W = μ I; minimum-norm solution g = P (Pᵀ W P)⁺ f, which also
        // serves collinear (beam-like) carriers when consistent.
        std::vector<int>& J = m.inPlaneCarriers;
        if (n <= 3) {
            for (int k = 0; k < n; ++k) J.push_back(k);
        } else {
            double best = -1;
            int bi = 0, bj = 1, bk = 2;
            for (int i = 0; i < n; ++i)
                for (int j = i + 1; j < n; ++j)
                    for (int k = j + 1; k < n; ++k) {
                        const double area = std::abs((px[j] - px[i]) * (py[k] - py[i]) -
                                                     (px[k] - px[i]) * (py[j] - py[i]));
                        if (area > best * (1 + 1e-12)) {
                            best = area;
                            bi = i;
                            bj = j;
                            bk = k;
                        }
                    }
            J = {bi, bj, bk};
        }
        const int nj = int(J.size());
        Eigen::MatrixXd P(nj, 3);
        for (int r = 0; r < nj; ++r) P.row(r) << 1.0, px[J[r]], py[J[r]];
        const Eigen::Matrix3d PtWP = m.carrierMass_kg * P.transpose() * P;
        Eigen::JacobiSVD<Eigen::Matrix3d> svd(PtWP, Eigen::ComputeFullU | Eigen::ComputeFullV);
        const Eigen::Vector3d sv = svd.singularValues();
        Eigen::Matrix3d pinv = Eigen::Matrix3d::Zero();
        for (int i = 0; i < 3; ++i)
            if (sv[i] > 1e-10 * sv[0])
                pinv += svd.matrixV().col(i) * svd.matrixU().col(i).transpose() / sv[i];
        const Eigen::MatrixXd solveMap = P * pinv;  // nj×3
        m.Dx.assign(nj, Eigen::MatrixXd::Zero(n, n));
        m.Dy.assign(nj, Eigen::MatrixXd::Zero(n, n));
        double scale = 0;
        for (int k = 0; k < 6; ++k) scale = std::max(scale, data.F[k].cwiseAbs().maxCoeff());
        double residual = 0;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const Eigen::Vector3d fx(data.F[0](i, j), data.F[2](i, j), data.F[4](i, j));
                const Eigen::Vector3d fy(data.F[1](i, j), data.F[3](i, j), data.F[5](i, j));
                const Eigen::VectorXd gx = solveMap * fx, gy = solveMap * fy;
                for (int r = 0; r < nj; ++r) {
                    m.Dx[r](i, j) = gx[r];
                    m.Dy[r](i, j) = gy[r];
                }
                const Eigen::Vector3d rx = m.carrierMass_kg * P.transpose() * gx - fx;
                const Eigen::Vector3d ry = m.carrierMass_kg * P.transpose() * gy - fy;
                residual = std::max(residual,
                                    std::max(rx.cwiseAbs().maxCoeff(), ry.cwiseAbs().maxCoeff()));
            }
        m.foreshorteningResidual = scale > 0 ? residual / scale : 0;
        if (m.foreshorteningResidual > 1e-7)
            throw std::invalid_argument("EquivalentMechanism: with " + std::to_string(n) +
                                        " modes the carriers cannot reproduce the foreshortening "
                                        "moments (relative residual " +
                                        str(m.foreshorteningResidual) +
                                        "); the nonlinear fidelity needs at least 3 modes whose "
                                        "carriers are not collinear");
        m.Gx.resize(nj);
        m.Gy.resize(nj);
        for (int r = 0; r < nj; ++r) {
            m.Gx[r] = m.Sinv.transpose() * m.Dx[r] * m.Sinv;
            m.Gy[r] = m.Sinv.transpose() * m.Dy[r] * m.Sinv;
            m.Gx[r] = 0.5 * (m.Gx[r] + m.Gx[r].transpose()).eval();
            m.Gy[r] = 0.5 * (m.Gy[r] + m.Gy[r].transpose()).eval();
        }
    }
    return m;
}

}  // namespace flexfold
