#pragma once
// What a stepper must know of a State's discrete part.
#include "SimTKcommon.h"

namespace flexfold::internal {

/** The auto-update discrete variables of a State realized to Model
 * (Measure::Delay, Minimum, Maximum, ...: swapped with their update values at
 * the start of every step). */
inline int countAutoUpdateDiscreteVariables(const SimTK::State& s) {
    int n = 0;
    for (SimTK::SubsystemIndex i(0); i < s.getNumSubsystems(); ++i)
        for (SimTK::DiscreteVariableIndex d(0); s.hasDiscreteVar(SimTK::DiscreteVarKey(i, d)); ++d)
            if (s.getDiscreteVarUpdateIndex(i, d).isValid()) ++n;
    return n;
}

}  // namespace flexfold::internal
