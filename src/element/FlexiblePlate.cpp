#include "flexfold/element/FlexiblePlate.h"

#include "element/internal/PlateElements.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace flexfold {

using namespace SimTK;
using internal::PlateData;

Fidelity fidelityFromString(const std::string& name) {
    if (name == "rigid") return Fidelity::Rigid;
    if (name == "linear") return Fidelity::Linear;
    if (name == "nonlinear") return Fidelity::Nonlinear;
    throw std::invalid_argument("fidelity '" + name + "' is not one of: rigid, linear, nonlinear");
}

const char* toString(Fidelity f) {
    switch (f) {
        case Fidelity::Rigid:
            return "rigid";
        case Fidelity::Linear:
            return "linear";
        case Fidelity::Nonlinear:
            return "nonlinear";
    }
    return "?";
}

namespace {
MassProperties laminaMassProperties(double mass, const Eigen::Vector2d& f,
                                    const Eigen::Matrix2d& S) {
    // Thin lamina in z = 0: inertia about the body origin.
    const Inertia I(Vec3(S(1, 1), S(0, 0), S(0, 0) + S(1, 1)), Vec3(-S(0, 1), 0, 0));
    return MassProperties(mass, Vec3(f[0] / mass, f[1] / mass, 0), I);
}

std::vector<double> rowMajor(const Eigen::MatrixXd& M) {
    std::vector<double> v(size_t(M.rows() * M.cols()));
    for (int i = 0; i < M.rows(); ++i)
        for (int j = 0; j < M.cols(); ++j) v[size_t(i * M.cols() + j)] = M(i, j);
    return v;
}
}  // namespace

namespace {
std::string transformText(const Transform& X) {
    std::string t;
    char b[40];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 4; ++j) {
            std::snprintf(b, sizeof b, "%s%.6g", (i || j) ? (j ? ", " : "; ") : "",
                          j < 3 ? X.R()[i][j] : X.p()[i]);
            t += b;
        }
    return "[" + t + "]";
}

void checkFrameOnBody(const Transform& X_BF) {
    bool finite = true;
    for (int i = 0; i < 3; ++i) {
        finite = finite && std::isfinite(X_BF.p()[i]);
        for (int j = 0; j < 3; ++j) finite = finite && std::isfinite(X_BF.R()[i][j]);
    }
    if (!finite)
        throw std::invalid_argument("FlexiblePlate: X_BF = " + transformText(X_BF) +
                                    " (rows [R | p]) is not finite; the plate frame on its body "
                                    "must be a finite rigid transform");
    const Mat33& R = X_BF.R().asMat33();
    const Mat33 RtR = ~R * R;
    double err = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) err = std::max(err, std::abs(RtR(i, j) - (i == j ? 1 : 0)));
    if (err > 1e-9 || det(R) < 0)
        throw std::invalid_argument("FlexiblePlate: the rotation of X_BF = " + transformText(X_BF) +
                                    " (rows [R | p]) is not a proper orthonormal matrix "
                                    "(|RᵀR − I| = " +
                                    std::to_string(err) + "); build it with SimTK::Rotation");
}
}  // namespace

FlexiblePlate::FlexiblePlate(GeneralForceSubsystem& forces, MobilizedBody& body,
                             std::shared_ptr<const PlateModel> model,
                             const FlexiblePlateOptions& options)
    : FlexiblePlate(forces, body, Transform(), std::move(model), options) {}

