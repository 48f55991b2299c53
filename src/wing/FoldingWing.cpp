#include "flexfold/wing/FoldingWing.h"

#include "flexfold/util/EnumNames.h"

#include "util/Require.h"
#include "wing/internal/ScheduleMotion.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace flexfold {

using namespace SimTK;

namespace {

using internal::formatNumber;

bool finite(double v) {
    return std::isfinite(v);
}

// The joint frame of a hinge: its z axis (the Pin's axis) along the panel's y.
const Rotation& hingeRotation() {
    static const Rotation R(UnitVec3(0, 1, 0), ZAxis);
    return R;
}

}  // namespace

// ============================================================ AngleSchedule ==

AngleSchedule::AngleSchedule() : times_{0.0}, angles_{0.0} {}

AngleSchedule AngleSchedule::constant(double angle_rad) {
    return AngleSchedule({0.0}, {angle_rad});
}

AngleSchedule::AngleSchedule(std::vector<double> times_s, std::vector<double> angles_rad,
                             Profile profile)
    : times_(std::move(times_s)), angles_(std::move(angles_rad)), profile_(profile) {
    if (times_.empty())
        throw std::invalid_argument(
            "AngleSchedule: no waypoints; allowed: at least one (time, angle) pair");
    if (times_.size() != angles_.size())
        throw std::invalid_argument("AngleSchedule: " + std::to_string(times_.size()) +
                                    " times but " + std::to_string(angles_.size()) +
                                    " angles; allowed: the same number of each");
    for (size_t k = 0; k < times_.size(); ++k) {
        if (!finite(times_[k]) || !finite(angles_[k]))
            throw std::invalid_argument("AngleSchedule: waypoint " + std::to_string(k) +
                                        " (t = " + formatNumber(times_[k]) + " s, angle = " +
                                        formatNumber(angles_[k]) + " rad) is not finite");
        if (k > 0 && !(times_[k] > times_[k - 1]))
            throw std::invalid_argument("AngleSchedule: times must increase strictly; t[" +
                                        std::to_string(k) + "] = " + formatNumber(times_[k]) +
                                        " s is not after t[" + std::to_string(k - 1) +
                                        "] = " + formatNumber(times_[k - 1]) + " s");
    }
}

void AngleSchedule::eval(double t, double& q, double& qd, double& qdd) const {
    qd = qdd = 0;
    if (t <= times_.front()) {
        q = angles_.front();
        return;
    }
    if (t >= times_.back()) {
        q = angles_.back();
        return;
    }
    const size_t k = size_t(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) - 1;
    const double T = times_[k + 1] - times_[k], tau = (t - times_[k]) / T;
    const double dq = angles_[k + 1] - angles_[k];
    double s, sd, sdd;
    if (profile_ == Profile::Quintic) {
        const double t2 = tau * tau, t3 = t2 * tau;
        s = t3 * (10 - 15 * tau + 6 * t2);
        sd = 30 * t2 * (1 - 2 * tau + t2);
        sdd = 60 * tau * (1 - 3 * tau + 2 * t2);
    } else {
        s = 0.5 * (1 - std::cos(Pi * tau));
        sd = 0.5 * Pi * std::sin(Pi * tau);
        sdd = 0.5 * Pi * Pi * std::cos(Pi * tau);
    }
    q = angles_[k] + dq * s;
    qd = dq * sd / T;
    qdd = dq * sdd / (T * T);
}

double AngleSchedule::getAngle(double t) const {
    double q, qd, qdd;
    eval(t, q, qd, qdd);
    return q;
}
double AngleSchedule::getRate(double t) const {
    double q, qd, qdd;
    eval(t, q, qd, qdd);
    return qd;
}
double AngleSchedule::getAcceleration(double t) const {
    double q, qd, qdd;
    eval(t, q, qd, qdd);
    return qdd;
}
double AngleSchedule::getMinAngle() const {
    return *std::min_element(angles_.begin(), angles_.end());
}
double AngleSchedule::getMaxAngle() const {
    return *std::max_element(angles_.begin(), angles_.end());
}

namespace {
constexpr EnumName<AngleSchedule::Profile> kProfileNames[] = {
    {AngleSchedule::Profile::Quintic, "quintic"}, {AngleSchedule::Profile::Cosine, "cosine"}};
constexpr EnumName<HingeActuation::Mode> kHingeModeNames[] = {
    {HingeActuation::Mode::Free, "free"},
    {HingeActuation::Mode::Locked, "locked"},
    {HingeActuation::Mode::Prescribed, "prescribed"},
    {HingeActuation::Mode::Servo, "servo"}};
}  // namespace

