// The rigid-segment grid model of a rectangular plate (see the header and
// docs/reference-models.md, section 2.4): RigidSegmentPlate strips side by
// side and one Force::Custom for the chordwise, Poisson and twist energy.
#include "flexfold/references/RigidSegmentGrid.h"

#include "util/Require.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace flexfold {

using namespace SimTK;

namespace {

using internal::num;
using internal::require;

// k_t,j of the header (0-based segment j; 0 for a single strip).
double twistStiffness(const RigidSegmentGridPlate& p, int nx, int ny, int j) {
    if (ny < 2) return 0;
    const double b = p.chord_m / ny, len = j + 1 < nx ? p.span_m / nx : 0.5 * p.span_m / nx;
    return 2 * (1 - p.poissonRatio) * p.flexuralRigidity_N_m * len * p.chord_m / ((ny - 1) * b * b);
}

// The coupling energy of the grid (the twist and chordwise terms of V).
class GridCoupling : public Force::Custom::Implementation {
public:
    GridCoupling(const SimbodyMatterSubsystem& matter, const RigidSegmentGridPlate& p, int nx,
                 std::vector<std::vector<MobilizedBodyIndex>> bodies)
        : matter_(matter), nx_(nx), ny_(int(bodies.size())), bodies_(std::move(bodies)) {
        const double L = p.span_m, c = p.chord_m;
        ell_ = L / nx_;
        b_ = c / ny_;
        D_ = p.flexuralRigidity_N_m;
        nu_ = p.poissonRatio;
        len_.resize(nx_);
        kt_.assign(nx_, 0.0);
        area_.assign(nx_, 0.0);
        for (int j = 0; j < nx_; ++j) {
            len_[j] = j + 1 < nx_ ? ell_ : 0.5 * ell_;
            kt_[j] = twistStiffness(p, nx_, ny_, j);
            if (ny_ >= 3) area_[j] = len_[j] * c / (ny_ - 2);
        }
        phi_.assign(size_t(ny_) * nx_, 0.0);
        beta_.assign(size_t(ny_) * nx_, 0.0);
        dVdphi_.assign(size_t(ny_) * nx_, 0.0);
        dVdbeta_.assign(size_t(ny_) * nx_, 0.0);
    }
    void calcForce(const State& s, Vector_<SpatialVec>& bodyForces, Vector_<Vec3>&,
                   Vector& mobilityForces) const override {
        evaluate(s, &bodyForces, &mobilityForces);
    }
    Real calcPotentialEnergy(const State& s) const override {
        return evaluate(s, nullptr, nullptr);
    }
    bool dependsOnlyOnPositions() const override { return true; }

private:
    const MobilizedBody& body(int i, int j) const {
        return matter_.getMobilizedBody(bodies_[i][j]);
    }
    size_t at(int i, int j) const { return size_t(i) * nx_ + j; }
    Vec3 node(const State& s, int i, int j) const {
        return body(i, j).findStationLocationInGround(s, Vec3(0.5 * len_[j], (i + 0.5) * b_, 0));
    }