FlexiblePlate::FlexiblePlate(GeneralForceSubsystem& forces, MobilizedBody& body,
                             const Transform& X_BF, std::shared_ptr<const PlateModel> model,
                             const FlexiblePlateOptions& options) {
    if (!model) throw std::invalid_argument("FlexiblePlate: the plate model is null");
    if (!body.isInSubsystem())
        throw std::invalid_argument(
            "FlexiblePlate: the host MobilizedBody is not part of a matter subsystem");
    SimbodyMatterSubsystem& matter = body.updMatterSubsystem();
    if (&matter.getSystem() != static_cast<const System*>(&forces.getMultibodySystem()))
        throw std::invalid_argument(
            "FlexiblePlate: the host body belongs to another System than the force subsystem");
    checkFrameOnBody(X_BF);
    if (options.fidelity != Fidelity::Rigid && options.fidelity != Fidelity::Linear &&
        options.fidelity != Fidelity::Nonlinear)
        throw std::invalid_argument(
            "FlexiblePlate: fidelity = " + std::to_string(int(options.fidelity)) +
            " is not one of Fidelity::Rigid, Linear, Nonlinear");
    const int maxModes = std::min(model->getNumModes(), internal::kMaxModes);
    if (options.numModes < 1 || options.numModes > maxModes)
        throw std::invalid_argument(
            "FlexiblePlate: numModes = " + std::to_string(options.numModes) +
            " is outside the allowed range [1, " + std::to_string(maxModes) + "]");

    auto d = std::make_shared<PlateData>();
    d->model = model;
    d->options = options;
    d->forces = &forces;
    d->matter = &matter;
    d->host = body.getMobilizedBodyIndex();
    d->X_BF = X_BF;

    const ModalData md = model->calcModalData(options.numModes);
    if (options.membraneEnergy) {
        if (options.fidelity != Fidelity::Nonlinear)
            throw std::invalid_argument(
                std::string("FlexiblePlate: membraneEnergy needs the nonlinear fidelity (got ") +
                toString(options.fidelity) + ")");
        if (md.membraneQuartic.rows() != options.numModes * (options.numModes + 1) / 2)
            throw std::invalid_argument(
                "FlexiblePlate: membraneEnergy needs a plate model built with the membrane "
                "foreshortening model ([basis] foreshortening = \"membrane\")");
        d->W.assign(md.membraneQuartic.data(),
                    md.membraneQuartic.data() + md.membraneQuartic.size());
    }
    if (options.fidelity == Fidelity::Rigid) {
        // Damping ratios are still checked so that a scenario is valid in every fidelity.
        EquivalentMechanism::build(md, options.dampingRatio, false);
        d->n = 0;
        MobilizedBody::Weld lamina(
            body, X_BF,
            Body::Rigid(laminaMassProperties(md.mass_kg, md.firstMoment, md.secondMoment)),
            Transform());
        d->lamina = d->frame = lamina.getMobilizedBodyIndex();
        data_ = d;
        return;
    }
    const bool nonlinear = options.fidelity == Fidelity::Nonlinear;
    d->mech = EquivalentMechanism::build(md, options.dampingRatio, nonlinear);
    const EquivalentMechanism& m = d->mech;
    const int n = d->n = m.numCarriers;
    d->K = rowMajor(m.stiffness);
    d->C = rowMajor(m.damping);
    d->Sinv = rowMajor(m.Sinv);
    const int nj = int(m.inPlaneCarriers.size());
    if (nonlinear) {
        d->Gx.resize(size_t(nj) * n * n);
        d->Gy.resize(size_t(nj) * n * n);
        for (int r = 0; r < nj; ++r) {
            const auto gx = rowMajor(m.Gx[r]), gy = rowMajor(m.Gy[r]);
            std::copy(gx.begin(), gx.end(), d->Gx.begin() + size_t(r) * n * n);
            std::copy(gy.begin(), gy.end(), d->Gy.begin() + size_t(r) * n * n);
        }
    }

    // The lamina's body frame is F: the carriers are mobilized on it, so their
    // coordinates are F's (and the foreshortening constraint's ancestor is F).
    MobilizedBody::Weld lamina(
        body, X_BF,
        Body::Rigid(laminaMassProperties(m.remainderMass_kg, m.remainderFirstMoment,
                                         m.remainderSecondMoment)),
        Transform());
    d->lamina = d->frame = lamina.getMobilizedBodyIndex();

    const Body::Rigid carrierBody(MassProperties(m.carrierMass_kg, Vec3(0), Inertia(0)));
    int off = 0;
    for (int k = 0; k < n; ++k) {
        const Vec3 p(m.carrierPosition_m[k][0], m.carrierPosition_m[k][1], 0);
        const auto it = std::find(m.inPlaneCarriers.begin(), m.inPlaneCarriers.end(), k);
        d->qOff.push_back(off);
        d->station.push_back(p);
        if (nonlinear && it != m.inPlaneCarriers.end()) {
            // In-plane carrier: x, y (constrained to d(η)) and ζ.
            MobilizedBody::Translation c(lamina, Transform(p), carrierBody, Transform());
            d->carriers.push_back(c.getMobilizedBodyIndex());
            d->zOff.push_back(off + 2);
            off += 3;
        } else {
            d->zOff.push_back(off);
            off += 1;
            // Slider moves along the common x axis of its frames: turn it onto F's z.
            const Rotation R_FM(-Pi / 2, YAxis);
            MobilizedBody::Slider c(lamina, Transform(R_FM, p), carrierBody, Transform(R_FM));
            d->carriers.push_back(c.getMobilizedBodyIndex());
        }
    }
    d->numQ = off;
    for (int r = 0; r < nj; ++r) {
        d->inPlane.push_back(m.inPlaneCarriers[r]);
        d->inPlaneQOff.push_back(d->qOff[m.inPlaneCarriers[r]]);
    }
    Force::Custom(forces, new internal::PlateElasticForce(d));
    if (nonlinear) Constraint::Custom(new internal::PlateForeshorteningConstraint(matter, d));
    data_ = d;
}