const char* toString(AngleSchedule::Profile p) {
    return enumToString(kProfileNames, p);
}
AngleSchedule::Profile angleProfileFromString(const std::string& name) {
    return enumFromString(kProfileNames, name, "angle profile");
}
std::vector<std::string> angleProfileNames() {
    return enumNames(kProfileNames);
}

// =========================================================== HingeActuation ==

HingeActuation HingeActuation::free(TimeFunction torque) {
    HingeActuation h;
    h.mode = Mode::Free;
    h.torque = std::move(torque);
    return h;
}
HingeActuation HingeActuation::locked(double angle_rad) {
    HingeActuation h;
    h.mode = Mode::Locked;
    h.lockedAngle_rad = angle_rad;
    return h;
}
HingeActuation HingeActuation::prescribed(const AngleSchedule& schedule) {
    HingeActuation h;
    h.mode = Mode::Prescribed;
    h.schedule = schedule;
    return h;
}
HingeActuation HingeActuation::servo(const AngleSchedule& command, double k, double c) {
    HingeActuation h;
    h.mode = Mode::Servo;
    h.schedule = command;
    h.servoStiffness_N_m_rad = k;
    h.servoDamping_N_m_s_rad = c;
    return h;
}

const char* toString(HingeActuation::Mode m) {
    return enumToString(kHingeModeNames, m);
}
HingeActuation::Mode hingeModeFromString(const std::string& name) {
    return enumFromString(kHingeModeNames, name, "hinge mode");
}
std::vector<std::string> hingeModeNames() {
    return enumNames(kHingeModeNames);
}

void HingeActuation::validate(const std::string& what) const {
    const std::string p = what + ": ";
    if (mode == Mode::Locked && !finite(lockedAngle_rad))
        throw std::invalid_argument(p + "locked angle " + formatNumber(lockedAngle_rad) +
                                    " rad is not finite");
    if (mode == Mode::Servo) {
        if (!(servoStiffness_N_m_rad > 0) || !finite(servoStiffness_N_m_rad))
            throw std::invalid_argument(p + "servo stiffness " +
                                        formatNumber(servoStiffness_N_m_rad) +
                                        " N m/rad is out of range; allowed: > 0");
        if (!(servoDamping_N_m_s_rad >= 0) || !finite(servoDamping_N_m_s_rad))
            throw std::invalid_argument(p + "servo damping " +
                                        formatNumber(servoDamping_N_m_s_rad) +
                                        " N m s/rad is out of range; allowed: >= 0");
    }
    if ((mode == Mode::Locked || mode == Mode::Prescribed) && torque)
        throw std::invalid_argument(p + "an applied torque on a " + std::string(toString(mode)) +
                                    " hinge has no effect; allowed only on free and servo hinges");
    if (mode == Mode::Free && (!finite(initialAngle_rad) || !finite(initialRate_rad_s)))
        throw std::invalid_argument(p + "initial angle and rate must be finite");
    if (hasStops) {
        if (!finite(lowerStop_rad) || !finite(upperStop_rad) || !(lowerStop_rad < upperStop_rad))
            throw std::invalid_argument(p + "stops [" + formatNumber(lowerStop_rad) + ", " +
                                        formatNumber(upperStop_rad) +
                                        "] rad: allowed: finite, lower < upper");
        if (!(stopStiffness_N_m_rad > 0) || !finite(stopStiffness_N_m_rad))
            throw std::invalid_argument(p + "stop stiffness " +
                                        formatNumber(stopStiffness_N_m_rad) +
                                        " N m/rad is out of range; allowed: > 0");
        if (!(stopDissipation_s_rad >= 0) || !finite(stopDissipation_s_rad))
            throw std::invalid_argument(p + "stop dissipation " +
                                        formatNumber(stopDissipation_s_rad) +
                                        " s/rad is out of range; allowed: >= 0");
        // The hinge's range: for a prescribed or locked hinge the stops are
        // only this check (the Motion or the Weld holds the angle).
        double lo = initialAngle_rad, hi = initialAngle_rad;
        const char* range = "initial angle";
        if (mode == Mode::Locked) {
            lo = hi = lockedAngle_rad;
            range = "locked angle";
        }
        if (mode == Mode::Prescribed || mode == Mode::Servo) {
            lo = schedule.getMinAngle();
            hi = schedule.getMaxAngle();
            range = mode == Mode::Servo ? "servo command range" : "schedule range";
        }
        if (lo < lowerStop_rad - 1e-12 || hi > upperStop_rad + 1e-12)
            throw std::invalid_argument(p + range + " [" + formatNumber(lo) + ", " +
                                        formatNumber(hi) + "] rad is outside the stops [" +
                                        formatNumber(lowerStop_rad) + ", " +
                                        formatNumber(upperStop_rad) + "] rad");
    }
}