    // Energy, and (when the outputs are given) its forces. Scratch storage is
    // preallocated: no allocation per call.
    Real evaluate(const State& s, Vector_<SpatialVec>* bodyForces, Vector* mobilityForces) const {
        const bool forces = bodyForces != nullptr;
        for (int i = 0; i < ny_; ++i) {
            double phi = 0;
            for (int j = 0; j < nx_; ++j) {
                beta_[at(i, j)] = body(i, j).getOneQ(s, MobilizerQIndex(0));
                phi += beta_[at(i, j)];
                phi_[at(i, j)] = phi;
            }
        }
        std::fill(dVdphi_.begin(), dVdphi_.end(), 0.0);
        std::fill(dVdbeta_.begin(), dVdbeta_.end(), 0.0);
        Real V = 0;
        // Twist: relative rotation of neighbouring strips' segments (about y).
        for (int i = 0; i + 1 < ny_; ++i)
            for (int j = 0; j < nx_; ++j) {
                const double d = phi_[at(i + 1, j)] - phi_[at(i, j)];
                V += 0.5 * kt_[j] * d * d;
                dVdphi_[at(i + 1, j)] += kt_[j] * d;
                dVdphi_[at(i, j)] -= kt_[j] * d;
            }
        // Chordwise bending and the Poisson coupling, at the interior strips.
        const double b2 = b_ * b_, b4 = b2 * b2;
        for (int i = 1; i + 1 < ny_; ++i)
            for (int j = 0; j < nx_; ++j) {
                const Vec3 pm = node(s, i - 1, j), p0 = node(s, i, j), pp = node(s, i + 1, j);
                const Vec3 n = body(i, j).getBodyRotation(s).z();
                const Vec3 delta = pp - 2 * p0 + pm;
                const double sij = dot(n, delta);
                const double betaNext = j + 1 < nx_ ? beta_[at(i, j + 1)] : 0.0;
                const double kappa = (beta_[at(i, j)] + betaNext) / (2 * ell_);
                const double DA = D_ * area_[j];
                V += DA * (0.5 * sij * sij / b4 + nu_ * kappa * sij / b2);
                if (!forces) continue;
                const double g = DA * (sij / b4 + nu_ * kappa / b2);  // ∂V/∂s
                const double gk = DA * nu_ * sij / b2 / (2 * ell_);   // ∂V/∂κ ∂κ/∂β
                dVdbeta_[at(i, j)] += gk;
                if (j + 1 < nx_) dVdbeta_[at(i, j + 1)] += gk;
                const Vec3 st(0.5 * len_[j], 0, 0);
                const Vec3 f = -g * n;
                body(i - 1, j).applyForceToBodyPoint(s, st + Vec3(0, (i - 0.5) * b_, 0), f,
                                                     *bodyForces);
                body(i + 1, j).applyForceToBodyPoint(s, st + Vec3(0, (i + 1.5) * b_, 0), f,
                                                     *bodyForces);
                body(i, j).applyForceToBodyPoint(s, st + Vec3(0, (i + 0.5) * b_, 0), -2 * f,
                                                 *bodyForces);
                body(i, j).applyBodyTorque(s, -g * cross(n, delta), *bodyForces);
            }
        if (forces) {
            // φ_ij = Σ_{k≤j} β_ik: ∂V/∂β_ik = Σ_{j≥k} ∂V/∂φ_ij.
            for (int i = 0; i < ny_; ++i) {
                double acc = 0;
                for (int j = nx_ - 1; j >= 0; --j) {
                    acc += dVdphi_[at(i, j)];
                    body(i, j).applyOneMobilityForce(s, MobilizerUIndex(0),
                                                     -(acc + dVdbeta_[at(i, j)]), *mobilityForces);
                }
            }
        }
        return V;
    }

    const SimbodyMatterSubsystem& matter_;
    int nx_, ny_;
    std::vector<std::vector<MobilizedBodyIndex>> bodies_;
    double ell_ = 0, b_ = 0, D_ = 0, nu_ = 0;
    std::vector<double> len_, kt_, area_;
    mutable std::vector<double> phi_, beta_, dVdphi_, dVdbeta_;
};

}  // namespace

// ---------------------------------------------------- RigidSegmentGridPlate ----