Fidelity FlexiblePlate::getFidelity() const {
    return data_->options.fidelity;
}
int FlexiblePlate::getNumModes() const {
    return data_->n;
}
const PlateModel& FlexiblePlate::getPlateModel() const {
    return *data_->model;
}
const EquivalentMechanism& FlexiblePlate::getMechanism() const {
    return data_->mech;
}
const MobilizedBody& FlexiblePlate::getBody() const {
    return data_->matter->getMobilizedBody(data_->host);
}
const Transform& FlexiblePlate::getFrameOnBody() const {
    return data_->X_BF;
}
const MobilizedBody& FlexiblePlate::getFrame() const {
    return data_->matter->getMobilizedBody(data_->frame);
}
const std::vector<MobilizedBodyIndex>& FlexiblePlate::getCarrierBodies() const {
    return data_->carriers;
}
MobilizedBodyIndex FlexiblePlate::getLaminaBody() const {
    return data_->lamina;
}

int FlexiblePlate::getNumQ() const {
    return data_->numQ;
}
int FlexiblePlate::getNumU() const {
    return data_->numQ;  // q̇ = u for the Slider and Translation carriers
}
QIndex FlexiblePlate::getFirstQIndex(const State& s) const {
    requireModel(s, "getFirstQIndex");
    return data_->numQ ? QIndex(data_->firstCarrierQ(s)) : QIndex();
}
UIndex FlexiblePlate::getFirstUIndex(const State& s) const {
    requireModel(s, "getFirstUIndex");
    return data_->numQ ? UIndex(data_->firstCarrierU(s)) : UIndex();
}
std::vector<QIndex> FlexiblePlate::getQIndices(const State& s) const {
    std::vector<QIndex> q;
    if (data_->numQ == 0) return q;
    const int q0 = getFirstQIndex(s);
    for (int i = 0; i < data_->numQ; ++i) q.push_back(QIndex(q0 + i));
    return q;
}
std::vector<UIndex> FlexiblePlate::getUIndices(const State& s) const {
    std::vector<UIndex> u;
    if (data_->numQ == 0) return u;
    const int u0 = getFirstUIndex(s);
    for (int i = 0; i < data_->numQ; ++i) u.push_back(UIndex(u0 + i));
    return u;
}
bool FlexiblePlate::ownsQ(const State& s, QIndex q) const {
    if (data_->numQ == 0 || !q.isValid()) return false;
    const int q0 = getFirstQIndex(s);
    return q >= q0 && q < q0 + data_->numQ;
}
bool FlexiblePlate::ownsU(const State& s, UIndex u) const {
    if (data_->numQ == 0 || !u.isValid()) return false;
    const int u0 = getFirstUIndex(s);
    return u >= u0 && u < u0 + data_->numQ;
}
void FlexiblePlate::setUndeformed(State& s) const {
    requireModel(s, "setUndeformed");
    const int nq = data_->numQ;
    if (nq == 0) return;
    const int q0 = data_->firstCarrierQ(s), u0 = data_->firstCarrierU(s);
    for (int i = 0; i < nq; ++i) {
        s.updQ()[q0 + i] = 0;
        s.updU()[u0 + i] = 0;
    }
}

