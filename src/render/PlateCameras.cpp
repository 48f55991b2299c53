#include "flexfold/render/PlateCameras.h"

#include <algorithm>
#include <stdexcept>

namespace flexfold {

namespace {

SimTK::Vec3 plateCentre(const Planform& pf) {
    return SimTK::Vec3(0.5 * pf.span_m, -0.5 * pf.rootChord_m, 0);
}

std::string joined(const std::vector<std::string>& names) {
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "\"" : ", \"") + n + "\"";
    return s;
}

}  // namespace

Camera makeCameraOnPlate(const FlexiblePlate& plate) {
    const Planform& pf = plate.getPlateModel().getPlanform();
    const SimTK::Vec3 target_F = plateCentre(pf);
    const SimTK::Vec3 dir = SimTK::Vec3(-0.45, -1.0, 0.8) / SimTK::Vec3(-0.45, -1.0, 0.8).norm();
    const double distance = 3.2 * std::max(pf.span_m, pf.rootChord_m);
    return Camera::fixedInBody(plate.getFrame().getMobilizedBodyIndex(), target_F + distance * dir,
                               target_F, SimTK::Vec3(0, 0, 1), 30 * SimTK::Pi / 180);
}

Camera makeCameraFollowingPlate(const FlexiblePlate& plate) {
    const Planform& pf = plate.getPlateModel().getPlanform();
    return Camera::followFace(plate.getFrame().getMobilizedBodyIndex(),
                              SimTK::Vec3(-0.35, -0.55, 1.0), plateCentre(pf));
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
