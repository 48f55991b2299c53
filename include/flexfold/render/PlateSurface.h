#pragma once
/** @file
 * Draws a FlexiblePlate as its deformed surface: the real deflection field
 * w(x, y) and (nonlinear fidelity) the foreshortening U, sampled on a grid
 * over the planform, coloured by the deflection w [m] or by the bending
 * strain-energy density e = ½ D [(κxx + κyy)² − 2(1 − ν)(κxx κyy − κxy²)]
 * [J/m²] (κ = ∂²w), optionally with the undeformed plate's outline.
 *
 * Deformation scale k (as FE post-processors show it): a drawn point is
 * X_GF·(p0 + k·(p − p0)), with p0 = (x, y, 0) the undeformed point and p
 * the deformed one in the plate frame F, so mm-scale deflections of a
 * metre-scale plate become visible; the colours (w, e) stay the true
 * values. Say so in the caption (formatDeformationScale).
 */
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/render/ShadedSurface.h"

#include <string>

namespace flexfold {

enum class PlateColoring { Deflection, StrainEnergyDensity };

class PlateSurfaceSource : public SurfaceSource {
public:
    /** nu × nv samples over the planform (mapped coordinates), each in [2, 1000].
     * The plate must outlive this source. Throws std::invalid_argument. */
    explicit PlateSurfaceSource(const FlexiblePlate& plate, int nu = 41, int nv = 21,
                                PlateColoring coloring = PlateColoring::Deflection,
                                bool showUndeformedOutline = false);
    void appendSurfaces(const SimTK::State& state,
                        std::vector<ShadedSurface>& surfaces) const override;

    /** Deformation scale k > 0 (finite; default 1, the true shape). Throws
     * std::invalid_argument otherwise. */
    PlateSurfaceSource& setDeformationScale(double k);
    double getDeformationScale() const { return scale_; }
    /** Caption text for a scale: "deformation x 10" (empty for k = 1). */
    static std::string formatDeformationScale(double k);

private:
    const FlexiblePlate& plate_;
    int nu_, nv_;
    PlateColoring coloring_;
    bool outline_;
    double scale_ = 1.0;
    std::vector<double> x_, y_;      // grid points in F (u fastest)
    std::vector<FieldValue> modes_;  // point-major: modes_[p * n + i]
};

}  // namespace flexfold
