#include "flexfold/render/Camera.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace flexfold {

namespace {

SimTK::Vec3 unit(const SimTK::Vec3& v) {
    const double n = v.norm();
    return n > 0 ? SimTK::Vec3(v / n) : SimTK::Vec3(0);
}

// Right, up and "front" (towards the viewer of the front view) axes for a
// Ground up axis; right × up = front.
void presetAxes(SimTK::CoordinateAxis upAxis, SimTK::Vec3& R, SimTK::Vec3& U, SimTK::Vec3& F) {
    if (upAxis == SimTK::ZAxis) {
        R = SimTK::Vec3(1, 0, 0);
        U = SimTK::Vec3(0, 0, 1);
        F = SimTK::Vec3(0, -1, 0);
    } else if (upAxis == SimTK::XAxis) {
        R = SimTK::Vec3(0, 1, 0);
        U = SimTK::Vec3(1, 0, 0);
        F = SimTK::Vec3(0, 0, -1);
    } else {
        R = SimTK::Vec3(1, 0, 0);
        U = SimTK::Vec3(0, 1, 0);
        F = SimTK::Vec3(0, 0, 1);
    }
}

std::string fmt(double x) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.6g", x);
    return buf;
}

void checkFov(double fov, const char* who) {
    if (!(fov > 0 && fov < SimTK::Pi)) {
        throw std::invalid_argument(std::string(who) + ": vertical field of view " + fmt(fov) +
                                    " rad is outside the allowed range (0, pi)");
    }
}

// Orthonormal camera basis from a direction towards the eye and an up hint;
// falls back to another hint when they are (nearly) parallel.
void basis(const SimTK::Vec3& towardsEye, const SimTK::Vec3& upHint, SimTK::Vec3& f, SimTK::Vec3& r,
           SimTK::Vec3& u) {
    f = unit(-towardsEye);
    SimTK::Vec3 up = unit(upHint);
    if (std::abs(SimTK::dot(f, up)) > 0.9999 || up.norm() == 0) {
        up = std::abs(f[1]) < 0.9 ? SimTK::Vec3(0, 1, 0) : SimTK::Vec3(0, 0, -1);
    }
    r = unit(SimTK::cross(f, up));
    u = SimTK::cross(r, f);
}

}  // namespace

// ------------------------------------------------------------ CameraView ----
SimTK::Vec3 CameraView::getForward() const {
    return unit(target_G - eye_G);
}

SimTK::Vec3 CameraView::getRight() const {
    SimTK::Vec3 f, r, u;
    basis(eye_G - target_G, up_G, f, r, u);
    return r;
}

SimTK::Vec3 CameraView::getCameraUp() const {
    SimTK::Vec3 f, r, u;
    basis(eye_G - target_G, up_G, f, r, u);
    return u;
}

bool CameraView::project(const SimTK::Vec3& p_G, int width, int height, SimTK::Vec2& pixel) const {
    SimTK::Vec3 f, r, u;
    basis(eye_G - target_G, up_G, f, r, u);
    const SimTK::Vec3 d = p_G - eye_G;
    const double z = SimTK::dot(d, f);
    if (!(z > 0)) return false;
    const double t = std::tan(0.5 * verticalFieldOfView_rad);
    const double aspect = static_cast<double>(width) / height;
    const double nx = SimTK::dot(d, r) / (z * t * aspect);
    const double ny = SimTK::dot(d, u) / (z * t);
    pixel = SimTK::Vec2(0.5 * (nx + 1.0) * width, 0.5 * (1.0 - ny) * height);
    return true;
}

// ---------------------------------------------------------------- Camera ----
Camera Camera::isometric() {
    Camera c;
    c.kind = Kind::Isometric;
    return c;
}

Camera Camera::front() {
    Camera c;
    c.kind = Kind::Front;
    return c;
}

Camera Camera::side() {
    Camera c;
    c.kind = Kind::Side;
    return c;
}

Camera Camera::top() {
    Camera c;
    c.kind = Kind::Top;
    return c;
}

Camera Camera::followBody(SimTK::MobilizedBodyIndex b, const SimTK::Vec3& eyeOffset_G,
                          const SimTK::Vec3& targetOffset_G) {
    if (!b.isValid()) {
        throw std::invalid_argument("Camera::followBody: the MobilizedBodyIndex is invalid");
    }
    if (!(eyeOffset_G.norm() > 0) || !std::isfinite(eyeOffset_G.norm())) {
        throw std::invalid_argument("Camera::followBody: eyeOffset_G must be finite and non-zero");
    }
    Camera c;
    c.kind = Kind::FollowBody;
    c.autoFit = false;
    c.body = b;
    c.eyeOffset = eyeOffset_G;
    c.targetOffset = targetOffset_G;
    c.up = SimTK::Vec3(0, 1, 0);
    return c;
}