namespace {
void checkPoint(const PlateModel& model, double x, double y, const char* what) {
    if (!std::isfinite(x) || !std::isfinite(y) || !model.getPlanform().contains(x, y, 1e-9))
        throw std::invalid_argument(std::string("FlexiblePlate::") + what + ": the point (" +
                                    std::to_string(x) + ", " + std::to_string(y) +
                                    ") m is outside the planform");
}
}  // namespace

void FlexiblePlate::addModalForce(int mode, TimeFunction Q) {
    if (mode < 0 || mode >= data_->options.numModes)
        throw std::invalid_argument("FlexiblePlate::addModalForce: mode " + std::to_string(mode) +
                                    " is outside the allowed range [0, " +
                                    std::to_string(data_->options.numModes - 1) + "]");
    if (!Q) throw std::invalid_argument("FlexiblePlate::addModalForce: the time function is empty");
    internal::PlateLoadForce::Spec spec;
    spec.modal = true;
    spec.mode = mode;
    spec.f = std::move(Q);
    Force::Custom(*data_->forces, new internal::PlateLoadForce(data_, std::move(spec)));
}

void FlexiblePlate::addPointForce(double x, double y, const Vec3& direction, bool inGround,
                                  TimeFunction f) {
    const PlateModel& model = *data_->model;
    checkPoint(model, x, y, "addPointForce");
    if (!f) throw std::invalid_argument("FlexiblePlate::addPointForce: the time function is empty");
    const double len = direction.norm();
    if (!(len > 0) || !std::isfinite(len))
        throw std::invalid_argument(
            "FlexiblePlate::addPointForce: the direction must be a non-zero finite vector");
    internal::PlateLoadForce::Spec spec;
    spec.modal = false;
    spec.x = x;
    spec.y = y;
    spec.direction = direction / len;
    spec.inGround = inGround;
    spec.f = std::move(f);
    const int n = data_->n;
    spec.phi.resize(n);
    for (int i = 0; i < n; ++i) spec.phi[i] = model.evalMode(i, x, y).w;
    if (data_->options.fidelity == Fidelity::Nonlinear) {
        spec.H1.resize(size_t(n) * n);
        spec.H2.resize(size_t(n) * n);
        model.evalH(n, x, y, spec.H1.data(), spec.H2.data());
    }
    Force::Custom(*data_->forces, new internal::PlateLoadForce(data_, std::move(spec)));
}

void FlexiblePlate::requireModel(const State& state, const char* what) const {
    if (!data_->matter->getSystem().systemTopologyHasBeenRealized() ||
        state.getSystemStage() < Stage::Model)
        throw std::logic_error(
            std::string("FlexiblePlate::") + what +
            ": the state is not realized to Model stage (call realizeTopology() first "
            "and use the state it returns)");
}

Vector FlexiblePlate::getModalAmplitudes(const State& s) const {
    requireModel(s, "getModalAmplitudes");
    const int n = data_->n;
    Vector eta(n, 0.0);
    internal::Buf z, e;
    data_->readZeta(s, z.data());
    data_->toModal(z.data(), e.data());
    for (int i = 0; i < n; ++i) eta[i] = e[i];
    return eta;
}

Vector FlexiblePlate::getModalRates(const State& s) const {
    Vector etad(data_->n, 0.0);
    if (data_->n > 0)
        getModalRates(s, &etad[0]);
    else
        requireModel(s, "getModalRates");
    return etad;
}

void FlexiblePlate::getModalRates(const State& s, Real* etaDot) const {
    requireModel(s, "getModalRates");
    internal::Buf z, e;
    data_->readZetaDot(s, z.data());
    data_->toModal(z.data(), e.data());
    for (int i = 0; i < data_->n; ++i) etaDot[i] = e[i];
}

