#include "flexfold/element/PlatePointFrame.h"

#include "element/internal/PlatePointConstraints.h"
#include "util/Require.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flexfold {

using namespace SimTK;
using internal::num;
using internal::PlateDataAccess;
using internal::PlatePointData;

namespace internal {
SimbodyMatterSubsystem& updMatterOf(const PlateData& d);  // PlatePointSupport.cpp
}

PlatePointFrame::PlatePointFrame(FlexiblePlate& plate, double x, double y,
                                 const MassProperties& mp) {
    const std::string what = "PlatePointFrame";
    internal::checkPlatePointCall(plate, x, y, what);
    const double m = mp.getMass();
    const Vec3& c = mp.getMassCenter();
    const Mat33 I = mp.getUnitInertia().toMat33();
    bool finite =
        std::isfinite(m) && std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) finite = finite && std::isfinite(I(i, j));
    if (!finite)
        throw std::invalid_argument(what + ": the follower's mass properties (mass " + num(m) +
                                    " kg) are not finite");
    if (m < 0)
        throw std::invalid_argument(what + ": the follower's mass " + num(m) +
                                    " kg is negative; allowed: mass >= 0 (with mass 0, weld a "
                                    "body with mass and inertia to it)");
    plate_ = PlateDataAccess::get(plate);
    point_ = PlatePointData::make(*plate_, x, y);
    SimbodyMatterSubsystem& matter = internal::updMatterOf(*plate_);
    MobilizedBody& lamina = matter.updMobilizedBody(plate_->lamina);
    // q = 0 puts M at P's undeformed location with F's orientation.
    MobilizedBody::Free M(lamina, Transform(Vec3(x, y, 0)), Body::Rigid(mp), Transform());
    body_ = M.getMobilizedBodyIndex();
    Constraint::Custom cons(new internal::PlateFrameConstraint(matter, plate_, point_, M));
    constraint_ = cons.getConstraintIndex();
}

double PlatePointFrame::getX_m() const {
    return point_->x;
}
double PlatePointFrame::getY_m() const {
    return point_->y;
}
const MobilizedBody& PlatePointFrame::getBody() const {
    return plate_->matter->getMobilizedBody(body_);
}
MobilizedBody& PlatePointFrame::updBody() {
    return internal::updMatterOf(*plate_).updMobilizedBody(body_);
}
const Constraint& PlatePointFrame::getConstraint() const {
    return plate_->matter->getConstraint(constraint_);
}

namespace {
void requireStage(const internal::PlateData& d, const State& s, Stage stage, const char* what) {
    if (!d.matter->getSystem().systemTopologyHasBeenRealized() || s.getSystemStage() < stage)
        throw std::logic_error(std::string("PlatePointFrame::") + what +
                               ": the state is not realized to " + stage.getName() +
                               " stage (call realizeTopology() first and realize the state it "
                               "returns)");
}
}  // namespace

Transform PlatePointFrame::calcSurfaceFrameInPlate(const State& s) const {
    requireStage(*plate_, s, Stage::Model, "calcSurfaceFrameInPlate");
    Transform X_FP;
    internal::calcSurfaceFrame(*plate_, *point_, s, X_FP, nullptr);
    return X_FP;
}

SpatialVec PlatePointFrame::calcSurfaceFrameVelocityInPlate(const State& s) const {
    requireStage(*plate_, s, Stage::Model, "calcSurfaceFrameVelocityInPlate");
    Transform X_FP;
    SpatialVec V_FP;
    internal::calcSurfaceFrame(*plate_, *point_, s, X_FP, &V_FP);
    return V_FP;
}

void PlatePointFrame::setBodyToFollow(State& s) const {
    requireStage(*plate_, s, Stage::Model, "setBodyToFollow");
    Transform X_FP;
    SpatialVec V_FP;
    internal::calcSurfaceFrame(*plate_, *point_, s, X_FP, &V_FP);
    const MobilizedBody& M = getBody();
    // The Free mobilizer's inboard frame is at (x, y, 0) on F, aligned with F.
    const Vec3 p0(point_->x, point_->y, 0);
    M.setQToFitTransform(s, Transform(X_FP.R(), X_FP.p() - p0));
    M.setUToFitVelocity(s, V_FP);
}

double PlatePointFrame::calcPositionError(const State& s) const {
    requireStage(*plate_, s, Stage::Position, "calcPositionError");
    const Vector e = getConstraint().getPositionErrorsAsVector(s);
    double m = 0;
    for (int i = 0; i < e.size(); ++i) m = std::max(m, std::abs(e[i]));
    return m;
}

}  // namespace flexfold