RigidSegmentGridPlate RigidSegmentGridPlate::fromPlateModel(const PlateModel& plate) {
    const Planform& p = plate.getPlanform();
    require(plate.getOptions().carriedMasses.empty(),
            "RigidSegmentGridPlate::fromPlateModel: the plate model carries " +
                std::to_string(plate.getOptions().carriedMasses.size()) +
                " rigid bodies (PlateModelOptions::carriedMasses), which this reference does not "
                "model; allowed: a plate without carried masses");
    require(
        p.leadingEdgeSweep_rad == 0 && p.trailingEdgeSweep_rad == 0,
        "RigidSegmentGridPlate::fromPlateModel: the planform is swept or tapered (leading edge " +
            num(p.leadingEdgeSweep_rad) + " rad, trailing edge " + num(p.trailingEdgeSweep_rad) +
            " rad); the grid model needs a rectangle (both sweeps 0)");
    RigidSegmentGridPlate g;
    g.span_m = p.span_m;
    g.chord_m = p.rootChord_m;
    g.flexuralRigidity_N_m = plate.getMaterial().flexuralRigidity();
    g.poissonRatio = plate.getMaterial().poissonRatio;
    g.arealDensity_kg_m2 = plate.getMaterial().arealDensity();
    g.validate();
    return g;
}

void RigidSegmentGridPlate::validate() const {
    for (auto [v, name] : {std::pair<double, const char*>{span_m, "span_m"},
                           {chord_m, "chord_m"},
                           {flexuralRigidity_N_m, "flexuralRigidity_N_m"},
                           {arealDensity_kg_m2, "arealDensity_kg_m2"}})
        require(std::isfinite(v) && v > 0, std::string("RigidSegmentGridPlate: ") + name + " = " +
                                               num(v) + " must be positive and finite");
    require(std::isfinite(poissonRatio) && poissonRatio > -1 && poissonRatio < 0.5,
            "RigidSegmentGridPlate: poissonRatio = " + num(poissonRatio) +
                " is outside the allowed range (-1, 0.5)");
}

// --------------------------------------------------------- RigidSegmentGrid ----

RigidSegmentGrid::RigidSegmentGrid(GeneralForceSubsystem& forces, MobilizedBody& frame,
                                   const RigidSegmentGridPlate& plate, int numSpanwise,
                                   int numChordwise)
    : plate_(plate), nx_(numSpanwise) {
    plate.validate();
    require(numSpanwise >= 1 && numSpanwise <= RigidSegmentPlate::kMaxSegments,
            "RigidSegmentGrid: numSpanwise = " + std::to_string(numSpanwise) +
                " is outside the allowed range [1, " +
                std::to_string(RigidSegmentPlate::kMaxSegments) + "]");
    require(numChordwise >= 1 && numChordwise <= kMaxChordwise,
            "RigidSegmentGrid: numChordwise = " + std::to_string(numChordwise) +
                " is outside the allowed range [1, " + std::to_string(kMaxChordwise) + "]");
    matter_ = &frame.getMatterSubsystem();
    forces_ = &forces;
    const double b = plate.chord_m / numChordwise;
    std::vector<std::vector<MobilizedBodyIndex>> bodies;
    for (int i = 0; i < numChordwise; ++i) {
        RigidSegmentBeam strip;
        strip.length_m = plate.span_m;
        strip.chord_m = b;
        strip.chordOffset_m = i * b;
        strip.bendingStiffness_N_m2 = plate.flexuralRigidity_N_m * b;
        strip.massPerLength_kg_m = plate.arealDensity_kg_m2 * b;
        strips_.push_back(std::make_unique<RigidSegmentPlate>(forces, frame, strip, numSpanwise));
        bodies.push_back(strips_.back()->getSegmentBodies());
    }
    if (numChordwise >= 2)
        coupling_ =
            Force::Custom(forces, new GridCoupling(*matter_, plate, numSpanwise, std::move(bodies)))
                .getForceIndex();
}

const RigidSegmentPlate& RigidSegmentGrid::getStrip(int i) const {
    require(i >= 0 && i < getNumChordwise(),
            "RigidSegmentGrid::getStrip: strip " + std::to_string(i) +
                " is outside the allowed range [0, " + std::to_string(getNumChordwise() - 1) + "]");
    return *strips_[i];
}

double RigidSegmentGrid::getTwistStiffness(int j) const {
    require(j >= 1 && j <= nx_, "RigidSegmentGrid::getTwistStiffness: segment " +
                                    std::to_string(j) + " is outside the allowed range [1, " +
                                    std::to_string(nx_) + "]");
    return twistStiffness(plate_, nx_, getNumChordwise(), j - 1);
}