void FlexiblePlate::setModalAmplitudes(State& s, const Vector& eta) const {
    requireModel(s, "setModalAmplitudes");
    const PlateData& d = *data_;
    const int n = d.n;
    if (eta.size() != n)
        throw std::invalid_argument(
            "FlexiblePlate::setModalAmplitudes: " + std::to_string(eta.size()) +
            " amplitudes given; the plate has " + std::to_string(n) + " modes");
    for (int i = 0; i < n; ++i)
        if (!std::isfinite(eta[i]))
            throw std::invalid_argument("FlexiblePlate::setModalAmplitudes: amplitude " +
                                        std::to_string(i) + " is not finite");
    const Eigen::Map<const Eigen::VectorXd> e(&eta[0], n);
    const Eigen::VectorXd z = d.mech.S * e;
    if (n == 0) return;
    double* q = &s.updQ()[d.firstCarrierQ(s)];
    for (int k = 0; k < n; ++k) q[d.zOff[k]] = z[k];
    for (size_t r = 0; r < d.inPlane.size(); ++r) {
        q[d.inPlaneQOff[r]] = z.dot(d.mech.Gx[r] * z);
        q[d.inPlaneQOff[r] + 1] = z.dot(d.mech.Gy[r] * z);
    }
    if (!d.inPlane.empty()) setModalRates(s, getModalRates(s));
}

void FlexiblePlate::setModalRates(State& s, const Vector& etaDot) const {
    requireModel(s, "setModalRates");
    const PlateData& d = *data_;
    const int n = d.n;
    if (etaDot.size() != n)
        throw std::invalid_argument(
            "FlexiblePlate::setModalRates: " + std::to_string(etaDot.size()) +
            " rates given; the plate has " + std::to_string(n) + " modes");
    for (int i = 0; i < n; ++i)
        if (!std::isfinite(etaDot[i]))
            throw std::invalid_argument("FlexiblePlate::setModalRates: rate " + std::to_string(i) +
                                        " is not finite");
    if (n == 0) return;
    const Eigen::Map<const Eigen::VectorXd> ed(&etaDot[0], n);
    const Eigen::VectorXd zd = d.mech.S * ed;
    Eigen::VectorXd z(n);
    d.readZeta(s, z.data());
    double* u = &s.updU()[d.firstCarrierU(s)];
    for (int k = 0; k < n; ++k) u[d.zOff[k]] = zd[k];
    for (size_t r = 0; r < d.inPlane.size(); ++r) {
        u[d.inPlaneQOff[r]] = 2 * zd.dot(d.mech.Gx[r] * z);
        u[d.inPlaneQOff[r] + 1] = 2 * zd.dot(d.mech.Gy[r] * z);
    }
}

void FlexiblePlate::checkOwnPoint(const Point& p, const char* what) const {
    const bool nonlinear = data_->options.fidelity == Fidelity::Nonlinear && data_->n > 0;
    if (p.phi_.size() != size_t(data_->n) || p.H1_.empty() == nonlinear)
        throw std::invalid_argument(std::string("FlexiblePlate::") + what +
                                    ": the Point was made by another plate (makePoint of this "
                                    "plate gives one)");
}

FlexiblePlate::Point FlexiblePlate::makePoint(double x, double y) const {
    return makePointFor(x, y, "makePoint");
}

FlexiblePlate::Point FlexiblePlate::makePointFor(double x, double y, const char* what) const {
    checkPoint(*data_->model, x, y, what);
    const int n = data_->n;
    Point p;
    p.x_ = x;
    p.y_ = y;
    p.phi_.resize(size_t(n));
    for (int i = 0; i < n; ++i) p.phi_[size_t(i)] = data_->model->evalMode(i, x, y).w;
    if (data_->options.fidelity == Fidelity::Nonlinear && n > 0) {
        p.H1_.resize(size_t(n) * n);
        p.H2_.resize(size_t(n) * n);
        data_->model->evalH(n, x, y, p.H1_.data(), p.H2_.data());
    }
    return p;
}

double FlexiblePlate::calcDeflection(const State& s, const Point& p) const {
    requireModel(s, "calcDeflection");
    checkOwnPoint(p, "calcDeflection");
    internal::Buf z, eta;
    data_->readZeta(s, z.data());
    data_->toModal(z.data(), eta.data());
    double w = 0;
    for (size_t i = 0; i < p.phi_.size(); ++i) w += p.phi_[i] * eta[i];
    return w;
}

