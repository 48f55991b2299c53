#pragma once
// The small folding wing of the study tests: a Section-3-like wing of
// rectangles (inner panel 0.4 x 0.4 m, outer plate 0.2 x 0.4 m, 2 mm,
// 1600 kg/m^3, 10 GPa) with a small polynomial basis for speed, as the text
// of a folding-wing model file.
#include <string>

namespace flexfold {
namespace test {

inline std::string smallWingModelToml(int spanwise, int chordwise) {
    return R"(
description = "test wing"
[inner]
span_m = 0.4
root_chord_m = 0.4
leading_edge_sweep_deg = 0.0
trailing_edge_sweep_deg = 0.0
thickness_m = 0.002
density_kg_m3 = 1600.0
[outer.planform]
span_m = 0.2
root_chord_m = 0.4
leading_edge_sweep_deg = 0.0
trailing_edge_sweep_deg = 0.0
[outer.material]
youngs_modulus_Pa = 10e9
poisson_ratio = 0.3
density_kg_m3 = 1600.0
thickness_m = 0.002
[outer.basis]
kind = "polynomial"
spanwise = )" +
           std::to_string(spanwise) + "\nchordwise = " + std::to_string(chordwise) + "\n";
}

/** The base scenario of the study tests and benchmarks, on the wing model in
 * "wing.toml" next to it (the small wing above in the tests): nonlinear, `modes` modes,
 * `duration_s` long, the root locked and the fold hinge free under a sine torque whose amplitude,
 * frequency and end the studies set (the phase is kept), no frames. */
inline std::string studyBaseScenarioToml(int modes = 4, const std::string& duration_s = "0.3") {
    return R"(
model = "wing.toml"
fidelity = "nonlinear"
modes = )" +
           std::to_string(modes) + "\nduration_s = " + duration_s + R"(
report_interval_s = 0.005
[hinges.root]
mode = "locked"
[hinges.fold]
mode = "free"
[hinges.fold.torque]
kind = "sine"
amplitude_N_m = 0.04
frequency_Hz = 1.0
phase_deg = 90.0
[frames]
enabled = false
)";
}

/** A frequencies study of the base scenario: rigid and linear at 30 degrees
 * fold, the root on a 40 N m/rad servo, the fold hinge locked, two modes
 * reported. */
inline const char* smallWingModeShapeStudyToml() {
    return R"(
study = "frequencies"
scenario = "base.toml"
fidelities = ["rigid", "linear"]
[frequencies]
fold_angles_deg = [30.0]
root_hinge = "servo"
root_stiffness_N_m_rad = 40.0
fold_hinge = "locked"
reported_modes = 2
)";
}

}  // namespace test
}  // namespace flexfold
