#pragma once
// Private to flexfold_render: the frame's primitives in Ground, collected
// from DecorativeGeometry and ShadedSurfaces before any GL call, so that the
// bounding box (auto-fit), clip planes and draw order are known up front.
#include "flexfold/render/ShadedSurface.h"

#include <SimTKcommon.h>

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace flexfold {
namespace internal {

/** Triangles with per-vertex position, normal and RGBA colour. */
struct TriangleBuffer {
    std::vector<float> position;  // 9 per triangle
    std::vector<float> normal;    // 9 per triangle
    std::vector<float> color;     // 12 per triangle
    size_t size() const { return position.size() / 9; }
    void clear() {
        position.clear();
        normal.clear();
        color.clear();
    }
};

/** Line segments with per-vertex RGBA colour and a width per segment in
 * output pixels (multiplied by the supersampling factor when drawn). */
struct LineBuffer {
    std::vector<float> position;  // 6 per segment
    std::vector<float> color;     // 8 per segment
    std::vector<float> width;     // 1 per segment
    size_t size() const { return width.size(); }
    void clear() {
        position.clear();
        color.clear();
        width.clear();
    }
};

struct PointBuffer {
    std::vector<float> position;  // 3 per point
    std::vector<float> color;     // 4 per point
    std::vector<float> size;      // output pixels
    void clear() {
        position.clear();
        color.clear();
        size.clear();
    }
};

struct TextItem {
    SimTK::Vec3 anchor_G;  // ignored for screen text
    std::string text;
    SimTK::Vec3 color;
    double scale = 1;
    bool screen = false;
};

struct Scene {
    TriangleBuffer opaque;
    TriangleBuffer transparent;
    LineBuffer lines;
    PointBuffer points;
    std::vector<TextItem> texts;
    SimTK::Vec3 lo{1e300, 1e300, 1e300};
    SimTK::Vec3 hi{-1e300, -1e300, -1e300};
    bool hasSurfaceScalars = false;

    void clear();
    bool isEmpty() const { return lo[0] > hi[0]; }
    void grow(const SimTK::Vec3& p) {
        for (int k = 0; k < 3; ++k) {
            if (p[k] < lo[k]) lo[k] = p[k];
            if (p[k] > hi[k]) hi[k] = p[k];
        }
    }
};

/** One message per kind; `sink` receives the text. */
class Warnings {
public:
    std::function<void(const std::string&)> sink;
    void warn(const std::string& kind, const std::string& message);
    int count() const { return static_cast<int>(issued.size()); }

private:
    std::set<std::string> issued;
};

/** A triangle mesh in a geometry's local frame, before scale and placement. */
struct LocalMesh {
    std::vector<SimTK::Vec3> p;
    std::vector<SimTK::Vec3> n;
    std::vector<std::array<int, 3>> tri;
    std::vector<std::array<int, 2>> featureEdges;  // drawn dark on surfaces
    std::vector<std::array<int, 2>> wireEdges;     // wireframe; empty = triangle edges
    void append(const LocalMesh& other, const SimTK::Transform& X);
};

/** Tessellations (local frames as Simbody defines them). */
LocalMesh makeSphereMesh(int slices, int stacks);  // unit sphere, poles on ±y
LocalMesh makeBrickMesh(const SimTK::Vec3& halfLengths);
LocalMesh makeCylinderMesh(double radius, double halfHeight, int segments);  // axis y
LocalMesh makeConeMesh(double baseRadius, double height, int segments);      // base at 0, apex +y
LocalMesh makeTorusMesh(double torusRadius, double tubeRadius, int segments, int tubeSegments);
LocalMesh makeDiskMesh(double radius, int segments);  // xy plane, normal +z
LocalMesh makeArrowMesh(const SimTK::Vec3& start, const SimTK::Vec3& end, double tipLength,
                        int segments);
/** Polygon mesh: fan-triangulated, normals smoothed across edges whose
 * dihedral angle is under 40°, feature edges at creases and borders. */
LocalMesh makePolygonalMesh(const SimTK::PolygonalMesh& mesh);

/** Options the scene builder needs from the renderer. */
struct BuildOptions {
    SimTK::Vec3 defaultColor{0.72, 0.74, 0.80};
    bool showEdges = true;
    double scalarMin = -1;
    double scalarMax = 1;
    int colorMap = 0;  // flexfold::ColorMap as int
};

/** Appends the primitives of a ShadedSurface to the scene. */
void addSurfaceToScene(const ShadedSurface& surface, const BuildOptions& options, Scene& scene);

}  // namespace internal
}  // namespace flexfold