// =============================================================== RigidPanel ==

void RigidPanel::validate() const {
    planform.validate();
    if (!(thickness_m > 0) || !finite(thickness_m))
        throw std::invalid_argument("RigidPanel: thickness " + formatNumber(thickness_m) +
                                    " m is out of range; allowed: > 0");
    if (!(density_kg_m3 > 0) || !finite(density_kg_m3))
        throw std::invalid_argument("RigidPanel: density " + formatNumber(density_kg_m3) +
                                    " kg/m^3 is out of range; allowed: > 0");
}

namespace {
// Corners of a planform, in order around the boundary.
std::vector<Vec2> corners(const Planform& p) {
    const double a = p.span_m;
    return {Vec2(0, 0), Vec2(a, p.leadingEdgeY(a)), Vec2(a, p.trailingEdgeY(a)),
            Vec2(0, p.rootChord_m)};
}
}  // namespace

MassProperties RigidPanel::calcMassProperties() const {
    validate();
    // Polygon area moments by Green's theorem (exact for straight edges).
    const std::vector<Vec2> v = corners(planform);
    double A = 0, Sx = 0, Sy = 0, Ixx = 0, Iyy = 0, Ixy = 0;  // ∫1, ∫x, ∫y, ∫x², ∫y², ∫xy
    for (size_t i = 0; i < v.size(); ++i) {
        const Vec2& p = v[i];
        const Vec2& q = v[(i + 1) % v.size()];
        const double c = p[0] * q[1] - q[0] * p[1];
        A += c / 2;
        Sx += c * (p[0] + q[0]) / 6;
        Sy += c * (p[1] + q[1]) / 6;
        Ixx += c * (p[0] * p[0] + p[0] * q[0] + q[0] * q[0]) / 12;
        Iyy += c * (p[1] * p[1] + p[1] * q[1] + q[1] * q[1]) / 12;
        Ixy += c * (p[0] * q[1] + 2 * p[0] * p[1] + 2 * q[0] * q[1] + q[0] * p[1]) / 24;
    }
    const double sgn = A < 0 ? -1.0 : 1.0;  // orientation of the corner list
    const double m = density_kg_m3 * thickness_m;
    const double M = m * sgn * A;
    const Vec3 com(sgn * Sx / (sgn * A), sgn * Sy / (sgn * A), 0);
    const double x2 = m * sgn * Ixx, y2 = m * sgn * Iyy, xy = m * sgn * Ixy;
    // Thin lamina in z = 0, about P_k's origin: Ixx = ∫y², Iyy = ∫x², Izz = sum.
    return MassProperties(M, com, Inertia(Vec3(y2, x2, x2 + y2), Vec3(-xy, 0, 0)));
}

void FoldingWingGeometry::validate() const {
    if (!outerPlate)
        throw std::invalid_argument("FoldingWingGeometry: the outer plate model is null");
    for (size_t k = 0; k < innerPanels.size(); ++k) {
        try {
            innerPanels[k].validate();
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument("FoldingWingGeometry: inner panel " + std::to_string(k) +
                                        ": " + e.what());
        }
    }
    for (size_t k = 0; k < innerPanels.size(); ++k) {
        const double tip = innerPanels[k].planform.tipChord();
        const double next = k + 1 < innerPanels.size() ? innerPanels[k + 1].planform.rootChord_m
                                                       : outerPlate->getPlanform().rootChord_m;
        if (std::abs(next - tip) > 1e-6 * tip)
            throw std::invalid_argument(
                "FoldingWingGeometry: the root chord " + formatNumber(next) + " m of " +
                (k + 1 < innerPanels.size() ? "inner panel " + std::to_string(k + 1)
                                            : std::string("the outer plate")) +
                " differs from the tip chord " + formatNumber(tip) + " m of inner panel " +
                std::to_string(k) +
                "; allowed: equal to 1e-6 relative (the panels meet along the whole hinge line)");
    }
}

