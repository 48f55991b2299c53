#pragma once
// The CalculiX frequencies of a plate for the compare-references study, in
// a translation unit of its own (CalculixDriver.h and SpinStudies.h each
// define a SpinAxis and cannot be included together).
#include "flexfold/element/PlateModel.h"

#include <string>
#include <vector>

namespace flexfold {
namespace internal {

/** True when ccx is found (the configured path, else on PATH). */
bool isCalculixFound(const std::string& executable);

/** The out-of-plane clamped frequencies [rad/s] of a uniform S8R mesh of
 * spanwise x chordwise elements (first numModes modes asked of ccx);
 * numNodes gets the shell nodes. Throws what CalculixDriver throws. */
std::vector<double> calcCalculixOutOfPlaneFrequencies(const Planform& planform,
                                                      const Material& material, int spanwise,
                                                      int chordwise, int numModes,
                                                      const std::string& executable, int& numNodes);

}  // namespace internal
}  // namespace flexfold
