#pragma once
/** @file
 * Headless (OSMesa) renderer for any Simbody MultibodySystem: draws the
 * system's DecorativeGeometry, user DecorationGenerators and deformed
 * surfaces (ShadedSurface) coloured by a scalar field, into an RGB Image.
 *
 * What is drawn for a State s realized to stage g ≥ Stage::Position (a
 * State below Position is copied and realized to Position first):
 *  1. the geometry of system.calcDecorativeGeometryAndAppend(s, k, ·) for
 *     every stage k from Topology to g, as Simbody's Visualizer collects it;
 *  2. the decorations added with addDecoration() (fixed, in Ground unless
 *     their body id says otherwise);
 *  3. what every registered DecorationGenerator appends for s;
 *  4. the surfaces of every registered SurfaceSource, smooth-shaded and
 *     coloured through a colour map (with a colour bar and min/max labels).
 * Each DecorativeGeometry G on body B is placed at X_GB(s)·X_BD with its
 * scale factors, colour, opacity, representation (points, wireframe,
 * surface), resolution and line thickness. Text is drawn with a built-in
 * 5×7 bitmap font, facing the camera. Anything that cannot be drawn (an
 * empty or unknown DecorativeGeometry kind, a mesh file that does not load,
 * a body id outside the system, non-finite coordinates) is skipped with ONE
 * warning per kind through the warning sink (default: std::cerr).
 *
 * Anti-aliasing: the scene is rendered at factor·width × factor·height and
 * box-filtered down in integer arithmetic (supersampling), which is exact
 * and deterministic; factor 1 turns it off. Output is deterministic: the
 * same inputs give the same pixels and the same PNG bytes.
 *
 * OSMesa facts honoured here: libOSMesa alone provides GL (never libGL);
 * glFinish() before reading; the buffer's rows are bottom-first and are
 * flipped into the Image's top-first order; no multisampled default
 * framebuffer (hence supersampling). All GL calls happen inside render(),
 * on the calling thread; one renderer must not be used from two threads at
 * once. Several renderers may exist in one thread.
 */
#include "flexfold/render/Camera.h"
#include "flexfold/render/ColorMap.h"
#include "flexfold/render/Image.h"
#include "flexfold/render/ShadedSurface.h"

#include <Simbody.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace flexfold {

/** Two directional lights fixed to the camera plus ambient light. Directions
 * point from the scene TOWARDS the light, in camera coordinates (x right,
 * y up, z towards the viewer). Colours are RGB in [0, 1]. */
struct Lighting {
    SimTK::Vec3 keyDirection_C{-0.45, 0.65, 0.62};
    SimTK::Vec3 keyColor{0.72, 0.72, 0.70};
    SimTK::Vec3 fillDirection_C{0.65, 0.05, 0.45};
    SimTK::Vec3 fillColor{0.26, 0.27, 0.30};
    SimTK::Vec3 ambient{0.30, 0.30, 0.32};
    double specular = 0.22;   ///< strength of the white highlight, [0, 1]
    double shininess = 40.0;  ///< Phong exponent, [1, 128]
};

/** A ground grid on the plane {p : p·n = height} with n the chosen axis.
 * Spacing 0 picks a 1-2-5 step of about a tenth of the scene's size; the
 * grid covers the scene's footprint with a border and fades towards its
 * edge. Every fifth line is darker. */
struct GroundGrid {
    bool show = true;
    SimTK::CoordinateAxis normalAxis = SimTK::YAxis;
    /** true: the plane sits just below the lowest point of the scene along
     * the axis; false: at `height_m`. */
    bool autoHeight = true;
    double height_m = 0.0;
    double spacing_m = 0.0;  ///< ≥ 0; 0 = automatic
    SimTK::Vec3 color{0.42, 0.45, 0.50};
    double opacity = 0.45;  ///< (0, 1]
};

/** How surface scalars map to colours, and the colour bar. */
struct ScalarColoring {
    enum class Range {
        Symmetric,  ///< [−m, m] with m = max |scalar| over all surfaces (signed fields)
        MinMax,     ///< [min, max] over all surfaces
        Fixed,      ///< [fixedMin, fixedMax] (animations: the same colours every frame)
    };
    ColorMap map = ColorMap::CoolWarm;
    Range range = Range::Symmetric;
    double fixedMin = -1.0;
    double fixedMax = 1.0;
    bool showColorBar = true;
    std::string label;        ///< drawn above the bar, e.g. "w [mm]"
    double labelScale = 1.0;  ///< numbers on the bar are scalar·labelScale (e.g. 1000 for mm)
};

class OffscreenRenderer {
public:
    using WarningSink = std::function<void(const std::string&)>;