// ================================================================ the force ==

namespace {

struct HingeDrive {
    HingeActuation act;
    MobilizedBodyIndex body;
};

double actuatorTorque(const HingeActuation& a, double t, double q, double u) {
    double tau = a.torque ? a.torque(t) : 0.0;
    if (a.mode == HingeActuation::Mode::Servo)
        tau += -a.servoStiffness_N_m_rad * (q - a.schedule.getAngle(t)) -
               a.servoDamping_N_m_s_rad * (u - a.schedule.getRate(t));
    return tau;
}

/** Applied torque and servo of the free/servo hinges (an actuator: no potential energy). */
class HingeActuatorForce : public Force::Custom::Implementation {
public:
    HingeActuatorForce(const SimbodyMatterSubsystem& matter, std::vector<HingeDrive> drives)
        : matter_(matter), drives_(std::move(drives)) {}
    void calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&,
                   Vector& mobilityForces) const override {
        for (const HingeDrive& d : drives_) {
            const MobilizedBody& b = matter_.getMobilizedBody(d.body);
            const double tau = actuatorTorque(d.act, s.getTime(), b.getOneQ(s, 0), b.getOneU(s, 0));
            b.applyOneMobilityForce(s, 0, tau, mobilityForces);
        }
    }
    Real calcPotentialEnergy(const State&) const override { return 0; }

private:
    const SimbodyMatterSubsystem& matter_;
    std::vector<HingeDrive> drives_;
};

// A slab of the planform, thickness h, centred on z = 0.
PolygonalMesh slabMesh(const Planform& p, double h) {
    PolygonalMesh mesh;
    const std::vector<Vec2> c = corners(p);
    for (int side = 0; side < 2; ++side)
        for (const Vec2& v : c) mesh.addVertex(Vec3(v[0], v[1], side == 0 ? -h / 2 : h / 2));
    Array_<int> f(4);
    for (int i = 0; i < 4; ++i) f[i] = i;
    mesh.addFace(f);
    for (int i = 0; i < 4; ++i) f[i] = 7 - i;
    mesh.addFace(f);
    for (int i = 0; i < 4; ++i) {
        const int j = (i + 1) % 4;
        f[0] = i;
        f[1] = 4 + i;
        f[2] = 4 + j;
        f[3] = j;
        mesh.addFace(f);
    }
    return mesh;
}

}  // namespace

// ============================================================= FoldingWing ==

struct FoldingWing::Impl {
    FoldingWingGeometry geometry;
    FoldingWingOptions options;
    const SimbodyMatterSubsystem* matter = nullptr;
    std::vector<MobilizedBodyIndex> hingeBodies;
    std::vector<Transform>
        hingeFrames;  // hinge frame (z = axis) on the inboard body, plate convention
    std::unique_ptr<FlexiblePlate> plate;
    Vec2 tip;
    FlexiblePlate::Point tipPoint;  // the tip's mode values, evaluated once
};