Vec3 FlexiblePlate::findPointLocationInFrame(const State& s, const Point& p) const {
    requireModel(s, "findPointLocationInFrame");
    checkOwnPoint(p, "findPointLocationInFrame");
    const int n = int(p.phi_.size());
    internal::Buf z, eta;
    data_->readZeta(s, z.data());
    data_->toModal(z.data(), eta.data());
    double w = 0, ux = 0, uy = 0;
    for (int i = 0; i < n; ++i) w += p.phi_[size_t(i)] * eta[i];
    if (!p.H1_.empty())
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                ux -= 0.5 * eta[i] * eta[j] * p.H1_[size_t(i * n + j)];
                uy -= 0.5 * eta[i] * eta[j] * p.H2_[size_t(i * n + j)];
            }
    return Vec3(p.x_ + ux, p.y_ + uy, w);
}

Vec3 FlexiblePlate::findPointLocationInGround(const State& s, const Point& p) const {
    return getFrame().findStationLocationInGround(s, findPointLocationInFrame(s, p));
}

Vec3 FlexiblePlate::findPointVelocityInGround(const State& s, const Point& p) const {
    requireModel(s, "findPointVelocityInGround");
    checkOwnPoint(p, "findPointVelocityInGround");
    const int n = int(p.phi_.size());
    internal::Buf z, eta, zd, etad;
    data_->readZeta(s, z.data());
    data_->toModal(z.data(), eta.data());
    data_->readZetaDot(s, zd.data());
    data_->toModal(zd.data(), etad.data());
    double w = 0, wd = 0, ux = 0, uy = 0, uxd = 0, uyd = 0;
    for (int i = 0; i < n; ++i) {
        w += p.phi_[size_t(i)] * eta[i];
        wd += p.phi_[size_t(i)] * etad[i];
    }
    if (!p.H1_.empty())
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const double h1 = p.H1_[size_t(i * n + j)], h2 = p.H2_[size_t(i * n + j)];
                ux -= 0.5 * eta[i] * eta[j] * h1;
                uy -= 0.5 * eta[i] * eta[j] * h2;
                uxd -= etad[i] * eta[j] * h1;
                uyd -= etad[i] * eta[j] * h2;
            }
    const MobilizedBody& F = getFrame();
    const Vec3 p_F(p.x_ + ux, p.y_ + uy, w);
    const Vec3 vrel_F(uxd, uyd, wd);
    return F.findStationVelocityInGround(s, p_F) + F.getBodyRotation(s) * vrel_F;
}

double FlexiblePlate::calcDeflection(const State& s, double x, double y) const {
    return calcDeflection(s, makePointFor(x, y, "calcDeflection"));
}

Vec2 FlexiblePlate::calcInPlaneDisplacement(const State& s, double x, double y) const {
    const Point p = makePointFor(x, y, "calcInPlaneDisplacement");
    const Vec3 r = findPointLocationInFrame(s, p);
    return Vec2(r[0] - x, r[1] - y);
}

Vec3 FlexiblePlate::findPointLocationInFrame(const State& s, double x, double y) const {
    return findPointLocationInFrame(s, makePointFor(x, y, "findPointLocationInFrame"));
}

Vec3 FlexiblePlate::findPointLocationInGround(const State& s, double x, double y) const {
    return findPointLocationInGround(s, makePointFor(x, y, "findPointLocationInGround"));
}

Vec3 FlexiblePlate::findPointVelocityInGround(const State& s, double x, double y) const {
    return findPointVelocityInGround(s, makePointFor(x, y, "findPointVelocityInGround"));
}

double FlexiblePlate::calcStrainEnergy(const State& s) const {
    const Vector eta = getModalAmplitudes(s);
    const int n = eta.size();
    if (n == 0) return 0;
    // ½ ζᵀ Kc ζ equals ½ ηᵀ K η by construction.
    internal::Buf z;
    data_->readZeta(s, z.data());
    double e = 0;
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j) e += z[k] * data_->K[k * n + j] * z[j];
    return 0.5 * e;
}