Camera Camera::fixedInBody(SimTK::MobilizedBodyIndex b, const SimTK::Vec3& eye_B,
                           const SimTK::Vec3& target_B, const SimTK::Vec3& up_B, double fov_rad) {
    if (!b.isValid()) {
        throw std::invalid_argument("Camera::fixedInBody: the MobilizedBodyIndex is invalid");
    }
    Camera c = lookAt(eye_B, target_B, up_B, fov_rad);  // the same checks, in B
    c.kind = Kind::FixedInBody;
    c.body = b;
    c.targetOffset = target_B;
    return c;
}

Camera Camera::followFace(SimTK::MobilizedBodyIndex b, const SimTK::Vec3& viewDirection_B,
                          const SimTK::Vec3& target_B) {
    if (!b.isValid()) {
        throw std::invalid_argument("Camera::followFace: the MobilizedBodyIndex is invalid");
    }
    if (!(viewDirection_B.norm() > 0) || !std::isfinite(viewDirection_B.norm())) {
        throw std::invalid_argument(
            "Camera::followFace: the view direction must be finite and non-zero");
    }
    if (!std::isfinite(target_B.norm())) {
        throw std::invalid_argument("Camera::followFace: the target must be finite");
    }
    Camera c;
    c.kind = Kind::FollowFace;
    c.autoFit = true;
    c.body = b;
    c.eyeOffset = unit(viewDirection_B);
    c.targetOffset = target_B;
    return c;
}

Camera Camera::lookAt(const SimTK::Vec3& eye_G, const SimTK::Vec3& target_G,
                      const SimTK::Vec3& up_G, double fov_rad) {
    checkFov(fov_rad, "Camera::lookAt");
    const SimTK::Vec3 d = target_G - eye_G;
    if (!(d.norm() > 0) || !std::isfinite(d.norm())) {
        throw std::invalid_argument("Camera::lookAt: eye and target must be finite and distinct");
    }
    if (!(up_G.norm() > 0) || std::abs(SimTK::dot(unit(d), unit(up_G))) > 0.9999) {
        throw std::invalid_argument(
            "Camera::lookAt: the up vector must be non-zero and not parallel to the view "
            "direction");
    }
    Camera c;
    c.kind = Kind::LookAt;
    c.autoFit = false;
    c.eye = eye_G;
    c.target = target_G;
    c.up = up_G;
    c.fov = fov_rad;
    return c;
}

Camera& Camera::setVerticalFieldOfView(double fov_rad) {
    checkFov(fov_rad, "Camera::setVerticalFieldOfView");
    fov = fov_rad;
    return *this;
}

Camera& Camera::setAutoFit(bool a) {
    autoFit = a;
    return *this;
}

Camera& Camera::setFitMargin(double m) {
    if (!(m >= 1.0) || !std::isfinite(m)) {
        throw std::invalid_argument("Camera::setFitMargin: margin " + fmt(m) +
                                    " is outside the allowed range [1, inf)");
    }
    margin = m;
    return *this;
}

Camera& Camera::setUpAxis(SimTK::CoordinateAxis a) {
    upAxis = a;
    if (kind == Kind::FollowBody) up = SimTK::Vec3(SimTK::UnitVec3(a));
    return *this;
}

Camera& Camera::setTarget(const SimTK::Vec3& t) {
    if (!std::isfinite(t.norm())) {
        throw std::invalid_argument("Camera::setTarget: the target must be finite");
    }
    target = t;
    return *this;
}

Camera& Camera::setDistance(double d) {
    if (!(d > 0) || !std::isfinite(d)) {
        throw std::invalid_argument("Camera::setDistance: distance " + fmt(d) +
                                    " m is outside the allowed range (0, inf)");
    }
    distance = d;
    return *this;
}

SimTK::Vec3 Camera::getViewDirection(const SimTK::Transform& X_GB) const {
    SimTK::Vec3 R, U, F;
    presetAxes(upAxis, R, U, F);
    switch (kind) {
        case Kind::Isometric:
            return unit(R + U + F);
        case Kind::Front:
            return F;
        case Kind::Side:
            return R;
        case Kind::Top:
            return U;
        case Kind::FollowBody:
            return unit(eyeOffset);
        case Kind::LookAt:
            return unit(eye - target);
        case Kind::FixedInBody:
            return unit(X_GB.R() * (eye - targetOffset));
        case Kind::FollowFace:
            return unit(X_GB.R() * eyeOffset);
    }
    return F;
}

SimTK::Vec3 Camera::getUpHint(const SimTK::Transform& X_GB) const {
    SimTK::Vec3 R, U, F;
    presetAxes(upAxis, R, U, F);
    switch (kind) {
        case Kind::Top:
            return -F;
        case Kind::LookAt:
            return up;
        case Kind::FollowBody:
            return up;
        case Kind::FixedInBody:
            return X_GB.R() * up;
        default:
            return U;
    }
}

