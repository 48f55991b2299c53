#pragma once
/** @file
 * Draws a FlexiblePlate as its deformed surface: the real deflection field
 * w(x, y) and (nonlinear fidelity) the foreshortening U, sampled on a grid
 * over the planform, coloured by the deflection w [m] or by the bending
 * strain-energy density e = ½ D [(κxx + κyy)² − 2(1 − ν)(κxx κyy − κxy²)]
 * [J/m²] (κ = ∂²w), optionally with the undeformed plate's outline.
 */
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/render/ShadedSurface.h"

namespace flexfold {

enum class PlateColoring { Deflection, StrainEnergyDensity };

class PlateSurfaceSource : public SurfaceSource {
public:
    /** nu × nv samples over the planform (mapped coordinates), each in [2, 1000].
     * The plate must outlive this source. Throws std::invalid_argument. */
    explicit PlateSurfaceSource(const FlexiblePlate& plate, int nu = 41, int nv = 21,
                                PlateColoring coloring = PlateColoring::Deflection,
                                bool showUndeformedOutline = false);
    void appendSurfaces(const SimTK::State& state, std::vector<ShadedSurface>& surfaces) const override;

private:
    const FlexiblePlate& plate_;
    int nu_, nv_;
    PlateColoring coloring_;
    bool outline_;
    std::vector<double> x_, y_;        // grid points in F (u fastest)
    std::vector<FieldValue> modes_;    // point-major: modes_[p * n + i]
};

}  // namespace flexfold
