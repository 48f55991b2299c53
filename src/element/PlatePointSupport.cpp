#include "flexfold/element/PlatePointSupport.h"

#include "element/internal/PlatePointConstraints.h"
#include "util/Require.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace flexfold {

using namespace SimTK;
using internal::num;
using internal::PlateData;
using internal::PlateDataAccess;
using internal::PlatePointData;

namespace internal {
SimbodyMatterSubsystem& updMatterOf(const PlateData& d) {
    // The plate was built on a writable body of this subsystem; PlateData
    // keeps it const because the plate's elements only read it.
    return const_cast<SimbodyMatterSubsystem&>(*d.matter);
}
}  // namespace internal

namespace {

std::string vecText(const Vec3& v) {
    return "(" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + ")";
}

void checkOtherBody(const PlateData& d, const MobilizedBody& body, const std::string& what) {
    if (!body.isInSubsystem())
        throw std::invalid_argument(what + ": the other body is not part of a matter subsystem");
    if (&body.getMatterSubsystem() != d.matter)
        throw std::invalid_argument(what + ": the other body (MobilizedBodyIndex " +
                                    std::to_string(int(body.getMobilizedBodyIndex())) +
                                    ") belongs to another System than the plate");
    const MobilizedBodyIndex b = body.getMobilizedBodyIndex();
    if (b == d.lamina || std::find(d.carriers.begin(), d.carriers.end(), b) != d.carriers.end())
        throw std::invalid_argument(
            what + ": the other body (MobilizedBodyIndex " + std::to_string(int(b)) +
            ") is the plate's own lamina or one of its carriers; support the plate on another "
            "body, its host or Ground");
}

void checkFinite(const Vec3& v, const std::string& what, const char* name) {
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
        throw std::invalid_argument(what + ": " + name + " = " + vecText(v) + " is not finite");
}

}  // namespace

PlatePointSupport PlatePointSupport::ball(FlexiblePlate& plate, double x, double y,
                                          const MobilizedBody& body, const Vec3& p_BS) {
    const std::string what = "PlatePointSupport::ball";
    internal::checkPlatePointCall(plate, x, y, what);
    const auto& d = PlateDataAccess::get(plate);
    checkOtherBody(*d, body, what);
    checkFinite(p_BS, what, "p_BS");
    SimbodyMatterSubsystem& matter = internal::updMatterOf(*d);
    Constraint::Custom c(new internal::PlatePointLocationConstraint(
        matter, d, PlatePointData::make(*d, x, y), body, 3,
        std::array<Vec3, 3>{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}, p_BS));
    return PlatePointSupport(matter, c.getConstraintIndex(), Kind::Ball, x, y, Vec3(0));
}

PlatePointSupport PlatePointSupport::pointInPlane(FlexiblePlate& plate, double x, double y,
                                                  const MobilizedBody& body, const Vec3& normal_B,
                                                  double height) {
    const std::string what = "PlatePointSupport::pointInPlane";
    internal::checkPlatePointCall(plate, x, y, what);
    const auto& d = PlateDataAccess::get(plate);
    checkOtherBody(*d, body, what);
    checkFinite(normal_B, what, "normal_B");
    const double len = normal_B.norm();
    if (!(len > 0))
        throw std::invalid_argument(what + ": normal_B = " + vecText(normal_B) +
                                    " must be a non-zero vector (the plane's normal in the body)");
    if (!std::isfinite(height))
        throw std::invalid_argument(what + ": height_m = " + num(height) + " is not finite");
    SimbodyMatterSubsystem& matter = internal::updMatterOf(*d);
    const UnitVec3 n(normal_B / len);
    Constraint::Custom c(new internal::PlatePointLocationConstraint(
        matter, d, PlatePointData::make(*d, x, y), body, 1,
        std::array<Vec3, 3>{n.asVec3(), Vec3(0), Vec3(0)}, Vec3(height, 0, 0)));
    return PlatePointSupport(matter, c.getConstraintIndex(), Kind::PointInPlane, x, y, n.asVec3());
}

const Constraint& PlatePointSupport::getConstraint() const {
    return matter_->getConstraint(index_);
}

double PlatePointSupport::calcPositionError(const State& s) const {
    const Vector e = getConstraint().getPositionErrorsAsVector(s);
    double m = 0;
    for (int i = 0; i < e.size(); ++i) m = std::max(m, std::abs(e[i]));
    return m;
}

Vec3 PlatePointSupport::findForceOnPlateInGround(const State& s) const {
    const Constraint& c = getConstraint();
    const Vector lambda = c.getMultipliersAsVector(s);
    const Rotation& R_GA = c.getAncestorMobilizedBody().getBodyRotation(s);
    // Simbody's multipliers enter as M u̇ + Gᵀλ = f: the constraint's force
    // is −Gᵀλ, which on the plate at P is −λ (ball) or −λ n (plane).
    if (kind_ == Kind::Ball) return -(R_GA * Vec3(lambda[0], lambda[1], lambda[2]));
    const MobilizedBody& B = c.getMobilizedBodyFromConstrainedBody(
        ConstrainedBodyIndex(c.getNumConstrainedBodies() - 1));
    return -lambda[0] * (B.getBodyRotation(s) * normal_B_);
}

}  // namespace flexfold
