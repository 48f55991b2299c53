// The rigid-segment reference model of a beam-like plate (see the header and
// docs/reference-models.md). Plain Simbody parts only: Pin mobilizers,
// MobilityLinearSpring forces, a Motion for the spin-up hub.
#include "flexfold/references/RigidSegmentPlate.h"

#include "references/internal/SpinupRun.h"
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

// A thin strip lamina of length len along x (from the body origin) and chord c
// along y from y0: its mass properties about the body origin.
MassProperties stripMassProperties(double mu, double len, double c, double y0) {
    const double m = mu * len;
    const Vec3 com(0.5 * len, y0 + 0.5 * c, 0);
    const Inertia Icom(m * c * c / 12, m * len * len / 12, m * (len * len + c * c) / 12);
    return MassProperties(m, com, Icom.shiftFromMassCenter(com, m));
}

// The Pin's rotation axis (its frames' z) on −y_F: positive angle lifts the tip to +z_F.
const Rotation& jointRotation() {
    static const Rotation R(UnitVec3(0, -1, 0), ZAxis);
    return R;
}

}  // namespace

// --------------------------------------------------------- RigidSegmentBeam ----

RigidSegmentBeam RigidSegmentBeam::fromPlateModel(const PlateModel& plate) {
    const Planform& p = plate.getPlanform();
    require(plate.getOptions().carriedMasses.empty(),
            "RigidSegmentBeam::fromPlateModel: the plate model carries " +
                std::to_string(plate.getOptions().carriedMasses.size()) +
                " rigid bodies (PlateModelOptions::carriedMasses), which this reference does not "
                "model; allowed: a plate without carried masses");
    require(p.leadingEdgeSweep_rad == 0 && p.trailingEdgeSweep_rad == 0,
            "RigidSegmentBeam::fromPlateModel: the planform is swept (leading edge " +
                num(p.leadingEdgeSweep_rad) + " rad, trailing edge " +
                num(p.trailingEdgeSweep_rad) +
                " rad); the segment model needs a rectangle (both sweeps 0)");
    RigidSegmentBeam b;
    b.length_m = p.span_m;
    b.chord_m = p.rootChord_m;
    b.bendingStiffness_N_m2 = plate.getMaterial().flexuralRigidity() * p.rootChord_m;
    b.massPerLength_kg_m = plate.getMaterial().arealDensity() * p.rootChord_m;
    b.validate();
    return b;
}

RigidSegmentBeam RigidSegmentBeam::fromKaneBeam(const KaneBeam& k) {
    RigidSegmentBeam b;
    b.length_m = k.length_m;
    b.chord_m = k.chord_m;
    b.bendingStiffness_N_m2 = k.bendingStiffness_N_m2;
    b.massPerLength_kg_m = k.massPerLength_kg_m;
    b.validate();
    return b;
}

void RigidSegmentBeam::validate() const {
    for (auto [v, name] : {std::pair<double, const char*>{length_m, "length_m"},
                           {chord_m, "chord_m"},
                           {bendingStiffness_N_m2, "bendingStiffness_N_m2"},
                           {massPerLength_kg_m, "massPerLength_kg_m"}})
        require(std::isfinite(v) && v > 0, std::string("RigidSegmentBeam: ") + name + " = " +
                                               num(v) + " must be positive and finite");
    require(std::isfinite(chordOffset_m),
            "RigidSegmentBeam: chordOffset_m = " + num(chordOffset_m) + " must be finite");
}

// -------------------------------------------------------- RigidSegmentPlate ----

RigidSegmentPlate::RigidSegmentPlate(GeneralForceSubsystem& forces, MobilizedBody& frame,
                                     const RigidSegmentBeam& beam, int numSegments)
    : beam_(beam), n_(numSegments) {
    beam.validate();
    require(numSegments >= 1 && numSegments <= kMaxSegments,
            "RigidSegmentPlate: numSegments = " + std::to_string(numSegments) +
                " is outside the allowed range [1, " + std::to_string(kMaxSegments) + "]");
    SimbodyMatterSubsystem& matter = frame.updMatterSubsystem();
    require(
        &forces.getSystem() == &matter.getSystem(),
        "RigidSegmentPlate: the force subsystem and the frame body belong to different systems");
    matter_ = &matter;
    frame_ = frame.getMobilizedBodyIndex();
    const double L = beam.length_m, c = beam.chord_m, mu = beam.massPerLength_kg_m,
                 y0 = beam.chordOffset_m;
    const double ell = L / n_, k = getJointStiffness();
    const Rotation& R = jointRotation();

    MobilizedBody::Weld root(frame, Transform(),
                             Body::Rigid(stripMassProperties(mu, 0.5 * ell, c, y0)), Transform());
    root_ = root.getMobilizedBodyIndex();
    MobilizedBody parent = root;
    double inboardLength = 0.5 * ell;  // length of the parent segment (its joint sits at its end)
    for (int j = 1; j <= n_; ++j) {
        const double len = j < n_ ? ell : 0.5 * ell;
        MobilizedBody::Pin seg(parent, Transform(R, Vec3(inboardLength, 0, 0)),
                               Body::Rigid(stripMassProperties(mu, len, c, y0)), Transform(R));
        Force::MobilityLinearSpring(forces, seg, MobilizerUIndex(0), k, 0);
        segments_.push_back(seg.getMobilizedBodyIndex());
        parent = seg;
        inboardLength = len;
    }
}