void FlexiblePlate::calcSurfaceGrid(const State& s, int nu, int nv, std::vector<Vec3>& points_G,
                                    std::vector<double>& deflection) const {
    if (nu < 2 || nv < 2 || nu > 1000 || nv > 1000)
        throw std::invalid_argument("FlexiblePlate::calcSurfaceGrid: grid " + std::to_string(nu) +
                                    " x " + std::to_string(nv) +
                                    " is outside the allowed range [2, 1000] per side");
    requireModel(s, "calcSurfaceGrid");
    const PlateData& d = *data_;
    const int n = d.n;
    const auto g = d.getGrid(nu, nv);
    const Vector eta = getModalAmplitudes(s);
    const Transform& X_GF = getFrame().getBodyTransform(s);
    const int np = nu * nv;
    points_G.resize(np);
    deflection.resize(np);
    const bool fs = d.options.fidelity == Fidelity::Nonlinear;
    for (int p = 0; p < np; ++p) {
        double w = 0, ux = 0, uy = 0;
        for (int i = 0; i < n; ++i) w += g->phi[size_t(p) * n + i] * eta[i];
        if (fs)
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    const double ee = eta[i] * eta[j];
                    ux -= 0.5 * ee * g->H1[size_t(p) * n * n + i * n + j];
                    uy -= 0.5 * ee * g->H2[size_t(p) * n * n + i * n + j];
                }
        deflection[p] = w;
        points_G[p] = X_GF * Vec3(g->x[p] + ux, g->y[p] + uy, w);
    }
}

double FlexiblePlate::calcConstraintError(const State& s) const {
    requireModel(s, "calcConstraintError");
    const PlateData& d = *data_;
    if (d.options.fidelity != Fidelity::Nonlinear) return 0;
    const int n = d.n;
    Eigen::VectorXd z(n);
    d.readZeta(s, z.data());
    double err = 0;
    const double* q = &s.getQ()[d.firstCarrierQ(s)];
    for (size_t r = 0; r < d.inPlane.size(); ++r) {
        err = std::max(err, std::abs(q[d.inPlaneQOff[r]] - z.dot(d.mech.Gx[r] * z)));
        err = std::max(err, std::abs(q[d.inPlaneQOff[r] + 1] - z.dot(d.mech.Gy[r] * z)));
    }
    return err;
}

// ------------------------------------ energies and mass properties ----

double FlexiblePlate::calcKineticEnergy(const State& s) const {
    requireModel(s, "calcKineticEnergy");
    if (s.getSystemStage() < Stage::Velocity)
        throw std::logic_error(
            "FlexiblePlate::calcKineticEnergy: the state is not realized to Velocity stage");
    const PlateData& d = *data_;
    // ½ m v·v + m v·(ω × c) + ½ ω·I ω per body, in its own frame (v: origin velocity).
    auto bodyEnergy = [&](MobilizedBodyIndex b) {
        const MobilizedBody& mb = d.matter->getMobilizedBody(b);
        const Rotation& R_GB = mb.getBodyRotation(s);
        const SpatialVec& V_GB = mb.getBodyVelocity(s);
        const Vec3 w = ~R_GB * V_GB[0], v = ~R_GB * V_GB[1];
        const MassProperties& mp = mb.getBodyMassProperties(s);
        const double m = mp.getMass();
        return 0.5 * m * dot(v, v) + m * dot(v, w % mp.getMassCenter()) +
               0.5 * m * dot(w, mp.getUnitInertia() * w);
    };
    double T = bodyEnergy(d.lamina);
    for (MobilizedBodyIndex c : d.carriers) T += bodyEnergy(c);
    return T;
}

MassProperties FlexiblePlate::getMassPropertiesInFrame() const {
    const PlateModel& m = *data_->model;
    return laminaMassProperties(m.getMass_kg(), m.getCenterOfMass() * m.getMass_kg(),
                                m.getSecondMoment());
}

MassProperties FlexiblePlate::getMassPropertiesOnBody() const {
    // calcTransformedMassProps(X_FB) re-expresses F's mass properties in B.
    return getMassPropertiesInFrame().calcTransformedMassProps(~data_->X_BF);
}

}  // namespace flexfold
