#pragma once
/** @file
 * Deformed surfaces (flexible plates) handed to the renderer as triangle
 * meshes in Ground, with an optional scalar per vertex (deflection w in m,
 * bending strain energy density in J/m², …) that the renderer colours
 * through a colour map and explains with a colour bar.
 *
 * The physics side implements SurfaceSource (for example, a FlexiblePlate
 * sampling its deflection field w(x, y) and foreshortening on a grid) and
 * registers it with OffscreenRenderer::addSurfaceSource(). makeGridSurface()
 * builds the mesh from a parametric grid.
 */
#include <SimTKcommon.h>

#include <array>
#include <functional>
#include <vector>

namespace flexfold {

/** A triangle mesh in Ground, smooth-shaded by the renderer.
 * Invariants (checked by validate()): normals_G is empty or the same size as
 * vertices_G; scalar is empty or the same size as vertices_G; every index in
 * triangles and outlineEdges is in [0, vertices_G.size()); every coordinate
 * is finite. Winding does not matter (two-sided lighting). */
struct ShadedSurface {
    std::vector<SimTK::Vec3> vertices_G;           ///< positions in Ground [m]
    std::vector<SimTK::Vec3> normals_G;            ///< unit normals (empty: computed)
    std::vector<double> scalar;                    ///< per-vertex field (empty: uniform colour)
    std::vector<std::array<int, 3>> triangles;     ///< vertex indices
    std::vector<std::array<int, 2>> outlineEdges;  ///< drawn as lines (optional)
    /** Colour when `scalar` is empty (components in [0, 1]). */
    SimTK::Vec3 color = SimTK::Vec3(0.72, 0.76, 0.84);
    /** Colour of the outline edges. A surface with outline edges but no
     * triangles draws as lines only (for example the undeformed outline). */
    SimTK::Vec3 outlineColor = SimTK::Vec3(0.12, 0.13, 0.15);
    /** 1 = opaque; 0 < opacity < 1 is drawn blended, back to front. */
    double opacity = 1.0;
    /** Draw the edges of every triangle as thin lines (a mesh look). */
    bool showMeshLines = false;

    /** Throws std::invalid_argument naming the first broken invariant. */
    void validate() const;
};

/** Something that contributes surfaces for a State (a flexible plate, a
 * mode shape, …). Called by the renderer on its own thread, once per frame,
 * with the State realized to at least Stage::Position. */
class SurfaceSource {
public:
    virtual ~SurfaceSource();
    /** Appends this source's surfaces for `state` to `surfaces`. */
    virtual void appendSurfaces(const SimTK::State& state,
                                std::vector<ShadedSurface>& surfaces) const = 0;
};

/** A grid surface of nu × nv vertices at parameters u = i/(nu−1),
 * v = j/(nv−1) (i < nu, j < nv), vertex index i + nu·j, positions
 * position_G(u, v) [m], scalar scalar(u, v) (left empty if `scalar` is an
 * empty function), two triangles per cell, unit normals from the cross
 * product ∂p/∂u × ∂p/∂v by finite differences on the grid (central inside,
 * one-sided on the border), and the grid's border as outlineEdges.
 * Throws std::invalid_argument if nu or nv is below 2 or above 4096, if
 * position_G is empty, or if it returns a non-finite point. */
ShadedSurface makeGridSurface(int nu, int nv,
                              const std::function<SimTK::Vec3(double u, double v)>& position_G,
                              const std::function<double(double u, double v)>& scalar = {});

/** The same grid surface from already-sampled points: points_G[i + nu·j]
 * is the vertex at (i, j) (u fastest, "row-major in v"), scalar is empty or
 * of the same size. Throws std::invalid_argument if the sizes do not match
 * nu·nv, nu or nv is outside [2, 4096], or a point is not finite. */
ShadedSurface makeGridSurface(int nu, int nv, const std::vector<SimTK::Vec3>& points_G,
                              const std::vector<double>& scalar = {});

}  // namespace flexfold
