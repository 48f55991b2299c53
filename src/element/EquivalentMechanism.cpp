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

void EquivalentMechanism::checkDampingRatios(const std::vector<double>& dampingRatio, int n) {
    if (!(dampingRatio.empty() || int(dampingRatio.size()) == 1 || int(dampingRatio.size()) == n))
        throw std::invalid_argument("EquivalentMechanism: " + std::to_string(dampingRatio.size()) +
                                    " damping ratios given; expected 0, 1 or " + std::to_string(n));
    for (double z : dampingRatio)
        if (!(z >= 0 && z < 10))
            throw std::invalid_argument("EquivalentMechanism: damping ratio " + str(z) +
                                        " is outside the allowed range [0, 10)");
}

EquivalentMechanism EquivalentMechanism::build(const ModalData& data,
                                               const std::vector<double>& dampingRatio,
                                               bool withForeshortening) {
    const int n = data.numModes;
    if (n < 1)
        throw std::invalid_argument("EquivalentMechanism: number of modes is " + std::to_string(n) +
                                    "; at least 1 is required");
    if (data.Mff.rows() != n || data.K.rows() != n || data.a.size() != n)
        throw std::invalid_argument("EquivalentMechanism: modal data sizes are inconsistent");
    checkDampingRatios(dampingRatio, n);

    // The carriers move along F's z: they carry momentum along z and angular
    // momentum about F's x and y axes (a, b, c). Modes that also move mass
    // in the plane at first order (a carried body off the plane, or with
    // inertia products Ixz, Iyz) cannot be reproduced.
    if (data.ax.size() == n && data.ay.size() == n && data.hz.size() == n) {
        const double L = std::sqrt(std::max(data.secondMoment.trace(), 1e-300) / data.mass_kg);
        const double scale = std::max(data.a.cwiseAbs().maxCoeff(),
                                      std::max(data.b.cwiseAbs().maxCoeff(),
                                               data.c.cwiseAbs().maxCoeff()) / L);
        const double ax = data.ax.cwiseAbs().maxCoeff(), ay = data.ay.cwiseAbs().maxCoeff();
        const double hz = data.hz.cwiseAbs().maxCoeff();
        if (std::max(ax, ay) > 1e-12 * scale || hz > 1e-12 * scale * L)
            throw std::invalid_argument(
                "EquivalentMechanism: the modes move mass in the plate's plane at first order "
                "(largest momentum per unit modal rate along x " + str(ax) + ", along y " +
                str(ay) + " kg^1/2, angular momentum about z " + str(hz) +
                " kg^1/2 m, against " + str(scale) +
                " kg^1/2 along z): a carried body's centre is off the plate's plane or it has "
                "inertia products Ixz, Iyz, and the carriers move along the plate normal only; "
                "allowed here: carried masses with centreOffset_m[2] = 0 and Ixz = Iyz = 0 (the "
                "Ritz model and Fidelity::Rigid take any). To carry such a body in the linear or "
                "nonlinear fidelity, leave it out of carriedMasses and weld it to a "
                "PlatePointFrame at its plate point (MobilizedBody::Weld on the frame's "
                "updBody(), with the body's mass properties about the frame's origin; 6 "
                "constraint equations; docs/composing.md, \"Masses carried by the plate\")");
    }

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

    // Remainder: the plate lamina and the carried bodies less the carriers.
    const double totalMass = data.mass_kg + data.carriedMass_kg;
    m.remainderMass_kg = totalMass - n * m.carrierMass_kg;
    m.remainderFirstMoment3D = data.carriedFirstMoment;
    m.remainderFirstMoment3D.head<2>() += data.firstMoment;
    m.remainderSecondMoment3D = data.carriedSecondMoment;
    m.remainderSecondMoment3D.topLeftCorner<2, 2>() += data.secondMoment;
    for (int k = 0; k < n; ++k) {
        const Eigen::Vector2d& p = m.carrierPosition_m[k];
        m.remainderFirstMoment3D.head<2>() -= m.carrierMass_kg * p;
        m.remainderSecondMoment3D.topLeftCorner<2, 2>() -= m.carrierMass_kg * p * p.transpose();
    }
    m.remainderFirstMoment = m.remainderFirstMoment3D.head<2>();
    m.remainderSecondMoment = m.remainderSecondMoment3D.topLeftCorner<2, 2>();
    if (!(m.remainderMass_kg > 1e-9 * totalMass))
        throw std::invalid_argument(
            "EquivalentMechanism: the carriers take all of the plate's mass (" +
            str(m.remainderMass_kg) + " kg left); use fewer modes");
    // Bessel's inequality keeps the remainder a physical body when all the
    // mass lies in the plane (the bare plate, flat carried bodies). Rotary
    // inertia about in-plane axes from a body's extent along z is reproduced
    // by carriers far out in the plane, which may take more in-plane second
    // moment than there is: then the remainder is not a rigid body.
    if (data.carriedMass_kg > 0) {
        const Eigen::Vector3d f = m.remainderFirstMoment3D;
        const Eigen::Matrix3d Ec =
            m.remainderSecondMoment3D - f * f.transpose() / m.remainderMass_kg;
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(Ec);
        const double tol = 1e-10 * std::max(Ec.trace(), data.secondMoment.trace());
        if (es.eigenvalues().minCoeff() < -tol) {
            const Eigen::Vector3d ev = es.eigenvalues();
            throw std::invalid_argument(
                "EquivalentMechanism: with these carried masses the remainder (plate and "
                "carried bodies less the " + std::to_string(n) +
                " carriers) is not a physical rigid body: its central second moments are (" +
                str(ev[0]) + ", " + str(ev[1]) + ", " + str(ev[2]) +
                ") kg m^2, and all must be >= 0 (the carriers of b, c take more in-plane second "
                "moment than the plate and bodies have, since the bodies' rotary inertia about "
                "in-plane axes, from their extent along z, is larger than their in-plane second "
                "moment allows); use fewer modes or a flatter body (Izz closer to Ixx + Iyy), "
                "or Fidelity::Rigid");
        }
    }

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
