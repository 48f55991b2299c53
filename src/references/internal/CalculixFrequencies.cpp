#include "references/internal/CalculixFrequencies.h"

#include "flexfold/references/CalculixDriver.h"

namespace flexfold {
namespace internal {

bool isCalculixFound(const std::string& executable) {
    return !CalculixDriver::findExecutable(executable).empty();
}

std::vector<double> calcCalculixOutOfPlaneFrequencies(const Planform& planform,
                                                      const Material& material, int spanwise,
                                                      int chordwise, int numModes,
                                                      const std::string& executable,
                                                      int& numNodes) {
    CalculixOptions co;
    co.executable = executable;
    FeMeshOptions mesh;
    mesh.spanwiseElements = spanwise;
    mesh.chordwiseElements = chordwise;
    const FeFrequencyResult fe =
        CalculixDriver(co).calcFrequencies(planform, material, numModes, mesh);
    std::vector<double> w;
    for (size_t k = 0; k < fe.omega_rad_s.size(); ++k)
        if (fe.isOutOfPlane(int(k))) w.push_back(fe.omega_rad_s[k]);
    numNodes = int(fe.mesh.nodes.size());
    return w;
}

}  // namespace internal
}  // namespace flexfold
