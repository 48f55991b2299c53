#pragma once
// Shared by the Campbell study and the Kane spin-up: the hub Pin of a plate
// spun about an axis through F's origin, and the mode-count check of a spin run.
#include "flexfold/element/FlexiblePlate.h"
#include "flexfold/element/PlateModel.h"
#include "util/Require.h"

#include <SimTKsimbody.h>

#include <string>

namespace flexfold {
namespace internal {

// Pin at F's origin whose rotation axis is `axis` (F and Ground coincide at q = 0).
inline SimTK::MobilizedBody::Pin makeHub(SimTK::SimbodyMatterSubsystem& matter,
                                         const SimTK::Vec3& axis) {
    using namespace SimTK;
    const Rotation R(UnitVec3(axis), ZAxis);  // the Pin turns about its frames' z
    return MobilizedBody::Pin(matter.Ground(), Transform(R),
                              Body::Rigid(MassProperties(0, Vec3(0), Inertia(0))), Transform(R));
}

inline void checkModes(const PlateModel& model, Fidelity fid, int numModes, const char* who) {
    require(
        fid != Fidelity::Rigid,
        std::string(who) + ": fidelity 'rigid' has no elastic modes; allowed: linear, nonlinear");
    const int maxModes = model.getNumModes();
    const int minModes = fid == Fidelity::Nonlinear ? 3 : 1;
    require(numModes >= minModes && numModes <= maxModes,
            std::string(who) + ": numModes = " + std::to_string(numModes) +
                " is outside the allowed range [" + std::to_string(minModes) + ", " +
                std::to_string(maxModes) + "] for " + toString(fid) +
                " fidelity (the upper limit is the plate model's basis size)");
}

}  // namespace internal
}  // namespace flexfold