Vec3 RigidSegmentGrid::findPointLocationInFrame(const State& state, double x, double y) const {
    const double c = plate_.chord_m, tol = 1e-9 * std::max(plate_.span_m, c);
    require(std::isfinite(y) && y >= -tol && y <= c + tol,
            "RigidSegmentGrid: the point's y = " + num(y) + " m is outside the plate [0, " +
                num(c) + "] m");
    const int ny = getNumChordwise();
    const int i = std::max(0, std::min(ny - 1, int(std::floor(y / (c / ny)))));
    const double y0 = i * c / ny;
    return strips_[i]->findPointLocationInFrame(state, x, std::max(y0, std::min(y0 + c / ny, y)));
}

double RigidSegmentGrid::calcDeflection(const State& state, double x, double y) const {
    return findPointLocationInFrame(state, x, y)[2];
}

double RigidSegmentGrid::calcStrainEnergy(const State& state) const {
    double V = 0;
    for (const auto& s : strips_) V += s->calcStrainEnergy(state);
    if (coupling_.isValid())
        V += forces_->getForce(coupling_).calcPotentialEnergyContribution(state);
    return V;
}

std::vector<double> RigidSegmentGrid::calcClampedFrequencies_rad_s(const State& state0) const {
    for (const auto& s : strips_)
        for (double b : s->getJointAngles(state0))
            require(b == 0,
                    "RigidSegmentGrid::calcClampedFrequencies_rad_s: the joint angles must be zero "
                    "(the grid is linearised about the flat plate)");
    const MultibodySystem& system = forces_->getMultibodySystem();
    State s = state0;
    system.realize(s, Stage::Position);
    std::vector<int> u;
    std::vector<const MobilizedBody*> mb;
    for (const auto& st : strips_)
        for (MobilizedBodyIndex bi : st->getSegmentBodies()) {
            mb.push_back(&matter_->getMobilizedBody(bi));
            u.push_back(mb.back()->getFirstUIndex(s));
        }
    const int N = int(u.size());
    for (int a = 0; a < N; ++a)
        require(s.getU()[u[a]] == 0,
                "RigidSegmentGrid::calcClampedFrequencies_rad_s: the speeds must be zero");
    Matrix Mfull;
    matter_->calcM(s, Mfull);
    Eigen::MatrixXd M(N, N), K(N, N);
    for (int a = 0; a < N; ++a)
        for (int b = 0; b < N; ++b) M(a, b) = Mfull(u[a], u[b]);
    // Generalized applied force f(q) = mobility forces + Jᵀ (body forces).
    auto force = [&](Vector& f) {
        system.realize(s, Stage::Dynamics);
        matter_->multiplyBySystemJacobianTranspose(s, system.getRigidBodyForces(s, Stage::Dynamics),
                                                   f);
        f += system.getMobilityForces(s, Stage::Dynamics);
    };
    const double h = 1e-6;
    Vector fp, fm;
    for (int b = 0; b < N; ++b) {
        mb[b]->setOneQ(s, MobilizerQIndex(0), h);
        force(fp);
        mb[b]->setOneQ(s, MobilizerQIndex(0), -h);
        force(fm);
        mb[b]->setOneQ(s, MobilizerQIndex(0), 0);
        for (int a = 0; a < N; ++a) K(a, b) = -(fp[u[a]] - fm[u[a]]) / (2 * h);
    }
    const Eigen::MatrixXd Ks = 0.5 * (K + K.transpose());
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Ks, M);
    if (es.info() != Eigen::Success)
        throw std::runtime_error("RigidSegmentGrid: the eigenproblem K v = w^2 M v failed");
    std::vector<double> w(N);
    for (int a = 0; a < N; ++a) w[a] = std::sqrt(std::max(0.0, es.eigenvalues()[a]));
    return w;
}

}  // namespace flexfold
