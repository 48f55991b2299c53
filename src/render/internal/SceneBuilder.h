#pragma once
// Private to flexfold_render: visits DecorativeGeometry (Simbody's
// DecorativeGeometryImplementation) and appends placed primitives to a Scene.
#include "render/internal/Scene.h"

#include <Simbody.h>

#include <map>
#include <memory>
#include <string>

namespace flexfold {
namespace internal {

/** Mesh files loaded once per renderer; a failed load is remembered too. */
struct MeshFileCache {
    struct Entry {
        std::shared_ptr<const LocalMesh> mesh;  // null if the load failed
        std::string error;
    };
    std::map<std::string, Entry> entries;
};

class SceneBuilder : public SimTK::DecorativeGeometryImplementation {
public:
    /** `matter` and `state` may be null (geometry already in Ground). */
    SceneBuilder(Scene& scene, const BuildOptions& options, Warnings& warnings,
                 MeshFileCache& meshCache, const SimTK::SimbodyMatterSubsystem* matter,
                 const SimTK::State* state);

    /** Draws one decoration, or skips it with a warning; never throws for
     * unknown or broken geometry. */
    void add(const SimTK::DecorativeGeometry& geometry);

    void implementPointGeometry(const SimTK::DecorativePoint&) override;
    void implementLineGeometry(const SimTK::DecorativeLine&) override;
    void implementBrickGeometry(const SimTK::DecorativeBrick&) override;
    void implementCylinderGeometry(const SimTK::DecorativeCylinder&) override;
    void implementCircleGeometry(const SimTK::DecorativeCircle&) override;
    void implementSphereGeometry(const SimTK::DecorativeSphere&) override;
    void implementEllipsoidGeometry(const SimTK::DecorativeEllipsoid&) override;
    void implementFrameGeometry(const SimTK::DecorativeFrame&) override;
    void implementTextGeometry(const SimTK::DecorativeText&) override;
    void implementMeshGeometry(const SimTK::DecorativeMesh&) override;
    void implementMeshFileGeometry(const SimTK::DecorativeMeshFile&) override;
    void implementTorusGeometry(const SimTK::DecorativeTorus&) override;
    void implementArrowGeometry(const SimTK::DecorativeArrow&) override;
    void implementConeGeometry(const SimTK::DecorativeCone&) override;

private:
    bool placement(const SimTK::DecorativeGeometry& g, SimTK::Transform& X_GD, const char* kind);
    SimTK::Vec3 scaleOf(const SimTK::DecorativeGeometry& g) const;
    SimTK::Vec3 colorOf(const SimTK::DecorativeGeometry& g, const SimTK::Vec3& fallback) const;
    double opacityOf(const SimTK::DecorativeGeometry& g) const;
    int segmentsFor(const SimTK::DecorativeGeometry& g, int base) const;
    void emit(const SimTK::DecorativeGeometry& g, const LocalMesh& mesh,
              const SimTK::Vec3& extraScale, const char* kind);
    void addLine(const SimTK::Vec3& a, const SimTK::Vec3& b, const SimTK::Vec3& color,
                 double opacity, double width);

    Scene& scene;
    const BuildOptions& options;
    Warnings& warnings;
    MeshFileCache& meshCache;
    const SimTK::SimbodyMatterSubsystem* matter;
    const SimTK::State* state;
};

}  // namespace internal
}  // namespace flexfold