    /** width_px × height_px image (each in [1, 8192]), antialiasing factor in
     * [1, 4] (1 = off; supersampling factor per axis, the supersampled image
     * at most 16384 wide and high), background colour RGB in [0, 1].
     * Throws std::invalid_argument naming the bad value and the allowed
     * range. No GL work happens until the first render(). */
    OffscreenRenderer(int width_px, int height_px, int antialiasing = 2,
                      const SimTK::Vec3& background = SimTK::Vec3(1.0));
    ~OffscreenRenderer();
    OffscreenRenderer(const OffscreenRenderer&) = delete;
    OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;
    OffscreenRenderer(OffscreenRenderer&&) noexcept;
    OffscreenRenderer& operator=(OffscreenRenderer&&) noexcept;

    // ------------------------------------------------------------ setup --
    /** Image size (same limits as the constructor). */
    OffscreenRenderer& setImageSize(int width_px, int height_px);
    OffscreenRenderer& setAntialiasing(int factor);
    /** A plain background colour (RGB in [0, 1]); turns off the gradient. */
    OffscreenRenderer& setBackground(const SimTK::Vec3& rgb);
    /** A vertical gradient from `top` to `bottom` (RGB in [0, 1]). */
    OffscreenRenderer& setBackgroundGradient(const SimTK::Vec3& top, const SimTK::Vec3& bottom);
    OffscreenRenderer& setCamera(const Camera& camera);
    /** How the automatic choices (auto-fit eye and target, ground-grid
     * height, spacing and extent) carry from one render to the next. */
    enum class AutomaticView {
        EveryFrame,  ///< chosen afresh for each image (default)
        Frozen,      ///< chosen on the next render and kept: the view does not drift
        /** fitted to the union of the scene's bounding boxes of every render
         * so far: the view only widens, so a model that moves away is never
         * lost (and the view does not jitter with the motion). */
        Growing,
    };
    /** For animations. A camera that follows a body still follows it; with
     * Frozen its auto-fit distance is the first frame's. setCamera(),
     * setGroundGrid(), setImageSize() or calling this again start afresh. */
    OffscreenRenderer& setAutomaticView(AutomaticView mode);
    /** setAutomaticView(freeze ? Frozen : EveryFrame). */
    OffscreenRenderer& setFreezeAutomaticView(bool freeze);
    OffscreenRenderer& setLighting(const Lighting& lighting);
    OffscreenRenderer& setGroundGrid(const GroundGrid& grid);
    OffscreenRenderer& setScalarColoring(const ScalarColoring& coloring);
    /** Colour of geometry that does not set one (RGB in [0, 1]). */
    OffscreenRenderer& setDefaultColor(const SimTK::Vec3& rgb);
    /** Dark feature edges on solids (brick edges, cylinder rims, mesh
     * creases) and surface outlines; default on. */
    OffscreenRenderer& setShowEdges(bool show);
    /** A caption drawn in the top-left corner (empty: none), e.g. the time. */
    OffscreenRenderer& setCaption(const std::string& text);
    /** Where the one-per-kind warnings go; an empty function restores
     * std::cerr. */
    OffscreenRenderer& setWarningSink(WarningSink sink);

    /** Extra decoration drawn every frame (body id 0 means Ground). */
    OffscreenRenderer& addDecoration(const SimTK::DecorativeGeometry& geometry);
    /** Generator called every frame, like Visualizer::addDecorationGenerator. */
    OffscreenRenderer& addDecorationGenerator(
        std::shared_ptr<SimTK::DecorationGenerator> generator);
    /** Surfaces (deformed plates) drawn every frame. */
    OffscreenRenderer& addSurfaceSource(std::shared_ptr<const SurfaceSource> source);

    const Camera& getCamera() const;
    const Lighting& getLighting() const;
    const GroundGrid& getGroundGrid() const;
    const ScalarColoring& getScalarColoring() const;
    AutomaticView getAutomaticView() const;
    int getWidth() const;
    int getHeight() const;
    int getAntialiasing() const;
    /** Warnings issued so far (each kind once). */
    int getNumWarnings() const;

    // ----------------------------------------------------------- render --
    /** Renders `system` at `state`. Throws std::runtime_error if OSMesa
     * cannot make a context, std::invalid_argument if a SurfaceSource gives
     * a malformed ShadedSurface. */
    Image render(const SimTK::MultibodySystem& system, const SimTK::State& state);
    /** Renders geometry already placed in Ground (body ids ignored) plus
     * surfaces, without a System (mode shapes, tests). */
    Image renderScene(const std::vector<SimTK::DecorativeGeometry>& geometry_G,
                      const std::vector<ShadedSurface>& surfaces);
    /** render() then Image::writePng(path). */
    void renderToPng(const SimTK::MultibodySystem& system, const SimTK::State& state,
                     const std::string& path);

    /** The camera as resolved for the last image (for projecting points). */
    const CameraView& getLastView() const;
    /** The scalar range [min, max] used for the last image (0, 0 if none). */
    SimTK::Vec2 getLastScalarRange() const;

private:
    class Impl;
    std::unique_ptr<Impl> impl;
};

}  // namespace flexfold