FoldingWing::FoldingWing(GeneralForceSubsystem& forces, MobilizedBody& parent,
                         const Transform& X_PW, const FoldingWingGeometry& geometry,
                         const FoldingWingOptions& options)
    : impl_(std::make_shared<Impl>()) {
    if (!X_PW.p().isFinite() || !X_PW.R().asMat33().isFinite())
        throw std::invalid_argument("FoldingWing: the root frame X_PW (origin " +
                                    formatNumber(X_PW.p()[0]) + ", " + formatNumber(X_PW.p()[1]) +
                                    ", " + formatNumber(X_PW.p()[2]) +
                                    " m) is not finite; allowed: a finite transform");
    geometry.validate();
    if (!parent.isInSubsystem())
        throw std::invalid_argument(
            "FoldingWing: the parent MobilizedBody is not part of a matter subsystem");
    SimbodyMatterSubsystem& matter = parent.updMatterSubsystem();
    if (&matter.getSystem() != static_cast<const System*>(&forces.getMultibodySystem()))
        throw std::invalid_argument(
            "FoldingWing: the parent body belongs to another System than the force subsystem");
    const int nh = int(geometry.innerPanels.size()) + 1;
    std::vector<HingeActuation> hinges = options.hinges;
    if (hinges.empty()) hinges.assign(size_t(nh), HingeActuation::free());
    if (int(hinges.size()) != nh)
        throw std::invalid_argument("FoldingWing: " + std::to_string(hinges.size()) +
                                    " hinge actuations given; this wing has " + std::to_string(nh) +
                                    " hinges (one per inner panel, plus the fold hinge)");
    for (int k = 0; k < nh; ++k)
        hinges[size_t(k)].validate("FoldingWing: hinge " + std::to_string(k));

    Impl& d = *impl_;
    d.geometry = geometry;
    d.options = options;
    d.options.hinges = hinges;
    d.matter = &matter;

    std::vector<HingeDrive> drives;
    MobilizedBody inboard = parent;
    for (int k = 0; k < nh; ++k) {
        const bool isPlate = k == nh - 1;
        // Hinge point on the inboard body (W's origin for the root hinge; the
        // tip leading edge of the previous panel otherwise).
        Transform X_IH;
        if (k == 0) {
            X_IH = X_PW * Transform(hingeRotation());
        } else {
            const Planform& prev = geometry.innerPanels[size_t(k - 1)].planform;
            X_IH = Transform(hingeRotation(), Vec3(prev.span_m, prev.leadingEdgeY(prev.span_m), 0));
        }
        // The outboard body: a rigid panel, or the plate's (massless) frame F.
        Body::Rigid body(isPlate ? MassProperties(0, Vec3(0), Inertia(0))
                                 : geometry.innerPanels[size_t(k)].calcMassProperties());
        const Transform X_BM(hingeRotation());
        const HingeActuation& a = hinges[size_t(k)];
        MobilizedBody mob;
        if (a.mode == HingeActuation::Mode::Locked) {
            mob = MobilizedBody::Weld(inboard, X_IH * Transform(Rotation(a.lockedAngle_rad, ZAxis)),
                                      body, X_BM);
        } else {
            MobilizedBody::Pin pin(inboard, X_IH, body, X_BM);
            if (a.mode == HingeActuation::Mode::Prescribed)
                Motion::Custom(pin, new internal::ScheduleMotion(a.schedule));
            if (a.mode == HingeActuation::Mode::Free || a.mode == HingeActuation::Mode::Servo) {
                if (a.torque || a.mode == HingeActuation::Mode::Servo)
                    drives.push_back({a, pin.getMobilizedBodyIndex()});
                if (a.hasStops)
                    Force::MobilityLinearStop(forces, pin, MobilizerQIndex(0),
                                              a.stopStiffness_N_m_rad, a.stopDissipation_s_rad,
                                              a.lowerStop_rad, a.upperStop_rad);
            }
            mob = pin;
        }
        // Express the hinge frame in the plate convention for the query.
        d.hingeFrames.push_back(X_IH * Transform(~hingeRotation()));
        d.hingeBodies.push_back(mob.getMobilizedBodyIndex());

        if (options.decorate) {
            const double chord = isPlate ? geometry.outerPlate->getPlanform().rootChord_m
                                         : geometry.innerPanels[size_t(k)].planform.rootChord_m;
            // Hinge axis: a cylinder (Simbody's cylinders are along y) along the hinge line.
            const Transform X_IAxis = d.hingeFrames.back() * Transform(Vec3(0, chord / 2, 0));
            inboard.addBodyDecoration(X_IAxis, DecorativeCylinder(0.006, 0.5 * chord + 0.01)
                                                   .setColor(options.hingeColor)
                                                   .setResolution(2));
            if (!isPlate) {
                const RigidPanel& p = geometry.innerPanels[size_t(k)];
                mob.addBodyDecoration(Transform(),
                                      DecorativeMesh(slabMesh(p.planform, p.thickness_m))
                                          .setColor(options.panelColor));
            }
        }
        inboard = mob;
    }
    d.plate = std::make_unique<FlexiblePlate>(forces, inboard, geometry.outerPlate, options.plate);
    if (!drives.empty()) Force::Custom(forces, new HingeActuatorForce(matter, std::move(drives)));
    const Planform& op = geometry.outerPlate->getPlanform();
    d.tip = Vec2(op.span_m, op.leadingEdgeY(op.span_m) + 0.5 * op.tipChord());
    d.tipPoint = d.plate->makePoint(d.tip[0], d.tip[1]);
}

int FoldingWing::getNumHinges() const {
    return int(impl_->hingeBodies.size());
}
int FoldingWing::getNumRigidPanels() const {
    return int(impl_->geometry.innerPanels.size());
}
const FoldingWingGeometry& FoldingWing::getGeometry() const {
    return impl_->geometry;
}
const FlexiblePlate& FoldingWing::getOuterPlate() const {
    return *impl_->plate;
}
FlexiblePlate& FoldingWing::updOuterPlate() {
    return *impl_->plate;
}

