#pragma once
/** @file
 * Camera presets (isometric, front, side, top, follow a body) and an
 * explicit pinhole camera, with automatic framing of the scene.
 *
 * Pinhole model (what OffscreenRenderer draws): for a point p in Ground,
 * with eye e, forward f = (target − e)/|target − e|, right r = f × up / |…|
 * and camera up u = r × f,
 *   x_c = (p − e)·r,  y_c = (p − e)·u,  z_c = (p − e)·f  (depth, > 0 in view),
 *   ndc_x = x_c / (z_c tan(fov/2) aspect),  ndc_y = y_c / (z_c tan(fov/2)),
 *   pixel column = (ndc_x + 1)/2 · width,  pixel row (from the top) =
 *   (1 − ndc_y)/2 · height,
 * where fov is the VERTICAL field of view and aspect = width/height.
 *
 * Presets are defined relative to an "up" axis of Ground (default Y, as
 * Simbody's Visualizer; Z for aircraft-style models). With up = Y: front
 * looks along −Z (X to the right), side looks along −X (from +X; −Z to the
 * right), top looks down −Y (X to the right, −Z up the image), isometric
 * looks from the (+1, +1, +1) direction. With up = Z: front looks along +Y
 * from −Y (X to the right), side looks from +X, top looks down −Z (X to the
 * right, +Y up the image). Auto-fit places the target at the centre of the
 * scene's bounding box and moves the eye back along the view direction until
 * every corner of the box is inside the image, with a margin.
 *
 * Cameras that move with a body B (pose X_GB each frame):
 *  - followBody: target = origin of B (+ an offset in Ground), eye = target
 *    + an offset in GROUND; the view direction never turns, so a plate on B
 *    is seen edge-on when B turns its face away;
 *  - fixedInBody: eye, target and up given in B's frame and carried by X_GB
 *    (eye_G = X_GB·eye_B, …): the camera rides on the body like an on-board
 *    camera, the body stays still in the image and the world moves;
 *  - followFace: target = X_GB·target_B, eye = target + D·R_GB·d_B with
 *    d_B a direction in B (default the face normal +z of a plate's frame,
 *    tilted so the span and the deflection show), the image kept upright
 *    with Ground's up axis; auto-fit chooses D. The face is always seen
 *    from the same angle however B turns.
 */
#include <Simbody.h>

namespace flexfold {

/** A resolved camera: where it is, where it looks, and its clip range. */
struct CameraView {
    SimTK::Vec3 eye_G{0, 0, 5};     ///< eye position in Ground [m]
    SimTK::Vec3 target_G{0, 0, 0};  ///< looked-at point [m]
    SimTK::Vec3 up_G{0, 1, 0};      ///< up hint (need not be ⟂ to the view)
    double verticalFieldOfView_rad = 0.6;
    double near_m = 0.01;  ///< near clip distance [m], > 0
    double far_m = 100.0;  ///< far clip distance [m], > near

    /** Unit forward, right and camera-up vectors (see the file comment). */
    SimTK::Vec3 getForward() const;
    SimTK::Vec3 getRight() const;
    SimTK::Vec3 getCameraUp() const;

    /** Pixel coordinates (column, row from the top; pixel (i, j) covers
     * [i, i+1) × [j, j+1)) of p_G in a width × height image. Returns false
     * (and leaves `pixel` unchanged) if p_G is not in front of the eye. */
    bool project(const SimTK::Vec3& p_G, int width, int height, SimTK::Vec2& pixel) const;
};

/** How the renderer chooses the view each frame. A value type; cheap to copy. */
class Camera {
public:
    enum class Kind { Isometric, Front, Side, Top, FollowBody, LookAt, FixedInBody, FollowFace };

