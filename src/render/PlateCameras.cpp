#include "flexfold/render/PlateCameras.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flexfold {

namespace {

const double kFieldOfView_rad = 30 * SimTK::Pi / 180;
constexpr double kFitMargin = 1.15;
// Deflection kept in view, either side of the plane, as a fraction of the
// planform's larger in-plane size.
constexpr double kDeflectionAllowance = 0.25;

/** The planform's centre of area c_F, in F (z = 0). */
SimTK::Vec3 plateCentre(const PlateModel& model) {
    const Eigen::Vector2d c = model.getCenterOfMass();  // uniform plate: centre of area
    return SimTK::Vec3(c[0], c[1], 0);
}

/** The eye's distance from c_F at which the planform's bounding box in F,
 * deflected by kDeflectionAllowance either side, fits the vertical field of
 * view with kFitMargin from any direction (its bounding sphere about c_F
 * fits). */
double framingDistance(const Planform& pf, const SimTK::Vec3& c_F) {
    const double a = pf.span_m;
    const double yMin = std::min(0.0, pf.leadingEdgeY(a));
    const double yMax = std::max(pf.rootChord_m, pf.trailingEdgeY(a));
    const double dz = kDeflectionAllowance * std::max(a, yMax - yMin);
    double radius = 0;
    for (int k = 0; k < 8; ++k) {
        const SimTK::Vec3 corner((k & 1) ? a : 0.0, (k & 2) ? yMax : yMin, (k & 4) ? dz : -dz);
        radius = std::max(radius, (corner - c_F).norm());
    }
    return kFitMargin * radius / std::sin(0.5 * kFieldOfView_rad);
}

std::string joined(const std::vector<std::string>& names) {
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "\"" : ", \"") + n + "\"";
    return s;
}

}  // namespace

Camera makeCameraOnPlate(const FlexiblePlate& plate) {
    const PlateModel& model = plate.getPlateModel();
    const SimTK::Vec3 target_F = plateCentre(model);
    const SimTK::Vec3 dir = SimTK::Vec3(-0.45, 1.0, 0.8) / SimTK::Vec3(-0.45, 1.0, 0.8).norm();
    const double distance = framingDistance(model.getPlanform(), target_F);
    return Camera::fixedInBody(plate.getFrame().getMobilizedBodyIndex(), target_F + distance * dir,
                               target_F, SimTK::Vec3(0, 0, 1), kFieldOfView_rad);
}

Camera makeCameraFollowingPlate(const FlexiblePlate& plate) {
    const PlateModel& model = plate.getPlateModel();
    const SimTK::Vec3 target_F = plateCentre(model);
    Camera cam = Camera::followFace(plate.getFrame().getMobilizedBodyIndex(),
                                    SimTK::Vec3(-0.35, 0.55, 1.0), target_F);
    // Not fitted to the scene, which holds the host model too: framed on
    // the plate.
    return cam.setVerticalFieldOfView(kFieldOfView_rad)
        .setAutoFit(false)
        .setDistance(framingDistance(model.getPlanform(), target_F));
}

const std::vector<std::string>& cameraNames() {
    static const std::vector<std::string> names{"isometric", "front",    "side",
                                                "top",       "on-plate", "follow-plate"};
    return names;
}

Camera cameraFromName(const std::string& name, const FlexiblePlate* plate,
                      SimTK::CoordinateAxis upAxis) {
    Camera cam = Camera::isometric();
    if (name == "isometric") {
    } else if (name == "front") {
        cam = Camera::front();
    } else if (name == "side") {
        cam = Camera::side();
    } else if (name == "top") {
        cam = Camera::top();
    } else if (name == "on-plate" || name == "follow-plate") {
        if (!plate) {
            throw std::invalid_argument("cameraFromName: camera \"" + name +
                                        "\" needs a plate to look at");
        }
        cam = name == "on-plate" ? makeCameraOnPlate(*plate) : makeCameraFollowingPlate(*plate);
    } else {
        throw std::invalid_argument("cameraFromName: camera \"" + name +
                                    "\" is not known (allowed: " + joined(cameraNames()) + ")");
    }
    return cam.setUpAxis(upAxis);
}

OffscreenRenderer::AutomaticView automaticViewFromName(const std::string& name) {
    using V = OffscreenRenderer::AutomaticView;
    if (name == "every-frame") return V::EveryFrame;
    if (name == "frozen") return V::Frozen;
    if (name == "growing") return V::Growing;
    throw std::invalid_argument("automaticViewFromName: automatic view \"" + name +
                                "\" is not known (allowed: \"every-frame\", \"frozen\", "
                                "\"growing\")");
}

}  // namespace flexfold