namespace {
void checkHinge(int k, int n, const char* what) {
    if (k < 0 || k >= n)
        throw std::invalid_argument(std::string("FoldingWing::") + what + ": hinge " +
                                    std::to_string(k) + " is outside the allowed range [0, " +
                                    std::to_string(n - 1) + "]");
}
}  // namespace

const HingeActuation& FoldingWing::getHingeActuation(int k) const {
    checkHinge(k, getNumHinges(), "getHingeActuation");
    return impl_->options.hinges[size_t(k)];
}

const MobilizedBody& FoldingWing::getHingeBody(int k) const {
    checkHinge(k, getNumHinges(), "getHingeBody");
    return impl_->matter->getMobilizedBody(impl_->hingeBodies[size_t(k)]);
}

Transform FoldingWing::getHingeFrameOnInboardBody(int k) const {
    checkHinge(k, getNumHinges(), "getHingeFrameOnInboardBody");
    return impl_->hingeFrames[size_t(k)];
}

void FoldingWing::setInitialState(State& s) const {
    if (s.getSystemStage() < Stage::Model)
        throw std::logic_error(
            "FoldingWing::setInitialState: the state is not realized to Model stage");
    for (int k = 0; k < getNumHinges(); ++k) {
        const HingeActuation& a = impl_->options.hinges[size_t(k)];
        const MobilizedBody& b = getHingeBody(k);
        if (a.mode == HingeActuation::Mode::Free) {
            b.setOneQ(s, 0, a.initialAngle_rad);
            b.setOneU(s, 0, a.initialRate_rad_s);
        } else if (a.mode == HingeActuation::Mode::Servo) {
            b.setOneQ(s, 0, a.schedule.getAngle(s.getTime()));
            b.setOneU(s, 0, a.schedule.getRate(s.getTime()));
        }
    }
    impl_->matter->getSystem().prescribe(s);
}

double FoldingWing::getHingeAngle(const State& s, int k) const {
    checkHinge(k, getNumHinges(), "getHingeAngle");
    const HingeActuation& a = impl_->options.hinges[size_t(k)];
    if (a.mode == HingeActuation::Mode::Locked) return a.lockedAngle_rad;
    return getHingeBody(k).getOneQ(s, 0);
}

double FoldingWing::getHingeRate(const State& s, int k) const {
    checkHinge(k, getNumHinges(), "getHingeRate");
    if (impl_->options.hinges[size_t(k)].mode == HingeActuation::Mode::Locked) return 0;
    return getHingeBody(k).getOneU(s, 0);
}

double FoldingWing::calcHingeTorque(const State& s, int k) const {
    checkHinge(k, getNumHinges(), "calcHingeTorque");
    const HingeActuation& a = impl_->options.hinges[size_t(k)];
    const MobilizedBody& b = getHingeBody(k);
    switch (a.mode) {
        case HingeActuation::Mode::Locked:
            return 0;
        // Simbody's tau enters as M u̇ + … = f_applied − tau: the motor applies −tau.
        case HingeActuation::Mode::Prescribed:
            return -b.getOneTau(s, MobilizerUIndex(0));
        default:
            return actuatorTorque(a, s.getTime(), b.getOneQ(s, 0), b.getOneU(s, 0));
    }
}

double FoldingWing::calcActuatorPower(const State& s) const {
    double P = 0;
    for (int k = 0; k < getNumHinges(); ++k) P += calcHingeTorque(s, k) * getHingeRate(s, k);
    return P;
}

Vec2 FoldingWing::getTipPoint() const {
    return impl_->tip;
}

double FoldingWing::calcTipDeflection(const State& s) const {
    return impl_->plate->calcDeflection(s, impl_->tipPoint);
}

Vec3 FoldingWing::findTipLocationInGround(const State& s) const {
    return impl_->plate->findPointLocationInGround(s, impl_->tipPoint);
}

std::vector<RigidCoordinate> FoldingWing::getHingeCoordinates() const {
    std::vector<RigidCoordinate> c;
    for (int k = 0; k < getNumHinges(); ++k) {
        const HingeActuation::Mode m = impl_->options.hinges[size_t(k)].mode;
        if (m == HingeActuation::Mode::Free || m == HingeActuation::Mode::Servo)
            c.push_back({impl_->hingeBodies[size_t(k)], 0});
    }
    return c;
}

}  // namespace flexfold