    /** Presets; auto-fit on, vertical field of view 30°, up axis Y. */
    static Camera isometric();
    static Camera front();
    static Camera side();
    static Camera top();
    /** The target follows the origin of `body` (plus `targetOffset_G`);
     * the eye stays at target + eyeOffset_G [m]. Auto-fit off (turn it on
     * to keep the direction but fit the distance to the scene). Throws
     * std::invalid_argument if `body` is invalid or eyeOffset_G is zero. */
    static Camera followBody(SimTK::MobilizedBodyIndex body, const SimTK::Vec3& eyeOffset_G,
                             const SimTK::Vec3& targetOffset_G = SimTK::Vec3(0));
    /** A camera carried by `body`: eye_B, target_B [m] and up_B are fixed in
     * the body's frame B (for a frame F fixed on B, pass X_BF·p_F and
     * R_BF·up_F). Auto-fit off (turn it on to keep the direction in B and
     * fit the distance). Throws std::invalid_argument if `body` is invalid,
     * eye and target coincide, up is zero or parallel to the view direction,
     * or the field of view is outside (0, π). */
    static Camera fixedInBody(SimTK::MobilizedBodyIndex body, const SimTK::Vec3& eye_B,
                              const SimTK::Vec3& target_B, const SimTK::Vec3& up_B,
                              double verticalFieldOfView_rad);
    /** Looks at `body`'s face from the direction viewDirection_B (from the
     * target towards the eye, in B's frame; the default sees a plate's
     * +z face from slightly behind and inboard), at target_B [m] in B; the
     * image stays upright with the up axis of Ground (setUpAxis). Auto-fit
     * on: the distance is fitted to the scene every frame (with a frozen
     * automatic view, the first frame's distance is kept). Throws
     * std::invalid_argument if `body` is invalid or the direction is zero
     * or not finite. */
    static Camera followFace(SimTK::MobilizedBodyIndex body,
                             const SimTK::Vec3& viewDirection_B = SimTK::Vec3(-0.35, -0.55, 1.0),
                             const SimTK::Vec3& target_B = SimTK::Vec3(0));
    /** An explicit camera. Auto-fit off. Throws std::invalid_argument if eye
     * and target coincide, up is zero or parallel to the view direction, or
     * the field of view is outside (0, π). */
    static Camera lookAt(const SimTK::Vec3& eye_G, const SimTK::Vec3& target_G,
                         const SimTK::Vec3& up_G, double verticalFieldOfView_rad);

    /** Vertical field of view [rad], in (0, π); throws otherwise. */
    Camera& setVerticalFieldOfView(double fov_rad);
    /** Frame the scene's bounding box every frame (see file comment). */
    Camera& setAutoFit(bool autoFit);
    /** Margin factor of the fit, ≥ 1 (1: the box touches the image edge);
     * default 1.15. Throws std::invalid_argument otherwise. */
    Camera& setFitMargin(double margin);
    /** Up axis of Ground for the presets, followBody and followFace (X, Y or Z). */
    Camera& setUpAxis(SimTK::CoordinateAxis upAxis);
    /** Presets without auto-fit: the point looked at [m] and the eye's
     * distance from it [m] (> 0; default origin and 5 m); the distance is
     * also followFace's without auto-fit. */
    Camera& setTarget(const SimTK::Vec3& target_G);
    Camera& setDistance(double distance_m);

    Kind getKind() const { return kind; }
    bool getAutoFit() const { return autoFit; }
    double getVerticalFieldOfView() const { return fov; }
    double getFitMargin() const { return margin; }
    SimTK::CoordinateAxis getUpAxis() const { return upAxis; }
    SimTK::MobilizedBodyIndex getFollowedBody() const { return body; }
    /** True for the cameras that move with a body (FollowBody, FixedInBody,
     * FollowFace): resolve() needs that body's pose. */
    bool followsBody() const {
        return kind == Kind::FollowBody || kind == Kind::FixedInBody || kind == Kind::FollowFace;
    }

    /** Unit vector from the target towards the eye, and the up hint, that
     * this camera uses, in Ground, for the followed body at pose X_GB
     * (ignored by the cameras that follow no body). */
    SimTK::Vec3 getViewDirection(const SimTK::Transform& X_GB = SimTK::Transform()) const;
    SimTK::Vec3 getUpHint(const SimTK::Transform& X_GB = SimTK::Transform()) const;

    /** Resolves the view for a scene bounded by [sceneMin_G, sceneMax_G]
     * (an empty box, min > max, is treated as the unit cube about the
     * origin), an image aspect ratio width/height, and for the cameras that
     * follow a body that body's pose X_GB. Clip planes are set from the box;
     * the renderer widens them to include everything it draws. */
    CameraView resolve(const SimTK::Vec3& sceneMin_G, const SimTK::Vec3& sceneMax_G, double aspect,
                       const SimTK::Transform& X_GB) const;
    /** As above with X_GB a pure translation to followedOrigin_G. */
    CameraView resolve(const SimTK::Vec3& sceneMin_G, const SimTK::Vec3& sceneMax_G, double aspect,
                       const SimTK::Vec3& followedOrigin_G = SimTK::Vec3(0)) const;

private:
    Camera() = default;
    Kind kind = Kind::Isometric;
    bool autoFit = true;
    double fov = 30.0 * SimTK::Pi / 180.0;
    double margin = 1.15;
    SimTK::CoordinateAxis upAxis = SimTK::YAxis;
    SimTK::Vec3 target{0, 0, 0};
    double distance = 5.0;
    SimTK::Vec3 eye{0, 0, 5};           // LookAt, FixedInBody (in B)
    SimTK::Vec3 up{0, 1, 0};            // LookAt, FollowBody, FixedInBody (in B)
    SimTK::Vec3 eyeOffset{3, 3, 3};     // FollowBody (in G); FollowFace: direction in B
    SimTK::Vec3 targetOffset{0, 0, 0};  // FollowBody (in G); FixedInBody, FollowFace (in B)
    SimTK::MobilizedBodyIndex body;
};

}  // namespace flexfold
