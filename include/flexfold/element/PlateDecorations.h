#pragma once
/** @file
 * Drawing a FlexiblePlate in Simbody's own terms: a SimTK::DecorationGenerator
 * that emits the deformed plate as a DecorativeMesh (in Ground), optionally
 * split into colour bands of the deflection w, and the undeformed outline as
 * DecorativeLines on the moving plate frame F. No GL: any viewer of Simbody
 * decorations draws it, Simbody's Visualizer (simbody-visualizer) included.
 *
 *     SimTK::Visualizer viz(system);
 *     viz.addDecorationGenerator(new flexfold::PlateDecorationGenerator(plate));
 *
 * or, for whatever draws System::calcDecorativeGeometryAndAppend,
 * flexfold::addPlateDecorations(decorationSubsystem, plate).
 *
 * Default geometry: Simbody draws its default geometry (a frame, a point at
 * the mass centre, lines to the joint frames) on every MobilizedBody, so on
 * the plate's lamina and carriers too, and 3.7 has no per-body switch (only
 * SimbodyMatterSubsystem::setShowDefaultGeometry, for the whole model). With
 * hideDefaultGeometry the generator removes from the geometry it is handed
 * whatever Simbody drew on the plate's own bodies (and the lamina's joint
 * frame on the host body), leaving the host model's geometry alone. The
 * Visualizer hands a generator everything collected for the frame, so this
 * works there; a DecorationSubsystem generator registered at Stage::Position
 * sees what was collected before it in the same array.
 *
 * Simbody's Visualizer caches every DecorativeMesh it is sent by the
 * address of its mesh and never forgets it (at most 65535 meshes per
 * session). So that a new mesh is never taken for an old one at a reused
 * address, the generator keeps the meshes it emitted alive for its own
 * lifetime: about 10 kB per frame and colour band at the default grid.
 */
#include "flexfold/element/FlexiblePlate.h"

#include "SimTKsimbody.h"

#include <vector>

namespace flexfold {

struct PlateDecorationOptions {
    int gridU = 21;                    ///< mesh points along the span, 2..200
    int gridV = 11;                    ///< mesh points along the chord, 2..200
    SimTK::Vec3 color{1.0, 0.5, 0.0};  ///< plate colour (RGB in [0, 1])
    double opacity = 1;                ///< in (0, 1]
    /** Split the mesh into numColorBands meshes coloured blue (w = −range)
     * through white to red (w = +range) by each face's mean deflection. */
    bool colorByDeflection = false;
    int numColorBands = 7;  ///< 2..32
    /** |w| [m] of the outermost bands; 0: the frame's own max |w|. */
    double deflectionRange_m = 0;
    bool showOutline = true;  ///< the undeformed planform's border, on F
    SimTK::Vec3 outlineColor{0.1, 0.1, 0.1};
    bool hideDefaultGeometry = true;  ///< see the file comment
    /** Throws std::invalid_argument naming a value out of range. */
    void validate() const;
};

class PlateDecorationGenerator : public SimTK::DecorationGenerator {
public:
    /** Draws `plate` (which must outlive the generator). Throws
     * std::invalid_argument for bad options. */
    explicit PlateDecorationGenerator(const FlexiblePlate& plate,
                                      const PlateDecorationOptions& options = {});
    /** Appends the plate's decorations for `state` (realised to Position)
     * and, with hideDefaultGeometry, removes the plate bodies' default
     * geometry from `geometry`. */
    void generateDecorations(const SimTK::State& state,
                             SimTK::Array_<SimTK::DecorativeGeometry>& geometry) override;

    const PlateDecorationOptions& getOptions() const { return options_; }

private:
    void removeDefaultGeometry(SimTK::Array_<SimTK::DecorativeGeometry>& geometry) const;

    const FlexiblePlate* plate_;
    PlateDecorationOptions options_;
    std::vector<SimTK::PolygonalMesh> emitted_;  // kept alive: see the file comment
};

/** Registers a PlateDecorationGenerator at Stage::Position with a
 * DecorationSubsystem (which takes ownership). */
void addPlateDecorations(SimTK::DecorationSubsystem& decorations, const FlexiblePlate& plate,
                         const PlateDecorationOptions& options = {});

}  // namespace flexfold