double RigidSegmentPlate::getJointStiffness() const {
    return beam_.bendingStiffness_N_m2 * n_ / beam_.length_m;
}

std::vector<double> RigidSegmentPlate::getJointAngles(const State& state) const {
    std::vector<double> b(n_);
    for (int j = 0; j < n_; ++j)
        b[j] = matter_->getMobilizedBody(segments_[j]).getOneQ(state, MobilizerQIndex(0));
    return b;
}

void RigidSegmentPlate::setJointAngles(State& state, const std::vector<double>& beta) const {
    require(int(beta.size()) == n_,
            "RigidSegmentPlate::setJointAngles: " + std::to_string(beta.size()) +
                " angles given; the chain has " + std::to_string(n_) + " joints");
    for (int j = 0; j < n_; ++j)
        if (!std::isfinite(beta[j]))
            throw std::invalid_argument("RigidSegmentPlate::setJointAngles: angle " +
                                        std::to_string(j) + " = " + num(beta[j]) +
                                        " rad is not finite; allowed: finite values");
    for (int j = 0; j < n_; ++j)
        matter_->getMobilizedBody(segments_[j]).setOneQ(state, MobilizerQIndex(0), beta[j]);
}

Vec3 RigidSegmentPlate::findPointLocationInFrame(const State& state, double x, double y) const {
    const double L = beam_.length_m, c = beam_.chord_m, y0 = beam_.chordOffset_m, ell = L / n_;
    const double tol = 1e-9 * std::max(L, c + std::abs(y0));
    require(std::isfinite(x) && std::isfinite(y) && x >= -tol && x <= L + tol && y >= y0 - tol &&
                y <= y0 + c + tol,
            "RigidSegmentPlate: the point (" + num(x) + ", " + num(y) +
                ") m is outside the plate [0, " + num(L) + "] x [" + num(y0) + ", " + num(y0 + c) +
                "] m");
    // Segment holding x: the root half for x < ℓ/2, else j = floor(x/ℓ + ½) (1..n).
    int j = int(std::floor(x / ell + 0.5));
    j = std::max(0, std::min(n_, j));
    const MobilizedBody& F = matter_->getMobilizedBody(frame_);
    if (j == 0) return Vec3(x, y, 0);  // the root half segment is welded to F
    const MobilizedBody& S = matter_->getMobilizedBody(segments_[j - 1]);
    const Vec3 station(x - (j - 0.5) * ell, y, 0);
    return S.findStationLocationInAnotherBody(state, station, F);
}

double RigidSegmentPlate::calcDeflection(const State& state, double x, double y) const {
    return findPointLocationInFrame(state, x, y)[2];
}

double RigidSegmentPlate::calcStrainEnergy(const State& state) const {
    double V = 0;
    const double k = getJointStiffness();
    for (double b : getJointAngles(state)) V += 0.5 * k * b * b;
    return V;
}

std::vector<double> RigidSegmentPlate::calcClampedFrequencies_rad_s(const State& state) const {
    for (double b : getJointAngles(state))
        require(b == 0,
                "RigidSegmentPlate::calcClampedFrequencies_rad_s: the joint angles must be zero "
                "(the chain is linearised about its straight configuration)");
    Matrix Mfull;
    matter_->calcM(state, Mfull);
    std::vector<int> u(n_);
    for (int j = 0; j < n_; ++j)
        u[j] = matter_->getMobilizedBody(segments_[j]).getFirstUIndex(state);
    Eigen::MatrixXd M(n_, n_), K = Eigen::MatrixXd::Identity(n_, n_) * getJointStiffness();
    for (int a = 0; a < n_; ++a)
        for (int b = 0; b < n_; ++b) M(a, b) = Mfull(u[a], u[b]);
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M);
    if (es.info() != Eigen::Success)
        throw std::runtime_error("RigidSegmentPlate: the eigenproblem K v = w^2 M v failed");
    std::vector<double> w(n_);
    for (int a = 0; a < n_; ++a) w[a] = std::sqrt(std::max(0.0, es.eigenvalues()[a]));
    return w;
}

// ----------------------------------------------------------------- spin-up ----

SpinupResult runRigidSegmentSpinup(const SpinupOptions& o, int numSegments) {
    o.validate();
    const RigidSegmentBeam beam = RigidSegmentBeam::fromKaneBeam(o.beam);
    const double L = beam.length_m, yTip = 0.5 * beam.chord_m;

    MultibodySystem system;
    SimbodyMatterSubsystem matter(system);
    GeneralForceSubsystem forces(system);
    // Hub about −y_F, as runSpinup: a lagging tip has w < 0.
    MobilizedBody::Pin hub(matter.Ground(), Transform(jointRotation()),
                           Body::Rigid(MassProperties(0, Vec3(0), Inertia(0))),
                           Transform(jointRotation()));
    Motion::Custom(hub, new internal::PrescribedSpinupMotion(o.profile));
    const RigidSegmentPlate plate(forces, hub, beam, numSegments);
    return internal::runSystemSpinup(o, system, internal::makeSpinupSample(plate, hub, L, yTip),
                                     [&](const State& initial) {
                                         // The chain's lowest frequency, for the result.
                                         State s0 = initial;
                                         system.realize(s0, Stage::Position);
                                         return plate.calcClampedFrequencies_rad_s(s0)[0];
                                     });
}

}  // namespace flexfold