CameraView Camera::resolve(const SimTK::Vec3& sceneMin_G, const SimTK::Vec3& sceneMax_G,
                           double aspect, const SimTK::Vec3& followedOrigin_G) const {
    return resolve(sceneMin_G, sceneMax_G, aspect, SimTK::Transform(followedOrigin_G));
}

CameraView Camera::resolve(const SimTK::Vec3& sceneMin_G, const SimTK::Vec3& sceneMax_G,
                           double aspect, const SimTK::Transform& X_GB) const {
    const SimTK::Vec3& followedOrigin_G = X_GB.p();
    if (!(aspect > 0) || !std::isfinite(aspect)) {
        throw std::invalid_argument("Camera::resolve: aspect ratio " + fmt(aspect) +
                                    " is outside the allowed range (0, inf)");
    }
    SimTK::Vec3 lo = sceneMin_G, hi = sceneMax_G;
    if (!(lo[0] <= hi[0] && lo[1] <= hi[1] && lo[2] <= hi[2])) {
        lo = SimTK::Vec3(-0.5);
        hi = SimTK::Vec3(0.5);
    }
    if ((hi - lo).norm() < 1e-9) {
        lo -= SimTK::Vec3(0.5);
        hi += SimTK::Vec3(0.5);
    }
    const SimTK::Vec3 centre = 0.5 * (lo + hi);
    const SimTK::Vec3 dir = getViewDirection(X_GB);
    const SimTK::Vec3 upHint = getUpHint(X_GB);

    CameraView v;
    v.verticalFieldOfView_rad = fov;
    v.up_G = upHint;

    SimTK::Vec3 f, r, u;
    basis(dir, upHint, f, r, u);
    const double t = std::tan(0.5 * fov);
    const double tx = t * aspect / margin;
    const double ty = t / margin;
    auto fitDistance = [&](const SimTK::Vec3& tgt) {
        double D = 0;
        double zmax = -1e300;
        for (int k = 0; k < 8; ++k) {
            const SimTK::Vec3 q((k & 1) ? hi[0] : lo[0], (k & 2) ? hi[1] : lo[1],
                                (k & 4) ? hi[2] : lo[2]);
            const SimTK::Vec3 d = q - tgt;
            const double x = SimTK::dot(d, r);
            const double y = SimTK::dot(d, u);
            const double z = SimTK::dot(d, dir);
            D = std::max(D, z + std::abs(x) / tx);
            D = std::max(D, z + std::abs(y) / ty);
            zmax = std::max(zmax, z);
        }
        return std::max(D, zmax + 1e-3 * (hi - lo).norm());
    };

    switch (kind) {
        case Kind::Isometric:
        case Kind::Front:
        case Kind::Side:
        case Kind::Top: {
            v.target_G = autoFit ? centre : target;
            const double D = autoFit ? fitDistance(v.target_G) : distance;
            v.eye_G = v.target_G + D * dir;
            break;
        }
        case Kind::FollowBody: {
            v.target_G = followedOrigin_G + targetOffset;
            const double D = autoFit ? fitDistance(v.target_G) : eyeOffset.norm();
            v.eye_G = v.target_G + D * dir;
            break;
        }
        case Kind::FixedInBody: {
            v.target_G = X_GB * targetOffset;
            const double D = autoFit ? fitDistance(v.target_G) : (eye - targetOffset).norm();
            v.eye_G = v.target_G + D * dir;
            break;
        }
        case Kind::FollowFace: {
            v.target_G = X_GB * targetOffset;
            const double D = autoFit ? fitDistance(v.target_G) : distance;
            v.eye_G = v.target_G + D * dir;
            break;
        }
        case Kind::LookAt: {
            if (autoFit) {
                v.target_G = centre;
                v.eye_G = centre + fitDistance(centre) * dir;
            } else {
                v.target_G = target;
                v.eye_G = eye;
            }
            break;
        }
    }
    // Clip range from the box's corners.
    double zmin = 1e300, zmax = -1e300;
    for (int k = 0; k < 8; ++k) {
        const SimTK::Vec3 q((k & 1) ? hi[0] : lo[0], (k & 2) ? hi[1] : lo[1],
                            (k & 4) ? hi[2] : lo[2]);
        const double z = SimTK::dot(q - v.eye_G, f);
        zmin = std::min(zmin, z);
        zmax = std::max(zmax, z);
    }
    v.far_m = std::max(zmax * 1.05, 1e-3) + 1e-6;
    v.near_m = zmin > 0 ? 0.95 * zmin : v.far_m * 1e-3;
    v.near_m = std::max(v.near_m, v.far_m * 1e-4);
    return v;
}

}  // namespace flexfold
